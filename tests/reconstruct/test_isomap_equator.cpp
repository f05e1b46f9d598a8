// The band ordered around a circle by Isomap: against the true angle of points on a noisy loop
// in 3-D, for classical MDS (small bands) and landmark MDS (large ones).

#include "onering/reconstruct/isomap_equator.hpp"

#include "onering/core/error.hpp"
#include "onering/core/rng.hpp"

#include "embedding_cases.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>

namespace onering {
namespace {

struct Loop {
  std::vector<Eigen::Vector3d> points, normals;
  std::vector<double> angle;  // the true angle of each point about the loop
};

// n points on a strip of the given width around a circle of radius 1 in a tilted plane, bent
// out of the plane by a wave (so that the loop is not planar), seeded; at random angles, or
// (even) at jittered even steps, so that a small sample has no gap.
Loop noisy_loop(std::size_t n, double width, std::uint64_t seed, bool even = false) {
  Loop l;
  Rng rng(seed);
  const Eigen::Matrix3d tilt = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 0).normalized()).toRotationMatrix();
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 2 * std::numbers::pi * (even ? (static_cast<double>(i) + 0.3 * rng.uniform()) / static_cast<double>(n) : rng.uniform());
    const double r = 1 + width * (rng.uniform() - 0.5);
    const Eigen::Vector3d p(r * std::cos(t), r * std::sin(t), 0.2 * std::sin(3 * t));
    l.points.push_back(tilt * p);
    l.normals.push_back(tilt * Eigen::Vector3d::UnitZ());
    l.angle.push_back(t);
  }
  return l;
}

// Walks the returned order: the true angle must advance by small steps, once around.
void expect_circle_order(const Loop& l, const Equator& eq, double max_step) {
  ASSERT_EQ(eq.order.size(), l.points.size());
  double total = 0, worst = 0;
  for (std::size_t k = 0; k < eq.order.size(); ++k) {
    const double a = l.angle[eq.order[k]], b = l.angle[eq.order[(k + 1) % eq.order.size()]];
    const double step = std::remainder(b - a, 2 * std::numbers::pi);
    total += step;
    worst = std::max(worst, std::abs(step));
  }
  EXPECT_NEAR(std::abs(total), 2 * std::numbers::pi, 1e-6) << "not once around";
  EXPECT_LT(worst, max_step);
  for (std::size_t k = 1; k < eq.angle.size(); ++k) EXPECT_LE(eq.angle[k - 1], eq.angle[k]);
}

TEST(IsomapEquator, SmallBandByClassicalMds) {
  const Loop l = noisy_loop(48, 0.05, 5, true);
  const NeighbourhoodGraph g = neighbourhood_graph(test::knn_analysis(l.points, l.normals, 4));
  const std::vector<std::uint8_t> band(l.points.size(), 1);
  const Equator eq = isomap_equator(g, l.points, band);
  EXPECT_EQ(eq.landmarks, 48u);
  EXPECT_GT(eq.lambda2 / eq.lambda1, 0.7);  // a round loop: two nearly equal eigenvalues
  expect_circle_order(l, eq, 0.6);
}

TEST(IsomapEquator, LargeBandByLandmarks) {
  const Loop l = noisy_loop(3000, 0.08, 6);
  const NeighbourhoodGraph g = neighbourhood_graph(test::knn_analysis(l.points, l.normals, 8));
  const std::vector<std::uint8_t> band(l.points.size(), 1);
  IsomapParams p;
  p.landmarks = 32;
  const Equator eq = isomap_equator(g, l.points, band, p);
  EXPECT_EQ(eq.landmarks, 32u);
  EXPECT_EQ(eq.band_components, 1u);
  EXPECT_GT(eq.lambda2 / eq.lambda1, 0.7);
  // Across the strip the order is noise; along it the angle never jumps back by much.
  expect_circle_order(l, eq, 0.2);
  EXPECT_LT(eq.largest_gap, 0.1);
}

TEST(IsomapEquator, OnlyTheBandIsOrdered) {
  Loop l = noisy_loop(400, 0.05, 7);
  const NeighbourhoodGraph g = neighbourhood_graph(test::knn_analysis(l.points, l.normals, 10));
  std::vector<std::uint8_t> band(l.points.size(), 0);
  std::size_t count = 0;
  for (std::size_t i = 0; i < band.size(); i += 2) band[i] = 1, ++count;
  const Equator eq = isomap_equator(g, l.points, band);
  ASSERT_EQ(eq.order.size(), count);
  for (const std::uint32_t i : eq.order) EXPECT_EQ(band[i], 1);
}

TEST(IsomapEquator, ABandInTwoPiecesIsRefused) {
  // Two loops far apart: no path joins them even through the band's neighbours.
  Loop a = noisy_loop(200, 0.05, 8), b = noisy_loop(200, 0.05, 9);
  for (Eigen::Vector3d& p : b.points) p += Eigen::Vector3d(10, 0, 0);
  a.points.insert(a.points.end(), b.points.begin(), b.points.end());
  a.normals.insert(a.normals.end(), b.normals.begin(), b.normals.end());
  const NeighbourhoodGraph g = neighbourhood_graph(test::knn_analysis(a.points, a.normals, 6));
  const std::vector<std::uint8_t> band(a.points.size(), 1);
  EXPECT_THROW(isomap_equator(g, a.points, band), InputError);
}

}  // namespace
}  // namespace onering
