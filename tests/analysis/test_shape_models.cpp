// Section 5: the smooth shape models on analytic surfaces.

#include "onering/analysis/shape_models.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <random>

namespace onering {
namespace {

constexpr double kPi = std::numbers::pi;

// 24 neighbours of d = 0 on a 5x5 grid of spacing h, lifted by z = f(x, y).
Neighbourhood lifted(const std::function<double(double, double)>& f, double h = 0.25,
                     const AnalysisParams& p = {}) {
  std::vector<Eigen::Vector3d> q;
  for (int i = -2; i <= 2; ++i)
    for (int j = -2; j <= 2; ++j)
      if (i != 0 || j != 0) q.emplace_back(i * h, j * h, f(i * h, j * h));
  Neighbourhood nb;
  nb.assign(Eigen::Vector3d::Zero(), q, p);
  return nb;
}

TEST(FallOffWeights, AreOneUpToTheMeanDistanceAndFallToPointOneAtTheFarthest) {
  const Neighbourhood nb = lifted([](double, double) { return 0.0; });
  double mean = 0, mx = 0;
  for (double d : nb.distance) {
    mean += d / static_cast<double>(nb.size());
    mx = std::max(mx, d);
  }
  for (std::size_t j = 0; j < nb.size(); ++j) {
    const double expect = std::min(1.0, 1.1 - (nb.distance[j] - mean) / (mx - mean));  // eq. 7 with min
    EXPECT_NEAR(nb.weight[j], expect, 1e-12);
    EXPECT_GE(nb.weight[j], 0.1 - 1e-12);
    EXPECT_LE(nb.weight[j], 1.0);
  }
  EXPECT_NEAR(nb.weight[nb.size() - 1], 0.1, 1e-12);  // a corner of the grid is the farthest
}

TEST(ShapeModels, ClassifyExactAnalyticPatches) {
  // curvatures strong enough that alpha exceeds pi/8 (no penalty): a = 2 over a half-width of 0.5
  const AnalysisParams p;
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const ShapeFit flat = fit_shape_models(lifted([](double, double) { return 0.0; }), up, p);
  EXPECT_EQ(flat.best, SmoothModel::Flat);
  EXPECT_LT(flat.best_score(), 1e-12);
  const ShapeFit ridge = fit_shape_models(lifted([](double x, double) { return -2 * x * x; }), up, p);
  EXPECT_EQ(ridge.best, SmoothModel::Ridge);
  EXPECT_LT(ridge.best_score(), 1e-9);
  EXPECT_NEAR(std::abs(ridge.ridge_direction.y()), 1.0, 1e-9);  // flush along y
  const ShapeFit bowl = fit_shape_models(lifted([](double x, double y) { return -2 * (x * x + y * y); }), up, p);
  EXPECT_EQ(bowl.best, SmoothModel::Bowl);
  EXPECT_LT(bowl.best_score(), 1e-9);
  const ShapeFit saddle = fit_shape_models(lifted([](double x, double y) { return 2 * (x * x - y * y); }), up, p);
  EXPECT_EQ(saddle.best, SmoothModel::Saddle);
  EXPECT_LT(saddle.best_score(), 1e-9);
}

TEST(ShapeModels, BowlAlphaIsTheChordAngleToTheFarthestNeighbourAndSideFollowsTheCurving) {
  const AnalysisParams p;
  const double a = 2.0;
  const Neighbourhood nb = lifted([a](double x, double y) { return -a * (x * x + y * y); });
  const ShapeFit down = fit_shape_models(nb, Eigen::Vector3d::UnitZ(), p);
  EXPECT_NEAR(down.of(SmoothModel::Bowl).alpha, std::atan(a * nb.max_distance), 1e-9);
  EXPECT_EQ(down.of(SmoothModel::Bowl).side, 1);  // curves away below: n points to the convex side
  const ShapeFit flipped = fit_shape_models(nb, -Eigen::Vector3d::UnitZ(), p);
  EXPECT_EQ(flipped.best, SmoothModel::Bowl);
  EXPECT_EQ(flipped.of(SmoothModel::Bowl).side, -1);
  EXPECT_NEAR(flipped.best_score(), down.best_score(), 1e-12);
}

TEST(ShapeModels, BowlPenaltyFallsLinearlyFromPiOver16ToPiOver8) {
  const AnalysisParams p;
  // exact paraboloids: the residual is 0, so the score is the penalty alone
  for (double a : {0.2, 0.4, 0.5, 0.6, 0.7, 0.8, 1.2}) {
    const Neighbourhood nb = lifted([a](double x, double y) { return -a * (x * x + y * y); });
    const ShapeFit f = fit_shape_models(nb, Eigen::Vector3d::UnitZ(), p);
    const double alpha = std::atan(a * nb.max_distance);  // x = max |q - d| (section 5)
    const double alpha_deg = alpha * 180 / kPi;
    const double expect = 0.1 * std::clamp((kPi / 8 - alpha) / (kPi / 8 - kPi / 16), 0.0, 1.0);
    EXPECT_NEAR(f.of(SmoothModel::Bowl).score, expect, 1e-9) << alpha_deg << " degrees";
  }
}

TEST(ShapeModels, FlatScoreIsTheRelativeRmsResidualAndGrowsLinearlyWithNoise) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<double> noise(24);
  for (double& e : noise) e = u(rng);
  auto score = [&](double amplitude) {
    int j = 0;
    const Neighbourhood nb = lifted([&](double, double) { return amplitude * noise[static_cast<std::size_t>(j++)]; });
    return fit_shape_models(nb, Eigen::Vector3d::UnitZ(), AnalysisParams{}).of(SmoothModel::Flat).score;
  };
  const double s1 = score(0.01), s2 = score(0.02);
  EXPECT_GT(s1, 0.0);
  EXPECT_NEAR(s2 / s1, 2.0, 1e-2);  // the fall-off weights move a little with the noise
}

TEST(ShapeModels, NoisyNeighbourhoodIsNotASaddle) {
  // heights alternating sign with angle at every point: the bins hold points above and below
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> u(-1, 1);
  const Neighbourhood nb = lifted([&](double, double) { return 0.3 * u(rng); });
  const ShapeFit f = fit_shape_models(nb, Eigen::Vector3d::UnitZ(), AnalysisParams{});
  EXPECT_NE(f.best, SmoothModel::Saddle);
  AnalysisParams no_bins;
  no_bins.saddle_bin_penalty = 0;
  EXPECT_GT(f.of(SmoothModel::Saddle).score, fit_shape_models(nb, Eigen::Vector3d::UnitZ(), no_bins).of(SmoothModel::Saddle).score);
}

TEST(ShapeModels, NoisySaddleKeepsItsLabelWhereTheBinsAllowForTheNoise) {
  // A saddle with normal noise: points scatter across the plane, so under the printed bin test
  // (heights beyond eq. 8's band) the up and down directions hold points of both signs. The
  // noise band (docs/decisions.md, "Saddle bins under noise") counts only heights beyond three
  // RMS residuals of the saddle fit, which the curvature reaches and the noise does not.
  std::mt19937_64 rng(10);
  std::normal_distribution<double> noise(0, 1);
  const Neighbourhood nb = lifted([&](double x, double y) { return 1.0 * (x * x - y * y) + 0.08 * noise(rng); });
  const AnalysisParams p;
  AnalysisParams printed;
  printed.saddle_bin_noise_band = 0;
  AnalysisParams no_bins;
  no_bins.saddle_bin_penalty = 0;
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const ShapeFit f = fit_shape_models(nb, up, p), g = fit_shape_models(nb, up, printed);
  EXPECT_EQ(f.best, SmoothModel::Saddle);
  EXPECT_DOUBLE_EQ(f.of(SmoothModel::Saddle).score, fit_shape_models(nb, up, no_bins).of(SmoothModel::Saddle).score);
  EXPECT_GT(g.of(SmoothModel::Saddle).score, f.of(SmoothModel::Saddle).score + 0.15);  // bad bins under the printed test
  EXPECT_NE(g.best, SmoothModel::Saddle);
}

TEST(ShapeModels, PrintedTwoBowlSaddleLeavesAResidualOnAnExactSaddle) {
  // Why the principal saddle is the default (docs/decisions.md): each group's height varies
  // with angle (h ~ r^2 cos 2 phi), which one radial bowl cannot follow.
  AnalysisParams printed;
  printed.saddle_model = SaddleModel::TwoBowls;
  const Neighbourhood nb = lifted([](double x, double y) { return 2 * (x * x - y * y); });
  EXPECT_GT(fit_shape_models(nb, Eigen::Vector3d::UnitZ(), printed).of(SmoothModel::Saddle).score, 0.05);
  EXPECT_LT(fit_shape_models(nb, Eigen::Vector3d::UnitZ(), AnalysisParams{}).of(SmoothModel::Saddle).score, 1e-9);
}

TEST(ShapeModels, FeatureSizeOfAFlatPointIsTheAlphaOfTheBestCurvedModel) {
  const Neighbourhood nb = lifted([](double x, double y) { return -0.1 * (x * x + y * y); });
  const ShapeFit f = fit_shape_models(nb, Eigen::Vector3d::UnitZ(), AnalysisParams{});
  ASSERT_EQ(f.best, SmoothModel::Flat);  // gentle: alpha < pi/16
  EXPECT_NEAR(f.feature_size(), f.of(SmoothModel::Bowl).alpha, 1e-12);
  EXPECT_GT(f.feature_size(), 0.0);
}

}  // namespace
}  // namespace onering
