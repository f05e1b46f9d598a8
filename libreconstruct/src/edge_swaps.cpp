// Edge swaps on the mesh back in 3-D (edge_swaps.hpp).

#include "onering/reconstruct/edge_swaps.hpp"

#include "mesh_assembly.hpp"
#include "onering/core/error.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <deque>
#include <numbers>

namespace onering {

bool has_graph_edge(const NeighbourhoodGraph& g, std::uint32_t i, std::uint32_t j) {
  const auto nb = g.neighbours(i);
  return std::binary_search(nb.begin(), nb.end(), j);
}

namespace {

using V3 = Eigen::Vector3d;

using detail::point;

double angle_at(const V3& apex, const V3& u, const V3& v) {
  const V3 a = u - apex, b = v - apex;
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// Two faces, (a, b, c) and (d, e, f), counter-clockwise: how sound each is, and their fold.
struct Pair {
  double worst_face;  // min over both faces of (normal . corner normal - cos limit); >= 0: sound
  double fold;        // normal . normal - cos fold limit; >= 0: no fold
  [[nodiscard]] bool sound() const { return worst_face >= 0 && fold >= 0; }
};

class Judge {
 public:
  Judge(const EdgeSwapParams& p, std::span<const Eigen::Vector3d> normals, std::span<const std::uint32_t> point_of)
      : cos_normal_(std::cos(p.max_normal_deg * std::numbers::pi / 180)),
        cos_fold_(std::cos(p.max_fold_deg * std::numbers::pi / 180)),
        normals_(normals),
        point_of_(point_of) {}

  [[nodiscard]] Pair judge(const Mesh& m, const OpenMesh::VertexHandle (&f1)[3], const OpenMesh::VertexHandle (&f2)[3]) const {
    V3 n1, n2;
    const double worst = std::min(face(m, f1, n1), face(m, f2, n2));
    return {worst, n1.dot(n2) - cos_fold_};
  }

 private:
  // Worst (normal . corner normal - cos limit) of one face; a degenerate face is the worst.
  double face(const Mesh& m, const OpenMesh::VertexHandle (&f)[3], V3& n) const {
    const V3 a = point(m, f[0]), b = point(m, f[1]), c = point(m, f[2]);
    n = (b - a).cross(c - a);
    const double len = n.norm();
    if (!(len > 0)) {
      n.setZero();
      return -2;
    }
    n /= len;
    double worst = 2;
    for (const auto v : f) worst = std::min(worst, n.dot(normals_[point_of_[static_cast<std::size_t>(v.idx())]]) - cos_normal_);
    return worst;
  }

  double cos_normal_, cos_fold_;
  std::span<const Eigen::Vector3d> normals_;
  std::span<const std::uint32_t> point_of_;
};

}  // namespace

EdgeSwapReport swap_edges(Mesh& m, std::span<const std::uint32_t> point_of, const NeighbourhoodGraph& g,
                          std::span<const Eigen::Vector3d> normals, const EdgeSwapParams& p) {
  ONERING_ASSERT(point_of.size() == m.n_vertices());
  EdgeSwapReport r;
  const Judge judge(p, normals, point_of);
  auto in_graph = [&](OpenMesh::VertexHandle u, OpenMesh::VertexHandle v) {
    return has_graph_edge(g, point_of[static_cast<std::size_t>(u.idx())], point_of[static_cast<std::size_t>(v.idx())]);
  };
  std::deque<int> queue;
  std::vector<std::uint8_t> queued(m.n_edges(), 1);
  for (std::size_t e = 0; e < m.n_edges(); ++e) queue.push_back(static_cast<int>(e));
  const auto budget = static_cast<std::size_t>(p.swap_budget * static_cast<double>(m.n_edges()));
  constexpr double kEps = 1e-12;
  while (!queue.empty()) {
    const OpenMesh::EdgeHandle e(queue.front());
    queue.pop_front();
    queued[static_cast<std::size_t>(e.idx())] = 0;
    if (m.is_boundary(e) || !m.is_flip_ok(e)) continue;
    const auto h0 = m.halfedge_handle(e, 0), h1 = m.halfedge_handle(e, 1);
    const auto a = m.from_vertex_handle(h0), b = m.to_vertex_handle(h0);
    const auto c = m.to_vertex_handle(m.next_halfedge_handle(h0));
    const auto d = m.to_vertex_handle(m.next_halfedge_handle(h1));
    const OpenMesh::VertexHandle old1[3] = {a, b, c}, old2[3] = {b, a, d};
    const OpenMesh::VertexHandle new1[3] = {c, a, d}, new2[3] = {d, b, c};
    const Pair before = judge.judge(m, old1, old2), after = judge.judge(m, new1, new2);
    bool swap = false;
    enum { Untangle, Ring, Delaunay } why = Delaunay;
    if (before.worst_face < 0) {
      // Rule 1 on the faces alone: the smallest face score of the mesh never decreases, so
      // untangling cannot cycle.
      swap = after.worst_face > before.worst_face + kEps;
      why = Untangle;
    } else if (!after.sound()) {
      ++r.refused;  // rule 2 (a sound face pair that folds is left as it is too)
    } else {
      const bool old_in = p.prefer_ring_edges && in_graph(a, b), new_in = p.prefer_ring_edges && in_graph(c, d);
      if (new_in != old_in) {
        swap = new_in;  // rule 3
        why = Ring;
      } else {
        const double alpha = angle_at(point(m, c), point(m, a), point(m, b));
        const double beta = angle_at(point(m, d), point(m, b), point(m, a));
        swap = alpha + beta > std::numbers::pi + kEps;  // rule 4
      }
    }
    if (!swap) continue;
    m.flip(e);
    ++(why == Untangle ? r.untangling : why == Ring ? r.ring : r.delaunay);
    if (r.total() >= budget) {
      r.budget_spent = true;
      break;
    }
    // The four edges around the swapped one may now want a swap.
    for (const auto h : {m.next_halfedge_handle(h0), m.prev_halfedge_handle(h0), m.next_halfedge_handle(h1),
                         m.prev_halfedge_handle(h1)}) {
      const int ei = m.edge_handle(h).idx();
      if (!queued[static_cast<std::size_t>(ei)]) {
        queued[static_cast<std::size_t>(ei)] = 1;
        queue.push_back(ei);
      }
    }
  }
  return r;
}

}  // namespace onering
