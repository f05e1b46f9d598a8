#pragma once
/// \file neighbourhood_graph.hpp
/// The one-rings as a graph over the points (section 8: "using the local neighborhoods as the
/// graph structure"), the structure every application of section 8 walks.
///
/// One-rings are chosen per point and need not agree: j may be in i's ring while i is not in
/// j's. The graph is their symmetrisation: i ~ j when either ring holds the other. Each edge
/// records whether it is mutual (in both rings) or one-sided; one-sided edges are kept, because
/// the side that dropped the edge often dropped it for a better-shaped ring, not because the
/// points are not neighbours (docs/reconstruction.md, "One-sided ring edges"). Exact duplicates
/// (PointAnalysis::first_of) are not vertices of the graph: they have no edges, and algorithms
/// give them their first copy's result.

#include "onering/analysis/point_analysis.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace onering {

/// Symmetric adjacency in CSR form over N points (input order).
struct NeighbourhoodGraph {
  std::vector<std::uint32_t> offsets{0};  ///< N + 1 entries
  std::vector<std::uint32_t> targets;     ///< neighbours of i: targets[offsets[i] .. offsets[i + 1]), ascending
  std::vector<std::uint8_t> mutual;       ///< per entry: 1 when the edge is in both one-rings

  [[nodiscard]] std::size_t size() const { return offsets.size() - 1; }
  [[nodiscard]] std::size_t degree(std::size_t i) const { return offsets[i + 1] - offsets[i]; }
  [[nodiscard]] std::span<const std::uint32_t> neighbours(std::size_t i) const {
    return {targets.data() + offsets[i], degree(i)};
  }
  /// Number of undirected edges.
  [[nodiscard]] std::size_t edge_count() const { return targets.size() / 2; }
};

/// The symmetrised one-ring graph of an analysis. Self-loops and edges to exact duplicates'
/// copies are left out. O(N * ring size).
NeighbourhoodGraph neighbourhood_graph(const PointAnalysis& analysis);

/// The mean length of the graph's edges: the point spacing the one-rings measure (each
/// undirected edge once). 0 for a graph without edges.
double mean_edge_length(const NeighbourhoodGraph& graph, std::span<const Eigen::Vector3d> positions);

/// Connected components of the graph: a label per point (copies get their first's label), and
/// the count. Labels are numbered in order of each component's first point.
struct Components {
  std::vector<std::uint32_t> label;
  std::size_t count = 0;
};
Components connected_components(const NeighbourhoodGraph& graph, const PointAnalysis& analysis);

}  // namespace onering
