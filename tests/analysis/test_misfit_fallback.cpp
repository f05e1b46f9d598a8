// The misfit fallback (misfit_fallback.cpp; docs/decisions.md, "Misfits the retries leave"): at
// the boundary of a strongly curved surface the search can close the half ring by tilting its
// projection; where that happened and a well-posed jet explains Q far better, the jet's normal is
// taken. Nowhere else is anything changed.

#include "onering/analysis/analyze.hpp"
#include "onering/evaluation/synthetic.hpp"

#include "method/local_fit.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace onering {
namespace {

struct Sweep {
  double mean_with = 0, mean_without = 0, worst_with = 1, worst_without = 1;
  int same = 0, total = 0;
};

// Every pattern, 12 seeds, noise-free and at normal noise 0.1, as bench synthetic samples them.
Sweep sweep(synthetic::Shape shape, bool boundary) {
  AnalysisParams on;
  on.k = on.shape_k = 24;
  on.features = Features::All;
  AnalysisParams off = on;
  off.misfit_jet_ratio = 0;
  Sweep out;
  for (const double noise : {0.0, 0.1})
    for (const synthetic::Pattern pat : synthetic::kPatterns)
      for (std::uint64_t seed = 1; seed <= 12; ++seed) {
        const synthetic::Patch patch = synthetic::make_patch(
            synthetic::sample_params(shape, pat, 1.0, 0.0, noise, 24, seed * 104729 + 3, boundary));
        const PointResult a = analyze_neighbourhood(patch.d, patch.neighbours, on, seed);
        const PointResult b = analyze_neighbourhood(patch.d, patch.neighbours, off, seed);
        const double da = std::abs(a.normal.dot(patch.normal)), db = std::abs(b.normal.dot(patch.normal));
        out.mean_with += da;
        out.mean_without += db;
        out.worst_with = std::min(out.worst_with, da);
        out.worst_without = std::min(out.worst_without, db);
        out.same += a.normal == b.normal && a.shape == b.shape;
        ++out.total;
      }
  out.mean_with /= out.total;
  out.mean_without /= out.total;
  return out;
}

TEST(MisfitFallback, ATiltedHalfRingOnACurvedBoundaryTakesTheJetNormal) {
  const Sweep s = sweep(synthetic::Shape::Sphere, true);
  std::printf("sphere boundary: mean |dot| %.4f (without %.4f), worst %.3f (%.3f), %d of %d unchanged\n",
              s.mean_with, s.mean_without, s.worst_with, s.worst_without, s.same, s.total);
  EXPECT_LT(s.worst_without, 0.7);  // the tilt: 45-65 degrees off
  EXPECT_GT(s.worst_with, s.worst_without + 0.2);
  EXPECT_GT(s.mean_with, s.mean_without + 0.01);
  EXPECT_LT(s.same, s.total);
}

TEST(MisfitFallback, InteriorPointsAreLeftAsTheSearchFoundThem) {
  // Surrounded by Q at every normal, no interior point qualifies, whatever its score.
  for (const synthetic::Shape shape : synthetic::kShapes) {
    const Sweep s = sweep(shape, false);
    EXPECT_EQ(s.same, s.total) << synthetic::shape_name(shape);
  }
}

TEST(MisfitFallback, TwoContourSlicesMakeAnIllPosedJet) {
  // On two parallel slices the constant, linear and quadratic terms across the slices cannot be
  // told apart; a half disk of the same size is well posed.
  const AnalysisParams p;
  std::vector<Eigen::Vector3d> slices{Eigen::Vector3d::Zero()}, half_disk{Eigen::Vector3d::Zero()};
  for (int i = -6; i <= 6; ++i)
    for (int j = 0; j <= 1; ++j)
      if (i != 0 || j != 0) slices.emplace_back(0.1 * i, 0.3 * j, -0.2 * (0.01 * i * i + 0.09 * j * j));
  for (int i = -3; i <= 3; ++i)
    for (int j = 0; j <= 3; ++j)
      if (i != 0 || j != 0) half_disk.emplace_back(0.1 * i, 0.1 * j, -0.2 * (0.01 * i * i + 0.01 * j * j));
  const method::JetFit a = method::fit_jet(slices, p.noise_fit_weighted, true);
  const method::JetFit b = method::fit_jet(half_disk, p.noise_fit_weighted, true);
  ASSERT_TRUE(a.ok);
  ASSERT_TRUE(b.ok);
  std::printf("conditioning: two slices %.3g, half disk %.3g\n", a.conditioning, b.conditioning);
  EXPECT_LT(a.conditioning, 0.1 * p.misfit_jet_conditioning);
  EXPECT_GT(b.conditioning, p.misfit_jet_conditioning);
}

}  // namespace
}  // namespace onering
