// One-ring filtering: noise removed on a sphere and on a bundled model, a plane kept on its plane,
// a clean sphere kept at its radius; the variants' switches do what they say.

#include "onering/analysis/analyze.hpp"
#include "onering/core/error.hpp"
#include "onering/evaluation/mesh_cases.hpp"
#include "onering/evaluation/surface_distance.hpp"
#include "onering/reconstruct/filtering.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <filesystem>
#include <functional>
#include <random>

namespace onering {
namespace {

double rms(const PointSet& p, const std::function<double(const Eigen::Vector3d&)>& distance) {
  double s = 0;
  for (const Eigen::Vector3d& x : p.positions) s += std::pow(distance(x), 2);
  return std::sqrt(s / static_cast<double>(p.size()));
}

PointSet filtered(const PointSet& p, const FilterParams& fp = {}, const AnalysisParams& ap = {}) {
  PointAnalysis a = analyze(p, ap);
  return filter_points(p, a, ap, fp);
}

// Isotropic Gaussian noise of sigma = fraction * diagonal per coordinate, seeded.
PointSet noisy(const PointSet& clean, double fraction, double diagonal, std::uint64_t seed) {
  PointSet p = clean;
  const std::vector<Eigen::Vector3d> z = evaluation::gaussian_vectors(p.size(), seed);
  for (std::size_t i = 0; i < p.size(); ++i) p.positions[i] += fraction * diagonal * z[i];
  return p;
}

TEST(Filtering, RemovesMostOfTheNoiseOnASphereWithoutShrinkingIt) {
  PointSet clean;
  clean.positions = test::sphere_points(20000, 1.0, 3);
  const PointSet in = noisy(clean, 0.005, 2 * std::sqrt(3.0), 4);  // 0.5% of the bounding-box diagonal
  auto to_sphere = [](const Eigen::Vector3d& x) { return std::abs(x.norm() - 1); };
  const PointSet out = filtered(in);
  const double reduction = 1 - rms(out, to_sphere) / rms(in, to_sphere);
  EXPECT_GE(reduction, 0.55);  // the acceptance; measured 73%
  double radius = 0;
  for (const Eigen::Vector3d& x : out.positions) radius += x.norm();
  EXPECT_LT(std::abs(radius / static_cast<double>(out.size()) - 1), 0.005);
  ASSERT_EQ(out.size(), in.size());
}

TEST(Filtering, RemovesMostOfTheNoiseOnABundledModel) {
  const ReferenceSurface m =
      evaluation::normalised_mesh(read_reference_surface(std::filesystem::path(ONERING_DATA_DIR) / "fandisk.off"));
  evaluation::MeshCaseParams cp;
  cp.n = 20000;
  cp.seed = 5;
  const PointSet clean = evaluation::make_mesh_case(m, evaluation::MeshVariant::Uniform, cp).points;
  const PointSet in = noisy(clean, 0.005, m.bounding_box_diagonal(), 6);
  TriangleSoup soup;
  soup.positions = m.positions;
  soup.faces = m.faces;
  const evaluation::TriangleDistance truth(soup);
  auto to_mesh = [&](const Eigen::Vector3d& x) { return truth.distance(x); };
  const double reduction = 1 - rms(filtered(in), to_mesh) / rms(in, to_mesh);
  EXPECT_GE(reduction, 0.55);  // measured 65.6%
}

TEST(Filtering, ANoiseFreePlaneStaysOnItsPlane) {
  // With the default (free) motion the ring means of coplanar points are coplanar. (Motion along
  // the normal is not used here: at the edge of an open plane the ring mean lies far off to one
  // side, and the rounding-level tilt of recomputed normals turns that offset into motion off the
  // plane; docs/reconstruction.md.)
  const Eigen::Vector3d n = Eigen::Vector3d(1, 2, 3).normalized(), c(0.3, -0.2, 0.5);
  PointSet in;
  in.positions = test::plane_points(5000, c, n, 1.0, 7);
  const PointSet out = filtered(in);
  double worst = 0;
  for (const Eigen::Vector3d& x : out.positions) worst = std::max(worst, std::abs((x - c).dot(n)));
  EXPECT_LT(worst, 1e-9 * 2 * std::sqrt(2.0));  // 1e-9 of the diagonal
}

TEST(Filtering, ACleanSphereShrinksByUnderHalfAPercent) {
  PointSet in;
  in.positions = test::sphere_points(20000, 1.0, 8);
  const PointSet out = filtered(in);
  double radius = 0;
  for (const Eigen::Vector3d& x : out.positions) radius += x.norm();
  EXPECT_LT(1 - radius / static_cast<double>(out.size()), 0.005);
  // and the paper's filter, without the compensation, shrinks it more: the compensation works
  FilterParams paper;
  paper.shrink_compensation = 0;
  const PointSet shrunk = filtered(in, paper);
  double r2 = 0;
  for (const Eigen::Vector3d& x : shrunk.positions) r2 += x.norm();
  EXPECT_LT(r2, radius);
}

TEST(Filtering, FixedFeaturesStayAndCopiesMoveTogether) {
  // A noisy cube analysed with the feature models: its edge and corner points do not move.
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> g(0, 0.002);
  PointSet in;
  for (int i = 0; i < 12000; ++i) {
    Eigen::Vector3d p(u(rng), u(rng), u(rng));
    const int axis = i % 3;
    p[axis] = (i / 3) % 2 ? 1.0 : 0.0;
    in.positions.push_back(p + Eigen::Vector3d(g(rng), g(rng), g(rng)));
  }
  in.positions.push_back(in.positions[5]);  // a copy
  AnalysisParams ap;
  ap.features = Features::All;
  PointAnalysis a = analyze(in, ap);
  std::vector<char> feature(in.size());
  for (std::size_t i = 0; i < in.size(); ++i)
    feature[i] = a.shape[i] == ShapeClass::Edge || a.shape[i] == ShapeClass::Corner || a.shape[i] == ShapeClass::Boundary;
  FilterParams fp;
  fp.reanalyse_every = 0;  // the first analysis decides which points are fixed
  FilterReport r;
  const PointSet out = filter_points(in, a, ap, fp, {}, &r);
  std::size_t fixed = 0;
  for (std::size_t i = 0; i < in.size(); ++i)
    if (feature[i] && a.is_distinct(i)) {
      EXPECT_EQ(out.positions[i], in.positions[i]) << i;
      ++fixed;
    }
  EXPECT_GT(fixed, 100u);
  EXPECT_EQ(out.positions.back(), out.positions[5]);
  EXPECT_EQ(r.mean_motion.size(), 20u);
}

TEST(Filtering, SameResultForAnyThreadCount) {
  PointSet clean;
  clean.positions = test::sphere_points(3000, 1.0, 10);
  const PointSet in = noisy(clean, 0.005, 2 * std::sqrt(3.0), 11);
  RunControl one, two;
  one.threads = 1;
  two.threads = 2;
  PointAnalysis a1 = analyze(in, {}, one), a2 = analyze(in, {}, two);
  EXPECT_EQ(filter_points(in, a1, {}, {}, one).positions, filter_points(in, a2, {}, {}, two).positions);
}

TEST(Filtering, RejectsParametersOutOfRange) {
  PointSet in;
  in.positions = test::sphere_points(200, 1.0, 12);
  PointAnalysis a = analyze(in);
  FilterParams fp;
  fp.weight = 0;
  EXPECT_THROW(filter_points(in, a, {}, fp), ParameterError);
  fp = {};
  fp.iterations = -1;
  EXPECT_THROW(filter_points(in, a, {}, fp), ParameterError);
}

}  // namespace
}  // namespace onering
