#pragma once
/// \file ring_score.hpp
/// Section 4.1: the one-ring score e_p of eqs. 1-5, on the ring projected to the tangent plane.
/// Lower is better; 0 for a regular polygon centred on d.

#include "onering/analysis/neighbourhood.hpp"
#include "onering/analysis/one_ring.hpp"
#include "onering/analysis/params.hpp"

#include <vector>

namespace onering {

struct RingScoreTerms {
  double angle = 0;      ///< (1/n) sum e_a(i), eq. 1
  double radius = 0;     ///< (1/n) sum e_r(i), eq. 2 without the printed 1/2 (docs/decisions.md)
  double centre = 0;     ///< e_c, eq. 3
  double convexity = 0;  ///< e_x, eq. 4 (params.convexity)
  double total = 0;      ///< e_p = e_x + (e_c + e_a + e_r) / 3, eq. 5
};

/// e_p of `ring` under the projection `proj`. \pre ring has at least 3 members.
RingScoreTerms ring_score(const TangentProjection& proj, const RingMembers& ring, const AnalysisParams& params);

/// e_p of `ring` with member `skip` (a position in ring, or -1 for none) left out. No allocation.
double ring_score_without(const TangentProjection& proj, const RingMembers& ring, int skip,
                          const AnalysisParams& params);

/// The ring unfolded into the plane: member i at 3-D distance |p_i - d| and at the running sum
/// of the 3-D wedge angles at d, rescaled to one full turn. For a ring on folded faces (an edge
/// or corner seen along the average normal) this is the ring as it lies on the surface, where
/// the tangent-plane projection foreshortens the tilted faces. Only the members' entries of
/// `out` are meaningful. \pre ring has at least 3 members.
void unfold_ring(const Neighbourhood& q, const RingMembers& ring, TangentProjection& out);

}  // namespace onering
