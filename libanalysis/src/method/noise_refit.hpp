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
