#include "onering/core/error.hpp"
#include "onering/core/io/mesh_io.hpp"
#include "onering/evaluation/reference_surface.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstring>
#include <numbers>
#include <string>
#include <vector>

namespace onering {
namespace {

// A unit cube as six quads, outward (counter-clockwise seen from outside).
const char* kCubeOff =
    "OFF\n"
    "# a unit cube\n"
    "8 6 0\n"
    "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
    "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 2 3 7 6\n4 1 2 6 5\n4 0 4 7 3\n";

const char* kCubeObj =
    "# a unit cube\n"
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
    "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 3 4 8 7\nf 2 3 7 6\nf 1 5 8 4\n";

const char* kCubePly =
    "ply\nformat ascii 1.0\ncomment a unit cube\nelement vertex 8\nproperty double x\nproperty double y\n"
    "property double z\nelement face 6\nproperty list uchar int vertex_indices\nend_header\n"
    "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
    "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 2 3 7 6\n4 1 2 6 5\n4 0 4 7 3\n";

void expect_unit_cube(const ReferenceSurface& m, const std::string& what) {
  SCOPED_TRACE(what);
  ASSERT_EQ(m.vertex_count(), 8u);
  ASSERT_EQ(m.face_count(), 12u);  // six quads, fan-triangulated
  EXPECT_EQ(m.degenerate_faces_dropped, 0u);
  const Eigen::Vector3d corners[8] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                      {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  double area = 0;
  for (std::size_t f = 0; f < m.face_count(); ++f) {
    area += m.face_areas[f];
    EXPECT_DOUBLE_EQ(m.face_areas[f], 0.5);
    // outward: the face normal points away from the cube's centre
    const Eigen::Vector3d centroid =
        (m.positions[m.faces[f][0]] + m.positions[m.faces[f][1]] + m.positions[m.faces[f][2]]) / 3.0;
    EXPECT_GT(m.face_normals[f].dot(centroid - Eigen::Vector3d(0.5, 0.5, 0.5)), 0.0);
    EXPECT_NEAR(m.face_normals[f].cwiseAbs().maxCoeff(), 1.0, 1e-15);  // axis-aligned
  }
  EXPECT_DOUBLE_EQ(area, 6.0);
  for (std::size_t v = 0; v < 8; ++v) {
    EXPECT_EQ(m.positions[v], corners[v]);
    ASSERT_TRUE(m.has_vertex_normal(v));
    EXPECT_NEAR(m.vertex_normals[v].norm(), 1.0, 1e-14);
    // every corner's area-weighted normal points into its own octant (all three faces contribute)
    const Eigen::Vector3d out = corners[v] - Eigen::Vector3d(0.5, 0.5, 0.5);
    for (int d = 0; d < 3; ++d) EXPECT_GT(m.vertex_normals[v][d] * out[d], 0.05) << "vertex " << v;
  }
  EXPECT_NEAR(m.bounding_box_diagonal(), std::sqrt(3.0), 1e-15);
}

TEST(MeshIo, ReadsTheSameCubeFromOffObjAndPly) {
  test::TempDir dir;
  test::write_file(dir / "cube.off", kCubeOff);
  test::write_file(dir / "cube.obj", kCubeObj);
  test::write_file(dir / "cube.PLY", kCubePly);  // extension case does not matter
  const ReferenceSurface off = read_reference_surface(dir / "cube.off");
  const ReferenceSurface obj = read_reference_surface(dir / "cube.obj");
  const ReferenceSurface ply = read_reference_surface(dir / "cube.PLY");
  expect_unit_cube(off, "off");
  expect_unit_cube(obj, "obj");
  expect_unit_cube(ply, "ply");
  EXPECT_EQ(off.faces, obj.faces);
  EXPECT_EQ(off.faces, ply.faces);
}

TEST(MeshIo, ReadsBinaryPly) {
  std::string text =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const float xyz[9] = {0, 0, 0, 2, 0, 0, 0, 2, 0};
  text.append(reinterpret_cast<const char*>(xyz), sizeof xyz);
  text.push_back(static_cast<char>(3));
  const std::int32_t idx[3] = {0, 1, 2};
  text.append(reinterpret_cast<const char*>(idx), sizeof idx);
  test::TempDir dir;
  test::write_file(dir / "tri.ply", text);
  const ReferenceSurface m = read_reference_surface(dir / "tri.ply");
  ASSERT_EQ(m.face_count(), 1u);
  EXPECT_DOUBLE_EQ(m.face_areas[0], 2.0);
  EXPECT_EQ(m.face_normals[0], Eigen::Vector3d(0, 0, 1));
  for (std::size_t v = 0; v < 3; ++v) EXPECT_EQ(m.vertex_normals[v], Eigen::Vector3d(0, 0, 1));
}

// On a closed tetrahedron the four outward area vectors sum to zero, so the area-weighted normal
// of a vertex (the sum of its three faces' area vectors) is minus the opposite face's normal.
TEST(MeshIo, AreaWeightedNormalsOfATetrahedronOpposeTheOppositeFace) {
  const Eigen::Vector3d p[4] = {{0, 0, 0}, {3, 0, 0}, {0, 2, 0}, {0.5, 0.7, 1.9}};
  // outward faces, each listed with the vertex it does not contain
  const std::vector<std::vector<std::uint32_t>> faces = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  const std::uint32_t opposite_of_face[4] = {3, 2, 0, 1};
  std::string off = "OFF\n4 4 0\n";
  for (const auto& q : p)
    off += std::to_string(q.x()) + " " + std::to_string(q.y()) + " " + std::to_string(q.z()) + "\n";
  for (const auto& f : faces)
    off += "3 " + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " + std::to_string(f[2]) + "\n";
  test::TempDir dir;
  test::write_file(dir / "tet.off", off);
  const ReferenceSurface m = read_reference_surface(dir / "tet.off");
  ASSERT_EQ(m.face_count(), 4u);
  for (std::size_t f = 0; f < 4; ++f) {
    const Eigen::Vector3d a = p[faces[f][0]], b = p[faces[f][1]], c = p[faces[f][2]];
    const Eigen::Vector3d expected_normal = (b - a).cross(c - a).normalized();
    EXPECT_LT((m.face_normals[f] - expected_normal).norm(), 1e-6);  // OpenMesh parses floats
    EXPECT_NEAR(m.face_areas[f], 0.5 * (b - a).cross(c - a).norm(), 1e-6);
    const std::uint32_t v = opposite_of_face[f];
    EXPECT_LT((m.vertex_normals[v] + expected_normal).norm(), 1e-6) << "vertex " << v;
  }
  double edges = 0;
  for (const auto& f : faces)
    for (int e = 0; e < 3; ++e)
      edges += (p[f[static_cast<std::size_t>(e)]] - p[f[static_cast<std::size_t>((e + 1) % 3)]]).norm();
  EXPECT_NEAR(m.mean_edge_length(), edges / 12.0, 1e-6);
}

TEST(MeshIo, FanTriangulatesPolygonsAndDropsDegenerateTriangles) {
  // a regular pentagon (fan: 3 triangles), a collinear triangle and a triangle with a repeated
  // vertex (both degenerate), and a vertex no face uses
  std::string off = "OFF\n9 3 0\n";
  for (int i = 0; i < 5; ++i) {
    const double a = 2 * std::numbers::pi * i / 5;
    off += std::to_string(std::cos(a)) + " " + std::to_string(std::sin(a)) + " 0\n";
  }
  off += "0 0 5\n1 0 5\n2 0 5\n7 7 7\n";
  off += "5 0 1 2 3 4\n3 5 6 7\n3 5 5 6\n";
  test::TempDir dir;
  test::write_file(dir / "poly.off", off);
  const ReferenceSurface m = read_reference_surface(dir / "poly.off");
  ASSERT_EQ(m.vertex_count(), 9u);
  EXPECT_EQ(m.face_count(), 3u);
  EXPECT_EQ(m.degenerate_faces_dropped, 2u);
  double area = 0;
  for (std::size_t f = 0; f < 3; ++f) {
    EXPECT_EQ(m.faces[f][0], 0u);  // fan about the first vertex
    area += m.face_areas[f];
  }
  EXPECT_NEAR(area, 2.5 * std::sin(2 * std::numbers::pi / 5), 1e-5);  // the pentagon's area
  for (std::size_t v = 5; v < 9; ++v) EXPECT_FALSE(m.has_vertex_normal(v)) << v;
  for (std::size_t v = 0; v < 5; ++v) EXPECT_LT((m.vertex_normals[v] - Eigen::Vector3d(0, 0, 1)).norm(), 1e-12);
}

TEST(MeshIo, KeepsTheFilesVerticesForNonManifoldInput) {
  // three triangles on one edge: OpenMesh's importer would duplicate vertices for two of them
  test::TempDir dir;
  test::write_file(dir / "fin.off", "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n0 -1 0\n3 0 1 2\n3 0 1 3\n3 0 1 4\n");
  const ReferenceSurface m = read_reference_surface(dir / "fin.off");
  EXPECT_EQ(m.vertex_count(), 5u);
  ASSERT_EQ(m.face_count(), 3u);
  EXPECT_EQ(m.faces[1], (std::array<std::uint32_t, 3>{0, 1, 3}));
  EXPECT_EQ(m.faces[2], (std::array<std::uint32_t, 3>{0, 1, 4}));
  // vertex 0 gets all three faces: +z, -y and -z (the last two of equal area cancel in z)
  const Eigen::Vector3d expected =
      (Eigen::Vector3d(0, 0, 1) + Eigen::Vector3d(0, -1, 0) + Eigen::Vector3d(0, 0, -1)) * 0.5;
  EXPECT_LT((m.vertex_normals[0] - expected.normalized()).norm(), 1e-12);
}

// `read` is io::read_mesh, or read_reference_surface for the checks that need the geometry.
template <class Read = decltype(&io::read_mesh)>
void expect_error(const std::filesystem::path& file, const std::string& part, Read read = &io::read_mesh) {
  try {
    (void)read(file);
    ADD_FAILURE() << file << ": no error";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(file.string() + ": ", 0), 0u) << what;
    EXPECT_NE(what.find(part), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

TEST(MeshIo, RejectsBadFilesWithOneLineNamingTheFile) {
  test::TempDir dir;
  expect_error(dir / "missing.off", "cannot open file");
  test::write_file(dir / "empty.off", "");
  expect_error(dir / "empty.off", "file is empty");
  test::write_file(dir / "garbage.off", "this is not a mesh\n");
  expect_error(dir / "garbage.off", "not an OFF file");
  test::write_file(dir / "garbage.ply", "ply\nformat ascii 1.0\nelement vertex 1\nend_header\n");
  expect_error(dir / "garbage.ply", "");
  test::write_file(dir / "points.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n");
  expect_error(dir / "points.off", "no faces");
  test::write_file(dir / "index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
  expect_error(dir / "index.off", "line 6: face vertex '7' is not a vertex number (0..2)");
  test::write_file(dir / "truncated.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n");
  expect_error(dir / "truncated.off", "the header declares 4 vertices but the file ends after 3");
  test::write_file(dir / "nan.off", "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n");
  expect_error(dir / "nan.off", "NaN or infinite");
  test::write_file(dir / "fewer.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  expect_error(dir / "fewer.off", "the header declares 2 faces but the file has 1 face lines");
  test::write_file(dir / "flat.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n2 0 0\n3 0 1 2\n");
  EXPECT_EQ(io::read_mesh(dir / "flat.off").face_count(), 1u);  // a soup keeps every face
  expect_error(dir / "flat.off", "every face is degenerate", &read_reference_surface);
  test::write_file(dir / "cube.stl", "solid x\nendsolid x\n");
  expect_error(dir / "cube.stl", "unsupported mesh format '.stl'");
  std::string ply = kCubePly;
  ply.resize(ply.size() - 40);  // a face list cut short
  test::write_file(dir / "cut.ply", ply);
  try {
    (void)io::read_mesh(dir / "cut.ply");
    ADD_FAILURE() << "cut.ply: no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind((dir / "cut.ply").string() + ": ", 0), 0u) << e.what();
  }
}

TEST(MeshIo, WithPositionsRecomputesNormals) {
  const std::vector<std::vector<std::uint32_t>> tri = {{0, 1, 2}};
  const ReferenceSurface m = make_reference_surface(triangulate_polygons({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, tri));
  const ReferenceSurface tilted = with_positions(m, {{0, 0, 0}, {1, 0, 0}, {0, 1, 1}});
  ASSERT_EQ(tilted.face_count(), 1u);
  EXPECT_LT((tilted.face_normals[0] - Eigen::Vector3d(0, -1, 1).normalized()).norm(), 1e-15);
  EXPECT_NEAR(tilted.face_areas[0], 0.5 * std::sqrt(2.0), 1e-15);
  const ReferenceSurface collapsed = with_positions(m, {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}});
  EXPECT_EQ(collapsed.face_count(), 0u);
  EXPECT_EQ(collapsed.degenerate_faces_dropped, 1u);
}

}  // namespace
}  // namespace onering
