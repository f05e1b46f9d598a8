// InsideSolid: the parts of a self-overlapping closed mesh that lie inside the solid it bounds.

#include "onering/evaluation/orientation_metrics.hpp"

#include "onering/evaluation/solids.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cstddef>

namespace onering::evaluation {
namespace {

// Two unit spheres whose centres are 1 apart, as one soup: each sphere's cap inside the other is
// a part of the surface inside the solid. A point of face f is inside exactly when it is within
// the other sphere.
void expect_caps_inside(const ReferenceSurface& s, std::size_t first_of_b) {
  const InsideSolid inside(s);
  std::size_t in = 0, out = 0;
  for (std::size_t f = 0; f < s.face_count(); ++f) {
    const auto& t = s.faces[f];
    const Eigen::Vector3d c = (s.positions[t[0]] + s.positions[t[1]] + s.positions[t[2]]) / 3;
    const Eigen::Vector3d other = f < first_of_b ? Eigen::Vector3d(1, 0, 0) : Eigen::Vector3d(0, 0, 0);
    const double d = (c - other).norm();
    if (d > 0.97 && d < 1.03) continue;  // faces across the other sphere's surface
    const bool want = d < 1;
    EXPECT_EQ(inside(c, f), want) << "face " << f << " at distance " << d << " from the other centre";
    (want ? in : out) += 1;
  }
  EXPECT_GT(in, 50u);
  EXPECT_GT(out, 1000u);
}

TEST(InsideSolid, TheCapsOfTwoOverlappingSpheresAreInsideTheRestIsNot) {
  const TriangleSoup a = sphere_mesh({0, 0, 0}, 1.0, 3), b = sphere_mesh({1, 0, 0}, 1.0, 3);
  const ReferenceSurface s = make_reference_surface(merge_soups(a, b));
  ASSERT_GT(signed_volume(s), 0);
  expect_caps_inside(s, a.face_count());
}

TEST(InsideSolid, FacesThatWindInwardAreAllowed) {
  TriangleSoup m = merge_soups(sphere_mesh({0, 0, 0}, 1.0, 3), sphere_mesh({1, 0, 0}, 1.0, 3));
  for (auto& f : m.faces) std::swap(f[1], f[2]);
  const std::size_t first_of_b = sphere_mesh({0, 0, 0}, 1.0, 3).face_count();
  const ReferenceSurface s = make_reference_surface(m);
  ASSERT_LT(signed_volume(s), 0);
  expect_caps_inside(s, first_of_b);
}

TEST(InsideSolid, NothingOfOneClosedSphereIsInside) {
  const ReferenceSurface s = make_reference_surface(sphere_mesh({0, 0, 0}, 1.0, 3));
  const InsideSolid inside(s);
  for (std::size_t f = 0; f < s.face_count(); ++f) {
    const auto& t = s.faces[f];
    EXPECT_FALSE(inside((s.positions[t[0]] + s.positions[t[1]] + s.positions[t[2]]) / 3, f)) << "face " << f;
  }
}

}  // namespace
}  // namespace onering::evaluation
