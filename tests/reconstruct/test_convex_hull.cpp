// The hull of points on the sphere (Qhull): every point a vertex, 2n - 4 faces wound outward, a
// closed manifold; co-spherical degeneracies triangulated; near-duplicates reported as missing.

#include "onering/reconstruct/convex_hull.hpp"

#include "onering/core/mesh.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

namespace onering {
namespace {

void expect_closed_outward(const std::vector<Eigen::Vector3d>& pts, const SphereHull& h) {
  TriangleSoup soup;
  soup.positions = pts;
  soup.faces = h.faces;
  const SoupTopology t = soup_topology(soup);
  EXPECT_EQ(t.boundary_edges, 0u);
  EXPECT_EQ(t.non_manifold_edges, 0u);
  EXPECT_EQ(t.inconsistent_edges, 0u);
  EXPECT_EQ(t.non_manifold_vertices, 0u);
  std::size_t inward = 0;
  for (const auto& f : h.faces) inward += pts[f[0]].dot(pts[f[1]].cross(pts[f[2]])) <= 0;
  EXPECT_EQ(inward, 0u);
}

TEST(ConvexHull, EverySpherePointIsAVertex) {
  const std::vector<Eigen::Vector3d> pts = test::sphere_points(2000, 1.0, 4);
  const SphereHull h = sphere_hull(pts);
  EXPECT_TRUE(h.missing.empty());
  EXPECT_EQ(h.faces.size(), 2 * pts.size() - 4);
  EXPECT_FALSE(h.joggled);
  expect_closed_outward(pts, h);
}

TEST(ConvexHull, CoSphericalPointsAreTriangulated) {
  // A cube's corners and the octahedron's: each face plane of the cube holds four points on one
  // circle, so Qhull's facets are squares until Qt splits them.
  std::vector<Eigen::Vector3d> pts;
  for (int x : {-1, 1})
    for (int y : {-1, 1})
      for (int z : {-1, 1}) pts.push_back(Eigen::Vector3d(x, y, z).normalized());
  for (int k = 0; k < 3; ++k)
    for (int s : {-1, 1}) pts.push_back(s * Eigen::Vector3d::Unit(k));
  const SphereHull h = sphere_hull(pts);
  EXPECT_TRUE(h.missing.empty());
  EXPECT_EQ(h.faces.size(), 2 * pts.size() - 4);
  expect_closed_outward(pts, h);
}

TEST(ConvexHull, NearDuplicatesAreReportedNotLost) {
  std::vector<Eigen::Vector3d> pts = test::sphere_points(500, 1.0, 5);
  // Ten points within 1e-14 of others: below Qhull's precision, they cannot all be vertices.
  for (std::size_t i = 0; i < 10; ++i)
    pts.push_back((pts[i] + Eigen::Vector3d(1e-14, -1e-14, 1e-14)).normalized());
  const SphereHull h = sphere_hull(pts);
  // The rest is a closed outward triangulation of the points that are vertices.
  expect_closed_outward(pts, h);
  std::vector<char> used(pts.size(), 0);
  for (const auto& f : h.faces)
    for (const std::uint32_t v : f) used[v] = 1;
  std::size_t vertices = 0;
  for (const char u : used) vertices += u;
  EXPECT_EQ(vertices + h.missing.size(), pts.size());
  EXPECT_EQ(h.faces.size(), 2 * vertices - 4);
  EXPECT_GE(h.missing.size(), 1u);
  for (const std::uint32_t m : h.missing) EXPECT_FALSE(used[m]);
}

}  // namespace
}  // namespace onering
