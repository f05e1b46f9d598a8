#pragma once
/// \file edge_swaps.hpp
/// Section 8.1, step 5: "The mesh is a Delaunay triangulation on the sphere; when we move the
/// vertices back to their original positions in 3D the triangles will no longer be Delaunay. We
/// therefore run an edge-swap optimization to improve the triangulation."
///
/// An edge (a, b) between the faces (a, b, c) and (b, a, d) may be swapped for (c, d). OpenMesh's
/// is_flip_ok checks topology only (c != d, and c-d not an edge yet); the geometry is judged
/// here. A pair of faces is *sound* when every face normal is within `max_normal_deg` of the
/// analysis normals of its three corners and the two faces' normals are within
/// `max_fold_deg` of each other (no fold across the surface). The criterion, in order:
/// 1. Untangling: a pair with a face against its corners' normals is swapped when the swapped
///    pair's worst face is better (judged on the faces alone, so that the worst face of the
///    mesh never gets worse and untangling cannot cycle).
/// 2. Soundness: a sound pair is never swapped into an unsound one.
/// 3. One-ring edges: an edge of the one-ring graph replaces one that is not in it, and is not
///    replaced by one that is not.
/// 4. Delaunay in 3-D: otherwise, swapped when the two angles opposite the edge sum to more than
///    pi (each measured in its own face).
/// Edges are processed from a queue (all edges in index order first, then the four edges around
/// every swap), single-threaded and deterministic, until the queue is empty or the swap budget
/// is spent.

#include "onering/core/mesh.hpp"
#include "onering/reconstruct/neighbourhood_graph.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <span>

namespace onering {

struct EdgeSwapParams {
  double max_normal_deg = 60;  ///< a face normal further than this from a corner's normal is unsound
  double max_fold_deg = 120;   ///< two adjacent faces whose normals differ by more than this fold
  bool prefer_ring_edges = true;  ///< rule 3
  /// The 3-D Delaunay rule need not terminate on a curved surface: swaps stop after this many
  /// per edge of the mesh.
  double swap_budget = 20;
};

struct EdgeSwapReport {
  std::size_t untangling = 0;  ///< swaps by rule 1
  std::size_t ring = 0;        ///< swaps by rule 3
  std::size_t delaunay = 0;    ///< swaps by rule 4
  std::size_t refused = 0;     ///< swaps the topology allowed but rule 2 refused
  bool budget_spent = false;
  [[nodiscard]] std::size_t total() const { return untangling + ring + delaunay; }
  /// Adds another pass's counts (the budget is spent when either's was).
  EdgeSwapReport& operator+=(const EdgeSwapReport& o) {
    untangling += o.untangling;
    ring += o.ring;
    delaunay += o.delaunay;
    refused += o.refused;
    budget_spent = budget_spent || o.budget_spent;
    return *this;
  }
};

/// Swaps edges of a closed triangle mesh in place. Vertex v of the mesh is input point
/// point_of[v]: its graph vertex and the index of its normal.
/// \pre point_of.size() == mesh.n_vertices(); normals are unit, outward.
EdgeSwapReport swap_edges(Mesh& mesh, std::span<const std::uint32_t> point_of, const NeighbourhoodGraph& graph,
                          std::span<const Eigen::Vector3d> normals, const EdgeSwapParams& params = {});

/// Whether the one-ring graph has the edge (i, j) (binary search in i's sorted neighbours).
bool has_graph_edge(const NeighbourhoodGraph& graph, std::uint32_t i, std::uint32_t j);

}  // namespace onering
