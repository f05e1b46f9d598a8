#pragma once
/// \file spherical_embedding.hpp
/// The watertight genus-0 reconstruction of section 8.1 ("Surface reconstruction via sphere
/// embedding"), the public entry point: from a point set and its oriented analysis to a closed
/// triangle mesh whose vertices are the input points.
///
/// The steps, each a unit of its own (docs/reconstruction.md, "Spherical embedding"):
/// 0. the symmetrised one-ring graph (neighbourhood_graph.hpp) and the input check
///    (embedding_input.hpp: one component, closed, genus 0, or a refusal);
/// 1. two disks grown from the ends of a graph diameter, and the band between them
///    (disk_growing.hpp);
/// 2. the band ordered around a circle by Isomap (isomap_equator.hpp);
/// 3. the points on the unit sphere (sphere_placement.hpp);
/// 4. their convex hull by Qhull, and the points the hull left out inserted (convex_hull.hpp);
/// 5. the hull's triangles back on the 3-D points, improved by edge swaps (edge_swaps.hpp), the
///    vertices of folded patches moved into sound faces (fold_repair.hpp) and the swaps run again;
/// 6. outward orientation (positive signed volume) and vertex normals.
/// Mesh vertex v is the v-th distinct input point (PointAnalysis::first_of[i] == i) in input
/// order; every one of them is a vertex, and the mesh has no other vertex.

#include "onering/analysis/point_analysis.hpp"
#include "onering/core/mesh.hpp"
#include "onering/core/point_set.hpp"
#include "onering/core/run_control.hpp"
#include "onering/reconstruct/edge_swaps.hpp"
#include "onering/reconstruct/embedding_input.hpp"
#include "onering/reconstruct/fold_repair.hpp"
#include "onering/reconstruct/isomap_equator.hpp"
#include "onering/reconstruct/sphere_placement.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace onering {

/// Every parameter of the reconstruction, by step; the defaults are the documented choices.
struct SphericalEmbeddingParams {
  EmbeddingInputParams input;        ///< step 0: what is refused
  IsomapParams isomap;               ///< step 2
  SpherePlacementParams placement;   ///< step 3
  EdgeSwapParams swaps;              ///< step 5
  FoldRepairParams folds;            ///< step 5, after the swaps
  int fold_cycles = 3;               ///< fold repair + swaps, until no vertex moves or this many times
  /// Step 4: a point the hull left out (or a stray point) goes into the nearest face around
  /// this many of its nearest vertices.
  std::size_t insertion_candidates = 16;
  /// Report: a mesh edge longer than this many times the local point spacing is "long".
  double long_edge_ratio = 3;
};

/// Time per step, seconds.
struct EmbeddingTimes {
  double graph = 0, check = 0, disks = 0, isomap = 0, placement = 0, hull = 0, insertion = 0, swaps = 0, finish = 0;
  [[nodiscard]] double total() const { return graph + check + disks + isomap + placement + hull + insertion + swaps + finish; }
};

/// What the reconstruction did and what the mesh is.
struct EmbeddingReport {
  // the input
  std::size_t points = 0;        ///< input points N
  std::size_t distinct = 0;      ///< distinct points (= vertices of the mesh)
  std::size_t stray_points = 0;  ///< distinct points outside the main component, inserted at the end
  EmbeddingInput input;          ///< the input check (components, boundary, handles)
  // disks, equator, sphere
  std::size_t north = 0, south = 0, band = 0;
  double diameter = 0;                 ///< geodesic distance between the two seeds
  double equator_eigen_ratio = 0;      ///< lambda_2 / lambda_1 of the Isomap (1: a round loop)
  double equator_largest_gap = 0;      ///< radians
  std::size_t landmarks = 0;
  SpherePlacement sphere_stats;        ///< its `sphere` member is moved into the result
  // hull
  std::size_t hull_faces = 0;
  std::size_t hull_missing = 0;  ///< points that were no hull vertex (near-duplicates on the sphere)
  bool hull_joggled = false;
  // swaps and the mesh
  EdgeSwapReport swaps;          ///< both swap passes (before and after the fold repair)
  FoldRepairReport folds;
  std::size_t vertices = 0, faces = 0, edges = 0;
  std::size_t boundary_edges = 0, non_manifold_edges = 0, non_manifold_vertices = 0, unreferenced_vertices = 0;
  long euler = 0;                       ///< V - E + F (2 for a closed genus-0 mesh)
  std::size_t faces_against_normals = 0;  ///< faces whose normal points against their corners' analysis normals
  std::size_t edges_not_in_graph = 0;     ///< mesh edges that are not one-ring graph edges
  double mean_edge_ratio = 0, max_edge_ratio = 0;  ///< edge length / local point spacing
  std::size_t long_edges = 0;                      ///< edges above long_edge_ratio
  double long_edge_ratio = 0;                      ///< the params' long_edge_ratio
  bool reversed = false;                           ///< faces turned over to make the volume positive
  double volume = 0;                               ///< signed volume of the result (> 0)
  EmbeddingTimes seconds;
};

struct SphericalEmbedding {
  Mesh mesh;                            ///< closed, outward, vertex normals set
  std::vector<Eigen::Vector3d> sphere;  ///< N: each input point's position on the unit sphere
  EmbeddingReport report;
};

/// Reconstructs the closed genus-0 surface through the points.
/// \pre analysis.size() == points.size(); the analysis is oriented outward (orient_normals then
///      apply_orientation).
/// \throws InputError (one line naming the case and pointing to `onering repair`) for input it
///         cannot handle: several components, an open surface, handles (genus > 0).
SphericalEmbedding spherical_embedding(const PointSet& points, const PointAnalysis& analysis,
                                       const SphericalEmbeddingParams& params = {}, const RunControl& control = {});

/// The cannot-reconstruct message for a failed input check ("cannot reconstruct: REASON").
std::string refusal_message(const EmbeddingInput& check);

}  // namespace onering
