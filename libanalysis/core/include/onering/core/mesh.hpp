#pragma once
/// \file mesh.hpp
/// The project's mesh type, shared by I/O, evaluation and libreconstruct (docs/decisions.md,
/// "One mesh type").
///
/// - Mesh: OpenMesh's TriMesh with double-precision points and normals. It is what
///   libreconstruct builds, edits (edge swaps) and returns, and what downstream tools get. A
///   halfedge mesh holds manifold connectivity only.
/// - TriangleSoup: triangles as index triples over a point array, in the points' order. This is
///   what a mesh file holds before it is interpreted, and what the one-ring soup is; it may be
///   non-manifold. mesh_from_soup() turns it into a Mesh and says what it had to change.

#include "onering/core/point_set.hpp"

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace onering {

/// OpenMesh traits of Mesh: double points and normals, status flags for edits (flips, deletions).
struct MeshTraits : public OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
  VertexAttributes(OpenMesh::Attributes::Normal | OpenMesh::Attributes::Status);
  FaceAttributes(OpenMesh::Attributes::Normal | OpenMesh::Attributes::Status);
  EdgeAttributes(OpenMesh::Attributes::Status);
  HalfedgeAttributes(OpenMesh::Attributes::PrevHalfedge | OpenMesh::Attributes::Status);
};

/// The project's mesh: a manifold triangle mesh, double precision.
using Mesh = OpenMesh::TriMesh_ArrayKernelT<MeshTraits>;

/// Triangles over a point array (V positions, F index triples). Faces may share vertices in any
/// way, including non-manifold; `precision` is that of the source, kept by the writers.
struct TriangleSoup {
  std::vector<Eigen::Vector3d> positions;           ///< V positions
  std::vector<std::array<std::uint32_t, 3>> faces;  ///< F triangles, counter-clockwise seen from outside
  Precision precision = Precision::Float64;

  [[nodiscard]] std::size_t vertex_count() const { return positions.size(); }
  [[nodiscard]] std::size_t face_count() const { return faces.size(); }
};

/// Polygons (each at least 3 indices < positions.size()) fan-triangulated into a soup:
/// (v0, v1, ..., vm) -> (v0, vi, vi+1). \pre the indices are in range.
TriangleSoup triangulate_polygons(std::vector<Eigen::Vector3d> positions,
                                  std::span<const std::vector<std::uint32_t>> polygons);

/// Edges and vertices of a soup that a manifold mesh cannot hold as they are.
struct SoupTopology {
  std::size_t boundary_edges = 0;         ///< edges of exactly one face
  std::size_t non_manifold_edges = 0;     ///< edges of three or more faces
  std::size_t inconsistent_edges = 0;     ///< edges of two faces that traverse it the same way
  std::size_t non_manifold_vertices = 0;  ///< vertices whose faces form more than one fan
  std::size_t unreferenced_vertices = 0;  ///< vertices of no face
};

/// Counts the soup's boundary, non-manifold and inconsistently oriented edges and its
/// non-manifold vertices. O(F log F).
SoupTopology soup_topology(const TriangleSoup& soup);

/// What mesh_from_soup changed to make the soup a manifold Mesh.
struct SoupToMeshReport {
  std::size_t faces_added = 0;
  std::size_t vertices_duplicated = 0;  ///< extra copies made at complex edges and vertices
  std::size_t faces_dropped = 0;        ///< faces with a repeated index (not representable)
};

/// A Mesh with the soup's vertices (vertex i = soup point i, in order) and faces. Where a face
/// cannot be added as it is (it would make an edge or vertex non-manifold), its vertices are
/// duplicated, as OpenMesh's own importer does, so every face with three distinct indices is
/// kept; duplicates come after the soup's points. Vertex normals are not set.
Mesh mesh_from_soup(const TriangleSoup& soup, SoupToMeshReport* report = nullptr);

/// The faces of a Mesh as a soup over its vertices (vertex handle index = point index).
TriangleSoup soup_from_mesh(const Mesh& mesh);

/// Positions of a Mesh's vertices as Eigen vectors, in handle order.
std::vector<Eigen::Vector3d> mesh_positions(const Mesh& mesh);

}  // namespace onering
