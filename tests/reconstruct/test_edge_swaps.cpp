// Edge swaps: a planar triangulation becomes Delaunay; a swap OpenMesh allows but that would
// fold is refused; one-ring edges win over the Delaunay rule; a face against the normals is
// swapped away.

#include "onering/reconstruct/edge_swaps.hpp"

#include "onering/core/rng.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>

namespace onering {
namespace {

Mesh make_mesh(const std::vector<Eigen::Vector3d>& pts, const std::vector<std::array<int, 3>>& faces) {
  Mesh m;
  for (const auto& p : pts) m.add_vertex(Mesh::Point(p.x(), p.y(), p.z()));
  for (const auto& f : faces)
    EXPECT_TRUE(m.add_face(m.vertex_handle(f[0]), m.vertex_handle(f[1]), m.vertex_handle(f[2])).is_valid());
  return m;
}

// A graph over n points with the given undirected edges.
NeighbourhoodGraph graph_with(std::size_t n, const std::vector<std::pair<std::uint32_t, std::uint32_t>>& edges) {
  std::vector<std::vector<std::uint32_t>> adj(n);
  for (const auto& [a, b] : edges) adj[a].push_back(b), adj[b].push_back(a);
  NeighbourhoodGraph g;
  g.offsets.assign(1, 0);
  for (auto& a : adj) {
    std::sort(a.begin(), a.end());
    g.targets.insert(g.targets.end(), a.begin(), a.end());
    g.mutual.insert(g.mutual.end(), a.size(), 1);
    g.offsets.push_back(static_cast<std::uint32_t>(g.targets.size()));
  }
  return g;
}

std::vector<std::uint32_t> identity(std::size_t n) {
  std::vector<std::uint32_t> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<std::uint32_t>(i);
  return v;
}

bool has_edge(const Mesh& m, int a, int b) {
  return m.find_halfedge(m.vertex_handle(a), m.vertex_handle(b)).is_valid();
}

TEST(EdgeSwaps, PlanarTriangulationBecomesDelaunay) {
  // A jittered 12 x 12 grid, every cell split along the same diagonal: far from Delaunay.
  const int side = 12;
  Rng rng(3);
  std::vector<Eigen::Vector3d> pts;
  for (int y = 0; y < side; ++y)
    for (int x = 0; x < side; ++x) pts.emplace_back(x + 0.35 * (rng.uniform() - 0.5), 0.6 * y + 0.2 * (rng.uniform() - 0.5), 0);
  std::vector<std::array<int, 3>> faces;
  for (int y = 0; y + 1 < side; ++y)
    for (int x = 0; x + 1 < side; ++x) {
      const int a = y * side + x, b = a + 1, c = a + side, d = c + 1;
      faces.push_back({a, b, d});
      faces.push_back({a, d, c});
    }
  Mesh m = make_mesh(pts, faces);
  const std::vector<Eigen::Vector3d> normals(pts.size(), Eigen::Vector3d::UnitZ());
  const EdgeSwapReport r = swap_edges(m, identity(pts.size()), graph_with(pts.size(), {}), normals);
  EXPECT_GT(r.delaunay, 0u);
  EXPECT_FALSE(r.budget_spent);
  // Every interior edge: the two opposite angles sum to at most pi.
  for (const auto e : m.edges()) {
    if (m.is_boundary(e)) continue;
    const auto h0 = e.h0(), h1 = e.h1();
    auto p = [&](OpenMesh::VertexHandle v) {
      const auto q = m.point(v);
      return Eigen::Vector3d(q[0], q[1], q[2]);
    };
    auto angle = [&](const Eigen::Vector3d& apex, const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
      const Eigen::Vector3d a = u - apex, b = v - apex;
      return std::atan2(a.cross(b).norm(), a.dot(b));
    };
    const double alpha = angle(p(h0.next().to()), p(h0.from()), p(h0.to()));
    const double beta = angle(p(h1.next().to()), p(h1.from()), p(h1.to()));
    EXPECT_LE(alpha + beta, std::numbers::pi + 1e-9);
  }
}

TEST(EdgeSwapsGeometry, AFlipThatWouldInvertAFaceIsRefused) {
  // Quad a d b c, reflex at b: OpenMesh's is_flip_ok allows the flip to c-d, which would leave
  // face (d b c) upside down. The graph even asks for c-d (rule 3).
  const std::vector<Eigen::Vector3d> pts = {{0, 0, 0}, {2, 0, 0}, {1, 1, 0}, {3, -0.5, 0}};
  Mesh m = make_mesh(pts, {{0, 1, 2}, {1, 0, 3}});
  ASSERT_TRUE(m.is_flip_ok(m.edge_handle(m.find_halfedge(m.vertex_handle(0), m.vertex_handle(1)))));
  const std::vector<Eigen::Vector3d> normals(pts.size(), Eigen::Vector3d::UnitZ());
  const EdgeSwapReport r = swap_edges(m, identity(4), graph_with(4, {{2, 3}}), normals);
  EXPECT_EQ(r.total(), 0u);
  EXPECT_GE(r.refused, 1u);
  EXPECT_TRUE(has_edge(m, 0, 1));
}

TEST(EdgeSwapsGeometry, OneRingEdgesWinOverTheDelaunayRule) {
  // A wide rhombus: Delaunay keeps the short diagonal 2-3; the graph has the long one, 0-1.
  const std::vector<Eigen::Vector3d> pts = {{0, 0, 0}, {4, 0, 0}, {2, 1, 0}, {2, -1, 0}};
  Mesh m = make_mesh(pts, {{2, 0, 3}, {3, 1, 2}});
  const std::vector<Eigen::Vector3d> normals(pts.size(), Eigen::Vector3d::UnitZ());
  EdgeSwapReport r = swap_edges(m, identity(4), graph_with(4, {{0, 1}}), normals);
  EXPECT_EQ(r.ring, 1u);
  EXPECT_TRUE(has_edge(m, 0, 1));
  // Without the preference, the Delaunay rule keeps (or restores) the short diagonal.
  EdgeSwapParams p;
  p.prefer_ring_edges = false;
  r = swap_edges(m, identity(4), graph_with(4, {{0, 1}}), normals, p);
  EXPECT_TRUE(has_edge(m, 2, 3));
}

TEST(EdgeSwapsGeometry, AFaceAgainstTheNormalsIsSwappedAway) {
  // Faces (0 1 2) up and (1 0 3) upside down, folded over edge 0-1; swapping to 2-3 leaves both up.
  const std::vector<Eigen::Vector3d> pts = {{0, 0, 0}, {2, 0, 0}, {1, 1, 0}, {1, 0.5, 0}};
  Mesh m = make_mesh(pts, {{0, 1, 2}, {1, 0, 3}});
  const std::vector<Eigen::Vector3d> normals(pts.size(), Eigen::Vector3d::UnitZ());
  const EdgeSwapReport r = swap_edges(m, identity(4), graph_with(4, {}), normals);
  EXPECT_EQ(r.untangling, 1u);
  EXPECT_TRUE(has_edge(m, 2, 3));
  for (const auto f : m.faces()) {
    auto it = m.cfv_begin(f);
    const auto a = m.point(*it), b = m.point(*++it), c = m.point(*++it);
    EXPECT_GT(((b - a) % (c - a))[2], 0);
  }
}

}  // namespace
}  // namespace onering
