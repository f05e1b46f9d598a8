// Disk growing (section 8.1): geodesic distances against brute force, the double sweep's
// diameter on shapes whose diameter is known, two connected disks and their band.

#include "onering/reconstruct/disk_growing.hpp"

#include "embedding_cases.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace onering {
namespace {

using test::with_rings;

// Connected components of the points with disk == d, through graph edges.
std::size_t disk_components(const NeighbourhoodGraph& g, const Hemispheres& h, Disk d) {
  std::vector<std::uint8_t> seen(g.size(), 0);
  std::size_t count = 0;
  for (std::size_t s = 0; s < g.size(); ++s) {
    if (h.disk[s] != d || seen[s]) continue;
    ++count;
    std::vector<std::uint32_t> stack{static_cast<std::uint32_t>(s)};
    seen[s] = 1;
    while (!stack.empty()) {
      const std::uint32_t v = stack.back();
      stack.pop_back();
      for (const std::uint32_t w : g.neighbours(v))
        if (h.disk[w] == d && !seen[w]) seen[w] = 1, stack.push_back(w);
    }
  }
  return count;
}

TEST(DiskGrowing, GraphDistancesMatchFloydWarshall) {
  const std::vector<Eigen::Vector3d> pts = test::random_cloud(60, 3);
  std::vector<Eigen::Vector3d> normals(pts.size(), Eigen::Vector3d::UnitZ());
  const NeighbourhoodGraph g = neighbourhood_graph(test::knn_analysis(pts, normals, 4));
  const std::size_t n = g.size();
  std::vector<double> d(n * n, std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < n; ++i) {
    d[i * n + i] = 0;
    for (const std::uint32_t j : g.neighbours(i)) d[i * n + j] = (pts[i] - pts[j]).norm();
  }
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) d[i * n + j] = std::min(d[i * n + j], d[i * n + k] + d[k * n + j]);
  std::vector<double> dist;
  const std::uint32_t sources[] = {7, 31};
  graph_distances(g, pts, sources, dist);
  for (std::size_t j = 0; j < n; ++j) {
    const double expected = std::min(d[7 * n + j], d[31 * n + j]);
    if (std::isinf(expected))
      EXPECT_TRUE(std::isinf(dist[j]));
    else
      EXPECT_NEAR(dist[j], expected, 1e-12) << j;
  }
}

TEST(DiskGrowing, PathSplitsInTheMiddleWithATwoPointBand) {
  // A path 0 - 1 - ... - 9 on a line: the diameter is its two ends.
  std::vector<std::vector<std::uint32_t>> rings(10);
  std::vector<Eigen::Vector3d> pts;
  for (std::uint32_t i = 0; i < 10; ++i) {
    pts.emplace_back(i, 0, 0);
    if (i > 0) rings[i].push_back(i - 1);
    if (i < 9) rings[i].push_back(i + 1);
  }
  const NeighbourhoodGraph g = neighbourhood_graph(with_rings(rings));
  const Hemispheres h = grow_disks(g, pts, 4);
  EXPECT_EQ(std::min(h.north_seed, h.south_seed), 0u);
  EXPECT_EQ(std::max(h.north_seed, h.south_seed), 9u);
  EXPECT_DOUBLE_EQ(h.diameter, 9.0);
  EXPECT_EQ(h.north, 5u);
  EXPECT_EQ(h.south, 5u);
  EXPECT_EQ(h.band_size, 2u);
  EXPECT_TRUE(h.band[4] && h.band[5]);
}

TEST(DiskGrowing, SphereSplitsIntoTwoConnectedHalvesAlongAGreatCircle) {
  const std::vector<Eigen::Vector3d> pts = test::sphere_points(3000, 1.0, 11);
  const NeighbourhoodGraph g = neighbourhood_graph(test::knn_analysis(pts, pts, 8));
  const Hemispheres h = grow_disks(g, pts, 0);
  // The seeds are nearly antipodal; the geodesic diameter of the unit sphere is pi.
  EXPECT_LT(pts[h.north_seed].dot(pts[h.south_seed]), -0.95);
  EXPECT_GT(h.diameter, 0.97 * std::numbers::pi);
  EXPECT_LT(h.diameter, 1.15 * std::numbers::pi);  // graph paths zig-zag a little
  EXPECT_NEAR(static_cast<double>(h.north) / 3000.0, 0.5, 0.05);
  EXPECT_EQ(h.north + h.south, 3000u);
  EXPECT_EQ(disk_components(g, h, Disk::North), 1u);
  EXPECT_EQ(disk_components(g, h, Disk::South), 1u);
  // The band lies along the plane half-way between the seeds, a strip a few spacings wide.
  const Eigen::Vector3d axis = (pts[h.north_seed] - pts[h.south_seed]).normalized();
  const double spacing = std::sqrt(4 * std::numbers::pi / 3000.0);
  std::size_t far = 0;
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (h.band[i]) far += std::abs(pts[i].dot(axis)) > 3 * spacing;
  EXPECT_GT(h.band_size, 100u);
  EXPECT_EQ(far, 0u);
}

TEST(DiskGrowing, PointsOutsideTheStartsComponentAreInNoDisk) {
  std::vector<std::vector<std::uint32_t>> rings = {{1}, {0, 2}, {1}, {4}, {3}};
  std::vector<Eigen::Vector3d> pts = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {5, 5, 5}, {6, 5, 5}};
  const NeighbourhoodGraph g = neighbourhood_graph(with_rings(rings));
  const Hemispheres h = grow_disks(g, pts, 1);
  EXPECT_EQ(h.disk[3], Disk::None);
  EXPECT_EQ(h.disk[4], Disk::None);
  EXPECT_EQ(h.band[3] + h.band[4], 0);
  EXPECT_EQ(h.north + h.south, 3u);
}

}  // namespace
}  // namespace onering
