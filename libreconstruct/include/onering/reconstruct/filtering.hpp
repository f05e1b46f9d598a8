#pragma once
/// \file filtering.hpp
/// One-ring filtering (section 8.1, figure 10): "a very simple filter (80% of own location summed
/// with 20% of average of local neighborhood locations)", repeated, on the one-rings of the
/// analysis. docs/reconstruction.md ("One-ring filtering") has the measurements behind the
/// defaults.

#include "onering/analysis/params.hpp"
#include "onering/analysis/point_analysis.hpp"
#include "onering/core/point_set.hpp"
#include "onering/core/run_control.hpp"

#include <cstddef>
#include <vector>

namespace onering {

/// How a point may move towards its one-ring's average.
enum class FilterMotion : std::uint8_t {
  Free,        ///< the whole way (the paper's filter)
  AlongNormal  ///< only the component along the point's normal: no drift along the surface
};

struct FilterParams {
  int iterations = 20;  ///< the paper's figure 10 uses 20
  /// x <- (1 - weight) x + weight * mean of the one-ring (the paper: 0.2).
  double weight = 0.2;
  /// The one-rings (and normals) are recomputed on the moved points every this many iterations:
  /// the rings of noisy points improve as the noise goes. 0: the input's rings throughout.
  int reanalyse_every = 2;
  /// Measured (bench smooth, sigma 0.5% of the diagonal, 20 iterations): free motion removes 0.5-1
  /// points more of the noise than motion along the normal, on the sphere and on fandisk alike.
  FilterMotion motion = FilterMotion::Free;
  /// Leave points analysed as boundary, edge or corner where they are (only with --features).
  bool keep_features = true;
  /// After each step, add back the mean of the step's movement over each one-ring (a second,
  /// opposite Laplacian step, as in Taubin's lambda|mu filter): noise, which differs between
  /// neighbours, is removed, while the shrinking of curved surfaces, which neighbours share, is
  /// undone. 0 turns it off (the paper's filter), 1 removes the shared part of the motion
  /// completely. 0.75 measured best: a noisy sphere 73% less far from its surface and 0.05% of its
  /// radius smaller after 20 iterations (0: 76%, 0.28% smaller), fandisk 65.6% (1: 65.0%).
  double shrink_compensation = 0.75;
};

/// What filtering did, per iteration.
struct FilterReport {
  std::vector<double> mean_motion;  ///< mean distance moved per iteration
  std::size_t analyses = 0;         ///< times the analysis ran (the input's excluded)
  std::size_t fixed_points = 0;     ///< points kept in place (features)
};

/// Filters `points` with the one-rings of `analysis` (computed for them with `analysis_params`);
/// on return `analysis` is the analysis of the filtered points. Point count and order are kept;
/// exact duplicates move together. Parallel; the result does not depend on the thread count.
/// \throws ParameterError for params out of range, Cancelled when control.progress returns false.
PointSet filter_points(const PointSet& points, PointAnalysis& analysis, const AnalysisParams& analysis_params,
                       const FilterParams& params = {}, const RunControl& control = {},
                       FilterReport* report = nullptr);

/// The plain k-nearest-neighbour Laplacian of the same strength, for comparison (bench smooth):
/// every point moves to (1 - weight) x + weight * mean of its k nearest neighbours, whose
/// neighbours are found again every `requery_every` iterations (0: once).
PointSet knn_laplacian(const PointSet& points, std::size_t k, int iterations, double weight, int requery_every,
                       const RunControl& control = {});

}  // namespace onering
