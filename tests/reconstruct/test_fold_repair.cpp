// Fold repair: a closed sphere mesh with folded patches (two vertices' positions exchanged, so
// that their stars turn over) loses every face against the normals and stays a closed genus-0
// manifold over the same vertices; a mesh without folds is left exactly as it is.

#include "onering/reconstruct/convex_hull.hpp"
#include "onering/reconstruct/fold_repair.hpp"

#include "mesh_assembly.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>
#include <set>
#include <utility>
#include <vector>

namespace onering {
namespace {

// Fibonacci points on the unit sphere, and their hull as a mesh (faces outward).
std::vector<Eigen::Vector3d> fibonacci_sphere(std::size_t n) {
  std::vector<Eigen::Vector3d> p;
  const double golden = std::numbers::pi * (3 - std::sqrt(5.0));
  for (std::size_t i = 0; i < n; ++i) {
    const double z = 1 - 2 * (static_cast<double>(i) + 0.5) / static_cast<double>(n), r = std::sqrt(1 - z * z);
    const double t = golden * static_cast<double>(i);
    p.emplace_back(r * std::cos(t), r * std::sin(t), z);
  }
  return p;
}

Mesh hull_mesh(const std::vector<Eigen::Vector3d>& pts) {
  const SphereHull hull = sphere_hull(pts);
  EXPECT_TRUE(hull.missing.empty());
  return detail::mesh_from_closed_faces(pts, hull.faces);
}

std::vector<std::uint32_t> identity(std::size_t n) {
  std::vector<std::uint32_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<std::uint32_t>(i);
  return v;
}

std::vector<Eigen::Vector3d> vertex_normals_from_positions(const Mesh& m) {
  std::vector<Eigen::Vector3d> n;
  for (const auto v : m.vertices()) {
    const auto p = m.point(v);
    n.push_back(Eigen::Vector3d(p[0], p[1], p[2]).normalized());
  }
  return n;
}

// V - E + F over the faces, and whether every edge has two faces and every vertex some.
struct Topology {
  long euler = 0;
  bool closed = true;
  bool no_isolated = true;
};
Topology topology(const Mesh& m) {
  Topology t;
  std::set<std::pair<int, int>> edges;
  std::size_t faces = 0;
  for (const auto f : m.faces()) {
    ++faces;
    std::vector<int> c;
    for (const auto v : m.fv_range(f)) c.push_back(v.idx());
    for (int k = 0; k < 3; ++k) edges.insert(std::minmax(c[k], c[(k + 1) % 3]));
  }
  for (const auto e : m.edges()) t.closed = t.closed && !m.is_boundary(e);
  for (const auto v : m.vertices()) t.no_isolated = t.no_isolated && !m.is_isolated(v);
  t.euler = static_cast<long>(m.n_vertices()) - static_cast<long>(edges.size()) + static_cast<long>(faces);
  return t;
}

TEST(FoldRepair, ExchangedVerticesAreMovedBackIntoSoundFaces) {
  const std::vector<Eigen::Vector3d> pts = fibonacci_sphere(1500);
  Mesh m = hull_mesh(pts);
  // Fold three patches: vertex a and a vertex two rings away exchange positions (the normals
  // go with the positions: they are the true normals of where each point now is).
  int folded_pairs = 0;
  for (const int a : {100, 700, 1300}) {
    const auto va = m.vertex_handle(a);
    const auto first = *m.vv_begin(va);
    OpenMesh::VertexHandle b;
    for (const auto w : m.vv_range(first))
      if (w != va && !m.find_halfedge(va, w).is_valid()) b = w;
    ASSERT_TRUE(b.is_valid());
    const auto pa = m.point(va);
    m.set_point(va, m.point(b));
    m.set_point(b, pa);
    ++folded_pairs;
  }
  ASSERT_EQ(folded_pairs, 3);
  const std::vector<Eigen::Vector3d> normals = vertex_normals_from_positions(m);
  const auto point_of = identity(m.n_vertices());
  const std::size_t before = count_faces_against(m, point_of, normals);
  ASSERT_GT(before, 0u);  // the exchange folded something, or this test tests nothing
  const std::size_t vertices = m.n_vertices();

  const FoldRepairReport r = repair_folds(m, point_of, normals);
  EXPECT_EQ(r.against_before, before);
  EXPECT_GT(r.moved, 0u);
  EXPECT_EQ(r.against_after, 0u);
  EXPECT_EQ(count_faces_against(m, point_of, normals), 0u);
  EXPECT_EQ(m.n_vertices(), vertices);
  EXPECT_EQ(m.n_faces(), 2 * vertices - 4);
  const Topology t = topology(m);
  EXPECT_TRUE(t.closed);
  EXPECT_TRUE(t.no_isolated);
  EXPECT_EQ(t.euler, 2);
  // Still the sphere's positions (vertex v kept its point).
  for (const auto v : m.vertices()) EXPECT_NEAR(Eigen::Vector3d(m.point(v)[0], m.point(v)[1], m.point(v)[2]).norm(), 1.0, 1e-12);
}

TEST(FoldRepair, AMeshWithoutFoldsIsLeftAsItIs) {
  const std::vector<Eigen::Vector3d> pts = fibonacci_sphere(800);
  Mesh m = hull_mesh(pts);
  const std::vector<Eigen::Vector3d> normals = vertex_normals_from_positions(m);
  std::vector<std::vector<int>> faces_before;
  for (const auto f : m.faces()) {
    std::vector<int> c;
    for (const auto v : m.fv_range(f)) c.push_back(v.idx());
    faces_before.push_back(c);
  }
  const FoldRepairReport r = repair_folds(m, identity(m.n_vertices()), normals);
  EXPECT_EQ(r.against_before, 0u);
  EXPECT_EQ(r.moved, 0u);
  std::vector<std::vector<int>> faces_after;
  for (const auto f : m.faces()) {
    std::vector<int> c;
    for (const auto v : m.fv_range(f)) c.push_back(v.idx());
    faces_after.push_back(c);
  }
  EXPECT_EQ(faces_after, faces_before);
}

TEST(FoldRepair, DisabledMovesNothing) {
  const std::vector<Eigen::Vector3d> pts = fibonacci_sphere(600);
  Mesh m = hull_mesh(pts);
  const auto va = m.vertex_handle(300), vb = m.vertex_handle(340);
  const auto pa = m.point(va);
  m.set_point(va, m.point(vb));
  m.set_point(vb, pa);
  const std::vector<Eigen::Vector3d> normals = vertex_normals_from_positions(m);
  FoldRepairParams p;
  p.enabled = false;
  const FoldRepairReport r = repair_folds(m, identity(m.n_vertices()), normals, p);
  EXPECT_GT(r.against_before, 0u);
  EXPECT_EQ(r.moved, 0u);
  EXPECT_EQ(r.against_after, r.against_before);
}

}  // namespace
}  // namespace onering
