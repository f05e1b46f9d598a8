#pragma once
// Rings across a gap (not in the paper; docs/decisions.md, "Rings across a gap"). On contour
// slices the section 6.1 retries grow k to bridge the gap between slices, up to k_max. Where the
// slices are farther apart than that reaches, the final one-ring still has a gap: its normal
// leans on the one or two slices it holds (on the referee's bunny00 contour slices, 11% of the
// points, RMS 19 degrees). A jet over a larger neighbourhood spans several slices. It is taken
// only where it fits them closely: on creases and fine detail a jet across slices bends over
// what it cannot follow, and there the search's normal is the better one.

#include "onering/analysis/params.hpp"
#include "onering/core/knn_index.hpp"
#include "onering/core/run_control.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <span>
#include <vector>

namespace onering::method {

/// For each point of `gapped` (ascending indices into `points`): fits a jet over the point and
/// its gap_jet_k nearest, R the distance to the farthest of them, and where the centroid of
/// those neighbours is within gap_jet_max_offset R of the point, the jet's RMS residual at most
/// gap_jet_max_residual R and its conditioning at least gap_jet_min_conditioning, replaces
/// normals[i] by the jet's normal on the side of normals[i]. A cloud of at most gap_jet_k points
/// is left alone. Returns the points whose normal was replaced, ascending. Nothing when
/// gap_jet_k is 0. Deterministic for any thread count.
std::vector<std::uint32_t> fit_gap_jets(const KnnIndex& index, std::span<const Eigen::Vector3d> points,
                                        std::span<const std::uint32_t> gapped, std::span<Eigen::Vector3d> normals,
                                        const AnalysisParams& p, const RunControl& control);

}  // namespace onering::method
