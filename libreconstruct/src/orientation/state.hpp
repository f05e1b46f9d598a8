#pragma once
// What the steps of orient_normals share (orientation.cpp runs them in order; docs/
// reconstruction.md describes each): the inputs, the one-ring graph and its edge votes, and the
// signs as each step leaves them. One file per step:
//   edge_votes.cpp    1. spacing, the cloud's noise, the votes of the edges
//   propagation.cpp   2-3. consensus propagation and local refinement
//   outward.cpp       4. each component outward: volume, inward parts, cavities
//   visibility.cpp    5. thin parts, by the lines along the normals
//   single_points.cpp 6. single points against the winding around them
//   confidence.cpp    7. the result: small components, strays, conflicts flagged

#include "onering/core/run_control.hpp"
#include "onering/core/winding_tree.hpp"
#include "onering/reconstruct/neighbourhood_graph.hpp"
#include "onering/reconstruct/orientation.hpp"

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

namespace onering::detail {

using Triangle = WindingTree::Triangle;
class MinCut;

struct OrientState {
  OrientState(const PointSet& points, const PointAnalysis& analysis, const OrientationParams& params,
              const RunControl& run);

  const std::vector<Eigen::Vector3d>& pos;
  const PointAnalysis& a;
  const OrientationParams& p;
  const RunControl& control;
  std::size_t n;
  NeighbourhoodGraph g;

  // Step 1.
  std::vector<double> spacing;  ///< a point's spacing: its ring's mean edge (or its graph edges')
  double noise = 0;             ///< the cloud's noise, in spacings
  std::vector<double> vote;     ///< per graph edge (CSR, each undirected edge twice): > 0 same sign

  // Steps 2-6.
  std::vector<std::int8_t> sign;     ///< per point: +1 or -1 times the analysis normal (0: not yet)
  std::vector<std::uint32_t> seeds;  ///< the distinct points, most confident first

  // Step 4 on.
  Components comp;
  std::vector<std::vector<std::uint32_t>> members;  ///< per component, ascending
  std::vector<std::vector<Triangle>> soups;         ///< per component: its oriented fan soup
  std::vector<std::vector<std::uint32_t>> fans;     ///< ... where each point's fan begins in it
  std::vector<char> flip, ambiguous, large;         ///< per component

  // Steps 5-7.
  std::vector<std::int8_t> outward;  ///< visibility: +1 when +n_i is the clear side, -1 when -n_i is
  std::vector<std::uint32_t> met;    ///< with a reading: the point the other side's line met first
  std::vector<std::uint8_t> wound;   ///< the winding decided the point's sign (step 6)

  OrientationResult r;

  Eigen::Vector3d normal(std::size_t i) const { return sign[i] * a.normals[i]; }
  /// Rebuilds soups[c] and fans[c]: the triangles (i, r_k, r_k+1) of component c whose geometric
  /// normal agrees with i's oriented normal (so gaps and folded wedges are left out).
  void build_fan_soup(std::size_t c);
  /// The signed volume of component c's soup (rebuilt first) about its centroid, over the sum of
  /// its triangles' absolute contributions: positive when the normals point out of the volume it
  /// encloses (overlapping fans only scale it), close to 0 for a flat or otherwise open sheet.
  double volume_ratio(std::size_t c);
  WindingTree winding_tree(std::size_t c) const { return WindingTree(pos, soups[c], fans[c]); }
  /// The winding trees of the components of `points` (the others stay empty); with
  /// `rebuild_soups`, each of those components' soups is rebuilt first, under today's signs.
  std::vector<std::optional<WindingTree>> winding_trees_for(std::span<const std::uint32_t> points, bool rebuild_soups);
  /// Adds to `cut` the edges from i to its graph neighbours j > i, weighted by how much their
  /// vote agrees with their signs (0 where it is against them): the cuts of steps 4 and 5 turn
  /// regions over where this agreement is weakest.
  void add_agreement(MinCut& cut, std::uint32_t i) const;
  /// Point i's reading of its component's soup (oriented by sign, before the outward test): +1
  /// when i faces out of a closed part, -1 when it faces into one, 0 when it cannot tell (an open
  /// sheet, a thin part, readings under winding_min_reading in size). The caps shorten the offset
  /// on the side of +normal(i) (ahead) or -normal(i) (behind); lengths.
  double winding_reading(const WindingTree& tree, std::uint32_t i, double ahead_cap = INFINITY,
                         double behind_cap = INFINITY) const;
};

void vote_on_edges(OrientState& s);       // 1
void propagate_signs(OrientState& s);     // 2-3
void orient_outward(OrientState& s);      // 4
void turn_by_visibility(OrientState& s);  // 5
void turn_single_points(OrientState& s);  // 6
void finish_orientation(OrientState& s);  // 7

}  // namespace onering::detail
