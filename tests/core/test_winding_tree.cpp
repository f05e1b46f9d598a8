#include "onering/core/winding_number.hpp"
#include "onering/core/winding_tree.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace onering {
namespace {

// A latitude-longitude sphere of radius r about c, oriented outward (or inward), appended.
void add_sphere(std::vector<Eigen::Vector3d>& v, std::vector<WindingTree::Triangle>& t, const Eigen::Vector3d& c,
                double r, bool inward, int rows = 40, int cols = 80) {
  const auto base = static_cast<std::uint32_t>(v.size());
  for (int i = 0; i <= rows; ++i)
    for (int j = 0; j < cols; ++j) {
      const double th = std::numbers::pi * i / rows, ph = 2 * std::numbers::pi * j / cols;
      v.push_back(c + r * Eigen::Vector3d(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)));
    }
  auto id = [&](int i, int j) { return base + static_cast<std::uint32_t>(i * cols + (j % cols)); };
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) {
      // Seen from outside, (i, j), (i+1, j), (i+1, j+1) winds counter-clockwise.
      WindingTree::Triangle a{id(i, j), id(i + 1, j), id(i + 1, j + 1)}, b{id(i, j), id(i + 1, j + 1), id(i, j + 1)};
      if (inward) {
        std::swap(a[1], a[2]);
        std::swap(b[1], b[2]);
      }
      if (i + 1 < rows) t.push_back(a);  // the poles' degenerate triangles left out
      if (i > 0) t.push_back(b);
    }
}

double exact(const std::vector<Eigen::Vector3d>& v, const std::vector<WindingTree::Triangle>& t,
             const Eigen::Vector3d& q) {
  double w = 0;
  for (const auto& x : t) w += triangle_winding(q, v[x[0]], v[x[1]], v[x[2]]);
  return w;
}

TEST(WindingTree, AgreesWithTheExactSumAwayFromTheSurface) {
  std::vector<Eigen::Vector3d> v;
  std::vector<WindingTree::Triangle> t;
  add_sphere(v, t, Eigen::Vector3d::Zero(), 1.0, false);
  add_sphere(v, t, Eigen::Vector3d(2.5, 0, 0), 0.7, false);
  add_sphere(v, t, Eigen::Vector3d(2.5, 0, 0), 0.4, true);  // a cavity in the second ball
  const WindingTree tree(v, t);
  EXPECT_EQ(tree.size(), t.size());
  // Runs of 6 triangles kept together, as the orientation keeps each point's fan.
  std::vector<std::uint32_t> groups;
  for (std::uint32_t k = 0; k < t.size(); k += 6) groups.push_back(k);
  groups.push_back(static_cast<std::uint32_t>(t.size()));
  const WindingTree grouped(v, t, groups);
  EXPECT_EQ(grouped.size(), t.size());
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.5, 4.0);
  int tested = 0, inside = 0;
  double worst = 0;
  for (int k = 0; k < 800; ++k) {
    const Eigen::Vector3d q(u(rng), u(rng) * 0.6, u(rng) * 0.6);
    // Only points more than a few triangles off every sphere (edges about 0.08 long).
    const double d1 = std::abs(q.norm() - 1.0), d2 = std::abs((q - Eigen::Vector3d(2.5, 0, 0)).norm() - 0.7),
                 d3 = std::abs((q - Eigen::Vector3d(2.5, 0, 0)).norm() - 0.4);
    if (std::min({d1, d2, d3}) < 0.1) continue;
    const double e = exact(v, t, q), f = tree.at(q);
    const bool in = q.norm() < 1.0 ||
                    ((q - Eigen::Vector3d(2.5, 0, 0)).norm() < 0.7 && (q - Eigen::Vector3d(2.5, 0, 0)).norm() > 0.4);
    EXPECT_NEAR(e, in ? 1.0 : 0.0, 0.01) << q.transpose();
    worst = std::max({worst, std::abs(e - f), std::abs(e - grouped.at(q))});
    ++tested;
    inside += in;
  }
  EXPECT_GT(tested, 400);
  EXPECT_GT(inside, 20);
  EXPECT_LT(worst, 0.06);  // 0.047 measured, 0.050 grouped
}

TEST(WindingTree, AHigherAccuracySumsMoreExactly) {
  std::vector<Eigen::Vector3d> v;
  std::vector<WindingTree::Triangle> t;
  add_sphere(v, t, Eigen::Vector3d::Zero(), 1.0, false);
  const WindingTree rough(v, t, {}, 1.2), fine(v, t, {}, 6.0);
  double err_rough = 0, err_fine = 0;
  for (int k = 0; k < 50; ++k) {
    const Eigen::Vector3d q(-0.85 + 0.034 * k, 0.3, 0.1);
    err_rough = std::max(err_rough, std::abs(rough.at(q) - exact(v, t, q)));
    err_fine = std::max(err_fine, std::abs(fine.at(q) - exact(v, t, q)));
  }
  EXPECT_LT(err_fine, err_rough);
  EXPECT_LT(err_fine, 0.01);
}

TEST(WindingTree, AnEmptySoupWindsZero) {
  std::vector<Eigen::Vector3d> v{Eigen::Vector3d::Zero()};
  const WindingTree tree(v, {});
  EXPECT_EQ(tree.at(Eigen::Vector3d(1, 2, 3)), 0.0);
}

}  // namespace
}  // namespace onering
