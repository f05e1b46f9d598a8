#pragma once
/// \file repair.hpp
/// Volumetric repair of the one-ring triangle soup into a watertight mesh of any genus
/// (section 8.1's Polymender step), by CGAL's 3D alpha wrapping (GPL-3+: this target is optional,
/// ONERING_WITH_CGAL). The wrap is guaranteed watertight, 2-manifold, orientable, free of
/// self-intersections and enclosing the input; its vertices are new points on an offset surface.
/// docs/reconstruction.md ("Repair") has the rule for alpha and offset and its measurements.

#include "onering/core/mesh.hpp"
#include "onering/core/run_control.hpp"

#include <cstddef>

namespace onering {

struct RepairParams {
  /// alpha (the radius of the ball that may not pass between the wrap and the input) in units of
  /// the mean one-ring spacing: large enough to close sampling gaps, small enough to keep
  /// concavities and handles.
  double alpha_spacings = 1.0;
  /// ... but at least this fraction of the bounding-box diagonal: the wrap's time grows with
  /// (size / alpha)^2, and below this its fidelity (measured: mean distance 0.016% of the
  /// diagonal at 0.5%) exceeds what a point set of that density needs. 0 turns the floor off.
  double min_alpha_diagonal = 0.005;
  /// offset (how far outside the input the wrap lies) as a fraction of alpha; it bounds how close
  /// the wrap can follow the input.
  double offset_fraction = 1.0 / 30.0;
  /// A wrap whose volume is below this fraction of the soup's (the volume it encloses with its
  /// oriented faces) leaked through a gap into a thin two-sided shell: alpha grows by
  /// alpha_growth and the wrap is run again, at most max_retries times.
  double leak_volume_ratio = 0.5;
  double alpha_growth = 1.5;
  int max_retries = 3;
};

struct RepairReport {
  double spacing = 0;            ///< the spacing alpha is measured in
  double alpha = 0, offset = 0;  ///< of the final wrap
  int attempts = 0;              ///< wraps run (1 + retries after a leak)
  bool leaked = false;           ///< the final wrap still looks like a leak (volume far too small)
  /// The volume the oriented soup encloses (its signed volume divided by how many times its
  /// overlapping fans cover the surface: soup area / wrap area), and the wrap's volume.
  double soup_volume = 0, volume = 0;
  bool outward = false;          ///< the wrap's faces are outward oriented
  std::size_t vertices = 0, faces = 0, components = 0;
  long euler = 0;                ///< V - E + F
  long genus = 0;                ///< sum over components of (2 - chi) / 2
  /// The returned mesh's own topology, counted on it (not assumed from CGAL's guarantee):
  /// boundary, non-manifold and inconsistently oriented edges, non-manifold vertices.
  std::size_t boundary_edges = 0, non_manifold_edges = 0, inconsistent_edges = 0, non_manifold_vertices = 0;
  double seconds = 0;
  /// True when the counts above are all zero and the mesh has faces: closed, 2-manifold, oriented.
  [[nodiscard]] bool watertight() const {
    return faces > 0 && boundary_edges == 0 && non_manifold_edges == 0 && inconsistent_edges == 0 &&
           non_manifold_vertices == 0;
  }
};

/// Wraps the soup (faces oriented outward, e.g. one_ring_soup of an oriented analysis) with alpha
/// and offset from `spacing` (the mean distance of points to their one-ring neighbours).
/// `control.progress` is called every ~200 ms during each wrap with an estimated fraction (CGAL
/// does not know how much is left); when it returns false the wrap stops and Cancelled is thrown.
/// \throws InputError when the soup has no faces, a non-finite vertex, or spacing is not positive.
Mesh repair_soup(const TriangleSoup& soup, double spacing, const RepairParams& params = {},
                 RepairReport* report = nullptr, const RunControl& control = {});

/// True when two faces of the mesh intersect other than at shared vertices or edges (CGAL's
/// Polygon_mesh_processing::does_self_intersect), for tests and benchmarks.
bool has_self_intersections(const Mesh& mesh);

}  // namespace onering
