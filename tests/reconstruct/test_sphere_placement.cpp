// The points on the sphere: unit vectors, the two disks on their two hemispheres, no fold-over
// on a clean sphere, the fold-over test itself, and the same placement on 1 and 2 threads.

#include "onering/reconstruct/sphere_placement.hpp"

#include "embedding_cases.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>

namespace onering {
namespace {

struct Placed {
  PointSet points;
  PointAnalysis analysis;
  NeighbourhoodGraph graph;
  Hemispheres disks;
  SpherePlacement placement;
};

Placed place(std::size_t n, const test::Ellipsoid& e, int threads) {
  Placed p;
  p.points.positions = e.sample(n, 21);
  p.analysis = test::oriented_analysis(p.points, threads);
  p.graph = neighbourhood_graph(p.analysis);
  p.disks = grow_disks(p.graph, p.points.positions, 0);
  const Equator eq = isomap_equator(p.graph, p.points.positions, p.disks.band);
  RunControl rc;
  rc.threads = threads;
  p.placement = place_on_sphere(p.graph, p.points.positions, p.analysis, p.disks, eq, {}, rc);
  return p;
}

TEST(SpherePlacement, UnitVectorsHemispheresAndNoFoldOnAnEllipsoid) {
  test::Ellipsoid e;
  e.radii = {1.0, 0.8, 0.6};
  const Placed p = place(5000, e, 0);
  const auto& x = p.placement.sphere;
  std::size_t north_up = 0, north = 0, south_down = 0, south = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    ASSERT_TRUE(std::isfinite(x[i].squaredNorm()));
    EXPECT_NEAR(x[i].norm(), 1.0, 1e-12);
    if (p.disks.band[i]) continue;
    if (p.disks.disk[i] == Disk::North) ++north, north_up += x[i].z() > 0;
    if (p.disks.disk[i] == Disk::South) ++south, south_down += x[i].z() < 0;
  }
  // The relaxation moves points near the equator across it, a few only.
  EXPECT_GT(static_cast<double>(north_up), 0.97 * static_cast<double>(north));
  EXPECT_GT(static_cast<double>(south_down), 0.97 * static_cast<double>(south));
  EXPECT_GT(p.placement.fan_triangles, 5 * x.size());
  EXPECT_LE(p.placement.foldovers, p.placement.fan_triangles / 1000);
  EXPECT_GT(p.placement.min_spacing, 1e-3);  // a convex shape does not crowd
}

TEST(SpherePlacement, TheFoldOverTestSeesAMirroredPlacement) {
  test::Ellipsoid e;
  const Placed p = place(3000, e, 0);
  std::vector<Eigen::Vector3d> mirrored = p.placement.sphere;
  for (Eigen::Vector3d& v : mirrored) v.x() = -v.x();
  std::size_t tested = 0;
  std::vector<std::uint8_t> folded;
  const std::size_t reversed =
      count_foldovers(mirrored, p.points.positions, p.analysis, SpherePlacementParams{}.max_fan_angle_deg, &folded, &tested);
  EXPECT_EQ(tested, p.placement.fan_triangles);
  EXPECT_GT(reversed, tested - tested / 100);
  EXPECT_GT(std::count(folded.begin(), folded.end(), 1), 2900);
}

TEST(SpherePlacement, SameOnOneAndTwoThreads) {
  test::Ellipsoid e;
  e.radii = {1.0, 0.7, 0.7};
  const Placed one = place(3000, e, 1), two = place(3000, e, 2);
  ASSERT_EQ(one.placement.sphere.size(), two.placement.sphere.size());
  for (std::size_t i = 0; i < one.placement.sphere.size(); ++i) EXPECT_EQ(one.placement.sphere[i], two.placement.sphere[i]) << i;
}

}  // namespace
}  // namespace onering
