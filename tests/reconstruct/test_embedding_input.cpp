// What the spherical embedding refuses: several components, an open surface, handles; and what
// it takes: one closed genus-0 surface, also with sharp features.

#include "onering/reconstruct/embedding_input.hpp"

#include "onering/core/rng.hpp"

#include "embedding_cases.hpp"
#include "test_support.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace onering {
namespace {

EmbeddingInput check(const std::vector<Eigen::Vector3d>& pts) {
  PointSet ps;
  ps.positions = pts;
  const PointAnalysis a = test::oriented_analysis(ps);
  return check_embedding_input(neighbourhood_graph(a), pts, a);
}

TEST(EmbeddingInput, TakesAClosedGenusZeroSurface) {
  test::Ellipsoid e;
  e.radii = {1.0, 0.6, 0.4};
  const EmbeddingInput r = check(e.sample(5000, 2));
  EXPECT_EQ(r.problem, InputProblem::None) << r.reason;
  EXPECT_EQ(r.components, 1u);
  EXPECT_EQ(r.main_points, 5000u);
  EXPECT_EQ(r.handles, 0u);
  EXPECT_LT(r.longest_boundary_run, EmbeddingInputParams{}.min_boundary_run);
}

TEST(EmbeddingInput, TakesACubeWithItsEdgesAndCorners) {
  Rng rng(4);
  std::vector<Eigen::Vector3d> p;
  for (std::size_t i = 0; i < 6000; ++i) {
    const auto face = static_cast<int>(rng.next() % 6);
    Eigen::Vector3d q;
    q[face / 2] = face % 2;
    q[(face / 2 + 1) % 3] = rng.uniform();
    q[(face / 2 + 2) % 3] = rng.uniform();
    p.push_back(q);
  }
  const EmbeddingInput r = check(p);
  EXPECT_EQ(r.problem, InputProblem::None) << r.reason;
}

TEST(EmbeddingInput, RefusesSeveralComponents) {
  std::vector<Eigen::Vector3d> p = test::sphere_points(2500, 1.0, 5);
  for (const Eigen::Vector3d& q : test::sphere_points(2500, 1.0, 6)) p.push_back(q + Eigen::Vector3d(4, 0, 0));
  const EmbeddingInput r = check(p);
  EXPECT_EQ(r.problem, InputProblem::SeveralComponents);
  EXPECT_EQ(r.sizeable_components, 2u);
  EXPECT_NE(r.reason.find("onering repair"), std::string::npos) << r.reason;
}

TEST(EmbeddingInput, RefusesAnOpenSurface) {
  // A sphere without its cap above z = 0.5.
  std::vector<Eigen::Vector3d> p;
  for (const Eigen::Vector3d& q : test::sphere_points(6000, 1.0, 7))
    if (q.z() < 0.5) p.push_back(q);
  const EmbeddingInput r = check(p);
  EXPECT_EQ(r.problem, InputProblem::Open) << r.reason;
  EXPECT_GE(r.longest_boundary_run, EmbeddingInputParams{}.min_boundary_run);
  EXPECT_NE(r.reason.find("open"), std::string::npos);
  EXPECT_NE(r.reason.find("onering repair"), std::string::npos);
}

TEST(EmbeddingInput, RefusesATorus) {
  const EmbeddingInput r = check(test::torus_points(8000, 1.0, 0.4, 8));
  EXPECT_EQ(r.problem, InputProblem::Handles) << r.reason;
  EXPECT_EQ(r.handles, 1u);
  EXPECT_NE(r.reason.find("genus"), std::string::npos);
  EXPECT_NE(r.reason.find("onering repair"), std::string::npos);
}

// The graph plus one undirected edge i ~ j.
NeighbourhoodGraph with_edge(const NeighbourhoodGraph& g, std::uint32_t i, std::uint32_t j) {
  NeighbourhoodGraph out;
  for (std::uint32_t v = 0; v < g.size(); ++v) {
    std::vector<std::uint32_t> nb(g.neighbours(v).begin(), g.neighbours(v).end());
    if (v == i) nb.push_back(j);
    if (v == j) nb.push_back(i);
    std::sort(nb.begin(), nb.end());
    for (const std::uint32_t w : nb) out.targets.push_back(w), out.mutual.push_back(0);
    out.offsets.push_back(static_cast<std::uint32_t>(out.targets.size()));
  }
  return out;
}

// An edge that skips a level band (here one about 2.2 bands long, along the distance's gradient)
// makes three or four bands meet in a cycle with nothing beside it: no handle. At 1M points on a
// sphere such cycles showed up on their own, with thousands of points in their turning bands.
TEST(EmbeddingInput, AnEdgeThatSkipsALevelBandIsNoHandle) {
  const std::vector<Eigen::Vector3d> pts = test::sphere_points(5000, 1.0, 11);
  PointSet ps;
  ps.positions = pts;
  const PointAnalysis a = test::oriented_analysis(ps);
  const NeighbourhoodGraph g = neighbourhood_graph(a);
  const EmbeddingInput plain = check_embedding_input(g, pts, a);
  ASSERT_EQ(plain.problem, InputProblem::None) << plain.reason;
  // Two points on the great circle from the start (the level sets' centre), 2.2 bands apart.
  const Eigen::Vector3d s = pts[plain.start];
  const Eigen::Vector3d t = s.unitOrthogonal();
  const double band = EmbeddingInputParams{}.level_width * mean_edge_length(g, pts);
  auto nearest = [&](double angle) {
    const Eigen::Vector3d q = std::cos(angle) * s + std::sin(angle) * t;
    std::uint32_t best = 0;
    for (std::uint32_t k = 1; k < pts.size(); ++k)
      if ((pts[k] - q).squaredNorm() < (pts[best] - q).squaredNorm()) best = k;
    return best;
  };
  const std::uint32_t i = nearest(1.0), j = nearest(1.0 + 2.2 * band);
  ASSERT_GT((pts[i] - pts[j]).norm(), 1.8 * band);
  const EmbeddingInput r = check_embedding_input(with_edge(g, i, j), pts, a);
  EXPECT_GT(r.level_cycles, plain.level_cycles) << "the edge closes no cycle of bands: the test is void";
  EXPECT_EQ(r.problem, InputProblem::None) << r.reason;
  EXPECT_EQ(r.handles, 0u);
}

TEST(EmbeddingInput, RingGapOfAHalfDiskRing) {
  // Point 0 with ring 1..5 on a half circle about it: the largest step, 5 -> 1, is pi.
  PointAnalysis a;
  a.resize(6);
  a.rings.offsets = {0, 5, 5, 5, 5, 5, 5};
  a.rings.indices = {1, 2, 3, 4, 5};
  std::vector<Eigen::Vector3d> p = {{0, 0, 0}};
  for (int k = 0; k < 5; ++k) p.emplace_back(std::cos(k * std::numbers::pi / 4), std::sin(k * std::numbers::pi / 4), 0);
  EXPECT_NEAR(ring_gap(p, a, 0), std::numbers::pi, 1e-12);
  EXPECT_NEAR(ring_gap(p, a, 1), 2 * std::numbers::pi, 0);  // no ring
}

}  // namespace
}  // namespace onering
