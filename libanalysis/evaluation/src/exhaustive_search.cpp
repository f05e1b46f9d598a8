// Section 7.3: the exhaustive search over every one-ring of a small neighbourhood, and its
// comparison with the heuristic on the synthetic cases.
#include "onering/evaluation/exhaustive_search.hpp"

#include "onering/analysis/analyze.hpp"
#include "onering/analysis/local_frame.hpp"
#include "onering/analysis/normal_from_ring.hpp"
#include "onering/analysis/one_ring.hpp"
#include "onering/analysis/ring_score.hpp"
#include "onering/analysis/shape_models.hpp"
#include "onering/core/error.hpp"
#include "onering/evaluation/synthetic_sweep.hpp"

#include "onering/core/parallel_for.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <string>
#include <utility>

namespace onering::evaluation {

namespace {
using Clock = std::chrono::steady_clock;

void check(bool ok, const std::string& what) {
  if (!ok) throw ParameterError(what);
}

// The normal of the plane through d that fits the members best: the smallest singular vector of
// their offsets from d.
Eigen::Vector3d plane_normal(const Neighbourhood& q, const RingMembers& ring) {
  return local_frame(q.offset, ring).axes[0];
}

// min_s e_s at the unoriented normal: the better of n and -n. The models are meant to be symmetric
// (each one-sided model is fitted on both sides), but are not exactly: an exact hexagonal saddle's
// 6-ring scores 0 at +z and 0.1 at -z. The orientation of a normal is not part of the method
// (docs/decisions.md, "Normal sign"), so neither the optimum nor the heuristic pays for it.
double unoriented_shape_score(const Neighbourhood& q, const Eigen::Vector3d& n, const AnalysisParams& params) {
  return std::min(fit_shape_models(q, n, params).best_score(), fit_shape_models(q, -n, params).best_score());
}

// The working memory of one search.
struct Search {
  const AnalysisParams& params;
  const ExhaustiveOptions& options;
  Neighbourhood ring_q, shape_q;
  TangentProjection proj, reproj;
  RingMembers ring, previous;
  std::vector<int> scratch;
  // The normals visited for the current subset, with the start that visited them. A normal fixes
  // the projection, hence the order and the next normal: a start that reaches a normal visited
  // before follows the same path from there.
  std::vector<std::pair<Eigen::Vector3d, int>> visited;

  // The fixed point of order <-> normal for the members in `ring` from the start normal `n`
  // (start number `start`); on success `ring` is ordered counter-clockwise about the returned
  // pair's normal. A member that projects onto d on the way (a start parallel to its offset, as on
  // exact lattices) is sorted anywhere and may leave the origin at the next normal; only the final
  // pair must be valid. False also when the path joins an earlier start's (already considered);
  // a path that cycles stops and is validated where it is.
  bool settle(Eigen::Vector3d n, int start, Eigen::Vector3d& normal) {
    for (int it = 0; it < options.max_iterations; ++it) {
      const auto seen = std::find_if(visited.begin(), visited.end(), [&](const auto& v) { return v.first == n; });
      if (seen != visited.end()) {
        if (seen->second != start) return false;
        break;
      }
      visited.emplace_back(n, start);
      proj.project(ring_q, n);
      previous = ring;
      order_by_angle(proj, ring);
      const Eigen::Vector3d next = normal_from_ring(ring_q, proj, ring, params);
      if (next.squaredNorm() == 0) return false;
      const bool converged = (next - n).norm() < options.fixed_point_tolerance && previous == ring;
      n = next;
      if (converged) break;
    }
    proj.project(ring_q, n);
    order_by_angle(proj, ring);
    return validate_ring(ring_q, proj, ring, params, normal, reproj, scratch);
  }
};
}  // namespace

PairScore score_pair(const Eigen::Vector3d& d, std::span<const Eigen::Vector3d> neighbours, const RingMembers& ring,
                     const Eigen::Vector3d& normal, const AnalysisParams& params) {
  const std::size_t k = std::min(neighbours.size(), static_cast<std::size_t>(params.k));
  const std::size_t ks = std::min(neighbours.size(), static_cast<std::size_t>(params.shape_k));
  Neighbourhood ring_q, shape_q;
  ring_q.assign(d, neighbours.first(k), params);
  shape_q.assign(d, neighbours.first(ks), params);
  TangentProjection proj;
  proj.project(ring_q, normal);
  PairScore s;
  s.ring_score = ring_score(proj, ring, params).total;
  s.shape_score = unoriented_shape_score(shape_q, normal, params);
  return s;
}

ExhaustiveResult exhaustive_ring_search(const Eigen::Vector3d& d, std::span<const Eigen::Vector3d> neighbours,
                                        const AnalysisParams& params, const ExhaustiveOptions& options) {
  params.validate();
  check(options.max_iterations >= 1, "exhaustive search: max_iterations must be >= 1");
  const std::size_t k = std::min(neighbours.size(), static_cast<std::size_t>(params.k));
  check(k <= static_cast<std::size_t>(options.max_k) && options.max_k <= 30,
        "exhaustive search: k = " + std::to_string(k) +
            " means 2^k subsets; at most max_k = " + std::to_string(options.max_k) + " (<= 30)");
  const std::size_t ks = std::min(neighbours.size(), static_cast<std::size_t>(params.shape_k));
  Search s{params, options, {}, {}, {}, {}, {}, {}, {}, {}};
  s.ring_q.assign(d, neighbours.first(k), params);
  s.shape_q.assign(d, neighbours.first(ks), params);

  ExhaustiveResult out;
  if (k < 3) return out;
  // The heuristic's starting normals: the singular vectors of Q - d.
  const LocalFrame frame = local_frame(s.ring_q.offset);
  // Start 4: the plane through d fitted to the subset itself (filled per subset).
  std::array<Eigen::Vector3d, 4> starts{frame.axes[0], frame.axes[1], frame.axes[2], Eigen::Vector3d::UnitZ()};

  ScoredRing subset_best;
  RingMembers members;
  const std::uint64_t end = std::uint64_t{1} << k;
  for (std::uint64_t mask = 0; mask < end; ++mask) {
    if (std::popcount(mask) < 3) continue;
    ++out.subsets;
    bool any = false, scored = false;
    s.ring.clear();
    for (std::size_t j = 0; j < k; ++j)
      if (mask >> j & 1U) s.ring.push_back(static_cast<int>(j));
    starts[3] = plane_normal(s.ring_q, s.ring);
    members = s.ring;
    s.visited.clear();
    for (std::size_t start = 0; start < starts.size(); ++start) {
      s.ring = members;
      Eigen::Vector3d normal;
      if (!s.settle(starts[start], static_cast<int>(start), normal)) continue;
      any = true;
      PairScore score;
      score.ring_score = ring_score(s.reproj, s.ring, params).total;
      // e_s >= 0: a pair whose e_p alone reaches the best total so far cannot be the optimum, and
      // its shape models (most of the cost) are not fitted unless every valid pair is wanted.
      const bool beaten = (scored && score.ring_score >= subset_best.score.total()) ||
                          (out.found && score.ring_score >= out.best.score.total());
      if (beaten && !options.keep_valid) continue;
      score.shape_score = unoriented_shape_score(s.shape_q, normal, params);
      if (!scored || score.total() < subset_best.score.total()) {
        subset_best.ring = s.ring;
        subset_best.normal = normal;
        subset_best.score = score;
      }
      scored = true;
    }
    if (!any) continue;
    ++out.valid_rings;
    if (!scored) continue;
    if (!out.found || subset_best.score.total() < out.best.score.total()) out.best = subset_best;
    out.found = true;
    if (options.keep_valid) out.valid.push_back(subset_best);
  }
  return out;
}

GapResult run_gap_comparison(const GapParams& params, const RunControl& control) {
  check(!params.shapes.empty() && !params.patterns.empty() && !params.levels.empty(),
        "gap comparison: needs at least one shape, pattern and noise level");
  check(params.repeats >= 1, "gap comparison: repeats must be >= 1");
  check(params.k >= 3, "gap comparison: k must be >= 3");
  check(std::isfinite(params.epsilon) && params.epsilon > 0, "gap comparison: epsilon must be > 0");
  for (const double l : params.levels) check(std::isfinite(l) && l >= 0, "gap comparison: levels must be >= 0");
  AnalysisParams ap = params.analysis;
  ap.k = ap.shape_k = params.k;
  // The heuristic is compared with the optimum of its own objective: its ring and normal as the
  // search leaves them, before a noisy neighbourhood's jet or the misfit fallback's replaces it.
  ap.noise_refit = false;
  ap.misfit_jet_ratio = 0;
  ap.validate();
  check(params.k <= params.search.max_k, "gap comparison: k = " + std::to_string(params.k) + " exceeds search.max_k");

  const auto t0 = Clock::now();
  GapResult out;
  out.params = params;
  for (const synthetic::Shape sh : params.shapes)
    for (const synthetic::Pattern p : params.patterns)
      for (const double level : params.levels)
        for (int r = 0; r < params.repeats; ++r) {
          GapCase c;
          c.shape = sh;
          c.pattern = p;
          c.tangential = c.normal = level;
          c.repeat = r;
          c.seed = sample_seed(params.seed, sh, p, false, level, level, r);
          out.cases.push_back(c);
        }

  parallel_for(
      out.cases.size(), control,
      [&](std::size_t i, int) {
        GapCase& c = out.cases[i];
        const synthetic::Patch patch = synthetic::make_patch(
            synthetic::sample_params(c.shape, c.pattern, params.curvature, c.tangential, c.normal, params.k, c.seed));

        const auto c0 = Clock::now();
        const ExhaustiveResult ex = exhaustive_ring_search(patch.d, patch.neighbours, ap, params.search);
        c.seconds = std::chrono::duration<double>(Clock::now() - c0).count();
        c.subsets = ex.subsets;
        c.valid_rings = ex.valid_rings;
        c.optimum_found = ex.found;
        if (ex.found) {
          c.optimum = ex.best.score;
          c.optimum_ring_size = static_cast<int>(ex.best.ring.size());
        }

        const PointResult h = analyze_neighbourhood(patch.d, patch.neighbours, ap, c.seed);
        c.heuristic_found = h.status == PointStatus::Ok && h.ring.size() >= 3;
        if (c.heuristic_found) {
          RingMembers ring(h.ring.begin(), h.ring.end());
          c.heuristic = score_pair(patch.d, patch.neighbours, ring, h.normal, ap);
          c.heuristic_ring_size = static_cast<int>(ring.size());
          Neighbourhood q;
          q.assign(patch.d, std::span(patch.neighbours).first(static_cast<std::size_t>(params.k)), ap);
          TangentProjection proj;
          proj.project(q, h.normal);
          std::vector<int> scratch;
          c.heuristic_valid = ring_is_valid_under(q, proj, ring, scratch);
          if (ex.found) {
            c.same_ring = same_members(ring, ex.best.ring);
            c.normal_dot = std::abs(h.normal.dot(ex.best.normal));
            c.abs_gap = c.heuristic.total() - c.optimum.total();
            c.rel_gap = c.abs_gap / (c.optimum.total() + params.epsilon);
          }
        }
      },
      1);
  out.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return out;
}

GapSummary summarise(const GapResult& result) {
  GapSummary s;
  s.cases = result.cases.size();
  double sum = 0, sum_abs = 0;
  std::vector<double> rel;
  s.max_rel = s.max_abs = -std::numeric_limits<double>::infinity();
  for (const GapCase& c : result.cases) {
    if (!c.optimum_found || !c.heuristic_found) continue;
    ++s.compared;
    rel.push_back(c.rel_gap);
    sum += c.rel_gap;
    sum_abs += c.abs_gap;
    s.max_rel = std::max(s.max_rel, c.rel_gap);
    s.max_abs = std::max(s.max_abs, c.abs_gap);
    s.within_2_percent += c.rel_gap <= 0.02;
    s.heuristic_below += c.abs_gap < -1e-9;
    s.same_ring += c.same_ring;
  }
  if (s.compared == 0) {
    s.max_rel = s.max_abs = 0;
    return s;
  }
  const auto n = static_cast<double>(s.compared);
  s.mean_rel = sum / n;
  s.mean_abs = sum_abs / n;
  double ss = 0;
  for (const double r : rel) ss += (r - s.mean_rel) * (r - s.mean_rel);
  s.var_rel = ss / n;
  s.sd_rel = std::sqrt(s.var_rel);
  return s;
}

}  // namespace onering::evaluation
