#pragma once
// Uncertain flat points (not in the paper; docs/decisions.md, "Uncertain flat points"). The
// one-ring normal is exact on a clean plane, yet a point labelled flat with a low confidence,
// beside a crease or on a mesh's long thin triangles, can keep a ring several degrees off: on
// fandisk's vertices such points carried 90% of our error on flat points, where SVD with one
// round of normal-based weighting was 0.6 degrees. There a plane over the neighbours whose
// normals agree with the point's is exact, and under slight noise it averages more points.

#include "onering/analysis/params.hpp"
#include "onering/analysis/point_analysis.hpp"
#include "onering/core/knn_index.hpp"
#include "onering/core/run_control.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <span>
#include <vector>

namespace onering::method {

/// The stage (params flat_refit_*, documented in params.hpp): every point labelled flat, with
/// status Ok, a confidence below flat_refit_max_confidence and a `skip` flag of 0 (`skip` empty:
/// none skipped) takes the plane of its flat_refit_k nearest, weighted by the agreement of their
/// normals with its own, signed as before, when the neighbours' weights sum to at least
/// flat_refit_min_weight and the plane passes the three tests of params.hpp. `noise` is the
/// cloud's noise in spacings (the slight-noise stage's median gate value where that stage found
/// noise, else 0; a negative or non-finite value counts as 0): above 0 it widens the residual
/// test and, with flat_refit_smooth_under_noise, makes ridge, bowl and saddle points candidates
/// too. A refitted point keeps its label, e_s and confidence. Every plane is fitted from the
/// normals as they were on entry, so the result does not depend on the order or the thread
/// count. Returns the refitted points, ascending.
std::vector<std::uint32_t> refit_uncertain_flat(const KnnIndex& index, std::span<const Eigen::Vector3d> points,
                                                std::span<const ShapeClass> shape, std::span<const double> confidence,
                                                std::span<const PointStatus> status, std::span<const std::uint8_t> skip,
                                                std::span<Eigen::Vector3d> normals, double noise,
                                                const AnalysisParams& p, const RunControl& control);

}  // namespace onering::method
