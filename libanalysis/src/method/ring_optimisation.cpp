// Section 4.2: optimising a valid one-ring by removing points. A round removes points one after
// another under the current projection and only then validates ("removes several points at once
// before evaluating"); rounds repeat from the new ring and normal until one achieves nothing.
// Restart 0 removes greedily while e_p improves and validates the end of the round, bisecting for
// the longest valid prefix when the end is not valid. The sampled restarts walk down to three
// members and validate the prefixes of the walk with the lowest e_p, best first. Every validated
// ring is a candidate (e_p + min e_s).

#include "search_state.hpp"

#include "onering/analysis/normal_from_ring.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>

namespace onering::method {

namespace {

bool removable(const SearchState& s, const RingMembers& ring, std::size_t pos) {
  // Removing a member merges its two wedges. When the merged wedge is narrower than pi, a point
  // of Q inside the new triangle (the removed point itself, for a reflex vertex) would make the
  // ring invalid under the current projection: such removals are not candidates.
  const std::size_t m = ring.size();
  const auto prev = static_cast<std::size_t>(ring[(pos + m - 1) % m]);
  const auto next = static_cast<std::size_t>(ring[(pos + 1) % m]);
  const auto self = static_cast<std::size_t>(ring[pos]);
  const TangentProjection& p = s.proj;
  const double a0 = p.angle[prev];
  const double span = ccw_angle(a0, p.angle[next]);
  if (span >= std::numbers::pi) return true;
  const double ex = p.x[next] - p.x[prev], ey = p.y[next] - p.y[prev];
  const double tol = 1e-9 * s.ring_nb.mean_distance * std::sqrt(ex * ex + ey * ey);
  // Only the points within the merged wedge can lie in the new triangle: walk Q counter-clockwise
  // from prev's direction (s.by_angle) until the wedge ends. ccw_angle(a0, .) grows along the walk
  // except at the seam, where an angle of -pi (y = -0) can come out one ulp below the +pi before
  // it: a point at +pi does not end the walk.
  const RingMembers& order = s.by_angle;
  const std::size_t k = order.size();
  const auto first = static_cast<std::size_t>(
      std::upper_bound(order.begin(), order.end(), a0,
                       [&](double a, int j) { return a < p.angle[static_cast<std::size_t>(j)]; }) -
      order.begin());
  for (std::size_t t = 0; t < k; ++t) {
    const auto j = static_cast<std::size_t>(order[(first + t) % k]);
    if (ccw_angle(a0, p.angle[j]) >= span) {
      if (p.angle[j] == std::numbers::pi) continue;
      break;
    }
    if ((s.member[j] && j != self) || j == prev || j == next) continue;
    const double cross = ex * (p.y[j] - p.y[prev]) - ey * (p.x[j] - p.x[prev]);
    if (cross > tol) return false;
  }
  return true;
}

bool try_prefix(SearchState& s, const RingMembers& start, std::size_t count, const Eigen::Vector3d& normal) {
  // The round's start ring without the first `count` removed points. A smooth candidate is
  // validated with the normal it yields (s.proj is the projection the removals were chosen under);
  // a feature candidate keeps its model's normal, must stay valid under it and, where asked, its
  // wedges must split into its planes' groups (section 6).
  const AnalysisParams& p = s.params;
  s.trial.clear();
  const auto removed_end = s.removed.begin() + static_cast<std::ptrdiff_t>(count);
  for (int j : start)
    if (std::find(s.removed.begin(), removed_end, j) == removed_end) s.trial.push_back(j);
  if (s.fixed_feature >= 0) {
    bool valid = false;
    {
      const StageTimer timer(s.times, &StageTimes::validation);
      valid = ring_is_valid_under(s.ring_nb, s.proj, s.trial, s.scratch) && feature_ring_splits(s, s.trial, s.proj);
    }
    if (valid) {
      consider(s, s.trial, normal, s.proj);
      s.cand_normal = normal;
    }
    return valid;
  }
  Eigen::Vector3d n2;
  {
    const StageTimer timer(s.times, &StageTimes::normal);
    n2 = normal_from_ring(s.ring_nb, s.proj, s.trial, p);
  }
  bool valid = false;
  {
    const StageTimer timer(s.times, &StageTimes::validation);
    if (n2.squaredNorm() > 0 && n2.dot(normal) > p.min_normal_dot) {
      s.reproj.project(s.ring_nb, n2);
      valid = ring_is_valid_under(s.ring_nb, s.reproj, s.trial, s.scratch);
    }
  }
  if (valid) {
    consider(s, s.trial, n2, s.reproj);
    s.cand_normal = n2;
  }
  return valid;
}

std::size_t pick_removal(SearchState& s, bool greedy) {
  // Greedy: the removable member whose removal lowers e_p most (none when nothing improves).
  // Sampled: any removable member, with probability ~ exp(-delta / temperature) (section 4.2's
  // importance sampling); the walk may worsen e_p for a while, which lets it leave a local minimum
  // such as two symmetric spikes that only pay off when both are gone.
  const AnalysisParams& p = s.params;
  const std::size_t m = s.trial.size();
  const double base = s.scorer.total();
  s.delta.resize(m);
  const bool combined = p.removal == RemovalCriterion::Combined;
  double base_shape = 0;
  if (combined) {
    const Eigen::Vector3d nb = normal_from_ring(s.ring_nb, s.proj, s.trial, p);
    base_shape = nb.squaredNorm() > 0 ? shape_fit(s, nb).best_score() : 0.0;
  }
  double lowest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < m; ++i) {
    s.delta[i] = s.scorer.without(i) - base;
    if (combined) {  // plus the change of min e_s at the normal of the ring without member i
      s.without = s.trial;
      s.without.erase(s.without.begin() + static_cast<std::ptrdiff_t>(i));
      const Eigen::Vector3d ni = normal_from_ring(s.ring_nb, s.proj, s.without, p);
      if (ni.squaredNorm() > 0) s.delta[i] += shape_fit(s, ni).best_score() - base_shape;
    }
    lowest = std::min(lowest, s.delta[i]);
  }
  if (greedy) {
    for (;;) {
      std::size_t pick = m;
      for (std::size_t i = 0; i < m; ++i)
        if (s.delta[i] < 0 && (pick == m || s.delta[i] < s.delta[pick])) pick = i;
      if (pick == m || removable(s, s.trial, pick)) return pick;
      s.delta[pick] = 0;  // ruled out: it would leave a point of Q inside the ring
    }
  }
  // weights in s.delta from here on
  double total = 0;
  for (std::size_t i = 0; i < m; ++i) {
    s.delta[i] = std::exp(-(s.delta[i] - lowest) / p.removal_temperature);
    total += s.delta[i];
  }
  while (total > 1e-300) {
    double u = s.rng.uniform() * total;
    std::size_t pick = m - 1;
    for (std::size_t i = 0; i < m; ++i) {
      u -= s.delta[i];
      if (u < 0 && s.delta[i] > 0) {
        pick = i;
        break;
      }
    }
    if (s.delta[pick] > 0 && removable(s, s.trial, pick)) return pick;
    total -= s.delta[pick];
    s.delta[pick] = 0;
  }
  return m;
}

bool pick_pair(SearchState& s, std::size_t& first, std::size_t& second) {
  // Greedy look-ahead when no single removal improves e_p: the best pair of removals. Symmetric
  // configurations need it, e.g. a hexagonal lattice's 8-ring whose two opposite spikes each
  // break the symmetry alone but leave the regular 6-ring together. O(n^2) score updates, run only
  // once per round at the greedy path's end.
  const std::size_t m = s.trial.size();
  if (m < 5) return false;
  const double base = s.scorer.total();
  double best = 0;
  bool found = false;
  for (std::size_t i = 0; i < m; ++i) {
    if (!removable(s, s.trial, i)) continue;
    s.pair_scorer = s.scorer;
    s.pair_scorer.remove(i);
    s.pair_ring = s.trial;
    s.pair_ring.erase(s.pair_ring.begin() + static_cast<std::ptrdiff_t>(i));
    const int qi = s.trial[i];
    s.member[static_cast<std::size_t>(qi)] = 0;
    for (std::size_t j = 0; j < m - 1; ++j) {
      const double d = s.pair_scorer.without(j) - base;
      if (d < best - 1e-12 && removable(s, s.pair_ring, j)) {
        best = d;
        first = i;
        second = j;
        found = true;
      }
    }
    s.member[static_cast<std::size_t>(qi)] = 1;
  }
  return found;
}

// One round's removals under s.proj; fills s.removed and s.prefix_score.
void remove_points(SearchState& s, bool greedy) {
  s.round_start = s.ring;
  s.trial = s.ring;
  s.member.assign(s.ring_nb.size(), 0);
  for (int j : s.trial) s.member[static_cast<std::size_t>(j)] = 1;
  s.removed.clear();
  s.scorer.reset(s.proj, s.trial, s.params);
  s.prefix_score.assign(1, s.scorer.total());
  auto remove_at = [&](std::size_t pos) {
    const int q = s.trial[pos];
    s.member[static_cast<std::size_t>(q)] = 0;
    s.removed.push_back(q);
    s.trial.erase(s.trial.begin() + static_cast<std::ptrdiff_t>(pos));
    s.scorer.remove(pos);
    s.prefix_score.push_back(s.scorer.total());
  };
  while (s.trial.size() > 3) {
    const std::size_t pos = pick_removal(s, greedy);
    if (pos != s.trial.size()) {
      remove_at(pos);
      continue;
    }
    std::size_t first = 0, second = 0;
    if (!greedy || !pick_pair(s, first, second)) break;
    remove_at(first);
    remove_at(second);
  }
}

// The number of removals of the round that is adopted (0: none validated).
std::size_t adopt_prefix(SearchState& s, bool greedy, const Eigen::Vector3d& n) {
  if (greedy) {
    std::size_t lo = 0, hi = s.removed.size();
    if (try_prefix(s, s.round_start, hi, n)) return hi;
    while (hi - lo > 1) {
      const std::size_t mid = (lo + hi) / 2;
      if (try_prefix(s, s.round_start, mid, n))
        lo = mid;
      else
        hi = mid;
    }
    if (lo > 0) try_prefix(s, s.round_start, lo, n);  // leaves s.trial / s.cand_normal at lo
    return lo;
  }
  // the improving prefixes, lowest e_p first; the first that validates is adopted
  s.order.clear();
  for (std::size_t c = 1; c < s.prefix_score.size(); ++c)
    if (s.prefix_score[c] < s.prefix_score[0]) s.order.push_back(c);
  std::sort(s.order.begin(), s.order.end(), [&](std::size_t a, std::size_t b) {
    return s.prefix_score[a] < s.prefix_score[b] || (s.prefix_score[a] == s.prefix_score[b] && a < b);
  });
  for (std::size_t t = 0; t < s.order.size() && t < kPrefixTries; ++t)
    if (try_prefix(s, s.round_start, s.order[t], n)) return s.order[t];
  return 0;
}

}  // namespace

void optimise_ring(SearchState& s, const Candidate& start, int restart) {
  const bool greedy = restart == 0;
  s.ring = start.ring;
  Eigen::Vector3d n = start.normal;
  for (int round = 0; round < kMaxRemovalRounds && s.ring.size() > 3; ++round) {
    {
      const StageTimer timer(s.times, &StageTimes::one_ring);
      s.proj.project(s.ring_nb, n);
      s.by_angle.resize(s.ring_nb.size());
      std::iota(s.by_angle.begin(), s.by_angle.end(), 0);
      order_by_angle(s.proj, s.by_angle);
    }
    remove_points(s, greedy);
    if (s.removed.empty()) break;
    if (adopt_prefix(s, greedy, n) == 0) break;
    s.ring.swap(s.trial);
    n = s.cand_normal;
  }
}

}  // namespace onering::method
