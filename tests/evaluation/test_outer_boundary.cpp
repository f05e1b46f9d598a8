// outer_boundary: the part of a closed truth mesh that bounds its solid, for the benches that
// score against outward truth.

#include "onering/evaluation/outer_boundary.hpp"

#include "onering/evaluation/solids.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cstddef>
#include <utility>

namespace onering::evaluation {
namespace {

Eigen::Vector3d centroid(const ReferenceSurface& s, std::size_t f) {
  const auto& t = s.faces[f];
  return (s.positions[t[0]] + s.positions[t[1]] + s.positions[t[2]]) / 3;
}

TEST(OuterBoundary, OneClosedSphereKeepsEveryFace) {
  const ReferenceSurface s = make_reference_surface(sphere_mesh({0, 0, 0}, 1.0, 3));
  const OuterBoundary b = outer_boundary(s);
  EXPECT_EQ(b.interior_faces, 0u);
  EXPECT_EQ(b.intersecting_faces, 0u);
  EXPECT_EQ(b.surface.face_count(), s.face_count());
}

// Two unit spheres whose centres are 1 apart, as one mesh (the cow's tail through its rump): each
// sphere's cap inside the other is dropped. The caps are cut by the plane x = 0.5, height 0.5,
// area pi each, a quarter of the two spheres' 8 pi.
void expect_caps_dropped(bool wound_inward) {
  const TriangleSoup a = sphere_mesh({0, 0, 0}, 1.0, 4), b = sphere_mesh({1, 0, 0}, 1.0, 4);
  TriangleSoup both = merge_soups(a, b);
  if (wound_inward)
    for (auto& f : both.faces) std::swap(f[1], f[2]);
  const ReferenceSurface s = make_reference_surface(both);
  const OuterBoundary out = outer_boundary(s);
  EXPECT_GT(out.intersecting_faces, 0u);
  EXPECT_NEAR(out.interior_area_share, 0.25, 0.01);
  std::vector<char> kept(s.face_count(), 0);
  for (const std::uint32_t f : out.kept_faces) kept[f] = 1;
  std::size_t checked = 0;
  for (std::size_t f = 0; f < s.face_count(); ++f) {
    const Eigen::Vector3d other = f < a.face_count() ? Eigen::Vector3d(1, 0, 0) : Eigen::Vector3d(0, 0, 0);
    const double d = (centroid(s, f) - other).norm();
    if (d > 0.99 && d < 1.01) continue;  // across the other sphere
    EXPECT_EQ(kept[f] != 0, d > 1) << "face " << f << " at distance " << d << " from the other centre";
    ++checked;
  }
  EXPECT_GT(checked, s.face_count() * 9 / 10);
  ASSERT_EQ(out.kept_faces.size(), out.surface.face_count());
  for (std::size_t i = 0; i < out.kept_faces.size(); ++i)
    EXPECT_TRUE(out.surface.face_normals[i].isApprox(s.face_normals[out.kept_faces[i]])) << "kept face " << i;
}

TEST(OuterBoundary, TheCapsOfTwoOverlappingSpheresAreDropped) { expect_caps_dropped(false); }

TEST(OuterBoundary, FacesThatWindInwardAreHandledAlike) { expect_caps_dropped(true); }

// A sphere inside another crosses nothing: it is one region, dropped whole by its vote.
TEST(OuterBoundary, ASurfaceBuriedWithoutCrossingIsDroppedWhole) {
  const TriangleSoup outer = sphere_mesh({0, 0, 0}, 1.0, 3), buried = sphere_mesh({0.2, 0, 0}, 0.3, 3);
  const ReferenceSurface s = make_reference_surface(merge_soups(outer, buried));
  const OuterBoundary out = outer_boundary(s);
  EXPECT_EQ(out.intersecting_faces, 0u);
  EXPECT_EQ(out.interior_faces, buried.face_count());
  ASSERT_EQ(out.kept_faces.size(), outer.face_count());
  for (std::size_t i = 0; i < out.kept_faces.size(); ++i) EXPECT_EQ(out.kept_faces[i], i);
}

}  // namespace
}  // namespace onering::evaluation
