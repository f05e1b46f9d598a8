#pragma once
// Building the 3-D mesh of the spherical embedding (spherical_embedding.cpp): the hull's faces
// over the input points, points the hull left out inserted into the nearest face, orientation
// and vertex normals. Private to libreconstruct.

#include "onering/core/mesh.hpp"

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace onering::detail {

/// Vertex v's position as an Eigen vector.
inline Eigen::Vector3d point(const Mesh& m, OpenMesh::VertexHandle v) {
  const Mesh::Point& p = m.point(v);
  return {p[0], p[1], p[2]};
}

/// Among the faces around vertex u that `accept` takes, keeps in (best, best_d) the one nearest
/// to p (squared distance; ties: the lower face index). Called for each candidate vertex in turn.
template <class Accept>
void nearest_face_around(const Mesh& m, OpenMesh::VertexHandle u, const Eigen::Vector3d& p, Accept&& accept,
                         OpenMesh::FaceHandle& best, double& best_d);

/// A Mesh with one vertex per entry of `positions` (in order) and the given faces, added in
/// breadth-first order over shared edges so that every add_face extends one patch.
/// \throws InternalError when a face cannot be added (the faces are not a closed manifold).
Mesh mesh_from_closed_faces(std::span<const Eigen::Vector3d> positions,
                            std::span<const std::array<std::uint32_t, 3>> faces);

/// Inserts each isolated vertex of `insert` into the face nearest to it in 3-D among the faces
/// around its `candidates` nearest vertices that already have faces (1-to-3 split); vertices
/// are taken in the given order, so each can land next to one inserted before it. Returns, per
/// inserted vertex, the three corners of the face it split.
std::vector<std::array<std::uint32_t, 3>> insert_vertices(Mesh& mesh, std::span<const std::uint32_t> insert,
                                                          std::size_t candidates);

/// Squared distance from p to the triangle (a, b, c).
double distance2_to_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                             const Eigen::Vector3d& c);

template <class Accept>
void nearest_face_around(const Mesh& m, OpenMesh::VertexHandle u, const Eigen::Vector3d& p, Accept&& accept,
                         OpenMesh::FaceHandle& best, double& best_d) {
  for (const auto fh : m.vf_range(u)) {
    if (!accept(fh)) continue;
    auto fv = m.cfv_begin(fh);
    const Eigen::Vector3d a = point(m, *fv), b = point(m, *++fv), c = point(m, *++fv);
    const double d = distance2_to_triangle(p, a, b, c);
    if (d < best_d || (d == best_d && fh.idx() < best.idx())) best_d = d, best = fh;
  }
}

/// Signed volume of a closed mesh (positive when its faces wind counter-clockwise seen from outside).
double signed_volume(const Mesh& mesh);

/// The same mesh with every face's winding reversed (vertices unchanged).
Mesh reversed(const Mesh& mesh);

}  // namespace onering::detail
