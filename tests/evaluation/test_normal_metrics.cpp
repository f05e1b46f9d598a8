#include "onering/evaluation/normal_metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace onering::evaluation {
namespace {

// A unit vector at `deg` degrees from +z (in the xz-plane).
Eigen::Vector3d at_angle(double deg) {
  const double a = deg * std::numbers::pi / 180;
  return {std::sin(a), 0, std::cos(a)};
}

TEST(NormalMetrics, MatchHandComputedValuesAndIgnoreSign) {
  const std::vector<double> angles = {0, 3, 8, 20, 90};
  std::vector<Eigen::Vector3d> est, truth;
  for (std::size_t i = 0; i < angles.size(); ++i) {
    const Eigen::Vector3d e = at_angle(angles[i]) * (i % 2 ? -2.5 : 1.0);  // sign and length do not matter
    est.push_back(e);
    truth.emplace_back(0, 0, 3);  // nor the truth's length
  }
  const NormalMetrics m = normal_metrics(est, truth);
  ASSERT_EQ(m.n, 5u);
  EXPECT_EQ(m.n_bad, 0u);
  std::vector<double> d;
  for (const double a : angles) d.push_back(std::cos(a * std::numbers::pi / 180));
  double mean = 0, var = 0, rms = 0;
  for (const double x : d) mean += x / 5;
  for (const double x : d) var += (x - mean) * (x - mean) / 5;
  for (const double a : angles) rms += a * a / 5;
  EXPECT_NEAR(m.mean_absdot, mean, 1e-12);
  EXPECT_NEAR(m.sd_absdot, std::sqrt(var), 1e-12);
  EXPECT_NEAR(m.rms_deg, std::sqrt(rms), 1e-9);
  EXPECT_NEAR(m.mean_deg, (0 + 3 + 8 + 20 + 90) / 5.0, 1e-9);
  EXPECT_NEAR(m.mean_error, 1 - mean, 1e-12);
  // |dot|: 1, .9986, .9903, .9397, 0
  EXPECT_DOUBLE_EQ(m.pct_below_095, 40.0);
  EXPECT_DOUBLE_EQ(m.pct_below_097, 40.0);
  EXPECT_DOUBLE_EQ(m.pct_below_099, 40.0);
  EXPECT_DOUBLE_EQ(m.pgp5, 40.0);
  EXPECT_DOUBLE_EQ(m.pgp10, 60.0);
}

TEST(NormalMetrics, BadEstimatesCountAsNinetyDegrees) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Eigen::Vector3d> est = {{0, 0, 1}, {nan, 0, 1}, {0, 0, 0}};
  const std::vector<Eigen::Vector3d> truth(3, Eigen::Vector3d(0, 0, 1));
  const NormalMetrics m = normal_metrics(est, truth);
  EXPECT_EQ(m.n_bad, 2u);
  EXPECT_NEAR(m.mean_absdot, 1.0 / 3, 1e-15);
  EXPECT_NEAR(m.rms_deg, std::sqrt(2 * 90.0 * 90.0 / 3), 1e-9);
}

TEST(NormalMetrics, SubsetAndClassesSelectPoints) {
  const std::vector<Eigen::Vector3d> est = {at_angle(0), at_angle(10), at_angle(20), at_angle(30)};
  const std::vector<Eigen::Vector3d> truth(4, Eigen::Vector3d(0, 0, 1));
  const std::vector<std::uint32_t> subset = {1, 3};
  const NormalMetrics s = normal_metrics(est, truth, subset);
  EXPECT_EQ(s.n, 2u);
  EXPECT_NEAR(s.mean_deg, 20.0, 1e-9);
  const std::vector<ShapeClass> cls = {ShapeClass::Flat, ShapeClass::Ridge, ShapeClass::Flat, ShapeClass::Saddle};
  const auto by = normal_metrics_by_class(est, truth, cls);
  EXPECT_EQ(by[0].n, 2u);
  EXPECT_NEAR(by[0].mean_deg, 10.0, 1e-9);
  EXPECT_EQ(by[1].n, 1u);
  EXPECT_EQ(by[2].n, 0u);
  EXPECT_EQ(by[2].mean_absdot, 0.0);
  EXPECT_NEAR(by[3].mean_deg, 30.0, 1e-9);
  const auto split = normal_metrics_flat_split(est, truth, cls, subset);
  EXPECT_EQ(split[0].n, 0u);
  EXPECT_EQ(split[1].n, 2u);
  EXPECT_NEAR(split[1].mean_deg, 20.0, 1e-9);
}

TEST(NormalMetrics, SdHasNoCancellationForNearlyExactNormals) {
  std::vector<Eigen::Vector3d> est, truth;
  for (int i = 0; i < 1000; ++i) {
    est.push_back(at_angle(1e-4 * (i % 2)));  // |dot| = 1 or 1 - 1.5e-12
    truth.emplace_back(0, 0, 1);
  }
  const double d1 = std::cos(1e-4 * std::numbers::pi / 180);
  EXPECT_NEAR(normal_metrics(est, truth).sd_absdot, 0.5 * (1 - d1), 1e-16);
}

}  // namespace
}  // namespace onering::evaluation
