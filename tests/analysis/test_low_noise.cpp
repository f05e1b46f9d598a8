// The slight-noise stage (docs/decisions.md, "Slight noise"): a cloud whose noise is a few
// percent of the spacing, too weak for the noise gate, has its smooth points refitted over their
// agreeing neighbours; clean clouds, and clean clouds with fine detail, are left alone.

#include "method/local_fit.hpp"
#include "onering/analysis/analyze.hpp"
#include "onering/core/error.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <span>
#include <utility>
#include <random>
#include <vector>

namespace onering {
namespace {

constexpr std::size_t kSpherePoints = 20000;
// The spacing of 20 000 points on the unit sphere, sqrt(4 pi / 20000).
const double kSpacing = std::sqrt(4 * std::numbers::pi / static_cast<double>(kSpherePoints));

// Points on the unit sphere, moved along the radius by Gaussian noise of sigma.
PointSet noisy_sphere(double sigma, std::uint64_t seed) { return test::noisy_sphere(kSpherePoints, sigma, seed); }

// RMS unoriented angle to truth(i), degrees, over the points where `use(i)`.
template <class Truth, class Use>
double rms_deg(const PointAnalysis& a, Truth truth, Use use) {
  return test::rms_angle_deg(a.normals, truth, use);
}

AnalysisParams stage_off() {
  AnalysisParams p;
  p.low_noise_refit = false;
  return p;
}

TEST(LowNoise, ASlightlyNoisySphereGetsBetterNormals) {
  // Noise of 8% of the spacing: the noise gate (a fifth of the spacing) stays shut.
  const PointSet ps = noisy_sphere(0.08 * kSpacing, 7);
  AnalysisReport report;
  const PointAnalysis with = analyze(ps, AnalysisParams{}, {}, &report);
  const PointAnalysis without = analyze(ps, stage_off());
  EXPECT_EQ(report.noise_refitted, 0u);
  EXPECT_TRUE(report.low_noise_ran);
  EXPECT_GT(report.low_noise_gate_median, AnalysisParams{}.low_noise_gate_min);
  EXPECT_LT(report.low_noise_scale_ratio, AnalysisParams{}.low_noise_scale_ratio);
  EXPECT_GT(report.low_noise_refitted, ps.size() * 9 / 10);
  auto truth = [&](std::size_t i) { return ps.positions[i].normalized(); };
  auto all = [](std::size_t) { return true; };
  const double before = rms_deg(without, truth, all), after = rms_deg(with, truth, all);
  EXPECT_LT(after, 0.6 * before) << "one-ring " << before << " deg, with the stage " << after << " deg";
  for (std::size_t i = 0; i < ps.size(); ++i) ASSERT_GE(with.normals[i].dot(without.normals[i]), 0.0) << i;
}

TEST(LowNoise, ACleanCloudIsLeftAlone) {
  const PointSet ps = noisy_sphere(0.0, 9);
  AnalysisReport report;
  const PointAnalysis with = analyze(ps, AnalysisParams{}, {}, &report);
  const PointAnalysis without = analyze(ps, stage_off());
  EXPECT_LT(report.low_noise_gate_median, AnalysisParams{}.low_noise_gate_min);
  EXPECT_FALSE(report.low_noise_ran);
  for (std::size_t i = 0; i < ps.size(); ++i) ASSERT_EQ(with.normals[i], without.normals[i]) << i;
}

// A clean height field with bumps four spacings across: its jets leave residuals like slight
// noise's, but they grow with the fit's size, and the stage stays off.
TEST(LowNoise, FineDetailIsNotTakenForNoise) {
  const PointSet ps = test::bumpy_height_field(20000, 11);
  AnalysisReport report;
  const PointAnalysis with = analyze(ps, AnalysisParams{}, {}, &report);
  const PointAnalysis without = analyze(ps, stage_off());
  ASSERT_GE(report.low_noise_gate_median, AnalysisParams{}.low_noise_gate_min) << "the case must look like slight noise";
  EXPECT_GT(report.low_noise_scale_ratio, AnalysisParams{}.low_noise_scale_ratio);
  EXPECT_FALSE(report.low_noise_ran);
  for (std::size_t i = 0; i < ps.size(); ++i) ASSERT_EQ(with.normals[i], without.normals[i]) << i;
}

// A cube's faces with noise of 8% of the spacing: the faces get better normals, and the points
// beside the edges do not get worse (the fit counts only the neighbours that agree).
TEST(LowNoise, CreasesAreNotAveragedOver) {
  PointSet ps;
  std::vector<Eigen::Vector3d> truth;
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const std::size_t per_face = 4000;
  const double h = 2.0 / std::sqrt(static_cast<double>(per_face));
  std::normal_distribution<double> g(0.0, 0.08 * h);
  for (int axis = 0; axis < 3; ++axis)
    for (const double side : {-1.0, 1.0})
      for (std::size_t i = 0; i < per_face; ++i) {
        Eigen::Vector3d p(u(rng), u(rng), u(rng));
        p[axis] = side;
        Eigen::Vector3d n = Eigen::Vector3d::Zero();
        n[axis] = side;
        ps.positions.push_back(p + g(rng) * n);
        truth.push_back(n);
      }
  AnalysisReport report;
  const PointAnalysis with = analyze(ps, AnalysisParams{}, {}, &report);
  const PointAnalysis without = analyze(ps, stage_off());
  ASSERT_TRUE(report.low_noise_ran);
  auto t = [&](std::size_t i) { return truth[i]; };
  // Distance to the nearest edge: the second largest |coordinate| away from 1.
  auto edge_distance = [&](std::size_t i) {
    Eigen::Vector3d a = ps.positions[i].cwiseAbs();
    std::sort(a.data(), a.data() + 3);
    return 1.0 - a[1];
  };
  // Beside an edge, within the reach of a 36-point fit (about 3.4 spacings), and beyond it.
  auto at = [&](std::size_t i) { return edge_distance(i) < 1.5 * h; };
  auto beside = [&](std::size_t i) { return edge_distance(i) >= 1.5 * h && edge_distance(i) < 4 * h; };
  auto far = [&](std::size_t i) { return edge_distance(i) > 4 * h; };
  for (const auto& [name, in] : {std::pair<const char*, std::function<bool(std::size_t)>>{"at the edges", at},
                                 {"beside the edges", beside}}) {
    const double before = rms_deg(without, t, in), after = rms_deg(with, t, in);
    EXPECT_LT(after, 1.05 * before) << before << " -> " << after << " deg " << name;
    std::size_t changed = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) changed += in(i) && with.normals[i] != without.normals[i];
    EXPECT_GT(changed, 100u) << name << ": the stage must act there for the check to mean anything";
  }
  const double far_before = rms_deg(without, t, far), far_after = rms_deg(with, t, far);
  EXPECT_LT(far_after, 0.6 * far_before) << far_before << " -> " << far_after << " deg on the faces";
}

// Most of a sphere slightly noisy, a cap clean: the cap is a clean part of the cloud (its local
// gate median is under the floor) and keeps its normals.
TEST(LowNoise, TheCleanPartOfACloudIsLeftAlone) {
  PointSet ps;
  ps.positions = test::sphere_points(kSpherePoints, 1.0, 19);
  std::mt19937_64 rng(20);
  std::normal_distribution<double> g(0.0, 0.12 * kSpacing);
  for (Eigen::Vector3d& p : ps.positions)
    if (p.z() > -0.5) p *= 1.0 + g(rng);
  AnalysisReport report;
  const PointAnalysis with = analyze(ps, AnalysisParams{}, {}, &report);
  const PointAnalysis without = analyze(ps, stage_off());
  ASSERT_TRUE(report.low_noise_ran);
  std::size_t clean_changed = 0, noisy_changed = 0, clean = 0, noisy = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const bool changed = with.normals[i] != without.normals[i];
    // A band of five spacings about the border mixes both parts.
    if (ps.positions[i].z() < -0.5 - 5 * kSpacing) clean_changed += changed, ++clean;
    if (ps.positions[i].z() > -0.5 + 5 * kSpacing) noisy_changed += changed, ++noisy;
  }
  EXPECT_EQ(clean_changed, 0u) << "of " << clean;
  EXPECT_GT(noisy_changed, noisy * 8 / 10);
}

// The extra weights multiply the distance weights: all ones is the plain weighted fit, bit for bit.
TEST(LowNoise, AJetWithUnitExtraWeightsIsThePlainJet) {
  const std::vector<Eigen::Vector3d> cloud = test::sphere_points(37, 1.0, 23);
  std::vector<Eigen::Vector3d> pts(cloud.begin(), cloud.end());
  const std::vector<double> ones(pts.size(), 1.0);
  for (const bool weighted : {false, true}) {
    const method::JetFit a = method::fit_jet(pts, weighted), b = method::fit_jet(pts, weighted, false, ones);
    ASSERT_TRUE(a.ok);
    EXPECT_EQ(a.normal, b.normal);
    EXPECT_EQ(a.plane_normal, b.plane_normal);
    EXPECT_EQ(a.residual, b.residual);
  }
  // Zero weight on the far half of the points: the fit is that of the near half.
  std::vector<double> half(pts.size(), 1.0);
  std::fill(half.begin() + 19, half.end(), 0.0);
  const method::JetFit c = method::fit_jet(pts, false, false, half);
  const method::JetFit d = method::fit_jet(std::span<const Eigen::Vector3d>(pts.data(), 19), false);
  ASSERT_TRUE(c.ok && d.ok);
  EXPECT_LT((c.normal - d.normal).norm(), 1e-9);
}

TEST(LowNoise, SameNormalsOnOneAndTwoThreads) {
  const PointSet ps = noisy_sphere(0.08 * kSpacing, 17);
  RunControl one, two;
  one.threads = 1;
  two.threads = 2;
  AnalysisReport report;
  const PointAnalysis a = analyze(ps, AnalysisParams{}, one, &report), b = analyze(ps, AnalysisParams{}, two);
  ASSERT_TRUE(report.low_noise_ran);
  ASSERT_GT(report.low_noise_refitted, ps.size() / 2);
  for (std::size_t i = 0; i < ps.size(); ++i) ASSERT_EQ(a.normals[i], b.normals[i]) << i;
}

TEST(LowNoise, ParametersAreChecked) {
  AnalysisParams p;
  p.low_noise_k = 6;
  EXPECT_THROW(p.validate(), ParameterError);
  p = {};
  p.low_noise_agreement_deg = 0;
  EXPECT_THROW(p.validate(), ParameterError);
  p = {};
  p.low_noise_consistency = 0;
  EXPECT_THROW(p.validate(), ParameterError);
  p = {};
  p.low_noise_k = 1001;
  EXPECT_THROW(p.validate(), ParameterError);
  p = {};
  p.low_noise_agreement_deg = 91;
  EXPECT_THROW(p.validate(), ParameterError);
  p = {};
  p.low_noise_gate_min = -0.01;
  EXPECT_THROW(p.validate(), ParameterError);
  p = {};
  p.low_noise_scale_ratio = 0;
  EXPECT_THROW(p.validate(), ParameterError);
  p = {};
  p.low_noise_scale_k = 6;
  EXPECT_THROW(p.validate(), ParameterError);
  p = {};
  p.low_noise_min_weight = 6;
  EXPECT_THROW(p.validate(), ParameterError);
  EXPECT_NO_THROW(AnalysisParams{}.validate());
}

}  // namespace
}  // namespace onering
