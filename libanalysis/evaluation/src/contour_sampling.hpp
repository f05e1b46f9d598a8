#pragma once
// Private to the mesh cases: the `contour` variant (CT / range slices). The mesh is cut by planes
// perpendicular to one axis; the crossings are chained into polylines and sampled at a fixed
// arclength spacing s, with the planes contour_ratio * s apart.

#include "onering/core/rng.hpp"
#include "onering/evaluation/mesh_cases.hpp"

namespace onering::evaluation::detail {

/// Appends the contour samples of `m` (already normalised) to c.points, their face normals to
/// c.truth, and fills c's contour statistics.
void sample_contours(const ReferenceSurface& m, const MeshCaseParams& p, Rng rng, MeshCase& c);

}  // namespace onering::evaluation::detail
