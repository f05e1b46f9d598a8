// Building the 3-D mesh of the spherical embedding (mesh_assembly.hpp).

#include "mesh_assembly.hpp"

#include "onering/core/error.hpp"
#include "onering/core/knn_index.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <limits>
#include <tuple>

namespace onering::detail {

// Squared distance from p to triangle (a, b, c) (Ericson, Real-Time Collision Detection 5.1.5).
double distance2_to_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                             const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return ap.squaredNorm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return bp.squaredNorm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).squaredNorm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return cp.squaredNorm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).squaredNorm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0)
    return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).squaredNorm();
  const double sum = va + vb + vc;
  if (!(sum > 0)) return std::min({ap.squaredNorm(), bp.squaredNorm(), cp.squaredNorm()});
  return (p - (a + ab * (vb / sum) + ac * (vc / sum))).squaredNorm();
}

Mesh mesh_from_closed_faces(std::span<const Eigen::Vector3d> positions,
                            std::span<const std::array<std::uint32_t, 3>> faces) {
  Mesh m;
  for (const Eigen::Vector3d& p : positions) m.add_vertex(Mesh::Point(p.x(), p.y(), p.z()));
  // Face adjacency through directed edges: face f's edge (u, v) meets the face with (v, u).
  struct Directed {
    std::uint32_t u, v, face;
  };
  std::vector<Directed> edges;
  edges.reserve(3 * faces.size());
  for (std::uint32_t f = 0; f < faces.size(); ++f)
    for (int k = 0; k < 3; ++k)
      edges.push_back({faces[f][static_cast<std::size_t>(k)], faces[f][static_cast<std::size_t>((k + 1) % 3)], f});
  std::sort(edges.begin(), edges.end(),
            [](const Directed& x, const Directed& y) { return std::tie(x.u, x.v) < std::tie(y.u, y.v); });
  auto twin = [&](std::uint32_t u, std::uint32_t v) -> std::uint32_t {
    const auto it = std::lower_bound(edges.begin(), edges.end(), Directed{v, u, 0},
                                     [](const Directed& x, const Directed& y) { return std::tie(x.u, x.v) < std::tie(y.u, y.v); });
    return it != edges.end() && it->u == v && it->v == u ? it->face : std::numeric_limits<std::uint32_t>::max();
  };
  std::vector<std::uint8_t> added(faces.size(), 0);
  std::vector<std::uint32_t> queue;
  for (std::uint32_t s = 0; s < faces.size(); ++s) {
    if (added[s]) continue;
    added[s] = 1;
    queue.assign(1, s);
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const auto& f = faces[queue[q]];
      const auto fh = m.add_face(m.vertex_handle(static_cast<int>(f[0])), m.vertex_handle(static_cast<int>(f[1])),
                                 m.vertex_handle(static_cast<int>(f[2])));
      if (!fh.is_valid()) throw InternalError("the sphere triangulation is not a closed manifold (a face could not be added)");
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t t = twin(f[static_cast<std::size_t>(k)], f[static_cast<std::size_t>((k + 1) % 3)]);
        if (t != std::numeric_limits<std::uint32_t>::max() && !added[t]) {
          added[t] = 1;
          queue.push_back(t);
        }
      }
    }
  }
  return m;
}

std::vector<std::array<std::uint32_t, 3>> insert_vertices(Mesh& m, std::span<const std::uint32_t> insert,
                                                          std::size_t candidates) {
  std::vector<std::array<std::uint32_t, 3>> split_faces;
  if (insert.empty()) return split_faces;
  const std::vector<Eigen::Vector3d> pos = mesh_positions(m);
  const KnnIndex index(pos);
  const std::size_t k = std::min(candidates + 1, pos.size());
  std::vector<std::uint32_t> near(k);
  std::vector<double> d2(k);
  for (const std::uint32_t v : insert) {
    const auto vh = m.vertex_handle(static_cast<int>(v));
    ONERING_ASSERT(m.is_isolated(vh));
    std::size_t found = index.nearest(pos[v], k, near.data(), d2.data());
    OpenMesh::FaceHandle best;
    double best_d = std::numeric_limits<double>::infinity();
    auto consider = [&](OpenMesh::VertexHandle u) {
      nearest_face_around(m, u, pos[v], [](OpenMesh::FaceHandle) { return true; }, best, best_d);
    };
    for (std::size_t j = 0; j < found; ++j)
      if (near[j] != v && !m.is_isolated(m.vertex_handle(static_cast<int>(near[j]))))
        consider(m.vertex_handle(static_cast<int>(near[j])));
    if (!best.is_valid())  // no meshed vertex nearby: every vertex is a candidate
      for (const auto u : m.vertices())
        if (!m.is_isolated(u)) consider(u);
    ONERING_ASSERT(best.is_valid());
    std::array<std::uint32_t, 3> corners{};
    std::size_t c = 0;
    for (const auto u : m.fv_range(best)) corners[c++] = static_cast<std::uint32_t>(u.idx());
    split_faces.push_back(corners);
    m.split(best, vh);
  }
  return split_faces;
}

double signed_volume(const Mesh& m) {
  double v = 0;
  for (const auto f : m.faces()) {
    auto it = m.cfv_begin(f);
    const Eigen::Vector3d a = point(m, *it), b = point(m, *++it), c = point(m, *++it);
    v += a.dot(b.cross(c));
  }
  return v / 6;
}

Mesh reversed(const Mesh& m) {
  std::vector<Eigen::Vector3d> pos = mesh_positions(m);
  std::vector<std::array<std::uint32_t, 3>> faces;
  faces.reserve(m.n_faces());
  for (const auto f : m.faces()) {
    auto it = m.cfv_begin(f);
    const auto a = static_cast<std::uint32_t>(it->idx()), b = static_cast<std::uint32_t>((++it)->idx()),
               c = static_cast<std::uint32_t>((++it)->idx());
    faces.push_back({a, c, b});
  }
  return mesh_from_closed_faces(pos, faces);
}

}  // namespace onering::detail
