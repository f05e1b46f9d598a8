#pragma once
// Fits over a point's nearest in the cloud, shared by the stages that replace a one-ring's normal
// after the per-point method (the noise refit, the slight-noise stage, the jets across gaps, the
// uncertain flat points): gathering the nearest into per-thread buffers, the jet (a quadric
// height field in the PCA frame), the point spacing, and applying the fits a stage decided on.

#include "onering/core/knn_index.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace onering::method {

/// A jet fit of one neighbourhood: the point and its nearest neighbours, nearest first.
struct JetFit {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< unit normal of the fitted height field at the point
  /// The normal of the fit's (weighted) PCA plane, the frame the height field is fitted in.
  Eigen::Vector3d plane_normal = Eigen::Vector3d::UnitZ();
  double residual = 0;  ///< RMS height residual, sqrt(SSR / (n - 6)) (weighted: sqrt(WSSR / sum w * n / (n - 6)))
  bool ok = false;      ///< false for fewer than 7 points or a degenerate (collinear, coincident) set
  /// With `conditioning` asked for: the smallest eigenvalue of the fit's normal equations scaled
  /// to unit diagonal (1 for orthogonal columns, 0 when the samples cannot tell two of the six
  /// coefficients apart, as on two contour slices); else 0.
  double conditioning = 0;
};

/// Per-thread buffers of the stages that fit over a point's nearest in the cloud: room for k neighbours, the point
/// itself first in `pts`, and one value per point for the medians of the noise stage.
struct JetBuffers {
  std::vector<std::uint32_t> idx;
  std::vector<double> d2;
  std::vector<Eigen::Vector3d> pts;
  std::vector<float> values;
  explicit JetBuffers(std::size_t k) : idx(k), d2(k), pts(k + 1), values(k + 1) {}
};

/// Fills b.pts with point i, then its nearest neighbours (at most k, nearest first; b.idx and
/// b.d2 with their indices and squared distances) and returns how many neighbours were found.
std::size_t gather_nearest(const KnnIndex& index, std::span<const Eigen::Vector3d> points, std::uint32_t i,
                           std::size_t k, JetBuffers& b);

/// Fits z = a x^2 + b xy + c y^2 + d x + e y + f in the PCA frame of `pts` (pts[0] = the point),
/// by least squares; `weighted`: with Epanechnikov weights 1 - (d / R)^2 of the distance d to the
/// point, R just beyond the farthest point (the fit and the frame both weighted, but see
/// max_frame_ratio). `extra`: empty, or one more weight per point of `pts`, multiplied in (the
/// low-noise stage's agreement of normals). `max_frame_ratio`: a weighted frame whose smallest
/// PCA variance exceeds this fraction of the middle one (the weighted points are a blob, not a
/// patch of surface) gives way to the unweighted PCA of all the points; 1 never.
JetFit fit_jet(std::span<const Eigen::Vector3d> pts, bool weighted = false, bool conditioning = false,
               std::span<const double> extra = {}, double max_frame_ratio = 1.0);

/// The points the spacing is measured over: the 6 nearest, a hexagon's ring.
inline constexpr std::size_t kSpacingNeighbours = 6;

/// The point spacing of the gate and the slight-noise stage: the mean distance from pts[0] (the
/// point) to the next six points of `pts` (its nearest, nearest first), or to all of them when
/// there are fewer; 0 when there are none.
double point_spacing(std::span<const Eigen::Vector3d> pts);

/// Writes fitted[i] into normals[i] for every point with take[i] set, and returns those points,
/// ascending. The stages decide in parallel from the normals as they were on entry and apply the
/// fits afterwards, so that no point's decision sees another's new normal (any thread count gives
/// the same result).
std::vector<std::uint32_t> take_fitted(std::span<const std::uint8_t> take, std::span<const Eigen::Vector3d> fitted,
                                       std::span<Eigen::Vector3d> normals);

}  // namespace onering::method
