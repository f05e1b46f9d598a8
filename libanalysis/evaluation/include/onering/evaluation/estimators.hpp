#pragma once
/// \file evaluation/estimators.hpp
/// The estimators compared in the paper's real-data evaluation (section 7.2, table 1, figures 8
/// and 10), run the same way for every case: our analysis, and the SVD, quadratic and cubic
/// fits "calculated using one round of normal-based weighting (Vanco and Brunnett, 2007)".

#include "onering/analysis/params.hpp"
#include "onering/analysis/point_analysis.hpp"
#include "onering/core/knn_index.hpp"
#include "onering/core/point_set.hpp"
#include "onering/core/run_control.hpp"
#include "onering/evaluation/baselines.hpp"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace onering::evaluation {

struct Estimator {
  enum class Kind : std::uint8_t { Ours, Baseline };
  std::string name;   ///< file-friendly id: "ours", "ours_features", "svd_rw1", "quadratic_rw1", "cubic", "cubic_rw1"
  std::string label;  ///< short display name: "ours", "ours+feat", "SVD+1", "quad+1", "cubic", "cubic+1"
  Kind kind = Kind::Ours;
  AnalysisParams params;    ///< Kind::Ours
  BaselineParams baseline;  ///< Kind::Baseline
};

/// Table 1's methods: ours with `ours`; ours with features = all (section 6's edge, corner and
/// boundary models) unless `ours` already has them all or `with_features` is false; SVD and
/// quadratic with one re-weighting round; cubic with none and with one (the paper does not say
/// which it used). Baselines use k = ours.k neighbours.
std::vector<Estimator> table1_estimators(const AnalysisParams& ours, bool with_features = true);

/// The largest neighbourhood any baseline of `methods` needs (0 when there is none).
std::size_t baselines_k(const std::vector<Estimator>& methods);

struct EstimatorResult {
  std::vector<Eigen::Vector3d> normals;  ///< N unit normals
  std::vector<ShapeClass> shape;         ///< N classes (Kind::Ours only, else empty)
  std::vector<double> noise_score;       ///< N model errors e_s (Kind::Ours only, else empty)
  double seconds = 0;                    ///< wall time of the method (ours: including its kNN)
};

/// Runs one method on `points`. Baselines use `knn` (\pre knn.k >= method.baseline.k and
/// knn.size() == points.size()); ours computes its own neighbourhoods.
/// \throws what analyze() and baseline_normals() throw.
EstimatorResult run_estimator(const Estimator& method, const PointSet& points, const KnnTable& knn,
                              const RunControl& control = {});

}  // namespace onering::evaluation
