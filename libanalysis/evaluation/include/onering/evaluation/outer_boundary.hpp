#pragma once
/// \file outer_boundary.hpp
/// The part of a closed truth mesh that bounds its solid. Where two parts of a mesh pass through
/// each other (cow.off's tail passes through its rump), the faces of one that lie inside the other
/// are inside the object: no scanner sees them, no contour slice of the solid crosses them, and
/// their "outward" normal points into the solid. The benches that score against outward truth
/// (`bench orient`, `bench reconstruct`) sample and score this part only (docs/decisions.md,
/// "The truth's outer boundary").

#include "onering/evaluation/reference_surface.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace onering::evaluation {

struct OuterBoundary {
  ReferenceSurface surface;               ///< the faces kept, with the input's vertices (same indices)
  std::vector<std::uint32_t> kept_faces;  ///< index in the input of each face of `surface`
  std::size_t interior_faces = 0;         ///< faces dropped
  double interior_area_share = 0;         ///< their share of the input's area
  std::size_t intersecting_faces = 0;     ///< faces that cross a face they share no vertex with
};

/// Drops each face whose outer side lies inside the solid (InsideSolid at its centroid). The faces
/// within a few rings of a face that crosses another are tested one by one; the edge-connected
/// regions beyond them by the vote of three of their faces. A mesh that does not intersect itself
/// costs three winding numbers, O(F), beyond the search for crossing faces (a uniform grid of the
/// faces' boxes).
OuterBoundary outer_boundary(const ReferenceSurface& mesh);

}  // namespace onering::evaluation
