// The project's mesh type (core/mesh.hpp) and the mesh writers (core/io/mesh_io.hpp): soup
// topology counted against hand-made cases, soup -> OpenMesh conversion, and every format written
// and read back with its precision.

#include "onering/core/error.hpp"
#include "onering/core/io/mesh_io.hpp"
#include "onering/core/mesh.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cstring>
#include <fstream>
#include <string>

namespace onering {
namespace {

// A regular tetrahedron, faces counter-clockwise seen from outside.
TriangleSoup tetrahedron() {
  TriangleSoup s;
  s.positions = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  s.faces = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
  return s;
}

TEST(Mesh, ClosedSoupHasNoBoundaryOrNonManifoldElements) {
  const SoupTopology t = soup_topology(tetrahedron());
  EXPECT_EQ(t.boundary_edges, 0u);
  EXPECT_EQ(t.non_manifold_edges, 0u);
  EXPECT_EQ(t.inconsistent_edges, 0u);
  EXPECT_EQ(t.non_manifold_vertices, 0u);
  EXPECT_EQ(t.unreferenced_vertices, 0u);
}

TEST(Mesh, CountsBoundaryNonManifoldAndFlippedEdges) {
  TriangleSoup s = tetrahedron();
  s.faces.pop_back();  // open: the three edges of the removed face become boundary edges
  EXPECT_EQ(soup_topology(s).boundary_edges, 3u);
  s = tetrahedron();
  std::swap(s.faces[3][1], s.faces[3][2]);  // one face turned over: its three edges are traversed twice the same way
  EXPECT_EQ(soup_topology(s).inconsistent_edges, 3u);
  s = tetrahedron();
  s.positions.emplace_back(0, 0, 5);
  s.faces.push_back({0, 1, 4});  // a fin on edge 0-1: three faces there
  const SoupTopology t = soup_topology(s);
  EXPECT_EQ(t.non_manifold_edges, 1u);
  EXPECT_EQ(t.boundary_edges, 2u);
  // two tetrahedra sharing only vertex 0: a non-manifold vertex (two fans)
  TriangleSoup two = tetrahedron();
  for (int i = 1; i < 4; ++i) two.positions.push_back(-two.positions[static_cast<std::size_t>(i)]);
  for (const auto& f : tetrahedron().faces) {
    std::array<std::uint32_t, 3> g{};
    for (std::size_t k = 0; k < 3; ++k) g[k] = f[k] == 0 ? 0 : f[k] + 3;
    two.faces.push_back({g[0], g[2], g[1]});
  }
  EXPECT_EQ(soup_topology(two).non_manifold_vertices, 1u);
  EXPECT_EQ(soup_topology(two).non_manifold_edges, 0u);
  two.positions.emplace_back(9, 9, 9);
  EXPECT_EQ(soup_topology(two).unreferenced_vertices, 1u);
}

TEST(Mesh, SoupToMeshKeepsVerticesInOrderAndDuplicatesAtComplexEdges) {
  TriangleSoup s = tetrahedron();
  SoupToMeshReport r;
  Mesh m = mesh_from_soup(s, &r);
  EXPECT_EQ(m.n_vertices(), 4u);
  EXPECT_EQ(m.n_faces(), 4u);
  EXPECT_EQ(r.vertices_duplicated, 0u);
  for (int i = 0; i < 4; ++i) {
    const Mesh::Point& p = m.point(m.vertex_handle(i));
    EXPECT_EQ(Eigen::Vector3d(p[0], p[1], p[2]), s.positions[static_cast<std::size_t>(i)]);
  }
  // closed and consistently oriented: V - E + F = 2 and no boundary
  EXPECT_EQ(static_cast<int>(m.n_vertices()) - static_cast<int>(m.n_edges()) + static_cast<int>(m.n_faces()), 2);
  for (const auto e : m.edges()) EXPECT_FALSE(m.is_boundary(e));
  // A fin: the third face at an edge gets copies of its vertices instead of being lost.
  s.positions.emplace_back(0, 0, 5);
  s.faces.push_back({0, 1, 4});
  m = mesh_from_soup(s, &r);
  EXPECT_EQ(m.n_faces(), 5u);
  EXPECT_EQ(r.faces_added, 5u);
  EXPECT_EQ(r.vertices_duplicated, 3u);
  EXPECT_EQ(m.n_vertices(), 8u);
  // A repeated index cannot be represented: dropped and counted.
  s.faces.push_back({2, 2, 3});
  m = mesh_from_soup(s, &r);
  EXPECT_EQ(r.faces_dropped, 1u);
  // back to a soup: the same faces over the same first vertices
  const TriangleSoup back = soup_from_mesh(mesh_from_soup(tetrahedron()));
  EXPECT_EQ(back.faces, tetrahedron().faces);
}

TEST(MeshWriter, EveryFormatReadsBackWithItsPrecision) {
  test::TempDir dir;
  TriangleSoup s = tetrahedron();
  // coordinates that float cannot hold: georeferenced values with millimetres
  for (Eigen::Vector3d& p : s.positions) p = p * 0.001 + Eigen::Vector3d(4.5e6 + 0.123456789, 5.4e6, 123.0);
  const std::vector<Eigen::Vector3d> normals(s.positions.size(), Eigen::Vector3d::UnitZ());
  for (const char* name : {"m.ply", "m.off", "m.obj", "m.PLY"}) {
    io::MeshWriteOptions o;
    o.vertex_normals = &normals;
    o.ascii = std::string(name) == "m.PLY";
    io::write_mesh(dir / name, s, o);
    const TriangleSoup r = io::read_mesh(dir / name);
    EXPECT_EQ(r.positions, s.positions) << name;  // bit for bit
    EXPECT_EQ(r.faces, s.faces) << name;
  }
  // STL: binary, float32 by definition: 84 + 50 bytes per face, the facet normal outward.
  io::write_mesh(dir / "m.stl", s);
  const std::string stl = test::read_file(dir / "m.stl");
  ASSERT_EQ(stl.size(), 84u + 50u * s.faces.size());
  std::uint32_t count = 0;
  std::memcpy(&count, stl.data() + 80, 4);
  EXPECT_EQ(count, s.faces.size());
  float n[3];
  std::memcpy(n, stl.data() + 84, 12);
  const Eigen::Vector3d want =
      (s.positions[1] - s.positions[0]).cross(s.positions[2] - s.positions[0]).normalized();
  EXPECT_NEAR(n[0], want.x(), 1e-6);
  EXPECT_NEAR(n[2], want.z(), 1e-6);
}

TEST(MeshWriter, RejectsUnknownExtensionsAndBadIndicesWithoutWriting) {
  test::TempDir dir;
  TriangleSoup s = tetrahedron();
  EXPECT_THROW(io::write_mesh(dir / "m.xyz", s), InputError);
  s.faces.push_back({0, 1, 9});
  EXPECT_THROW(io::write_mesh(dir / "m.ply", s), ParameterError);
  EXPECT_TRUE(dir.files().empty());
}

TEST(MeshWriter, WritesAnOpenMeshWithItsNormals) {
  test::TempDir dir;
  Mesh m = mesh_from_soup(tetrahedron());
  m.update_normals();
  io::write_mesh(dir / "m.obj", m, true);
  const std::string text = test::read_file(dir / "m.obj");
  EXPECT_NE(text.find("\nvn "), std::string::npos);
  EXPECT_NE(text.find("f 1//1 2//2 3//3"), std::string::npos);
  EXPECT_EQ(io::read_mesh(dir / "m.obj").face_count(), 4u);
}

}  // namespace
}  // namespace onering
