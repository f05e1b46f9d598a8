#pragma once
/// \file evaluation/normal_metrics.hpp
/// Scores of estimated against true normals, orientation-agnostic (n and -n are equal): the
/// paper's table 1 and figure 8 (mean and sd of |dot|, % of points below 0.95 / 0.97 / 0.99) and
/// the PCPNet / referee metrics (RMS angle error in degrees, PGP5 / PGP10), optionally on a fixed
/// subset of points and broken out by shape class.

#include "onering/analysis/point_analysis.hpp"

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace onering::evaluation {

/// Per scored point: d = |<e/|e|, t/|t|>| clamped to [0, 1], angle = degrees(acos d). An estimate
/// that is NaN, infinite or of zero length counts as d = 0 (90 degrees), as in the referee.
struct NormalMetrics {
  std::size_t n = 0;         ///< scored points
  std::size_t n_bad = 0;     ///< scored estimates that were NaN, infinite or zero
  double mean_absdot = 0;    ///< mean of d
  double sd_absdot = 0;      ///< population standard deviation of d (numpy's std)
  double pct_below_095 = 0;  ///< % of points with d < 0.95
  double pct_below_097 = 0;  ///< % with d < 0.97
  double pct_below_099 = 0;  ///< % with d < 0.99
  double rms_deg = 0;        ///< sqrt(mean angle^2): PCPNet's "RMS angle error"
  double mean_deg = 0;       ///< mean angle
  double mean_error = 0;     ///< mean of 1 - d
  double pgp5 = 0;           ///< % of points with angle < 5 degrees
  double pgp10 = 0;          ///< % with angle < 10 degrees
};

/// Scores `estimated` against `truth` (N each) on the points listed in `subset` (all N when empty).
/// Every metric of an empty selection is 0 with n = 0.
/// \pre estimated.size() == truth.size(); every subset index < N; truth normals non-zero.
NormalMetrics normal_metrics(std::span<const Eigen::Vector3d> estimated, std::span<const Eigen::Vector3d> truth,
                             std::span<const std::uint32_t> subset = {});

/// The same, separately for the points of each class (`classes`: N labels, e.g. our analysis's
/// PointAnalysis::shape). Entry c holds the points with classes[i] == ShapeClass(c).
std::array<NormalMetrics, kShapeClassCount> normal_metrics_by_class(std::span<const Eigen::Vector3d> estimated,
                                                                    std::span<const Eigen::Vector3d> truth,
                                                                    std::span<const ShapeClass> classes,
                                                                    std::span<const std::uint32_t> subset = {});

/// The same for two groups: points labelled Flat (first) and every other class (second).
std::array<NormalMetrics, 2> normal_metrics_flat_split(std::span<const Eigen::Vector3d> estimated,
                                                       std::span<const Eigen::Vector3d> truth,
                                                       std::span<const ShapeClass> classes,
                                                       std::span<const std::uint32_t> subset = {});

}  // namespace onering::evaluation
