#pragma once
/// \file reference_surface.hpp
/// A triangle mesh as ground truth (paper section 7.2): its faces with normals and areas, and the
/// normals the paper compares against, area-weighted vertex normals ("deliberately calculated
/// using an area-weighted average, not the angle-weighted one we use, in an attempt to reduce
/// bias"). Built from the project's TriangleSoup (onering/core/mesh.hpp); degenerate triangles
/// are dropped by the referee's rule.

#include "onering/core/mesh.hpp"

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <vector>

namespace onering {

/// A soup's non-degenerate faces with derived geometry, struct-of-arrays.
struct ReferenceSurface {
  std::vector<Eigen::Vector3d> positions;           ///< V vertex positions
  std::vector<std::array<std::uint32_t, 3>> faces;  ///< F triangles, indices into positions
  std::vector<Eigen::Vector3d> face_normals;        ///< F unit normals, (b - a) x (c - a) direction
  std::vector<double> face_areas;                   ///< F areas, > 0
  /// V area-weighted vertex normals: sum over incident faces of area * face normal, normalised.
  /// The zero vector for a vertex that no face references, or whose incident faces cancel.
  std::vector<Eigen::Vector3d> vertex_normals;
  std::size_t degenerate_faces_dropped = 0;  ///< triangles dropped as degenerate

  [[nodiscard]] std::size_t vertex_count() const { return positions.size(); }
  [[nodiscard]] std::size_t face_count() const { return faces.size(); }
  /// True when vertex i has an area-weighted normal (it is referenced and its faces do not cancel).
  [[nodiscard]] bool has_vertex_normal(std::size_t i) const { return vertex_normals[i].squaredNorm() > 0; }
  /// Mean length of the faces' edges (each edge counted once per face that has it).
  [[nodiscard]] double mean_edge_length() const;
  /// Length of the diagonal of the vertices' axis-aligned bounding box.
  [[nodiscard]] double bounding_box_diagonal() const;
};

/// The soup's faces with their normals, areas and area-weighted vertex normals. A triangle is
/// dropped as degenerate when two of its indices are equal or when twice its area is at most
/// 1e-14 times the largest one (the referee's rule, ../shared/peers).
/// \pre every index is < soup.positions.size().
ReferenceSurface make_reference_surface(TriangleSoup soup);

/// The same surface with new vertex positions (same count): faces kept, normals and areas
/// recomputed; faces that became degenerate are dropped.
ReferenceSurface with_positions(const ReferenceSurface& surface, std::vector<Eigen::Vector3d> positions);

/// io::read_mesh, then make_reference_surface.
/// \throws InputError as read_mesh, and "FILE: mesh has no faces: every face is degenerate".
ReferenceSurface read_reference_surface(const std::filesystem::path& file);

}  // namespace onering
