#pragma once
/// \file one_ring.hpp
/// Section 4: a one-ring from a normal, and the cross-validation of a (one-ring, normal) pair.
///
/// A one-ring P is a cyclic sequence of indices into Q, counter-clockwise about the normal it was
/// projected with. Its region is the fan of triangles (0, p_i, p_i+1) in the tangent plane; a
/// wedge of pi or more is a gap and has no triangle (docs/decisions.md, "One-ring region").
/// Section 3 item 2 then reads: P projects to a polygon that winds once around d without folding
/// back (b), and no projected point of Q lies strictly inside a fan triangle (c).

#include "onering/analysis/neighbourhood.hpp"
#include "onering/analysis/params.hpp"

#include <Eigen/Core>

#include <vector>

namespace onering {

/// Indices into Q, in counter-clockwise order about the projection normal.
using RingMembers = std::vector<int>;

/// True when two rings hold the same members (in any order). \pre neither repeats a member.
bool same_members(const RingMembers& a, const RingMembers& b);

/// Counter-clockwise angle from direction angle a to direction angle b, in (0, 2 pi].
double ccw_angle(double a, double b);

/// Sorts `ring` counter-clockwise by angle under `proj`; ties (members on one ray from d) by
/// radius, then index, so the order never depends on the sort's internals.
void order_by_angle(const TangentProjection& proj, RingMembers& ring);

/// Builds the dense one-ring of section 4 from a projection of Q: params.wedges equal wedges, the
/// closest point of each (params.wedge_distance), then every point of Q that falls strictly inside
/// the ring is added (figure 3c). Points projecting onto d are never members.
/// `ring` is overwritten; `scratch` is working memory.
void ring_from_projection(const Neighbourhood& q, const TangentProjection& proj, const AnalysisParams& params,
                          RingMembers& ring, std::vector<int>& scratch);

/// True when no point of Q outside `ring` projects strictly inside the ring's fan triangles
/// under `proj`, and the ring winds exactly once about d without folding back.
/// A point of Q that projects onto d counts as inside.
bool ring_is_valid_under(const Neighbourhood& q, const TangentProjection& proj, const RingMembers& ring,
                         std::vector<int>& scratch);

/// Section 4 "Validating P, n": n' = normal_from_ring(P) (using `proj`, the projection P was
/// built or last validated with), <n, n'> > params.min_normal_dot, and P valid under the
/// projection with n'. On success returns true, sets `normal` to n' and leaves the projection
/// with n' in `reprojected`.
bool validate_ring(const Neighbourhood& q, const TangentProjection& proj, const RingMembers& ring,
                   const AnalysisParams& params, Eigen::Vector3d& normal, TangentProjection& reprojected,
                   std::vector<int>& scratch);

}  // namespace onering
