// Issue 12: the noise refit. Clean clouds are not touched; noisy ones get jet normals over a
// neighbourhood size the cloud's noise chooses, which beat the one-ring normals there.

#include "onering/analysis/analyze.hpp"
#include "onering/core/error.hpp"
#include "onering/core/rng.hpp"
#include "onering/evaluation/synthetic.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace onering {
namespace {

using test::noisy_sphere;

// The RMS unoriented angle between each analysis normal and truth(i), in degrees.
template <class Truth>
double rms_error_deg(const PointAnalysis& a, Truth truth) {
  return test::rms_angle_deg(a.normals, truth, [](std::size_t) { return true; });
}
// ... on a sphere about the origin, whose normal is the position.
double rms_error_deg(const PointSet& ps, const PointAnalysis& a) {
  return rms_error_deg(a, [&](std::size_t i) { return ps.positions[i]; });
}

// The default analysis (with its report) and the same without the refit.
struct WithAndWithout {
  AnalysisReport report;
  PointAnalysis with, without;
};
WithAndWithout with_and_without_refit(const PointSet& ps) {
  WithAndWithout r;
  AnalysisParams off;
  off.noise_refit = false;
  r.with = analyze(ps, AnalysisParams{}, {}, &r.report);
  r.without = analyze(ps, off);
  return r;
}

TEST(NoiseRefit, LeavesACleanCloudAlone) {
  const PointSet ps = noisy_sphere(8000, 0.0, 3);
  const auto [report, with, without] = with_and_without_refit(ps);
  EXPECT_EQ(report.noise_refitted, 0u);
  EXPECT_EQ(report.noise_scale_k, 0);
  for (std::size_t i = 0; i < ps.size(); ++i) ASSERT_EQ(with.normals[i], without.normals[i]) << i;
}

TEST(NoiseRefit, NoisyCloudGetsBetterNormalsAtALargerSize) {
  // Spacing of 8 000 points on the unit sphere: about sqrt(4 pi / 8000) = 0.04; sigma is a
  // third of it, the referee's noise_low is about that.
  const PointSet ps = noisy_sphere(8000, 0.013, 5);
  const auto [report, with, without] = with_and_without_refit(ps);
  EXPECT_GT(report.noise_refitted, ps.size() * 9 / 10);
  EXPECT_GT(report.noise_scale_k, AnalysisParams{}.k) << "a jet over no more points than the one-ring's";
  const double before = rms_error_deg(ps, without), after = rms_error_deg(ps, with);
  EXPECT_LT(after, 0.6 * before) << "one-ring " << before << " deg, refit " << after << " deg";
  // The refit keeps each normal on the side the analysis chose.
  for (std::size_t i = 0; i < ps.size(); ++i) ASSERT_GE(with.normals[i].dot(without.normals[i]), 0.0) << i;
}

// n points on a torus (radii 1 and 0.35), uniform by area, moved along the normal by Gaussian
// noise of sigma; `truth` gets the clean normals.
PointSet noisy_torus(std::size_t n, double sigma, std::uint64_t seed, std::vector<Eigen::Vector3d>& truth) {
  constexpr double R = 1.0, r = 0.35, kPi = 3.14159265358979323846;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, sigma);
  PointSet ps;
  truth.clear();
  while (ps.size() < n) {
    const double a = 2 * kPi * u(rng), b = 2 * kPi * u(rng);
    if (u(rng) * (R + r) > R + r * std::cos(b)) continue;  // area element (R + r cos b)
    const Eigen::Vector3d c(std::cos(a), std::sin(a), 0.0);
    const Eigen::Vector3d nrm = std::cos(b) * c + std::sin(b) * Eigen::Vector3d::UnitZ();
    ps.positions.push_back(R * c + (r + g(rng)) * nrm);
    truth.push_back(nrm);
  }
  return ps;
}

// The weighted jets (noise_fit_weighted) fade their points towards the rim: less bias from the
// surface's own bending at the size the noise needs. On a torus, whose curvature changes
// everywhere, they beat the box jets.
TEST(NoiseRefit, WeightedJetsBeatBoxJetsOnACurvedNoisySurface) {
  std::vector<Eigen::Vector3d> truth;
  const PointSet ps = noisy_torus(12000, 0.008, 11, truth);
  AnalysisParams at_size;
  at_size.noise_up_steps = 0;  // the kernels compared at the size rule's choice alone
  AnalysisParams box = at_size;
  box.noise_fit_weighted = false;
  AnalysisReport rw, rb;
  const PointAnalysis weighted = analyze(ps, at_size, {}, &rw), boxed = analyze(ps, box, {}, &rb);
  ASSERT_GT(rw.noise_refitted, ps.size() * 9 / 10);
  ASSERT_GT(rb.noise_refitted, ps.size() * 9 / 10);
  auto rms = [&](const PointAnalysis& a) { return rms_error_deg(a, [&](std::size_t i) { return truth[i]; }); };
  const double w = rms(weighted), b = rms(boxed);
  EXPECT_LT(w, 0.97 * b) << "weighted " << w << " deg over " << rw.noise_scale_k << ", box " << b << " deg over "
                         << rb.noise_scale_k;
  EXPECT_GT(rw.noise_scale_k, rb.noise_scale_k) << "a weighted jet counts as two thirds of its points";
}

// noise_up_steps: on a flat noisy square no region shows bias at the larger size, so most points
// take it, and the larger jets average more noise. Deterministic for any thread count too.
TEST(NoiseRefit, FlatRegionsTakeTheLargerSize) {
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 0.004);  // spacing about 0.01
  PointSet ps;
  for (int i = 0; i < 10000; ++i) ps.positions.emplace_back(u(rng), u(rng), g(rng));
  AnalysisParams stay;
  stay.noise_up_steps = 0;
  AnalysisReport up_report, stay_report;
  const PointAnalysis up = analyze(ps, AnalysisParams{}, {}, &up_report), kept = analyze(ps, stay, {}, &stay_report);
  ASSERT_GT(up_report.noise_refitted, ps.size() * 9 / 10);
  EXPECT_EQ(stay_report.noise_went_up, 0u);
  EXPECT_GT(up_report.noise_went_up, up_report.noise_refitted / 2);
  EXPECT_GT(up_report.noise_up_k, up_report.noise_scale_k);
  auto rms = [&](const PointAnalysis& a) {
    return rms_error_deg(a, [](std::size_t) -> Eigen::Vector3d { return Eigen::Vector3d::UnitZ(); });
  };
  const double e_up = rms(up), e_stay = rms(kept);
  EXPECT_LT(e_up, 0.8 * e_stay) << "larger " << e_up << " deg, cloud size " << e_stay << " deg";
  RunControl one;
  one.threads = 1;
  const PointAnalysis serial = analyze(ps, AnalysisParams{}, one);
  for (std::size_t i = 0; i < ps.size(); ++i) ASSERT_EQ(serial.normals[i], up.normals[i]) << i;
}

// Step 3 takes the larger size where a region's normals change between the two sizes by no more
// than the noise explains. On a plane under noise twice the spacing most regions do (all but
// those near the border, whose larger neighbourhoods are one-sided; the ratio of the two fits'
// residuals, the test until stop 25, refused every region of a plane at the referee's 0.6%
// noise). On a wavy noisy sheet, whose third derivatives bias the larger jet's slope, taking the
// larger size everywhere costs a third more error, and the test keeps nearly every region at the
// cloud's size.
TEST(NoiseRefit, TheLargerSizeIsTakenWhereTheNormalsMoveNoMoreThanTheNoise) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 0.014);  // spacing about 0.007
  PointSet plane, wave;
  constexpr double kAmplitude = 0.02, kWavelength = 0.12;
  const auto wave_height = [&](double x) { return kAmplitude * std::sin(2 * std::numbers::pi * x / kWavelength); };
  for (int i = 0; i < 20000; ++i) {
    const double x = u(rng), y = u(rng);
    plane.positions.emplace_back(x, y, g(rng));
    wave.positions.emplace_back(x, y, wave_height(x) + g(rng) * 0.4);
  }
  AnalysisParams stay, everywhere;
  stay.noise_up_steps = 0;
  everywhere.noise_up_bias = 1e-3;  // the test's limit 1 + 1e6: every region goes up
  const auto flat_truth = [](std::size_t) -> Eigen::Vector3d { return Eigen::Vector3d::UnitZ(); };
  const auto wave_truth = [&](std::size_t i) -> Eigen::Vector3d {
    const double x = wave.positions[i].x();
    const double slope = kAmplitude * 2 * std::numbers::pi / kWavelength * std::cos(2 * std::numbers::pi * x / kWavelength);
    return Eigen::Vector3d(-slope, 0, 1).normalized();
  };

  AnalysisReport plane_report;
  const double plane_up = rms_error_deg(analyze(plane, AnalysisParams{}, {}, &plane_report), flat_truth);
  const double plane_stay = rms_error_deg(analyze(plane, stay), flat_truth);
  ASSERT_GT(plane_report.noise_refitted, plane.size() * 9 / 10);
  EXPECT_GT(plane_report.noise_went_up, plane_report.noise_refitted / 2);
  EXPECT_LT(plane_up, 0.9 * plane_stay) << "larger " << plane_up << " deg, cloud size " << plane_stay << " deg";

  AnalysisReport wave_report, everywhere_report;
  const double wave_test = rms_error_deg(analyze(wave, AnalysisParams{}, {}, &wave_report), wave_truth);
  const double wave_stay = rms_error_deg(analyze(wave, stay), wave_truth);
  const double wave_all = rms_error_deg(analyze(wave, everywhere, {}, &everywhere_report), wave_truth);
  ASSERT_GT(wave_report.noise_refitted, wave.size() * 9 / 10);
  ASSERT_GT(wave_all, 1.2 * wave_stay) << "the wave must make the larger size pay in bias";
  EXPECT_LT(wave_report.noise_went_up, everywhere_report.noise_went_up / 10);
  EXPECT_LT(wave_test, wave_stay + 0.05) << "went up " << wave_report.noise_went_up;
}

TEST(NoiseRefit, StrongerNoiseTakesALargerSize) {
  AnalysisReport low, high;
  analyze(noisy_sphere(8000, 0.013, 7), AnalysisParams{}, {}, &low);
  analyze(noisy_sphere(8000, 0.04, 7), AnalysisParams{}, {}, &high);
  ASSERT_GT(low.noise_scale_k, 0);
  EXPECT_GT(high.noise_scale_k, low.noise_scale_k);
}

// With feature models, section 6.1's full retries resolve nothing on a noisy point (every size
// has a high noise score): a gated point keeps only the gap retries, and is offered no edge or
// corner models. So on a sphere that is noisy everywhere, the full retries give the same
// analysis as the gap retries, and no point is an edge or a corner; without the noise stage
// neither holds.
TEST(NoiseRefit, NoisyPointsStopAtTheGapRetries) {
  const PointSet ps = noisy_sphere(2000, 0.03, 11);
  AnalysisParams full, gaps;
  full.features = gaps.features = Features::All;
  gaps.adaptive_k = AdaptiveK::Gaps;
  AnalysisReport report;
  const PointAnalysis a = analyze(ps, full, {}, &report), b = analyze(ps, gaps);
  ASSERT_EQ(report.noise_refitted, ps.size()) << "the test needs every point gated";
  for (std::size_t i = 0; i < ps.size(); ++i) {
    ASSERT_EQ(a.normals[i], b.normals[i]) << i;
    ASSERT_EQ(a.shape[i], b.shape[i]) << i;
    ASSERT_EQ(a.k_used[i], b.k_used[i]) << i;
    ASSERT_NE(a.shape[i], ShapeClass::Edge) << i;
    ASSERT_NE(a.shape[i], ShapeClass::Corner) << i;
  }
  full.noise_refit = gaps.noise_refit = false;
  const PointAnalysis c = analyze(ps, full), d = analyze(ps, gaps);
  std::size_t differ = 0, features = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    differ += c.k_used[i] != d.k_used[i] || c.shape[i] != d.shape[i] || c.normals[i] != d.normals[i];
    features += c.shape[i] == ShapeClass::Edge || c.shape[i] == ShapeClass::Corner;
  }
  EXPECT_GT(differ, ps.size() / 20) << "without the gate the full retries should change many points";
  EXPECT_GT(features, ps.size() / 100) << "without the gate the noise should pass for edges and corners";
}

TEST(NoiseRefit, SameNormalsOnOneAndTwoThreads) {
  const PointSet ps = noisy_sphere(4000, 0.02, 9);
  RunControl one, two;
  one.threads = 1;
  two.threads = 2;
  const PointAnalysis a = analyze(ps, AnalysisParams{}, one), b = analyze(ps, AnalysisParams{}, two);
  for (std::size_t i = 0; i < ps.size(); ++i) ASSERT_EQ(a.normals[i], b.normals[i]) << i;
}

TEST(NoiseRefit, HalfANoisyCloudIsRefittedAndTheCleanHalfIsNot) {
  // The gate is per point: a sphere noisy above the equator only.
  PointSet ps = noisy_sphere(8000, 0.0, 11);
  std::mt19937_64 rng(12);
  std::normal_distribution<double> g(0.0, 0.015);
  for (Eigen::Vector3d& p : ps.positions)
    if (p.z() > 0.1) p *= 1.0 + g(rng);
  const auto [report, with, without] = with_and_without_refit(ps);
  std::size_t changed_north = 0, north = 0, changed_south = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const bool changed = with.normals[i] != without.normals[i];
    if (ps.positions[i].z() > 0.3) ++north, changed_north += changed;
    if (ps.positions[i].z() < -0.3) changed_south += changed;
  }
  EXPECT_GT(changed_north, north * 9 / 10);
  EXPECT_EQ(changed_south, 0u);
}

TEST(NoiseRefit, DegenerateNoisyInputsGiveFiniteNormals) {
  // Collinear points with noise across the line and a few exact duplicates: no NaN.
  PointSet ps;
  std::mt19937_64 rng(13);
  std::normal_distribution<double> g(0.0, 0.01);
  for (int i = 0; i < 400; ++i) ps.positions.emplace_back(i * 0.01, g(rng), g(rng));
  for (int i = 0; i < 20; ++i) ps.positions.push_back(ps.positions[static_cast<std::size_t>(i)]);
  const PointAnalysis a = analyze(ps, AnalysisParams{});
  for (std::size_t i = 0; i < ps.size(); ++i) {
    ASSERT_TRUE(a.normals[i].allFinite()) << i;
    ASSERT_NEAR(a.normals[i].norm(), 1.0, 1e-9) << i;
  }
}

// A gate over more neighbours than the analysis fetches (here 25: feature models without
// retries) gives no gate value, with the gate run first as with the gate run after: nothing is
// gated, and the analysis is that without the stage (under ASan: no read past its buffers).
TEST(NoiseRefit, AGateLargerThanTheNeighbourhoodGatesNothing) {
  const PointSet ps = noisy_sphere(1500, 0.03, 17);
  for (const Features f : {Features::None, Features::All}) {
    AnalysisParams p;
    p.features = f;
    p.adaptive_k = AdaptiveK::Off;
    p.noise_gate_k = 200;
    AnalysisReport report;
    const PointAnalysis a = analyze(ps, p, {}, &report);
    p.noise_refit = false;
    const PointAnalysis b = analyze(ps, p);
    EXPECT_EQ(report.noise_refitted, 0u);
    for (std::size_t i = 0; i < ps.size(); ++i) {
      ASSERT_EQ(a.normals[i], b.normals[i]) << i;
      ASSERT_EQ(a.shape[i], b.shape[i]) << i;
    }
  }
}

// noise_fit_frame_ratio: at 1 (the default) every jet keeps its weighted frame; at 0 each takes
// the PCA frame of all its points. On a smooth noisy sphere that frame is the better one (the
// nearest points, which the kernel weights most, are mostly noise): 1.90 against 2.00 degrees
// when this test was written. Where it loses is fine detail (docs/decisions.md, "Noise").
TEST(NoiseRefit, TheJetsFrameIsTheWeightedOneUnlessAsked) {
  const PointSet ps = noisy_sphere(8000, 0.02, 7);
  AnalysisParams never, always;
  never.noise_fit_frame_ratio = 1.0;
  always.noise_fit_frame_ratio = 0.0;
  const PointAnalysis def = analyze(ps, AnalysisParams{}), kept = analyze(ps, never), whole = analyze(ps, always);
  std::size_t moved = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    ASSERT_EQ(def.normals[i], kept.normals[i]) << i;
    moved += whole.normals[i] != def.normals[i];
  }
  EXPECT_GT(moved, ps.size() / 2) << "the frame of all the points moves most normals";
  const double w = rms_error_deg(ps, def), u = rms_error_deg(ps, whole);
  EXPECT_LT(u, w) << "weighted frame " << w << " deg, all points' " << u << " deg";
}

TEST(NoiseRefit, ParametersAreCheckedAndSettable) {
  AnalysisParams p;
  set_param(p, "noise_refit", "false");
  EXPECT_FALSE(p.noise_refit);
  set_param(p, "noise_normal_error", "0.05");
  EXPECT_DOUBLE_EQ(p.noise_normal_error, 0.05);
  EXPECT_THROW(set_param(p, "noise_refit", "maybe"), ParameterError);
  EXPECT_TRUE(p.noise_fit_weighted);
  set_param(p, "noise_fit_weighted", "0");
  EXPECT_FALSE(p.noise_fit_weighted);
  EXPECT_THROW(set_param(p, "noise_fit_weighted", "yes"), ParameterError);
  p = {};
  p.noise_up_bias = 0;
  EXPECT_THROW(p.validate(), ParameterError);
  p = {};
  p.noise_up_steps = -1;
  EXPECT_THROW(p.validate(), ParameterError);
  p = {};
  p.noise_fit_k_step = 1.0;
  EXPECT_THROW(p.validate(), ParameterError);
  p = {};
  p.noise_fit_frame_ratio = 1.5;
  EXPECT_THROW(p.validate(), ParameterError);
  p.noise_fit_frame_ratio = -0.1;
  EXPECT_THROW(p.validate(), ParameterError);
  p = {};
  p.noise_fit_k_min = 50;
  p.noise_fit_k_max = 20;
  EXPECT_THROW(p.validate(), ParameterError);
}

}  // namespace
TEST(NoiseRefit, RefittedPointsTakeTheShapeOfTheirNewNormal) {
  // The same 8000 points, clean and noisy: the refitted points' smooth classes, re-decided at the
  // jet normals, agree with the clean cloud's classes more often than the one-ring search's do.
  const PointSet clean = noisy_sphere(8000, 0.0, 13), noisy = noisy_sphere(8000, 0.013, 13);
  const PointAnalysis c = analyze(clean);
  AnalysisReport report;
  const PointAnalysis a = analyze(noisy, AnalysisParams{}, {}, &report);
  ASSERT_GT(report.noise_refitted, 7000u);
  std::size_t agree = 0;
  for (std::size_t i = 0; i < c.shape.size(); ++i) agree += a.shape[i] == c.shape[i];
  // Measured: 7942 of 8000 (99.3%); with the search's classes kept, 7419 (92.7%).
  EXPECT_GT(agree, 7700u);
}

// A single neighbourhood (analyze_neighbourhood): the gate looks at the point alone and the jet
// is over Q. The sweep's setting: k = shape_k = 24, every feature model, curvature 1.
struct SingleNeighbourhood {
  double dot_with = 0, dot_without = 0;  // mean |dot| with the true normal
  double class_with = 0, class_without = 0;  // share of the expected class
  double same = 0;  // share whose normal and class the refit left as they were
};
SingleNeighbourhood single_neighbourhoods(synthetic::Shape shape, double normal_noise, bool boundary = false) {
  AnalysisParams on;
  on.k = on.shape_k = 24;
  on.features = Features::All;
  AnalysisParams off = on;
  off.noise_refit = false;
  off.misfit_jet_ratio = 0;  // the search's own normal: at a boundary the misfit fallback takes jets too
  SingleNeighbourhood out;
  int n = 0;
  for (const synthetic::Pattern pat : synthetic::kPatterns)
    for (std::uint64_t seed = 1; seed <= 12; ++seed, ++n) {
      const synthetic::Patch patch = synthetic::make_patch(
          synthetic::sample_params(shape, pat, 1.0, 0.0, normal_noise, 24, seed * 7919 + 1, boundary));
      const PointResult a = analyze_neighbourhood(patch.d, patch.neighbours, on, seed);
      const PointResult b = analyze_neighbourhood(patch.d, patch.neighbours, off, seed);
      out.dot_with += std::abs(a.normal.dot(patch.normal));
      out.dot_without += std::abs(b.normal.dot(patch.normal));
      out.class_with += a.shape == patch.label;
      out.class_without += b.shape == patch.label;
      out.same += a.normal == b.normal && a.shape == b.shape;
    }
  for (double* v : {&out.dot_with, &out.dot_without, &out.class_with, &out.class_without, &out.same}) *v /= n;
  return out;
}

TEST(NoiseRefit, ASingleNoisyNeighbourhoodTakesTheJetNormalAndItsShape) {
  // Normal noise 0.6 (section 7.1's scale): the one-ring normals are off by 6-13 degrees on
  // average, the jet over the 24 neighbours by under 2; the smooth models pick the right shape
  // more often at the better normal.
  for (const synthetic::Shape s : {synthetic::Shape::Flat, synthetic::Shape::Cylinder, synthetic::Shape::Sphere,
                                   synthetic::Shape::Saddle}) {
    const SingleNeighbourhood r = single_neighbourhoods(s, 0.6);
    const std::string name(synthetic::shape_name(s));
    EXPECT_GT(r.dot_with, 0.998) << name;
    EXPECT_GT(r.dot_with, r.dot_without) << name;
    EXPECT_GE(r.class_with, r.class_without) << name;
    EXPECT_LT(r.same, 0.5) << name;  // the refit did run
  }
  // At a boundary the one-ring is half a ring, and its normal suffers most.
  for (const synthetic::Shape s : {synthetic::Shape::Flat, synthetic::Shape::Cylinder, synthetic::Shape::Sphere}) {
    const SingleNeighbourhood r = single_neighbourhoods(s, 0.6, true);
    const std::string name(synthetic::shape_name(s));
    EXPECT_GT(r.dot_with, 0.98) << name << " boundary";
    EXPECT_GT(r.dot_with, r.dot_without + 0.05) << name << " boundary";
  }
}

TEST(NoiseRefit, ASingleCleanNeighbourhoodKeepsItsNormalAndShape) {
  // Noise-free: the smooth shapes do not open the gate, and the clean edges and corners, which do
  // (a quadric cannot follow a crease), pass the bias test: every result is the search's own.
  for (const synthetic::Shape s : synthetic::kShapes) {
    const SingleNeighbourhood r = single_neighbourhoods(s, 0.0);
    EXPECT_EQ(r.same, 1.0) << synthetic::shape_name(s);
  }
}

TEST(NoiseRefit, ASingleNeighbourhoodIsLeftAloneWithTheRefitOff) {
  // The switch is the cloud's: off, analyze_neighbourhood returns the search's pair as it was.
  const synthetic::Patch patch = synthetic::make_patch(
      synthetic::sample_params(synthetic::Shape::Sphere, synthetic::Pattern::EvenRandom, 1.0, 0.0, 0.6, 24, 11));
  AnalysisParams off;
  off.k = off.shape_k = 24;
  off.noise_refit = false;
  AnalysisParams on = off;
  on.noise_refit = true;
  on.noise_point_gate_threshold = 1e9;  // the gate never opens
  const PointResult a = analyze_neighbourhood(patch.d, patch.neighbours, off, 3);
  const PointResult b = analyze_neighbourhood(patch.d, patch.neighbours, on, 3);
  EXPECT_EQ(a.normal, b.normal);
  EXPECT_EQ(a.ring, b.ring);
  EXPECT_EQ(a.shape, b.shape);
  on.noise_point_gate_threshold = 0;  // ... and with it always open, the normal moves
  EXPECT_NE(analyze_neighbourhood(patch.d, patch.neighbours, on, 3).normal, a.normal);
}

}  // namespace onering
