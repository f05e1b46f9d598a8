// The one-ring triangle soup, on a sampled sphere and a bundled model.

#include "onering/analysis/analyze.hpp"
#include "onering/core/io/mesh_io.hpp"
#include "onering/evaluation/mesh_cases.hpp"
#include "onering/reconstruct/orientation.hpp"
#include "onering/reconstruct/triangle_soup.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <filesystem>

namespace onering {
namespace {

OneRingSoup soup_of(const PointSet& p, SoupReport& r, const SoupParams& sp = {}) {
  PointAnalysis a = analyze(p);
  apply_orientation(a, orient_normals(p, a));
  return one_ring_soup(p, a, sp, &r);
}

void expect_acceptance(const PointSet& p, const OneRingSoup& s, const SoupReport& r, const std::string& what) {
  SCOPED_TRACE(what);
  EXPECT_GE(r.points_in_faces, static_cast<std::size_t>(0.99 * static_cast<double>(p.size())));
  // no degenerate triangle: distinct indices, area above the threshold
  double lo = 1e300;
  for (const auto& f : s.soup.faces) {
    EXPECT_TRUE(f[0] != f[1] && f[1] != f[2] && f[0] != f[2]);
    const Eigen::Vector3d& a = s.soup.positions[f[0]];
    lo = std::min(lo, 0.5 * (s.soup.positions[f[1]] - a).cross(s.soup.positions[f[2]] - a).norm());
  }
  EXPECT_GT(lo, 0);
  // more than 99% of the faces agree with the oriented normals of all three vertices
  std::size_t agree = 0;
  for (const auto& f : s.soup.faces) {
    const Eigen::Vector3d& a = s.soup.positions[f[0]];
    const Eigen::Vector3d n = (s.soup.positions[f[1]] - a).cross(s.soup.positions[f[2]] - a);
    agree += n.dot(s.vertex_normals[f[0]]) > 0 && n.dot(s.vertex_normals[f[1]]) > 0 && n.dot(s.vertex_normals[f[2]]) > 0;
  }
  EXPECT_GT(static_cast<double>(agree), 0.99 * static_cast<double>(s.soup.faces.size()));
  EXPECT_EQ(s.soup.faces.size() - agree, r.faces_against_normals);
  // written and read back (OpenMesh reads the faces): the same face count
  test::TempDir dir;
  io::MeshWriteOptions o;
  o.vertex_normals = &s.vertex_normals;
  for (const char* name : {"s.ply", "s.off", "s.obj"}) {
    io::write_mesh(dir / name, s.soup, o);
    EXPECT_EQ(io::read_mesh(dir / name).face_count(), s.soup.faces.size()) << name;
  }
  // as an OpenMesh mesh, every face kept (vertices duplicated where the soup is non-manifold)
  SoupToMeshReport m;
  EXPECT_EQ(mesh_from_soup(s.soup, &m).n_faces(), s.soup.faces.size());
}

TEST(TriangleSoup, SphereAndBundledModelMeetTheAcceptance) {
  PointSet sphere;
  sphere.positions = test::sphere_points(20000, 1.0, 13);
  SoupReport r;
  OneRingSoup s = soup_of(sphere, r);
  expect_acceptance(sphere, s, r, "sphere");
  const ReferenceSurface m =
      evaluation::normalised_mesh(read_reference_surface(std::filesystem::path(ONERING_DATA_DIR) / "fandisk.off"));
  evaluation::MeshCaseParams cp;
  cp.n = 20000;
  const PointSet fandisk = evaluation::make_mesh_case(m, evaluation::MeshVariant::Uniform, cp).points;
  s = soup_of(fandisk, r);
  expect_acceptance(fandisk, s, r, "fandisk");
}

TEST(TriangleSoup, VerticesAreTheDistinctPointsInInputOrder) {
  PointSet p;
  p.positions = test::sphere_points(2000, 1.0, 14);
  p.positions.insert(p.positions.begin() + 100, p.positions[7]);  // a copy, early
  SoupReport r;
  const OneRingSoup s = soup_of(p, r);
  ASSERT_EQ(s.soup.positions.size(), p.size() - 1);
  ASSERT_EQ(s.vertex_of.size(), p.size());
  EXPECT_EQ(s.vertex_of[100], s.vertex_of[7]);
  for (std::size_t v = 0; v < s.point_of.size(); ++v) {
    EXPECT_EQ(s.soup.positions[v], p.positions[s.point_of[v]]);
    if (v > 0) {
      EXPECT_LT(s.point_of[v - 1], s.point_of[v]);
    }
  }
}

TEST(TriangleSoup, MinConfidenceLeavesPointsOut) {
  PointSet p;
  p.positions = test::sphere_points(3000, 1.0, 15);
  PointAnalysis a = analyze(p);
  apply_orientation(a, orient_normals(p, a));
  for (std::size_t i = 0; i < 300; ++i) a.confidence[i] = 0.01;
  SoupParams sp;
  sp.min_confidence = 0.05;
  SoupReport r;
  const OneRingSoup s = one_ring_soup(p, a, sp, &r);
  for (const auto& f : s.soup.faces)
    for (const std::uint32_t v : f) EXPECT_GE(s.point_of[v], 300u);
  EXPECT_GT(r.low_confidence, 0u);
}

}  // namespace
}  // namespace onering
