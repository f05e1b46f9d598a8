#pragma once
/// \file feature_models.hpp
/// Section 6: the sharp edge and corner models. Two (three) planes are seeded by one-ring wedges
/// whose normals differ by more than edge_min_angle (corner_min_angle); every point of Q is
/// assigned to its nearest plane (to each plane within the eq. 8 distance), the planes are fitted
/// and oriented like their seeds, and the model's normal is the average of the plane normals.
/// Scores by eqs. 9-11.

#include "onering/analysis/neighbourhood.hpp"
#include "onering/analysis/one_ring.hpp"
#include "onering/analysis/params.hpp"
#include "onering/analysis/point_analysis.hpp"

#include <Eigen/Core>

#include <array>
#include <limits>
#include <span>
#include <vector>

namespace onering {

/// One fitted plane of a feature model.
struct FeaturePlane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< unit, oriented like its seed wedge
  double offset = 0;      ///< signed distance of the plane from d along `normal`
  double fit_score = 0;   ///< e_f: the flat model's score for the plane's points (RMS / l_a)
  int count = 0;          ///< |Q_i|, d not counted
};

/// An edge (2 planes) or corner (3 planes) model fitted to Q.
struct FeatureFit {
  ShapeClass kind = ShapeClass::Edge;  ///< Edge or Corner
  int plane_count = 0;                 ///< 2 or 3; 0 when nothing could be fitted
  std::array<FeaturePlane, 3> planes;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< the average of the plane normals (section 6)
  double score = std::numeric_limits<double>::infinity();  ///< e_s of eqs. 9-11
  double plane_residual = std::numeric_limits<double>::infinity();  ///< eq. 10's weighted mean e_f
  double min_plane_angle = 0;  ///< smallest angle between two plane normals, radians
  double dihedral = 0;         ///< feature size: pi minus the mean angle between plane normals
  /// Bit p set when d lies on plane p: the planes within params.feature_on_fraction * l_a of the
  /// plane nearest to d (docs/decisions.md, "Which normal at a sharp feature").
  unsigned planes_of_d = 0;
  /// The planes fit to within noise: their residual is above params.feature_noise_floor * l_a and
  /// has no trend (residual_trend_ratio below params.feature_trend_ratio).
  bool noisy = false;

  [[nodiscard]] bool fitted() const { return plane_count > 0; }
  /// d lies on one plane only (a face near the feature, not the feature itself).
  [[nodiscard]] bool on_one_face() const { return planes_of_d != 0 && (planes_of_d & (planes_of_d - 1)) == 0; }
  /// The normal to report: the average of the planes d lies on (its face, or the bisector on an
  /// edge, or the average of all three at a corner).
  [[nodiscard]] Eigen::Vector3d reported_normal() const;
};

/// Fits an edge (2 seeds) or a corner (3 seeds) model to Q from seed plane normals through d.
/// \pre seeds.size() is 2 or 3, unit vectors.
FeatureFit fit_feature(const Neighbourhood& q, std::span<const Eigen::Vector3d> seeds, const AnalysisParams& params);

/// Whether the fitted planes' residual has a trend, as the largest F statistic over the planes:
/// for each plane, over its m points of Q (those nearest to it), the weighted residual sums of
/// squares after a fit of 1, u, v (in-plane coordinates), L, and after a fit of 1, u, v, u^2, uv,
/// v^2, R: F = ((L - R) / 3) / (R / (m - 6)). Noise gives F near 1 (95th percentile about 4-5 at
/// these sizes); a curved face or a misfit leaves a trend and a large F. Each plane is tested on its
/// own when every plane has at least 9 points, else the sums are pooled over the planes of at
/// least 7 (planes of 4-6 points only join the RMS comparison). Infinite (a trend) when a plane
/// has fewer than 4 points or a residual is zero, when the tested planes leave fewer than 3
/// degrees of freedom, or when one plane's RMS residual (per degree of freedom) is over
/// params.feature_noise_rms_ratio times another's (noise is the same on every face).
double residual_trend_ratio(const Neighbourhood& q, const FeatureFit& fit, const AnalysisParams& params);

/// The unit normals of the wedges (d, p_i, p_i+1) of a one-ring; a gap wedge (pi or more in the
/// projection) gets the zero vector.
void wedge_normals(const Neighbourhood& q, const TangentProjection& proj, const RingMembers& ring,
                   std::vector<Eigen::Vector3d>& out);

/// Section 6 cross-validation in the other direction: walking around the ring, the wedges,
/// each assigned to the fitted plane its normal is closest to, form at most plane_count
/// consecutive groups, every plane has one, and each wedge is within edge_min_angle of its plane.
bool wedges_match_planes(std::span<const Eigen::Vector3d> wedge_normal, const FeatureFit& fit,
                         const AnalysisParams& params);

/// The largest wedge angle of the ring in the projection, radians (2 pi for fewer than 2 members).
double largest_wedge(const TangentProjection& proj, const RingMembers& ring);

}  // namespace onering
