// Vertex moves out of folded patches (fold_repair.hpp).

#include "onering/reconstruct/fold_repair.hpp"

#include "mesh_assembly.hpp"
#include "onering/core/error.hpp"
#include "onering/core/knn_index.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <limits>
#include <vector>

namespace onering {

namespace {

using V3 = Eigen::Vector3d;
using VH = OpenMesh::VertexHandle;
using FH = OpenMesh::FaceHandle;

using detail::point;

// The face (a, b, c)'s area vector dotted with the sum of its corners' normals: negative when the
// face points against them.
double agreement(const Mesh& m, std::span<const std::uint32_t> point_of, std::span<const V3> normals, VH a, VH b,
                 VH c) {
  const V3 n = (point(m, b) - point(m, a)).cross(point(m, c) - point(m, a));
  return n.dot(normals[point_of[static_cast<std::size_t>(a.idx())]] + normals[point_of[static_cast<std::size_t>(b.idx())]] +
               normals[point_of[static_cast<std::size_t>(c.idx())]]);
}

// Triangles judged by their corners' analysis normals.
class Judge {
 public:
  Judge(const Mesh& m, std::span<const std::uint32_t> point_of, std::span<const V3> normals)
      : m_(m), point_of_(point_of), normals_(normals) {}

  [[nodiscard]] const V3& normal(VH v) const { return normals_[point_of_[static_cast<std::size_t>(v.idx())]]; }

  // Against the sum of its corners' normals. A degenerate triangle counts as against here: a move
  // must not trade a folded face for a flat one.
  [[nodiscard]] bool bad(VH a, VH b, VH c) const { return !(agreement(m_, point_of_, normals_, a, b, c) > 0); }
  [[nodiscard]] bool bad(FH f) const {
    auto it = m_.cfv_begin(f);
    const VH a = *it, b = *++it, c = *++it;
    return bad(a, b, c);
  }

  // Worst dot of the unit face normal with a corner's normal; -2 when degenerate.
  [[nodiscard]] double worth(VH a, VH b, VH c) const {
    V3 n = (point(m_, b) - point(m_, a)).cross(point(m_, c) - point(m_, a));
    const double len = n.norm();
    if (!(len > 0)) return -2;
    n /= len;
    return std::min({n.dot(normal(a)), n.dot(normal(b)), n.dot(normal(c))});
  }

 private:
  const Mesh& m_;
  std::span<const std::uint32_t> point_of_;
  std::span<const V3> normals_;
};

}  // namespace

std::size_t count_faces_against(const Mesh& m, std::span<const std::uint32_t> point_of,
                                std::span<const Eigen::Vector3d> normals) {
  std::size_t count = 0;
  for (const auto f : m.faces()) {
    auto it = m.cfv_begin(f);
    const auto a = *it, b = *++it, c = *++it;
    count += agreement(m, point_of, normals, a, b, c) < 0;
  }
  return count;
}

FoldRepairReport repair_folds(Mesh& m, std::span<const std::uint32_t> point_of, std::span<const Eigen::Vector3d> normals,
                              const FoldRepairParams& p) {
  ONERING_ASSERT(point_of.size() == m.n_vertices());
  FoldRepairReport r;
  r.against_before = r.against_after = count_faces_against(m, point_of, normals);
  if (!p.enabled || r.against_before == 0 || m.n_vertices() < 5) return r;
  const Judge judge(m, point_of, normals);
  const std::vector<V3> pos = mesh_positions(m);
  const KnnIndex index(pos);
  const std::size_t k = std::min(p.candidates + 1, pos.size());
  std::vector<std::uint32_t> near(k);
  std::vector<double> d2(k);
  // Buffers reused by every move.
  std::vector<FH> star;
  std::vector<VH> ring;
  std::vector<std::array<VH, 3>> ears;
  for (int round = 0; round < p.rounds; ++round) {
    std::size_t moved = 0;
    for (const VH v : m.vertices()) {
      star.clear();
      int before = 0;
      for (const FH f : m.vf_range(v)) {
        star.push_back(f);
        before += judge.bad(f);
      }
      if (before == 0) continue;
      // v's ring, in the order of its faces (v, w_i, w_i+1).
      ring.clear();
      const auto h0 = m.halfedge_handle(v);
      auto h = h0;
      do {
        ring.push_back(m.to_vertex_handle(h));
        h = m.opposite_halfedge_handle(m.prev_halfedge_handle(h));
      } while (h != h0 && ring.size() <= star.size());
      if (ring.size() != star.size() || ring.size() < 3) continue;
      // 1. The star without v, by ear clipping: an ear (w_i-1, w_i, w_i+1) winds like the faces it
      // replaces; its diagonal must not be an edge of the mesh already.
      ears.clear();
      int after = 0;
      bool closed = true;
      while (ring.size() > 3) {
        std::size_t best = ring.size();
        double best_worth = -std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i < ring.size(); ++i) {
          const VH a = ring[(i + ring.size() - 1) % ring.size()], b = ring[i], c = ring[(i + 1) % ring.size()];
          if (m.find_halfedge(a, c).is_valid()) continue;
          const double w = judge.worth(a, b, c);
          if (w > best_worth) best_worth = w, best = i;
        }
        if (best == ring.size()) {
          closed = false;
          break;
        }
        const std::size_t n = ring.size();
        ears.push_back({ring[(best + n - 1) % n], ring[best], ring[(best + 1) % n]});
        ring.erase(ring.begin() + static_cast<std::ptrdiff_t>(best));
      }
      if (!closed) continue;
      ears.push_back({ring[0], ring[1], ring[2]});
      for (const auto& e : ears) after += judge.bad(e[0], e[1], e[2]);
      if (after >= before) continue;  // the target face adds no bad face, so this cannot pay
      // 2. The nearest face around v's nearest vertices (its star excluded) whose split keeps
      // all three faces with their corners' normals.
      const V3& pv = pos[static_cast<std::size_t>(v.idx())];
      const std::size_t found = index.nearest(pv, k, near.data(), d2.data());
      auto sound_split = [&](FH f) {
        if (std::find(star.begin(), star.end(), f) != star.end()) return false;
        auto it = m.cfv_begin(f);
        const VH x = *it, y = *++it, z = *++it;
        return !judge.bad(x, y, v) && !judge.bad(y, z, v) && !judge.bad(z, x, v);
      };
      FH target;
      double target_d = std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j < found; ++j)
        if (near[j] != static_cast<std::uint32_t>(v.idx()))
          detail::nearest_face_around(m, m.vertex_handle(static_cast<int>(near[j])), pv, sound_split, target, target_d);
      if (!target.is_valid()) continue;
      // The move: v's star out, the ears in, v into the target face.
      for (const FH f : star) m.delete_face(f, false);
      ONERING_ASSERT(m.is_isolated(v));
      for (const auto& e : ears)
        if (!m.add_face(e[0], e[1], e[2]).is_valid()) throw InternalError("fold repair: an ear could not be added");
      m.split(target, v);
      ++moved;
    }
    r.moved += moved;
    r.rounds = round + 1;
    if (moved == 0) break;
  }
  m.garbage_collection();
  r.against_after = count_faces_against(m, point_of, normals);
  return r;
}

}  // namespace onering
