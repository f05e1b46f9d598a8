#pragma once
// Normals across contour slices (not in the paper; docs/decisions.md, "Normals across slices").
// Where a surface crosses a slicing plane steeply, a point's nearest neighbours all lie on its
// own slice's curve: they are coplanar (exactly, or to the rounding of the coordinates), the
// one-ring lies in the slicing plane, and the search returns the plane's normal (or, where the
// stretch is exactly straight and the point Degenerate, any normal of the line), which is the
// sampling's, not the surface's (on 20 000 of
// the cow's contour points, 447 such points were 29 degrees off at the median). The surface's
// normal is perpendicular to the curve's tangent and to the step across to the slices on either
// side: where both steps run across the curve and their strips agree, they give it.

#include "onering/analysis/params.hpp"
#include "onering/core/knn_index.hpp"
#include "onering/core/run_control.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <span>
#include <vector>

namespace onering::method {

/// Whether d sits on one slice's curve: the first params.k of `nearest` (d's neighbours, nearest
/// first) lie within slice_plane_tolerance of their spacing (the mean distance of the six
/// nearest) of the plane through d normal to n, and the first slice_line_k run along a line
/// (second principal variance below slice_line_spread of the first). The tests of
/// fit_slice_normals that need no other query, run where the neighbours are at hand. False when
/// slice_search_k is 0.
bool on_one_slice(const Eigen::Vector3d& d, std::span<const Eigen::Vector3d> nearest, const Eigen::Vector3d& n,
                  const AnalysisParams& p);

/// For every point i of `candidates` (ascending; those for which on_one_slice held at
/// normals[i]), t the direction of the line its slice_line_k nearest run along: among its
/// slice_search_k nearest, the nearest point on each side of the plane (farther from it than
/// slice_lift spacings, the step to it along t at most slice_max_along of its length) gives a
/// normal t x (offset); where both sides give one and they agree within slice_side_agreement
/// (a dot product), normals[i] becomes their mean, on the side of normals[i]. Returns the points
/// whose normal was replaced, ascending. Nothing when slice_search_k is 0. Deterministic for any
/// thread count.
std::vector<std::uint32_t> fit_slice_normals(const KnnIndex& index, std::span<const Eigen::Vector3d> points,
                                             std::span<const std::uint32_t> candidates,
                                             std::span<Eigen::Vector3d> normals, const AnalysisParams& p,
                                             const RunControl& control);

}  // namespace onering::method
