#pragma once
/// \file analyze.hpp
/// The one entry point of the analysis (paper sections 3-6), and the same for one neighbourhood.

#include "onering/analysis/analysis_report.hpp"
#include "onering/analysis/params.hpp"
#include "onering/analysis/point_analysis.hpp"
#include "onering/core/point_set.hpp"
#include "onering/core/run_control.hpp"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace onering {

/// Analyses every point of `points` (section 3): normal, one-ring, shape class, feature size,
/// noise score, one-ring score and confidence. Exact duplicates are analysed once and share the
/// result (PointAnalysis::duplicates_merged). Parallel over points; the result is identical for
/// any RunControl::threads.
/// \throws ParameterError for invalid params, InputError when there are fewer than k + 1
///         distinct points or the coordinates are out of range (a magnitude above 1e100, or a
///         cloud that spans less than 1e-100), Cancelled when the progress callback asks to stop.
PointAnalysis analyze(const PointSet& points, const AnalysisParams& params = {}, const RunControl& control = {},
                      AnalysisReport* report = nullptr);

/// The range analyze() accepts: \throws InputError when a coordinate's magnitude exceeds 1e100
/// or the points span less than 1e-100 along every axis (squared distances would overflow or
/// underflow). Also for the baselines, which do not call analyze().
void check_coordinate_range(const std::vector<Eigen::Vector3d>& points);

/// The result for one point.
struct PointResult {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  std::vector<int> ring;  ///< ordered one-ring: indices into the neighbour list, CCW about `normal`
  ShapeClass shape = ShapeClass::Flat;
  double feature_size = 0;
  double noise_score = 0;  ///< e_s of the chosen model
  double ring_score = 0;   ///< e_p of the chosen one-ring
  double confidence = 0;
  PointStatus status = PointStatus::Ok;
  int k_used = 0;
};

/// Analyses d with its neighbours (nearest first, d itself not among them). Uses the first
/// params.k for the one-ring and the first params.shape_k for the shape models; section 6.1's
/// retries may use up to params.k_max when there are that many. `point_seed` seeds the
/// importance sampling. Allocates its own working memory: for many points use analyze().
/// When `times` is not null, the time of each stage (table 2) is added to it.
/// With params.noise_refit, a neighbourhood whose own noise gate opens (noise_point_*) takes a
/// jet normal over Q, as analyze() refits its noisy points (docs/decisions.md, "Noise at a single
/// neighbourhood"); the ring is the search's.
PointResult analyze_neighbourhood(const Eigen::Vector3d& d, std::span<const Eigen::Vector3d> neighbours,
                                  const AnalysisParams& params = {}, std::uint64_t point_seed = 0,
                                  StageTimes* times = nullptr);

}  // namespace onering
