// Step 5 of the orientation: on parts thinner than a few spacings the one-rings reach across, the
// votes agree with a whole side turned over, and no local sweep can turn it back (docs/
// reconstruction.md, "Visibility"). A point looks along both directions of its normal: the
// outside is the side where the line stays clear of points while the other side meets the
// opposite wall. These readings are of the outside, so they come after the outward test has
// fixed each component's sign; they join the votes in one minimum cut, which turns over whole
// regions where their readings outweigh the agreement along their border. A line that met a wall
// from outside is vetoed where the soup's winding says the point faces out.

#include "state.hpp"

#include "graph_reach.hpp"
#include "min_cut.hpp"

#include "onering/core/knn_index.hpp"
#include "onering/core/parallel_for.hpp"

#include <algorithm>
#include <cmath>

namespace onering::detail {

namespace {

// Each uncertain point's reading: outward[i] = +1 when the line along +n_i stays clear and the one
// along -n_i meets the surface, -1 the other way round; met[i] the point the meeting line met.
void read_along_normals(OrientState& s) {
  const auto& pos = s.pos;
  const PointAnalysis& a = s.a;
  const OrientationParams& p = s.p;
  const NeighbourhoodGraph& g = s.g;
  const KnnIndex all(pos);
  const int steps =
      p.visibility_step > 0 && p.visibility_reach >= p.visibility_start
          ? 1 + static_cast<int>(std::floor((p.visibility_reach - p.visibility_start) / p.visibility_step + 1e-9))
          : 0;
  const RunControl rays = part_of(s.control, 0.8, 0.95);
  const bool geodesic = p.visibility_geodesic_ratio > 0;
  const auto threads = static_cast<std::size_t>(thread_count(rays));
  std::vector<GraphReach> reach;
  std::vector<double> lengths;
  if (geodesic) {
    lengths.resize(g.targets.size());
    for (std::size_t v = 0; v < s.n; ++v)
      for (std::size_t e = g.offsets[v]; e < g.offsets[v + 1]; ++e) lengths[e] = (pos[g.targets[e]] - pos[v]).norm();
    reach.reserve(threads);
    for (std::size_t t = 0; t < threads; ++t) reach.emplace_back(g, pos, lengths);
  }
  parallel_for(s.seeds.size(), rays, [&](std::size_t k, int thread) {
    const std::uint32_t i = s.seeds[k];
    if (a.confidence[i] >= p.visibility_max_confidence) return;
    // A point without a ring of its own has a normal from a fallback (or from the slices around
    // it), not from a ring of its neighbours: too rough to look along (on the cow two such
    // points read against their right sign and were flagged).
    if (a.rings.ring(i).empty()) return;
    const double h = s.spacing[i];
    if (!(h > 0)) return;
    const double r2 = p.visibility_radius * p.visibility_radius * h * h;
    // What a line meets must be joined to i over the graph, round a rim, not across a gap
    // (visibility_geodesic_ratio): within i's two-ring, or by a search. The two-ring is marked
    // once a line of i meets something: on a thick part most lines meet nothing.
    bool two_ring_marked = false;
    auto meets = [&](double side) {
      if (!geodesic) {
        for (int q = 0; q < steps; ++q) {
          const double t = p.visibility_start + q * p.visibility_step;
          if (all.any_within(pos[i] + side * t * h * a.normals[i], r2)) return true;
        }
        return false;
      }
      GraphReach& walk = reach[static_cast<std::size_t>(thread)];
      for (int q = 0; q < steps; ++q) {
        const double t = p.visibility_start + q * p.visibility_step;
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
        if (joined) s.met[i] = j;
        return joined;
      }
      return false;
    };
    const bool ahead = meets(1.0);
    const std::uint32_t met_ahead = s.met[i];
    const bool behind = meets(-1.0);
    if (ahead != behind) s.outward[i] = ahead ? -1 : 1;
    if (ahead) s.met[i] = met_ahead;
  });
}

}  // namespace

void turn_by_visibility(OrientState& s) {
  s.outward.assign(s.n, 0);
  s.met.assign(s.n, 0);
  const OrientationParams& p = s.p;
  if (!(p.visibility_weight > 0) || s.seeds.empty()) return;
  read_along_normals(s);
  const PointAnalysis& a = s.a;
  const Components& comp = s.comp;
  // Only a reading against a point's sign can turn anything over: without one the cut is empty,
  // and the graph is not built.
  auto reading = [&](std::uint32_t i) {
    return s.large[comp.label[i]] ? s.outward[i] * s.sign[i] * (s.flip[comp.label[i]] ? -1 : 1) : 0;
  };
  // The veto. A line from inside a thin part meets its far wall from inside, and that wall faces
  // away along the line. A met wall that faces back was seen from outside: across a gap that a
  // few noisy rings bridge (the graph's walk then goes over the bridge), or the body's own tail
  // at a concave junction; or it is turned over with the whole thin part, which only the winding
  // can tell apart. So such a reading is dropped where the point's winding says it faces out of a
  // closed part.
  if (p.visibility_winding_veto) {
    std::vector<std::uint32_t> facing;
    for (const std::uint32_t i : s.seeds) {
      if (reading(i) >= 0) continue;
      const std::uint32_t j = s.met[i];
      const Eigen::Vector3d along = -s.outward[i] * a.normals[i];
      if ((s.flip[comp.label[j]] ? -1.0 : 1.0) * s.sign[j] * a.normals[j].dot(along) < 0) facing.push_back(i);
    }
    const auto trees = s.winding_trees_for(facing, false);
    parallel_for(facing.size(), part_of(s.control, 0.95, 0.98), [&](std::size_t k, int) {
      const std::uint32_t i = facing[k];
      const std::size_t c = comp.label[i];
      // Short of the met point, so that the reading does not cross into the part it met.
      const double cap = 0.5 * (s.pos[s.met[i]] - s.pos[i]).norm();
      const bool met_ahead = s.sign[i] * -s.outward[i] > 0;  // met along +normal(i)
      const double d =
          met_ahead ? s.winding_reading(*trees[c], i, cap, INFINITY) : s.winding_reading(*trees[c], i, INFINITY, cap);
      if ((s.flip[c] ? -1.0 : 1.0) * d > 0) s.outward[i] = 0;
    });
  }
  if (std::none_of(s.seeds.begin(), s.seeds.end(), [&](std::uint32_t i) { return reading(i) < 0; })) return;
  MinCut cut(s.n);
  for (const std::uint32_t i : s.seeds) {
    if (!s.large[comp.label[i]]) continue;
    s.add_agreement(cut, i);
    // Every point holds to its sign a little, so that a region with no readings (most of a thick
    // part) is not the cheap side to turn over.
    cut.add_source(i, p.visibility_anchor);
    const int keep = reading(i);
    if (keep > 0) cut.add_source(i, p.visibility_weight);
    if (keep < 0) cut.add_sink(i, p.visibility_weight);
  }
  cut.solve();
  // Which way a whole component faces is the outward test's to say: a cut that would turn most of
  // one over is not taken there.
  std::vector<std::size_t> turned(comp.count, 0);
  for (const std::uint32_t i : s.seeds) turned[comp.label[i]] += s.large[comp.label[i]] && cut.sink_side(i);
  for (const std::uint32_t i : s.seeds) {
    const std::size_t c = comp.label[i];
    if (s.large[c] && cut.sink_side(i) && 2 * turned[c] < s.members[c].size()) {
      s.sign[i] = static_cast<std::int8_t>(-s.sign[i]);
      ++s.r.visibility_turned;
    }
  }
}

}  // namespace onering::detail
