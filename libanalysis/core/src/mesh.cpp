// The project's mesh type: soup <-> OpenMesh conversion and the soup's topology counts.

#include "onering/core/mesh.hpp"

#include "openmesh_messages.hpp"

#include <algorithm>
#include <tuple>

namespace onering {

TriangleSoup triangulate_polygons(std::vector<Eigen::Vector3d> positions,
                                  std::span<const std::vector<std::uint32_t>> polygons) {
  TriangleSoup soup;
  soup.positions = std::move(positions);
  for (const std::vector<std::uint32_t>& p : polygons)
    for (std::size_t i = 1; i + 1 < p.size(); ++i) soup.faces.push_back({p[0], p[i], p[i + 1]});
  return soup;
}

SoupTopology soup_topology(const TriangleSoup& soup) {
  SoupTopology t;
  // Directed edges (a, b) with a < b and the direction each face traverses them in.
  struct Half {
    std::uint32_t a, b;
    bool forward;
  };
  std::vector<Half> halves;
  halves.reserve(3 * soup.faces.size());
  std::vector<char> used(soup.positions.size(), 0);
  for (const auto& f : soup.faces)
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t u = f[static_cast<std::size_t>(e)], v = f[static_cast<std::size_t>((e + 1) % 3)];
      used[u] = 1;
      if (u == v) continue;
      halves.push_back({std::min(u, v), std::max(u, v), u < v});
    }
  std::sort(halves.begin(), halves.end(),
            [](const Half& x, const Half& y) { return std::tie(x.a, x.b, x.forward) < std::tie(y.a, y.b, y.forward); });
  for (std::size_t i = 0; i < halves.size();) {
    std::size_t j = i, fwd = 0;
    while (j < halves.size() && halves[j].a == halves[i].a && halves[j].b == halves[i].b) fwd += halves[j++].forward;
    const std::size_t n = j - i;
    if (n == 1)
      ++t.boundary_edges;
    else if (n > 2)
      ++t.non_manifold_edges;
    else if (fwd != 1)
      ++t.inconsistent_edges;
    i = j;
  }
  t.unreferenced_vertices = static_cast<std::size_t>(std::count(used.begin(), used.end(), 0));
  // A vertex is non-manifold when its incident faces do not form one connected fan (connected
  // through shared edges at the vertex).
  std::vector<std::uint32_t> first(soup.positions.size() + 1, 0);
  for (const auto& f : soup.faces)
    for (const std::uint32_t v : f) ++first[v + 1];
  for (std::size_t v = 0; v < soup.positions.size(); ++v) first[v + 1] += first[v];
  std::vector<std::uint32_t> incident(first.back()), fill(first.begin(), first.end() - 1);
  for (std::uint32_t fi = 0; fi < soup.faces.size(); ++fi)
    for (const std::uint32_t v : soup.faces[fi]) incident[fill[v]++] = fi;
  std::vector<std::uint32_t> parent;
  for (std::size_t v = 0; v < soup.positions.size(); ++v) {
    const std::uint32_t b = first[v], e = first[v + 1];
    if (e - b < 2) continue;
    parent.resize(e - b);
    for (std::uint32_t i = 0; i < e - b; ++i) parent[i] = i;
    auto root = [&](std::uint32_t x) {
      while (parent[x] != x) x = parent[x] = parent[parent[x]];
      return x;
    };
    auto others = [&](std::uint32_t fi, std::uint32_t& p, std::uint32_t& q) {
      const auto& f = soup.faces[fi];
      const int at = f[0] == v ? 0 : f[1] == v ? 1 : 2;
      p = f[static_cast<std::size_t>((at + 1) % 3)];
      q = f[static_cast<std::size_t>((at + 2) % 3)];
    };
    for (std::uint32_t i = 0; i < e - b; ++i)
      for (std::uint32_t j = i + 1; j < e - b; ++j) {
        std::uint32_t p1, q1, p2, q2;
        others(incident[b + i], p1, q1);
        others(incident[b + j], p2, q2);
        if (p1 == p2 || p1 == q2 || q1 == p2 || q1 == q2) parent[root(i)] = root(j);
      }
    std::uint32_t roots = 0;
    for (std::uint32_t i = 0; i < e - b; ++i) roots += root(i) == i;
    if (roots > 1) ++t.non_manifold_vertices;
  }
  return t;
}

Mesh mesh_from_soup(const TriangleSoup& soup, SoupToMeshReport* report) {
  Mesh m;
  SoupToMeshReport r;
  m.reserve(soup.positions.size(), 3 * soup.faces.size() / 2, soup.faces.size());
  for (const Eigen::Vector3d& p : soup.positions) m.add_vertex(Mesh::Point(p.x(), p.y(), p.z()));
  detail::OpenMeshMessages quiet;  // failed add_face calls report on omerr; they are expected here
  for (const auto& f : soup.faces) {
    if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2]) {
      ++r.faces_dropped;
      continue;
    }
    const std::array<Mesh::VertexHandle, 3> v{m.vertex_handle(static_cast<int>(f[0])),
                                              m.vertex_handle(static_cast<int>(f[1])),
                                              m.vertex_handle(static_cast<int>(f[2]))};
    if (m.add_face(v[0], v[1], v[2]).is_valid()) {
      ++r.faces_added;
      continue;
    }
    // A complex edge or vertex: the face gets copies of its vertices, as OpenMesh's importer does.
    std::array<Mesh::VertexHandle, 3> c;
    for (std::size_t i = 0; i < 3; ++i) {
      const Mesh::Point copy = m.point(v[i]);  // add_vertex may reallocate the points m.point refers into
      c[i] = m.add_vertex(copy);
    }
    r.vertices_duplicated += 3;
    if (m.add_face(c[0], c[1], c[2]).is_valid())
      ++r.faces_added;
    else
      ++r.faces_dropped;
  }
  if (report) *report = r;
  return m;
}

TriangleSoup soup_from_mesh(const Mesh& mesh) {
  TriangleSoup s;
  s.positions = mesh_positions(mesh);
  s.faces.reserve(mesh.n_faces());
  for (const auto fh : mesh.faces()) {
    if (mesh.status(fh).deleted()) continue;
    std::array<std::uint32_t, 3> f{};
    std::size_t i = 0;
    for (const auto vh : mesh.fv_range(fh)) {
      if (i < 3) f[i] = static_cast<std::uint32_t>(vh.idx());
      ++i;
    }
    if (i == 3) s.faces.push_back(f);
  }
  return s;
}

std::vector<Eigen::Vector3d> mesh_positions(const Mesh& mesh) {
  std::vector<Eigen::Vector3d> p;
  p.reserve(mesh.n_vertices());
  for (const auto vh : mesh.vertices()) {
    const Mesh::Point& q = mesh.point(vh);
    p.emplace_back(q[0], q[1], q[2]);
  }
  return p;
}

}  // namespace onering
