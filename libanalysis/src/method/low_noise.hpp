#pragma once
// Slight noise (not in the paper; docs/decisions.md, "Slight noise"). Noise of a few percent of
// the spacing is too weak for the noise gate (noise_refit.hpp), which waits for a fifth of the
// spacing, yet it tilts each one-ring's normal by about its fraction of the spacing in radians:
// on a mesh's vertices with noise of 12% of the edge length our error was twice SVD's. Where the
// whole cloud is slightly noisy, each smooth point takes a fit over its nearest that counts only
// the neighbours whose normals agree with its own (a crease is not averaged over), when the fit
// stays within what the noise can explain of the ring's normal.

#include "onering/analysis/params.hpp"
#include "onering/analysis/point_analysis.hpp"
#include "onering/core/knn_index.hpp"
#include "onering/core/run_control.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <span>
#include <vector>

namespace onering::method {

struct LowNoiseReport {
  bool ran = false;         ///< the cloud passed both tests and its points were fitted
  double gate_median = 0;   ///< the cloud's median gate value (0 when the stage was off)
  double scale_ratio = 0;   ///< its median residual ratio of the two jet sizes (0 when not measured)
  std::vector<std::uint32_t> refitted;  ///< points whose normal was replaced, ascending
};

/// The stage (params low_noise_*, documented in params.hpp). `gate_raw` holds noise_gate_value
/// for every point, `gated` the noise refit's points (empty: none), which are left alone; `shape`
/// the search's classes. Runs only with noise_refit and low_noise_refit on, and only when the
/// cloud's median gate value is in [low_noise_gate_min, noise_gate_threshold) (above it the cloud
/// is noisy, and the refit's) and its median ratio of box-jet residuals over low_noise_scale_k
/// and noise_gate_k neighbours is at most low_noise_scale_ratio. Then every smooth point whose
/// local median gate value (over it and its low_noise_k nearest) is at least low_noise_gate_min
/// gets the fit of those nearest, weighted by distance and by the agreement of their plain jet
/// normals with its own (a plane where it is flat, else a jet), signed as before, when the fit
/// is within low_noise_consistency x that median (capped by the cloud's; radians) of its
/// normal, or of its plain jet's where that jet shows no bias. Deterministic for any thread
/// count.
LowNoiseReport refit_slightly_noisy(const KnnIndex& index, std::span<const Eigen::Vector3d> points,
                                    std::span<const float> gate_raw, std::span<const std::uint8_t> gated,
                                    std::span<const ShapeClass> shape,
                                    std::span<Eigen::Vector3d> normals, const AnalysisParams& p,
                                    const RunControl& control);

}  // namespace onering::method
