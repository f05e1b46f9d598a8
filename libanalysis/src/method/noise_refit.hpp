#pragma once
// Normals under noise (issue 12): where the points are noisy, a one-ring of 5-7 points cannot
// average the noise that a fit over tens or hundreds of points averages. This stage finds the
// noisy points and refits their normals with a jet (a quadric height field in the PCA frame)
// over a neighbourhood size chosen from the data (analyze() then re-decides their smooth
// shapes, redecide_smooth_shape). Clean points are not touched: on clean data
// the analysis' results are the same bytes as without this stage (docs/decisions.md, "Noise").

#include "onering/analysis/params.hpp"
#include "onering/analysis/analyze.hpp"
#include "onering/analysis/neighbourhood.hpp"
#include "onering/core/knn_index.hpp"
#include "onering/core/run_control.hpp"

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

/// Per-thread buffers of the stages that fit jets over a point's nearest in the cloud (the noise
/// refit, the jets across gaps): room for k neighbours, the point itself first in `pts`, and
/// one value per point for the medians of the noise stage.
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
/// point, R just beyond the farthest point (frame and fit both weighted). `extra`: empty, or one
/// more weight per point of `pts`, multiplied in (the low-noise stage's agreement of normals).
JetFit fit_jet(std::span<const Eigen::Vector3d> pts, bool weighted = false, bool conditioning = false,
               std::span<const double> extra = {});

/// The point spacing of the gate and the slight-noise stage: the mean distance from pts[0] (the
/// point) to the next six points of `pts` (its nearest, nearest first), or to all of them when
/// there are fewer; 0 when there are none.
double point_spacing(std::span<const Eigen::Vector3d> pts);
/// The gate statistic of one point: the jet residual over the point and its `gate_k` nearest
/// neighbours, divided by the point spacing (the mean distance to the 6 nearest). About 0.01 on
/// clean samples of smooth or sharp surfaces, 0.2 and above once the noise is a fifth of the
/// spacing. `nearest` holds the point and at least gate_k neighbours, nearest first.
double noise_gate_value(std::span<const Eigen::Vector3d> nearest, const AnalysisParams& p);

/// After a refit: a smooth class (flat, ridge, bowl, saddle) re-decided by the smooth models of
/// `q` (d and its shape_k nearest) at the new normal `n`, with its noise score and feature size;
/// the shape models score the shape better at a better normal. An edge, corner or boundary keeps
/// its label: the class is the search's decision there, the normal the noise stage's.
void redecide_smooth_shape(const Neighbourhood& q, const Eigen::Vector3d& n, const AnalysisParams& p,
                           ShapeClass& shape, double& noise_score, double& feature_size);

/// The stage for a single neighbourhood (analyze_neighbourhood), which has no cloud to pool the
/// gate over: when noise_gate_value of d and its nearest exceeds noise_point_gate_threshold, `r`
/// takes the normal of a jet over d and Q (the first max(k, shape_k) neighbours), signed as
/// before, and redecide_smooth_shape at it. An edge or corner whose score is under
/// noise_point_feature_ratio x the jet's residual / l_a keeps its normal (a crease, not noise).
/// Nothing when params.noise_refit is false.
void refit_noisy_neighbourhood(const Eigen::Vector3d& d, std::span<const Eigen::Vector3d> neighbours,
                               const AnalysisParams& p, PointResult& r);

/// What the stage did, for the report.
struct NoiseRefitReport {
  std::vector<std::uint32_t> refitted;  ///< the points whose normal was replaced, ascending
  int scale_k = 0;          ///< neighbours of their jet fits (0 when none was gated)
  double gate_median = 0;   ///< median gate value over the gated points
  std::size_t went_up = 0;  ///< refitted points whose region took the larger size up_k
  int up_k = 0;             ///< that size (0 when none was tried)
};

/// The noise gate over the whole cloud (see params noise_gate_*): per point, 1 when the
/// noise_gate_quantile of the gate values of the point and its noise_gate_region nearest
/// exceeds noise_gate_threshold. `gate_raw` holds noise_gate_value for every point. Empty when
/// fewer than noise_min_share of the points are gated: the cloud is not noisy. Deterministic
/// for any thread count.
std::vector<std::uint8_t> gate_noisy_points(const KnnIndex& index, std::span<const float> gate_raw,
                                            const AnalysisParams& p, const RunControl& control);

/// Refits the normals of the gated points (`gated` from gate_noisy_points; nothing when it is
/// empty): jet normals at one neighbourhood size chosen for the whole cloud from its noise
/// amplitude (the smallest size of the ladder noise_fit_k_min..noise_fit_k_max whose expected
/// normal error from the noise is at most noise_normal_error), smaller where that size's fit
/// shows bias, larger (noise_up_steps further up the ladder) where the normals of the region
/// change between the two sizes by no more than the noise explains, with the sign of the normal
/// they replace. Deterministic for any thread count.
NoiseRefitReport refit_noisy_normals(const KnnIndex& index, std::span<const Eigen::Vector3d> points,
                                     std::span<const float> gate_raw, std::span<const std::uint8_t> gated,
                                     std::span<Eigen::Vector3d> normals, const AnalysisParams& p,
                                     const RunControl& control);

}  // namespace onering::method
