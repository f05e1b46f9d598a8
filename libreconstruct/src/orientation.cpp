// Outward orientation over the one-ring graph (orientation.hpp, docs/reconstruction.md). The
// steps, one file each in orientation/ (orientation/state.hpp lists them), run in this order:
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
// 7. The result: small components follow the nearest large ones; points in conflict with their
//    neighbours' votes are flagged.

#include "onering/reconstruct/orientation.hpp"

#include "orientation/state.hpp"

#include "onering/core/error.hpp"

#include <algorithm>
#include <chrono>

namespace onering {

namespace detail {

OrientState::OrientState(const PointSet& points, const PointAnalysis& analysis, const OrientationParams& params,
                         const RunControl& run)
    : pos(points.positions), a(analysis), p(params), control(run), n(points.size()), g(neighbourhood_graph(analysis)) {
  ONERING_ASSERT(a.size() == n);
}

}  // namespace detail

OrientationResult orient_normals(const PointSet& points, const PointAnalysis& a, const OrientationParams& p,
                                 const RunControl& control) {
  const auto t0 = std::chrono::steady_clock::now();
  detail::OrientState s(points, a, p, control);
  detail::vote_on_edges(s);
  detail::propagate_signs(s);
  detail::orient_outward(s);
  detail::turn_by_visibility(s);
  detail::turn_single_points(s);
  detail::finish_orientation(s);
  s.r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (control.progress) control.progress(1.0);
  return std::move(s.r);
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
