// Two-way surface distances: the BVH's closest points against brute force, and distances between
// surfaces whose answer is known in closed form.

#include "onering/evaluation/surface_distance.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <limits>
#include <random>

namespace onering::evaluation {
namespace {

// The square [0, s]^2 at height z as two triangles.
TriangleSoup square(double s, double z) {
  TriangleSoup t;
  t.positions = {{0, 0, z}, {s, 0, z}, {s, s, z}, {0, s, z}};
  t.faces = {{0, 1, 2}, {0, 2, 3}};
  return t;
}

TEST(SurfaceDistance, ClosestPointsMatchBruteForce) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  TriangleSoup soup;
  for (int f = 0; f < 300; ++f) {
    const auto base = static_cast<std::uint32_t>(soup.positions.size());
    const Eigen::Vector3d c(u(rng), u(rng), u(rng));
    for (int k = 0; k < 3; ++k) soup.positions.push_back(c + 0.2 * Eigen::Vector3d(u(rng), u(rng), u(rng)));
    soup.faces.push_back({base, base + 1, base + 2});
  }
  soup.positions.push_back({0, 0, 0});  // and a degenerate one: a segment
  soup.positions.push_back({0.1, 0, 0});
  soup.faces.push_back({static_cast<std::uint32_t>(soup.positions.size() - 2),
                        static_cast<std::uint32_t>(soup.positions.size() - 1),
                        static_cast<std::uint32_t>(soup.positions.size() - 1)});
  const TriangleDistance bvh(soup);
  for (int q = 0; q < 200; ++q) {
    const Eigen::Vector3d p(1.5 * u(rng), 1.5 * u(rng), 1.5 * u(rng));
    // brute force over dense barycentric samples of every triangle: an upper bound that the exact
    // distance may undercut by at most the sampling step, never exceed
    double brute = std::numeric_limits<double>::infinity();
    for (const auto& f : soup.faces)
      for (int i = 0; i <= 40; ++i)
        for (int j = 0; i + j <= 40; ++j) {
          const Eigen::Vector3d x = soup.positions[f[0]] + (i / 40.0) * (soup.positions[f[1]] - soup.positions[f[0]]) +
                                    (j / 40.0) * (soup.positions[f[2]] - soup.positions[f[0]]);
          brute = std::min(brute, (x - p).norm());
        }
    const double d = bvh.distance(p);
    EXPECT_LE(d, brute + 1e-12);
    EXPECT_GE(d, brute - 0.02);  // sampling step of the largest triangle (0.4 / 40 per side)
  }
}

TEST(SurfaceDistance, ParallelSquaresAreTheirGapApartBothWays) {
  const TwoWayDistance d = two_way_distance(square(1, 0.25), square(1, 0), 20000, 3);
  EXPECT_NEAR(d.to_truth.mean, 0.25, 1e-12);
  EXPECT_NEAR(d.to_truth.max, 0.25, 1e-12);
  EXPECT_NEAR(d.from_truth.mean, 0.25, 1e-12);
  EXPECT_EQ(d.to_truth.samples, 20000u);
}

TEST(SurfaceDistance, AHalfCoveringSurfaceIsCloseOneWayAndFarTheOther) {
  // output covers [0,1]^2, truth [0,2]^2 in the same plane: output -> truth is 0; truth -> output
  // is the distance to the square for the three quarters outside it: mean over [0,2]^2 of the
  // distance to [0,1]^2, computed by numeric integration here.
  const TwoWayDistance d = two_way_distance(square(1, 0), square(2, 0), 200000, 9);
  EXPECT_LT(d.to_truth.max, 1e-12);
  double sum = 0;
  const int m = 400;
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) {
      const double x = 2 * (i + 0.5) / m, y = 2 * (j + 0.5) / m;
      sum += std::hypot(std::max(0.0, x - 1), std::max(0.0, y - 1));
    }
  EXPECT_NEAR(d.from_truth.mean, sum / (m * m), 3e-3);
  EXPECT_NEAR(d.from_truth.max, std::sqrt(2.0), 0.01);
}

}  // namespace
}  // namespace onering::evaluation
