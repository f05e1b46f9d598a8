#pragma once
/// \file embedding_input.hpp
/// What the spherical embedding can take: the points of one closed surface of genus 0. A sphere
/// triangulation exists for any input, so nothing downstream would notice a wrong input; it is
/// refused here instead, with the case named (docs/reconstruction.md, "Inputs it refuses"):
/// - several components: the one-ring graph falls apart into more than one sizeable piece
///   (pieces below `min_component` points are stray points: they are not embedded but
///   inserted into the finished mesh);
/// - open: a connected run of boundary points, points whose one-ring leaves a gap wider than
///   `boundary_gap_deg` about them (the 3-D angle at the point between two consecutive ring
///   neighbours: a rim point's ring is a half-disk), at least `min_boundary_run` long (points
///   up to two graph steps apart are one run). Measured in the ring's own order, not in a
///   tangent plane: on a part thinner than the ring, any plane sees a false gap;
/// - handles (genus > 0): the level sets of the geodesic distance from one point, cut into
///   bands `level_width` mean edge lengths wide, split and merge again. On a genus-0 surface
///   the bands' components form a tree (a split never merges again); every independent cycle of
///   that graph is a handle, counted when both of its branches (the bands strictly between the
///   cycle's lowest and highest band, on either side) hold at least `min_handle_points` points.

#include "onering/analysis/point_analysis.hpp"
#include "onering/reconstruct/neighbourhood_graph.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace onering {

struct EmbeddingInputParams {
  std::size_t min_component = 20;  ///< smaller components are stray points, not surfaces
  double boundary_gap_deg = 150;   ///< a one-ring gap wider than this makes a boundary point
  std::size_t min_boundary_run = 10;  ///< connected boundary points that make a hole
  double level_width = 3;          ///< level-set band width, in mean graph edge lengths
  std::size_t min_handle_points = 10;  ///< points on each branch of a counted handle
};

enum class InputProblem : std::uint8_t { None, SeveralComponents, Open, Handles, TooFewPoints };

struct EmbeddingInput {
  InputProblem problem = InputProblem::None;
  std::string reason;                   ///< one line naming the case (empty when None)
  std::vector<std::uint8_t> embedded;   ///< N: 1 for the points of the main component
  std::uint32_t start = 0;              ///< lowest-index point of the main component
  std::size_t components = 0;           ///< components of the graph, stray ones included
  std::size_t sizeable_components = 0;  ///< components of at least min_component points
  std::size_t main_points = 0;          ///< points of the main component
  std::size_t stray_points = 0;         ///< distinct points outside it
  std::size_t boundary_points = 0;      ///< points with a one-ring gap
  std::size_t longest_boundary_run = 0;  ///< largest connected set of them
  std::size_t handles = 0;               ///< counted cycles of the level-set graph
  std::size_t level_cycles = 0;          ///< all its independent cycles, small ones included
};

/// Checks that the analysed points are one closed genus-0 surface.
/// \pre analysis.size() == positions.size() == graph.size(); normals of the analysis are unit.
EmbeddingInput check_embedding_input(const NeighbourhoodGraph& graph, std::span<const Eigen::Vector3d> positions,
                                     const PointAnalysis& analysis, const EmbeddingInputParams& params = {});

/// The largest 3-D angle at point i between consecutive neighbours of its one-ring (in ring
/// order, the last and the first included), radians; 2 pi for a ring of fewer than 2 points.
double ring_gap(std::span<const Eigen::Vector3d> positions, const PointAnalysis& analysis, std::size_t i);

}  // namespace onering
