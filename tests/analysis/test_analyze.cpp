// Sections 3-5 end to end: one-ring sizes, shape classes, normals, confidence and determinism,
// on the synthetic patches of section 7.1 and on whole point sets with known normals.

#include "onering/analysis/analyze.hpp"
#include "onering/core/error.hpp"
#include "onering/core/knn_index.hpp"
#include "onering/evaluation/baselines.hpp"
#include "onering/evaluation/synthetic.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <random>

namespace onering {
namespace {

using synthetic::Pattern;
using synthetic::Shape;

constexpr double kPi = std::numbers::pi;
const Shape kSmooth[] = {Shape::Flat, Shape::Cylinder, Shape::Sphere, Shape::Saddle};

AnalysisParams patch_params() {
  AnalysisParams p;
  p.k = p.shape_k = 24;  // the 5 x 5 grid of section 7.1
  return p;
}

PointResult analyse(const synthetic::Patch& patch, std::uint64_t seed = 1) {
  return analyze_neighbourhood(patch.d, patch.neighbours, patch_params(), seed);
}

synthetic::Patch make(Shape s, Pattern p, std::uint64_t seed = 1, double curvature = 1.0) {
  synthetic::PatchParams pp;
  pp.shape = s;
  pp.pattern = p;
  pp.seed = seed;
  pp.curvature = curvature;
  return synthetic::make_patch(pp);
}

TEST(Analyze, InteriorPointOfAGridHasAnEightRingAndOfAHexagonalGridASixRing) {
  // section 7.1: "for the grid and hexagonal sampling patterns with interior points we know that
  // the LN should have eight and six points"
  for (Shape s : kSmooth) {
    EXPECT_EQ(analyse(make(s, Pattern::Grid)).ring.size(), 8u) << synthetic::shape_name(s);
    EXPECT_EQ(analyse(make(s, Pattern::Hexagonal)).ring.size(), 6u) << synthetic::shape_name(s);
  }
}

TEST(Analyze, GridEightRingIsTheLatticeNeighbours) {
  const synthetic::Patch patch = make(Shape::Flat, Pattern::Grid);
  const PointResult r = analyse(patch);
  ASSERT_EQ(r.ring.size(), 8u);
  for (int m : r.ring) {
    const Eigen::Vector3d v = patch.neighbours[static_cast<std::size_t>(m)] - patch.d;
    EXPECT_LE(std::max(std::abs(v.x()), std::abs(v.y())), 1.0 + 1e-9) << v.transpose();
  }
}

TEST(Analyze, NoiseFreeSmoothPatchesAreClassifiedOnEveryPattern) {
  for (Shape s : kSmooth)
    for (Pattern p : synthetic::kPatterns) {
      const bool lattice = p == Pattern::Grid || p == Pattern::Hexagonal;
      for (std::uint64_t seed = 1; seed <= (lattice ? 1u : 10u); ++seed) {
        const synthetic::Patch patch = make(s, p, seed);
        const PointResult r = analyse(patch, seed);
        EXPECT_EQ(r.shape, synthetic::expected_class(s))
            << synthetic::shape_name(s) << " " << synthetic::pattern_name(p) << " seed " << seed;
        EXPECT_EQ(r.status, PointStatus::Ok);
      }
    }
}

TEST(Analyze, NoiseFreeSmoothPatchesGiveTheTrueNormal) {
  for (Shape s : kSmooth)
    for (Pattern p : {Pattern::Grid, Pattern::Hexagonal, Pattern::Contours, Pattern::EvenRandom})
      for (std::uint64_t seed = 1; seed <= 10; ++seed) {
        const synthetic::Patch patch = make(s, p, seed);
        EXPECT_GT(std::abs(analyse(patch, seed).normal.dot(patch.normal)), 0.99)
            << synthetic::shape_name(s) << " " << synthetic::pattern_name(p) << " seed " << seed;
      }
}

TEST(Analyze, NoiseFreeRandomPatchesGiveTheTrueNormalOnNearlyEverySeed) {
  // Uniformly random samples of these strongly curved patches (the sphere's radius is 1.5 times
  // the neighbourhood's half-width) leave some one-rings lopsided; the angle-weighted normal of a
  // lopsided ring is off by a few degrees there. Measured over 30 seeds: flat, cylinder and saddle
  // all > 0.99; the sphere > 0.99 on 24 of 30, worst 0.975 (SVD: worst 0.973).
  for (Shape s : kSmooth) {
    int good = 0;
    double worst = 1;
    for (std::uint64_t seed = 1; seed <= 30; ++seed) {
      const synthetic::Patch patch = make(s, Pattern::Random, seed);
      const double dot = std::abs(analyse(patch, seed).normal.dot(patch.normal));
      good += dot > 0.99;
      worst = std::min(worst, dot);
    }
    EXPECT_GE(good, 24) << synthetic::shape_name(s);
    EXPECT_GT(worst, 0.97) << synthetic::shape_name(s);
  }
}

TEST(Analyze, ContourSamplingOfACylinderDefeatsThePlaneFitButNotTheOneRing) {
  // Figure 1c: three contours along the axis of a unit cylinder, 60 degrees apart, 10 samples
  // each at spacing 0.1; d is a middle sample of the middle contour, Q its 24 nearest.
  std::vector<Eigen::Vector3d> pts;
  const Eigen::Vector3d d(0, 0, 1);
  for (double angle : {-kPi / 3, 0.0, kPi / 3})
    for (int i = -4; i <= 5; ++i) {
      const Eigen::Vector3d p(0.1 * i, std::sin(angle), std::cos(angle));
      if ((p - d).norm() > 1e-12) pts.push_back(p);
    }
  std::sort(pts.begin(), pts.end(), [&](const auto& a, const auto& b) { return (a - d).norm() < (b - d).norm(); });
  pts.resize(24);
  const Eigen::Vector3d truth = Eigen::Vector3d::UnitZ();
  const PointResult r = analyze_neighbourhood(d, pts, patch_params(), 1);
  const double ours = test::unoriented_angle_deg(r.normal, truth);
  const double svd = test::unoriented_angle_deg(fit_normal(BaselineMethod::Svd, d, pts), truth);
  EXPECT_LT(ours, 5.0);
  EXPECT_GT(svd, 20.0);
  EXPECT_EQ(r.shape, ShapeClass::Ridge);
}

// Confidence thresholds: a clean surface patch is above 0.5, data that is not a surface below 0.25.
// Measured: clean grid / hex / contour / Poisson-disk patches of the four smooth shapes 0.52-1.0
// (uniformly random samples of these strongly curved patches 0.3-0.9: lopsided rings tilt the
// normal, and the residual at a tilted normal is what the confidence reads); random 3-D points
// below 0.02; two sheets crossing at 30 degrees 0.08-0.24.
constexpr double kHighConfidence = 0.5;
constexpr double kLowConfidence = 0.25;

TEST(Analyze, CleanPatchesHaveHighConfidence) {
  for (Shape s : kSmooth)
    for (Pattern p : {Pattern::Grid, Pattern::Hexagonal, Pattern::Contours, Pattern::EvenRandom}) {
      const PointResult r = analyse(make(s, p, 3));
      EXPECT_GT(r.confidence, kHighConfidence) << synthetic::shape_name(s) << " " << synthetic::pattern_name(p);
    }
}

TEST(Analyze, RandomThreeDimensionalNoiseHasLowConfidence) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 10; ++trial) {
    std::vector<Eigen::Vector3d> q;
    for (int j = 0; j < 24; ++j) q.emplace_back(0.5 * u(rng), 0.5 * u(rng), 0.5 * u(rng));
    std::sort(q.begin(), q.end(), [](const auto& a, const auto& b) { return a.norm() < b.norm(); });
    const PointResult r = analyze_neighbourhood(Eigen::Vector3d::Zero(), q, patch_params(), 1);
    EXPECT_LT(r.confidence, kLowConfidence) << "trial " << trial;
    EXPECT_TRUE(r.normal.allFinite());
  }
}

TEST(Analyze, TwoSheetsCrossingAt30DegreesHaveLowConfidence) {
  // Two planes through d, 30 degrees apart, both sampled within the neighbourhood.
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> u(-1, 1);
  const double a = 30 * kPi / 180;
  for (int trial = 0; trial < 10; ++trial) {
    std::vector<Eigen::Vector3d> pts;
    for (int j = 0; j < 150; ++j) {
      pts.emplace_back(u(rng), u(rng), 0);
      const double x = u(rng);
      pts.emplace_back(x * std::cos(a), u(rng), x * std::sin(a));
    }
    std::sort(pts.begin(), pts.end(), [](const auto& p, const auto& q) { return p.norm() < q.norm(); });
    pts.resize(24);
    const PointResult r = analyze_neighbourhood(Eigen::Vector3d::Zero(), pts, patch_params(), 1);
    EXPECT_LT(r.confidence, kLowConfidence) << "trial " << trial;
  }
}

// A torus sampled uniformly by area, with exact normals.
PointSet torus(std::size_t n, std::uint64_t seed, std::vector<Eigen::Vector3d>& truth) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ang(0, 2 * kPi), w(0, 1);
  const double big = 1.0, small = 0.4;
  PointSet p;
  while (p.size() < n) {
    const double uu = ang(rng), vv = ang(rng);
    if (w(rng) * (big + small) > big + small * std::cos(vv)) continue;
    const Eigen::Vector3d c(big * std::cos(uu), big * std::sin(uu), 0);
    const Eigen::Vector3d x((big + small * std::cos(vv)) * std::cos(uu), (big + small * std::cos(vv)) * std::sin(uu),
                            small * std::sin(vv));
    p.positions.push_back(x);
    truth.push_back((x - c).normalized());
  }
  return p;
}

TEST(Analyze, OneRingsOfRandomSamplesAverageFiveToEightPoints) {
  // "typically about six, rarely above twelve"; a sphere and a torus sampled at random
  std::vector<Eigen::Vector3d> truth;
  PointSet sphere;
  sphere.positions = test::sphere_points(4000, 1.0, 5);
  const PointSet tor = torus(4000, 6, truth);
  for (const PointSet* ps : {static_cast<const PointSet*>(&sphere), &tor}) {
    const PointAnalysis a = analyze(*ps);
    double mean = 0;
    std::size_t above12 = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      mean += static_cast<double>(a.rings.ring(i).size()) / static_cast<double>(a.size());
      above12 += a.rings.ring(i).size() > 12;
    }
    EXPECT_GE(mean, 5.0);
    EXPECT_LE(mean, 8.0);
    EXPECT_LT(above12, a.size() / 100);
  }
}

TEST(Analyze, BeatsThePlaneFitOnARandomlySampledTorus) {
  std::vector<Eigen::Vector3d> truth;
  const PointSet ps = torus(6000, 8, truth);
  const PointAnalysis a = analyze(ps);
  const KnnIndex index(ps.positions);
  BaselineParams svd;
  const std::vector<Eigen::Vector3d> base = baseline_normals(ps.positions, compute_knn(index, 25), svd);
  double ours = 0, theirs = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    ours += std::pow(test::unoriented_angle_deg(a.normals[i], truth[i]), 2);
    theirs += std::pow(test::unoriented_angle_deg(base[i], truth[i]), 2);
  }
  EXPECT_LT(ours, 0.8 * theirs) << "RMS " << std::sqrt(ours / 6000) << " vs SVD " << std::sqrt(theirs / 6000);
}

TEST(Analyze, ResultsAreIdenticalForOneAndTwoThreadsAndAcrossRuns) {
  std::vector<Eigen::Vector3d> truth;
  const PointSet ps = torus(3000, 9, truth);
  RunControl one, two;
  one.threads = 1;
  two.threads = 2;
  const PointAnalysis a = analyze(ps, {}, one), b = analyze(ps, {}, two), c = analyze(ps, {}, two);
  for (const PointAnalysis* x : {&b, &c}) {
    ASSERT_EQ(a.size(), x->size());
    EXPECT_EQ(0, std::memcmp(a.normals.data(), x->normals.data(), a.size() * sizeof(Eigen::Vector3d)));
    EXPECT_EQ(a.rings.offsets, x->rings.offsets);
    EXPECT_EQ(a.rings.indices, x->rings.indices);
    EXPECT_EQ(a.shape, x->shape);
    EXPECT_EQ(a.confidence, x->confidence);
    EXPECT_EQ(a.noise_score, x->noise_score);
    EXPECT_EQ(a.ring_score, x->ring_score);
    EXPECT_EQ(a.feature_size, x->feature_size);
  }
}

TEST(Analyze, DuplicatesShareTheirRepresentativesResultAndNeverAppearInRings) {
  std::vector<Eigen::Vector3d> truth;
  PointSet ps = torus(2000, 10, truth);
  const std::size_t n = ps.size();
  for (std::size_t i = 0; i < 200; ++i) ps.positions.push_back(ps.positions[i * 7]);
  const PointAnalysis a = analyze(ps);
  EXPECT_EQ(a.duplicates_merged, 200u);
  ASSERT_EQ(a.size(), n + 200);
  for (std::size_t i = 0; i < 200; ++i) {
    EXPECT_EQ(a.normals[n + i], a.normals[i * 7]);
    // the ring of a point never contains the point itself or a copy of it
    for (std::uint32_t m : a.rings.ring(n + i)) EXPECT_NE(ps.positions[m], ps.positions[n + i]);
  }
  for (std::uint32_t m : a.rings.indices) EXPECT_LT(m, n);  // rings refer to first occurrences
  // The mapping: every copy names the first point at its position (found here by brute force).
  ASSERT_EQ(a.first_of.size(), n + 200);
  for (std::size_t i = 0; i < n + 200; ++i) {
    std::size_t first = i;
    for (std::size_t j = 0; j < i && first == i; ++j)
      if (ps.positions[j] == ps.positions[i]) first = j;
    EXPECT_EQ(a.first_of[i], first) << i;
    EXPECT_EQ(a.is_distinct(i), first == i);
  }
}

TEST(Analyze, DegenerateNeighbourhoodsGiveADefinedResultWithZeroConfidence) {
  const AnalysisParams p = patch_params();
  // all neighbours at d's position
  const std::vector<Eigen::Vector3d> same(24, Eigen::Vector3d(1, 2, 3));
  PointResult r = analyze_neighbourhood(Eigen::Vector3d(1, 2, 3), same, p);
  EXPECT_EQ(r.status, PointStatus::Degenerate);
  EXPECT_EQ(r.confidence, 0.0);
  EXPECT_TRUE(r.normal.allFinite());
  EXPECT_NEAR(r.normal.norm(), 1.0, 1e-12);
  // collinear neighbours
  std::vector<Eigen::Vector3d> line;
  for (int i = 1; i <= 24; ++i) line.emplace_back(0.1 * ((i % 2) ? i : -i), 0.2 * ((i % 2) ? i : -i), 0.0);
  r = analyze_neighbourhood(Eigen::Vector3d::Zero(), line, p);
  EXPECT_EQ(r.status, PointStatus::Degenerate);
  EXPECT_EQ(r.confidence, 0.0);
  EXPECT_NEAR(r.normal.dot(Eigen::Vector3d(1, 2, 0).normalized()), 0.0, 1e-9);  // perpendicular to the line
  // too few neighbours
  r = analyze_neighbourhood(Eigen::Vector3d::Zero(), std::vector<Eigen::Vector3d>{{1, 0, 0}, {0, 1, 0}}, p);
  EXPECT_EQ(r.status, PointStatus::Degenerate);
  EXPECT_TRUE(r.normal.allFinite());
  // every field finite in every case above
  for (double v : {r.feature_size, r.noise_score, r.ring_score, r.confidence}) EXPECT_TRUE(std::isfinite(v));
}

TEST(Analyze, RejectsTooFewDistinctPointsAndBadParameters) {
  PointSet ps;
  for (int i = 0; i < 20; ++i) ps.positions.emplace_back(i, i * i, 0);
  EXPECT_THROW(analyze(ps), InputError);  // 20 points < k + 1 = 26
  AnalysisParams bad;
  bad.wedges = 2;
  EXPECT_THROW(analyze(ps, bad), ParameterError);
}

}  // namespace
}  // namespace onering
