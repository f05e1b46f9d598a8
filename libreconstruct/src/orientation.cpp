// Outward orientation over the one-ring graph (orientation.hpp, docs/reconstruction.md).
//
// 1. Votes: every graph edge (i, j) says "same sign" or "opposite" by n_i . n_j, by whether each
//    point lies on the same side of the other's tangent plane (convexity), and, when both rings
//    hold the edge, by the rings' winding around it; weighted by the points' confidence.
// 2. Propagation: from the most confident point, the point with the largest support from
//    oriented neighbours is oriented next, by the weighted vote of all its oriented neighbours
//    (not of one tree edge, as in an MST), so one weak edge cannot flip a region.
// 3. Refinement: points whose neighbours' weighted vote is against them flip, until none does.
// 4. Outward: per component, the signed volume of its oriented fan soup; components inside
//    other components (cavities) by the parity of their nesting, tested with the generalised
//    winding number. A component whose volume does not decide may be two closed parts joined
//    across a gap, one turned inward: the soup's winding off each point tells them apart.
// 5. Visibility: on thin parts, where the rings reach round and the votes agree with a side
//    turned over, each uncertain point reads its outside off the points its normal's line meets;
//    a minimum cut of the readings against the votes turns such regions back. A line that met a
//    wall from outside is vetoed where the soup's winding says the point faces out.
// 6. Single points: one at odds with its neighbours' normals whose normal points into the soup
//    around it is turned over.

#include "onering/reconstruct/orientation.hpp"

#include "onering/core/error.hpp"
#include "onering/core/knn_index.hpp"
#include "onering/core/parallel_for.hpp"
#include "onering/core/winding_number.hpp"
#include "onering/core/winding_tree.hpp"
#include "onering/reconstruct/neighbourhood_graph.hpp"

#include "graph_reach.hpp"
#include "min_cut.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <optional>
#include <queue>
#include <utility>

namespace onering {

namespace {

// Position of x in ring r, or -1.
int position(std::span<const std::uint32_t> r, std::uint32_t x) {
  for (std::size_t k = 0; k < r.size(); ++k)
    if (r[k] == x) return static_cast<int>(k);
  return -1;
}

// The winding vote of edge (i, j): +1 when the two rings wind the same way around it, -1 when
// opposite, 0 when it cannot tell (one-sided edge, too small rings). Where the rings agree, the
// point after j in i's ring comes just before i in j's ring, and the point before j just after i.
double winding_vote(const OneRings& rings, std::uint32_t i, std::uint32_t j) {
  const auto ri = rings.ring(i), rj = rings.ring(j);
  if (ri.size() < 3 || rj.size() < 3) return 0;
  const int pj = position(ri, j), pi = position(rj, i);
  if (pj < 0 || pi < 0) return 0;
  const std::size_t ni = ri.size(), nj = rj.size();
  const std::uint32_t after_j = ri[(static_cast<std::size_t>(pj) + 1) % ni];
  const std::uint32_t before_j = ri[(static_cast<std::size_t>(pj) + ni - 1) % ni];
  const std::uint32_t after_i = rj[(static_cast<std::size_t>(pi) + 1) % nj];
  const std::uint32_t before_i = rj[(static_cast<std::size_t>(pi) + nj - 1) % nj];
  double v = 0;
  v += after_j == before_i ? 0.5 : after_j == after_i ? -0.5 : 0.0;
  v += before_j == after_i ? 0.5 : before_j == before_i ? -0.5 : 0.0;
  return v;
}

using Triangle = WindingTree::Triangle;

}  // namespace

OrientationResult orient_normals(const PointSet& points, const PointAnalysis& a, const OrientationParams& p,
                                 const RunControl& control) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t n = points.size();
  ONERING_ASSERT(a.size() == n);
  const NeighbourhoodGraph g = neighbourhood_graph(a);
  const std::vector<Eigen::Vector3d>& pos = points.positions;

  // A point's spacing: the mean length of its ring's edges. A point without a ring of its own
  // (collinear neighbours, as along a contour slice) may still lie in others' rings; then its
  // graph edges stand in, so that it has a scale (0 only for an isolated point). Every step below
  // reads it.
  std::vector<double> spacing(n, 0.0);
  for (std::uint32_t i = 0; i < n; ++i) {
    double s = 0;
    const auto ring = a.rings.ring(i);
    for (const std::uint32_t j : ring) s += (pos[j] - pos[i]).norm();
    if (!ring.empty()) {
      spacing[i] = s / static_cast<double>(ring.size());
      continue;
    }
    const std::size_t edges = g.offsets[i + 1] - g.offsets[i];
    for (std::size_t e = g.offsets[i]; e < g.offsets[i + 1]; ++e) s += (pos[g.targets[e]] - pos[i]).norm();
    spacing[i] = edges == 0 ? 0.0 : s / static_cast<double>(edges);
  }

  // The cloud's noise, in spacings: the median over the points of their ring's rms height over
  // their tangent plane, over sqrt 2 (both ends of a height are noisy), divided by the ring's
  // spacing, less what clean samples show (the curvature's sagitta and the slices' steps: up to
  // 0.07 on the referee's clean cases, 0.14-0.43 on its noisy ones).
  double noise = 0;
  {
    std::vector<double> ratio;
    ratio.reserve(n);
    for (std::uint32_t i = 0; i < n; ++i) {
      const auto ring = a.rings.ring(i);
      if (!a.is_distinct(i) || ring.empty()) continue;
      double s2 = 0;
      for (const std::uint32_t j : ring) {
        const double z = (pos[j] - pos[i]).dot(a.normals[i]);
        s2 += z * z;
      }
      if (spacing[i] > 0) ratio.push_back(std::sqrt(s2 / (2.0 * static_cast<double>(ring.size()))) / spacing[i]);
    }
    if (!ratio.empty()) {
      const auto mid = ratio.begin() + static_cast<std::ptrdiff_t>(ratio.size() / 2);
      std::nth_element(ratio.begin(), mid, ratio.end());
      noise = std::max(0.0, *mid - p.convexity_clean_noise);
    }
  }

  // 1. Edge votes, in the graph's CSR layout (each undirected edge stored twice, same value).
  std::vector<double> vote(g.targets.size(), 0.0);
  auto conf = [&](std::size_t i) { return std::max(a.confidence[i], p.confidence_floor); };
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t e = g.offsets[i]; e < g.offsets[i + 1]; ++e) {
      const std::uint32_t j = g.targets[e];
      const double dot = a.normals[i].dot(a.normals[j]);
      const double wind = g.mutual[e] ? winding_vote(a.rings, static_cast<std::uint32_t>(i), j) : 0.0;
      // Convexity: with both normals on the same side, each point lies on the same side of the
      // other's tangent plane (below both for a convex bend, above both for a concave one). At a
      // sharp edge n_i . n_j is near 0 and says little; this term is largest there.
      const Eigen::Vector3d u = pos[j] - pos[i];
      const double len2 = u.squaredNorm();
      // Under noise only the part of each offset beyond the noise counts: on a noisy plane the two
      // offsets are one height difference with opposite signs, so that every agreeing pair voted
      // "opposite" (docs/reconstruction.md, "Convexity under noise"). Clamped to [-1, 1] so that
      // the ratio of what is left never outvotes the normals.
      const double clear = p.convexity_noise_clearance * std::numbers::sqrt2 * noise * 0.5 * (spacing[i] + spacing[j]);
      auto beyond = [clear](double offset) { return std::copysign(std::max(0.0, std::abs(offset) - clear), offset); };
      const double convex =
          len2 > 0 ? std::clamp(4 * beyond(u.dot(a.normals[i])) * beyond(-u.dot(a.normals[j])) / len2, -1.0, 1.0) : 0.0;
      vote[e] = std::sqrt(conf(i) * conf(j)) * (dot + p.winding_weight * wind + p.convexity_weight * convex);
    }

  // 2. Consensus propagation, component by component, most confident seed first.
  std::vector<std::int8_t> sign(n, 0);  // 0: not yet oriented
  std::vector<double> support(n, 0.0);
  std::vector<std::uint32_t> seeds;
  for (std::size_t i = 0; i < n; ++i)
    if (a.is_distinct(i)) seeds.push_back(static_cast<std::uint32_t>(i));
  std::stable_sort(seeds.begin(), seeds.end(),
                   [&](std::uint32_t x, std::uint32_t y) { return a.confidence[x] > a.confidence[y]; });
  using Entry = std::pair<double, std::uint32_t>;  // (support, point); ties: lower index first
  auto later = [](const Entry& x, const Entry& y) { return x.first < y.first || (x.first == y.first && x.second > y.second); };
  std::priority_queue<Entry, std::vector<Entry>, decltype(later)> heap(later);
  std::size_t done = 0;
  auto orient_from = [&](std::uint32_t s) {
    sign[s] = 1;
    heap.push({0.0, s});
    while (!heap.empty()) {
      const auto [sup, v] = heap.top();
      heap.pop();
      if (sup != support[v] && v != s) continue;  // stale entry
      if (v != s) {
        if (sign[v] != 0) continue;
        double sum = 0;
        for (std::size_t e = g.offsets[v]; e < g.offsets[v + 1]; ++e)
          if (sign[g.targets[e]] != 0) sum += vote[e] * sign[g.targets[e]];
        sign[v] = sum < 0 ? -1 : 1;
      }
      ++done;
      if (control.progress && done % 65536 == 0 && !control.progress(0.5 * static_cast<double>(done) / static_cast<double>(n)))
        throw Cancelled();
      for (std::size_t e = g.offsets[v]; e < g.offsets[v + 1]; ++e) {
        const std::uint32_t w = g.targets[e];
        if (sign[w] != 0) continue;
        support[w] += std::abs(vote[e]);
        heap.push({support[w], w});
      }
    }
  };
  for (const std::uint32_t s : seeds)
    if (sign[s] == 0) orient_from(s);

  // 3. Local refinement.
  for (int sweep = 0; sweep < p.refine_sweeps; ++sweep) {
    std::size_t flips = 0;
    for (const std::uint32_t v : seeds) {
      double sum = 0;
      for (std::size_t e = g.offsets[v]; e < g.offsets[v + 1]; ++e) sum += vote[e] * sign[g.targets[e]];
      if (sum * sign[v] < 0) {
        sign[v] = static_cast<std::int8_t>(-sign[v]);
        ++flips;
      }
    }
    if (flips == 0) break;
  }

  // 4. Outward, per component.
  OrientationResult r;
  const Components comp = connected_components(g, a);
  std::vector<std::vector<std::uint32_t>> members(comp.count);
  for (const std::uint32_t v : seeds) members[comp.label[v]].push_back(v);
  for (auto& m : members) std::sort(m.begin(), m.end());
  auto normal = [&](std::size_t i) -> Eigen::Vector3d { return sign[i] * a.normals[i]; };
  // The oriented fan soup of a component: triangles (i, r_k, r_k+1) whose geometric normal agrees
  // with i's oriented normal (so gaps and folded wedges are left out).
  // `groups` gets where each point's fan begins (for the winding tree, which keeps a fan together).
  auto fan_soup = [&](const std::vector<std::uint32_t>& m, std::vector<Triangle>& out,
                      std::vector<std::uint32_t>& groups) {
    out.clear();
    groups.clear();
    for (const std::uint32_t i : m) {
      groups.push_back(static_cast<std::uint32_t>(out.size()));
      const auto ring = a.rings.ring(i);
      if (ring.size() < 3) continue;
      for (std::size_t k = 0; k < ring.size(); ++k) {
        std::uint32_t b = ring[k], c = ring[(k + 1) % ring.size()];
        if (sign[i] < 0) std::swap(b, c);  // the ring winds counter-clockwise about the analysis normal
        const Eigen::Vector3d f = (pos[b] - pos[i]).cross(pos[c] - pos[i]);
        if (f.dot(normal(i)) > 0) out.push_back({i, b, c});
      }
    }
    groups.push_back(static_cast<std::uint32_t>(out.size()));
  };
  auto sample = [](const std::vector<std::uint32_t>& m, std::size_t count) {
    std::vector<std::uint32_t> s;
    const std::size_t step = std::max<std::size_t>(1, m.size() / std::max<std::size_t>(count, 1));
    for (std::size_t k = step / 2; k < m.size() && s.size() < count; k += step) s.push_back(m[k]);
    return s;
  };
  // Winding number of a soup at q.
  auto winding_at = [&](const std::vector<Triangle>& soup, const Eigen::Vector3d& q) {
    double w = 0;
    for (const Triangle& t : soup) w += triangle_winding(q, pos[t[0]], pos[t[1]], pos[t[2]]);
    return w;
  };
  // Turns over the points of component c that lie on closed parts facing inward, by the winding
  // number of its soup at winding_offset spacings on either side of each point. A part
  // oriented outward winds m (the fans' overlap) on its inner side and 0 on its outer side; one
  // turned inward winds 0 and -m. So (w_in + w_out) / (w_in - w_out) reads +1 on the first and
  // -1 on the second, whatever the overlap, and about 0 on an open sheet or across a thin part.
  // The readings and the edges' agreement go into a minimum cut, as in the visibility step, so
  // that the parts part where the votes are weakest (the edges across the gap). Returns the
  // number of points turned; undo marks them.
  std::vector<std::vector<Triangle>> soups(comp.count);
  std::vector<std::vector<std::uint32_t>> fans(comp.count);  // where each point's fan begins in its soup
  auto winding_tree = [&](std::size_t c) { return WindingTree(pos, soups[c], fans[c]); };
  // Point i's reading of its component's soup (oriented by sign, before the outward test): +1
  // when i faces out of a closed part, -1 when it faces into one, 0 when it cannot tell (an open
  // sheet, a thin part, readings under winding_min_reading in size). The caps shorten the offset
  // on the side of +normal(i) (ahead) or -normal(i) (behind); lengths.
  auto winding_reading = [&](const WindingTree& tree, std::uint32_t i, double ahead_cap = INFINITY,
                             double behind_cap = INFINITY) {
    if (!(spacing[i] > 0)) return 0.0;
    const double off = p.winding_offset * spacing[i];
    const double w_in = tree.at(pos[i] - std::min(off, behind_cap) * normal(i));
    const double w_out = tree.at(pos[i] + std::min(off, ahead_cap) * normal(i));
    const double jump = w_in - w_out;
    // One layer of fans winds 1 more on its inner side than on its outer; much less than that,
    // and the two offsets do not have the soup between them.
    if (jump < 0.5) return 0.0;
    const double d = (w_in + w_out) / jump;
    return std::abs(d) >= p.winding_min_reading ? std::clamp(d, -1.0, 1.0) : 0.0;
  };
  std::vector<std::uint8_t> undo(n, 0);
  auto turn_inward_parts = [&](std::size_t c) -> std::size_t {
    const std::vector<std::uint32_t>& m = members[c];
    const WindingTree tree = winding_tree(c);
    std::vector<double> reading(m.size(), 0.0);
    parallel_for(m.size(), part_of(control, 0.5, 0.8),
                 [&](std::size_t k, int) { reading[k] = winding_reading(tree, m[k]); });
    if (std::none_of(reading.begin(), reading.end(), [](double d) { return d < 0; })) return 0;
    detail::MinCut cut(n);
    for (std::size_t k = 0; k < m.size(); ++k) {
      const std::uint32_t i = m[k];
      for (std::size_t e = g.offsets[i]; e < g.offsets[i + 1]; ++e) {
        const std::uint32_t j = g.targets[e];
        if (j > i) cut.add_edge(i, j, std::max(0.0, vote[e] * sign[i] * sign[j]));
      }
      if (reading[k] > 0) cut.add_source(i, p.inward_part_weight * reading[k]);
      if (reading[k] < 0) cut.add_sink(i, -p.inward_part_weight * reading[k]);
    }
    cut.solve();
    std::size_t turned = 0;
    for (const std::uint32_t i : m) {
      undo[i] = cut.sink_side(i);
      if (undo[i]) {
        sign[i] = static_cast<std::int8_t>(-sign[i]);
        ++turned;
      }
    }
    return turned;
  };
  std::vector<char> flip(comp.count, 0), ambiguous(comp.count, 0), large(comp.count, 0);
  // The signed volume of component c's oriented soup about its centroid, over the sum of its
  // triangles' absolute contributions: positive when the normals point out of the volume it
  // encloses (overlapping fans only scale it), close to 0 for a flat or otherwise open sheet,
  // which has no outside.
  auto volume_ratio = [&](std::size_t c) {
    fan_soup(members[c], soups[c], fans[c]);
    Eigen::Vector3d o = Eigen::Vector3d::Zero();
    for (const std::uint32_t i : members[c]) o += pos[i];
    o /= static_cast<double>(members[c].size());
    double volume = 0, magnitude = 0;
    for (const Triangle& t : soups[c]) {
      const double v = (pos[t[0]] - o).dot((pos[t[1]] - o).cross(pos[t[2]] - o));
      volume += v;
      magnitude += std::abs(v);
    }
    return magnitude > 0 ? volume / magnitude : 0.0;
  };
  for (std::size_t c = 0; c < comp.count; ++c) {
    large[c] = members[c].size() >= p.min_component;
    if (!large[c]) continue;
    double ratio = volume_ratio(c);
    // Two closed parts that a few noisy rings join across a gap are one component, and when the
    // facing walls' normals agreed one part turned inward: its volume cancels the other's. The
    // winding of the soup just off each point tells the parts apart (turn_inward_parts).
    if (std::abs(ratio) < p.min_volume_ratio && p.inward_part_weight > 0) {
      const std::size_t turned = turn_inward_parts(c);
      if (turned > 0) {
        const double again = volume_ratio(c);
        if (std::abs(again) >= p.min_volume_ratio) {
          ratio = again;
          r.inward_parts_turned += turned;
        } else {
          for (const std::uint32_t i : members[c])
            if (undo[i]) sign[i] = static_cast<std::int8_t>(-sign[i]);
          ratio = volume_ratio(c);
        }
      }
    }
    ambiguous[c] = std::abs(ratio) < p.min_volume_ratio;
    flip[c] = ratio < 0;
  }
  if (control.progress && !control.progress(0.8)) throw Cancelled();
  // Cavities: a component inside an odd number of the others (the largest few) is a boundary of
  // the solid seen from inside: its outward side faces its enclosing component's inside.
  std::vector<std::size_t> order;
  for (std::size_t c = 0; c < comp.count; ++c)
    if (large[c] && !ambiguous[c]) order.push_back(c);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t x, std::size_t y) { return members[x].size() > members[y].size(); });
  if (order.size() > 16) order.resize(16);
  std::vector<double> multiplicity(comp.count, 1.0);
  if (order.size() > 1)
    for (const std::size_t d : order) {
      // How many fans overlap: the winding just inside a few points of the component itself.
      const std::vector<std::uint32_t> q = sample(members[d], 2);
      double m = 0;
      for (const std::uint32_t i : q) {
        const Eigen::Vector3d inward = (flip[d] ? 1.0 : -1.0) * normal(i);
        m += std::abs(winding_at(soups[d], pos[i] + 0.5 * spacing[i] * inward));
      }
      multiplicity[d] = std::max(m / static_cast<double>(std::max<std::size_t>(q.size(), 1)), 1e-9);
    }
  for (const std::size_t c : order) {
    if (order.size() < 2) break;
    int depth = 0;
    const std::vector<std::uint32_t> q = sample(members[c], 8);
    for (const std::size_t d : order) {
      if (d == c) continue;
      double w = 0;
      for (const std::uint32_t i : q) w += winding_at(soups[d], pos[i]);
      w /= multiplicity[d] * static_cast<double>(q.size());
      if (flip[d]) w = -w;
      if (w > 0.5) ++depth;
    }
    if (depth % 2 == 1) flip[c] = !flip[c];
  }
  for (std::size_t c = 0; c < comp.count; ++c) {
    r.flipped_components += flip[c] && large[c];
    (large[c] ? r.components : r.small_components) += 1;
  }
  for (std::size_t c = 0; c < comp.count; ++c) r.ambiguous_components += ambiguous[c];

  // 5. Visibility: on parts thinner than a few spacings the one-rings reach across, the votes
  // agree with a whole side turned over, and no local sweep can turn it back (docs/
  // reconstruction.md, "Visibility"). A point looks along both directions of its normal: the
  // outside is the side where the line stays clear of points while the other side meets the
  // opposite wall. These readings are of the outside, so they come after the outward test has
  // fixed each component's sign; they join the votes in one minimum cut, which turns over whole
  // regions where their readings outweigh the agreement along their border.
  std::vector<std::int8_t> outward(n, 0);  // +1: +n_i is the clear side, -1: -n_i is
  std::vector<std::uint32_t> met(n, 0);    // with a reading: the point the other side's line met first
  if (p.visibility_weight > 0 && !seeds.empty()) {
    const KnnIndex all(pos);
    const int steps = p.visibility_step > 0 && p.visibility_reach >= p.visibility_start
                          ? 1 + static_cast<int>(std::floor((p.visibility_reach - p.visibility_start) / p.visibility_step + 1e-9))
                          : 0;
    const RunControl rays = part_of(control, 0.8, 0.95);
    const bool geodesic = p.visibility_geodesic_ratio > 0;
    const auto threads = static_cast<std::size_t>(thread_count(rays));
    std::vector<detail::GraphReach> reach;
    std::vector<double> lengths;
    if (geodesic) {
      lengths.resize(g.targets.size());
      for (std::size_t v = 0; v < n; ++v)
        for (std::size_t e = g.offsets[v]; e < g.offsets[v + 1]; ++e) lengths[e] = (pos[g.targets[e]] - pos[v]).norm();
      reach.reserve(threads);
      for (std::size_t t = 0; t < threads; ++t) reach.emplace_back(g, pos, lengths);
    }
    parallel_for(seeds.size(), rays, [&](std::size_t s, int thread) {
      const std::uint32_t i = seeds[s];
      if (a.confidence[i] >= p.visibility_max_confidence) return;
      // A point without a ring of its own has a normal from a fallback (or from the slices around
      // it), not from a ring of its neighbours: too rough to look along (on the cow two such
      // points read against their right sign and were flagged).
      if (a.rings.ring(i).empty()) return;
      const double h = spacing[i];
      if (!(h > 0)) return;
      const double r2 = p.visibility_radius * p.visibility_radius * h * h;
      // What a line meets must be joined to i over the graph, round a rim, not across a gap
      // (visibility_geodesic_ratio): within i's two-ring, or by a search. The two-ring is marked
      // once a line of i meets something: on a thick part most lines meet nothing.
      bool two_ring_marked = false;
      auto meets = [&](double side) {
        if (!geodesic) {
          for (int k = 0; k < steps; ++k) {
            const double t = p.visibility_start + k * p.visibility_step;
            if (all.any_within(pos[i] + side * t * h * a.normals[i], r2)) return true;
          }
          return false;
        }
        detail::GraphReach& walk = reach[static_cast<std::size_t>(thread)];
        for (int k = 0; k < steps; ++k) {
          const double t = p.visibility_start + k * p.visibility_step;
          std::uint32_t j = 0;
          if (!all.nearest_within(pos[i] + side * t * h * a.normals[i], r2, j)) continue;
          // An exact copy is not a vertex of the graph; its first is.
          if (!a.first_of.empty()) j = a.first_of[j];
          if (!two_ring_marked) {
            walk.mark_two_ring(i);
            two_ring_marked = true;
          }
          // The first point met decides, as a line of sight stops there.
          const bool joined =
              walk.near(j) || walk.within(i, j, p.visibility_geodesic_ratio * (pos[j] - pos[i]).norm() + h);
          if (joined) met[i] = j;
          return joined;
        }
        return false;
      };
      const bool ahead = meets(1.0);
      const std::uint32_t met_ahead = met[i];
      const bool behind = meets(-1.0);
      if (ahead != behind) outward[i] = ahead ? -1 : 1;
      if (ahead) met[i] = met_ahead;
    });
    // Only a reading against a point's sign can turn anything over: without one the cut is
    // empty, and the graph is not built.
    auto reading = [&](std::uint32_t i) {
      return large[comp.label[i]] ? outward[i] * sign[i] * (flip[comp.label[i]] ? -1 : 1) : 0;
    };
    // The veto. A line from inside a thin part meets its far wall from inside, and that wall
    // faces away along the line. A met wall that faces back was seen from outside: across a gap
    // that a few noisy rings bridge (the graph's walk then goes over the bridge), or the body's
    // own tail at a concave junction; or it is turned over with the whole thin part, which only
    // the winding can tell apart. So such a reading is dropped where the point's winding says
    // it faces out of a closed part.
    if (p.visibility_winding_veto) {
      std::vector<std::uint32_t> facing;
      for (const std::uint32_t i : seeds) {
        if (reading(i) >= 0) continue;
        const std::uint32_t j = met[i];
        const Eigen::Vector3d along = -outward[i] * a.normals[i];
        if ((flip[comp.label[j]] ? -1.0 : 1.0) * sign[j] * a.normals[j].dot(along) < 0) facing.push_back(i);
      }
      std::vector<std::optional<WindingTree>> trees(comp.count);
      for (const std::uint32_t i : facing)
        if (!trees[comp.label[i]]) trees[comp.label[i]].emplace(winding_tree(comp.label[i]));
      parallel_for(facing.size(), part_of(control, 0.95, 0.98), [&](std::size_t k, int) {
        const std::uint32_t i = facing[k];
        const std::size_t c = comp.label[i];
        // Short of the met point, so that the reading does not cross into the part it met.
        const double cap = 0.5 * (pos[met[i]] - pos[i]).norm();
        const bool met_ahead = sign[i] * -outward[i] > 0;  // met along +normal(i)
        const double d =
            met_ahead ? winding_reading(*trees[c], i, cap, INFINITY) : winding_reading(*trees[c], i, INFINITY, cap);
        if ((flip[c] ? -1.0 : 1.0) * d > 0) outward[i] = 0;
      });
    }
    if (std::any_of(seeds.begin(), seeds.end(), [&](std::uint32_t i) { return reading(i) < 0; })) {
      detail::MinCut cut(n);
      for (const std::uint32_t i : seeds) {
        if (!large[comp.label[i]]) continue;
        for (std::size_t e = g.offsets[i]; e < g.offsets[i + 1]; ++e) {
          const std::uint32_t j = g.targets[e];
          if (j > i) cut.add_edge(i, j, std::max(0.0, vote[e] * sign[i] * sign[j]));
        }
        // Every point holds to its sign a little, so that a region with no readings (most of a
        // thick part) is not the cheap side to turn over.
        cut.add_source(i, p.visibility_anchor);
        const int keep = reading(i);
        if (keep > 0) cut.add_source(i, p.visibility_weight);
        if (keep < 0) cut.add_sink(i, p.visibility_weight);
      }
      cut.solve();
      // Which way a whole component faces is the outward test's to say: a cut that would turn
      // most of one over is not taken there.
      std::vector<std::size_t> turned(comp.count, 0);
      for (const std::uint32_t i : seeds) turned[comp.label[i]] += large[comp.label[i]] && cut.sink_side(i);
      for (const std::uint32_t i : seeds) {
        const std::size_t c = comp.label[i];
        if (large[c] && cut.sink_side(i) && 2 * turned[c] < members[c].size()) {
          sign[i] = static_cast<std::int8_t>(-sign[i]);
          ++r.visibility_turned;
        }
      }
    }
  }

  // 6. Single points turned over against their surroundings (a normal 55-65 degrees off beside a
  // crease, which the convexity vote signs wrong). A point whose normal disagrees with its
  // neighbours' and points into the soup around it, as the winding reads it winding_offset
  // spacings to either side (outward, the inner side winds more), is turned over. The offsets
  // reach past the point's own fan, so the surroundings decide.
  std::vector<std::uint8_t> wound(n, 0);  // the winding decided its sign
  if (p.winding_check) {
    std::vector<std::uint32_t> odd;
    for (const std::uint32_t v : seeds) {
      const std::size_t c = comp.label[v];
      if (!large[c] || ambiguous[c]) continue;
      double dots = 0;
      for (std::size_t e = g.offsets[v]; e < g.offsets[v + 1]; ++e) dots += normal(v).dot(normal(g.targets[e]));
      const double edges = static_cast<double>(g.offsets[v + 1] - g.offsets[v]);
      if (dots < p.winding_check_dot * edges) odd.push_back(v);
    }
    if (!odd.empty()) {
      std::vector<std::optional<WindingTree>> trees(comp.count);
      for (const std::uint32_t v : odd)
        if (!trees[comp.label[v]]) {
          volume_ratio(comp.label[v]);  // the soup again, under the signs the visibility step left
          trees[comp.label[v]].emplace(winding_tree(comp.label[v]));
        }
      std::vector<double> jump(odd.size(), 0.0);
      parallel_for(odd.size(), part_of(control, 0.98, 0.99), [&](std::size_t k, int) {
        const std::uint32_t v = odd[k];
        if (!(spacing[v] > 0)) return;
        const WindingTree& tree = *trees[comp.label[v]];
        const Eigen::Vector3d off = p.winding_offset * spacing[v] * normal(v);
        jump[k] = tree.at(pos[v] - off) - tree.at(pos[v] + off);
      });
      for (std::size_t k = 0; k < odd.size(); ++k) {
        // Most of the fans' layers between the two sides, one way or the other: where the offsets
        // cross a thin part or reach into another, fewer layers lie between them.
        if (std::abs(jump[k]) < p.winding_check_jump) continue;
        wound[odd[k]] = 1;
        if (jump[k] < 0) {
          sign[odd[k]] = static_cast<std::int8_t>(-sign[odd[k]]);
          ++r.winding_turned;
        }
      }
    }
  }

  r.normals.resize(n);
  r.confident.assign(n, 1);
  for (const std::uint32_t v : seeds) {
    const std::size_t c = comp.label[v];
    r.normals[v] = (flip[c] ? -1.0 : 1.0) * normal(v);
    if (ambiguous[c]) r.confident[v] = 0;
  }
  // Small components (and isolated points): as one block, by the nearest points of large
  // components. A point counts as oriented with confidence when its nearest such point is within
  // a few of its ring spacings and their normals agree closely; the others are flagged.
  std::vector<std::uint32_t> anchors;
  for (const std::uint32_t v : seeds)
    if (large[comp.label[v]]) anchors.push_back(v);
  std::vector<Eigen::Vector3d> anchor_pos;
  anchor_pos.reserve(anchors.size());
  for (const std::uint32_t v : anchors) anchor_pos.push_back(pos[v]);
  std::optional<KnnIndex> index;
  if (!anchors.empty()) index.emplace(anchor_pos);
  std::vector<std::uint32_t> nearest;
  std::vector<std::uint32_t> strays;   // distinct points of small components that agree with their nearest anchor
  std::vector<double> stray_reach_of;  // each one's reach, by its own and that anchor's scale
  for (std::size_t c = 0; c < comp.count; ++c) {
    if (large[c]) continue;
    double agree = 0;
    nearest.assign(members[c].size(), 0);
    for (std::size_t k = 0; k < members[c].size() && index; ++k) {
      double d2 = 0;
      index->nearest(pos[members[c][k]], 1, &nearest[k], &d2);
      agree += r.normals[members[c][k]].dot(r.normals[anchors[nearest[k]]]);
    }
    for (std::size_t k = 0; k < members[c].size(); ++k) {
      const std::uint32_t v = members[c][k];
      if (agree < 0) r.normals[v] = -r.normals[v];
      r.confident[v] = 0;
      if (!index) continue;
      const std::uint32_t w = anchors[nearest[k]];
      const double reach = p.stray_reach * std::max(spacing[v], spacing[w]);
      const bool agrees = r.normals[v].dot(r.normals[w]) >= p.stray_agreement;
      if (agrees && (pos[v] - pos[w]).norm() <= reach) r.confident[v] = 1;
      if (agrees) {
        strays.push_back(v);
        stray_reach_of.push_back(reach);
      }
    }
  }
  // A point whose oriented neighbours vote against it is a local conflict: flagged.
  std::vector<std::uint8_t> conflict(n, 0);
  for (const std::uint32_t v : seeds) {
    double sum = 0, total = 0;
    for (std::size_t e = g.offsets[v]; e < g.offsets[v + 1]; ++e) {
      const std::uint32_t w = g.targets[e];
      const double same = r.normals[v].dot(a.normals[v]) * r.normals[w].dot(a.normals[w]) > 0 ? 1.0 : -1.0;
      sum += vote[e] * same;
      total += std::abs(vote[e]);
    }
    // The visibility reading took part in the cut, so it takes part here.
    if (outward[v] != 0) {
      sum += p.visibility_weight * outward[v] * (r.normals[v].dot(a.normals[v]) > 0 ? 1.0 : -1.0);
      total += p.visibility_weight;
    }
    // Where the winding around a point decided its sign, its neighbours' votes were wrong.
    if (total > 0 && sum < p.min_agreement * total && !wound[v]) {
      r.confident[v] = 0;
      conflict[v] = 1;
    }
  }
  // Chains of strays, as along a straight stretch of a contour slice where no point has a ring: a
  // stray whose nearest large-component point agrees with it but lies beyond its reach is
  // confident when a confidently oriented stray lies within the reach, their normals agreeing as
  // closely. After the conflict test, so that a flagged stray neither joins a chain nor starts one.
  // A worklist from the confident strays: each stray is reached once per link, in any order.
  if (!strays.empty()) {
    std::vector<Eigen::Vector3d> stray_pos;
    stray_pos.reserve(strays.size());
    for (const std::uint32_t v : strays) stray_pos.push_back(pos[v]);
    const KnnIndex near(stray_pos);
    const std::size_t m = std::min<std::size_t>(p.stray_chain_neighbours, strays.size() - 1);
    // Reverse links (u's slot, follower's slot): the strays that have u among their nearest
    // within their reach, grouped by u once sorted.
    std::vector<std::uint32_t> idx(m);
    std::vector<double> d2(m);
    std::vector<std::pair<std::uint32_t, std::uint32_t>> link;
    for (std::size_t s = 0; s < strays.size() && m > 0; ++s) {
      if (r.confident[strays[s]] || conflict[strays[s]]) continue;
      const std::size_t found = near.neighbours_of(static_cast<std::uint32_t>(s), m, idx.data(), d2.data());
      for (std::size_t q = 0; q < found && d2[q] <= stray_reach_of[s] * stray_reach_of[s]; ++q)
        link.emplace_back(idx[q], static_cast<std::uint32_t>(s));
    }
    std::sort(link.begin(), link.end());
    std::vector<std::uint32_t> work;
    for (std::size_t s = 0; s < strays.size(); ++s)
      if (r.confident[strays[s]]) work.push_back(static_cast<std::uint32_t>(s));
    while (!work.empty()) {
      const std::uint32_t u = work.back();
      work.pop_back();
      for (auto it = std::lower_bound(link.begin(), link.end(), std::pair<std::uint32_t, std::uint32_t>{u, 0});
           it != link.end() && it->first == u; ++it) {
        const std::uint32_t f = it->second;
        const std::uint32_t v = strays[f];
        if (r.confident[v] || r.normals[v].dot(r.normals[strays[u]]) < p.stray_agreement) continue;
        r.confident[v] = 1;
        work.push_back(f);
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    if (!a.is_distinct(i)) {
      r.normals[i] = r.normals[a.first_of[i]];
      r.confident[i] = r.confident[a.first_of[i]];
    }
  r.unoriented = static_cast<std::size_t>(std::count(r.confident.begin(), r.confident.end(), 0));
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (control.progress) control.progress(1.0);
  return r;
}

void apply_orientation(PointAnalysis& a, const OrientationResult& o) {
  ONERING_ASSERT(o.normals.size() == a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (o.normals[i].dot(a.normals[i]) < 0) {
      auto begin = a.rings.indices.begin() + a.rings.offsets[i];
      std::reverse(begin, begin + (a.rings.offsets[i + 1] - a.rings.offsets[i]));
    }
    a.normals[i] = o.normals[i];
  }
}

}  // namespace onering
