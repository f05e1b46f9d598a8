#pragma once
/// \file sphere_placement.hpp
/// Section 8.1, step 3: the points on the unit sphere (Saba et al. 2005, modified as the paper
/// describes: "placing each point at the (weighted) center of its local neighborhood instead of
/// the one ring of a mesh").
///
/// 1. The equator: each band point on the great circle z = 0 at its Isomap angle.
/// 2. The weighted centre of a point: the mean value coordinates of the point in its own
///    one-ring (Floater 2003, with the 3-D angles between consecutive ring neighbours), plus a
///    small share (`graph_share`) spread over all its graph neighbours so that every point stays
///    tied to the equator. Mean value weights reproduce a point's neighbourhood where the
///    placement is locally affine, and do not depend on the ring's direction, so a normal the
///    orientation got wrong does not enter the sphere. (Uniform and inverse-distance weights
///    over the symmetrised graph are kept as options; they fold far more, see
///    docs/reconstruction.md.)
/// 3. The hemispheres: each disk's other points are seeded by the planar embedding of the disk
///    into the unit disk, the band on the rim, every point at its weighted centre (one sparse
///    solve, BiCGSTAB with an incomplete LU: the fixed point the plain iteration needs
///    O(diameter^2) sweeps to reach), lifted to its hemisphere by inverse stereographic
///    projection.
/// 4. The iteration: every non-band point moves to its weighted centre on the sphere and is
///    projected back onto it (Jacobi sweeps, so the result does not depend on the thread
///    count), until the largest move of a sweep is below `tolerance` times the mean spacing of
///    N points on the unit sphere, sqrt(4 pi / N), or after `max_sweeps`.
/// 5. Whole-sphere relaxation: `relaxation_sweeps` more sweeps with the band free as well, each
///    followed by re-centring (the centroid moved back to the origin, a first-order Moebius
///    normalisation), so that the seam at the equator relaxes without the sphere collapsing.
/// 6. Fold-overs: a fan triangle (i, r_k, r_k+1) of a point's one-ring (counter-clockwise about
///    the oriented normal) whose orientation on the sphere is reversed (det[x_i, x_a, x_b] <= 0).
///    If most are reversed the whole placement is mirrored. The folded points and their
///    neighbours are relaxed again, alone, round after round for as long as that lowers the
///    count (at most `untangle_rounds`); the rest go to the hull, which triangulates any
///    placement, and show up in 3-D as faces against the normals, which the edge swaps' first
///    rule swaps away (edge_swaps.hpp).

#include "onering/analysis/point_analysis.hpp"
#include "onering/core/run_control.hpp"
#include "onering/reconstruct/disk_growing.hpp"
#include "onering/reconstruct/isomap_equator.hpp"
#include "onering/reconstruct/neighbourhood_graph.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <span>
#include <vector>

namespace onering {

struct SpherePlacementParams {
  /// Weights of the weighted centre: mean value coordinates in the point's one-ring (step 2),
  /// or, over the symmetrised graph alone, 1 per neighbour (Tutte's barycentre) or the inverse
  /// of the 3-D distance.
  enum class Weights : std::uint8_t { Uniform, InverseDistance, MeanValue };
  Weights weights = Weights::MeanValue;
  /// Factor on the weight of a one-sided graph edge (in one of the two one-rings only), for the
  /// graph weights.
  double one_sided_weight = 1.0;
  /// MeanValue: the graph neighbours' share of the weight beside the ring's (0.01 folded least
  /// on the bundled models: 0.001 and 0.1 were no better).
  double graph_share = 0.01;
  /// Stopping rule of the hemisphere iteration (step 4): largest move of a sweep below this
  /// fraction of the mean spacing sqrt(4 pi / N) of N points on the unit sphere.
  double tolerance = 1e-3;
  int max_sweeps = 30;         ///< cap of the hemisphere iteration (more made no difference, docs)
  int relaxation_sweeps = 10;  ///< whole-sphere sweeps after it
  int untangle_rounds = 30;    ///< rounds of relaxing folded points and their neighbours
  /// Fan triangles wider than this at their point (degrees, in 3-D) span a gap of the ring, not
  /// a piece of surface, and are not tested for fold-overs.
  double max_fan_angle_deg = 150;
};

struct SpherePlacement {
  std::vector<Eigen::Vector3d> sphere;  ///< N unit vectors; zero for points outside the disks
  int sweeps = 0;                       ///< hemisphere sweeps run
  bool converged = false;               ///< the stopping rule was met before max_sweeps
  double last_move = 0;                 ///< largest move of the last sweep / mean spacing
  bool mirrored = false;                ///< the embedding was mirrored to keep the outward side out
  std::size_t fan_triangles = 0;        ///< fan triangles tested
  std::size_t foldovers_before = 0;     ///< reversed fan triangles before the untangling
  std::size_t foldovers = 0;            ///< reversed fan triangles left
  std::size_t folded_points = 0;        ///< points with a reversed fan triangle left
  /// Smallest chord between a point and its nearest graph neighbour on the sphere, relative to
  /// the mean spacing: how crowded the embedding became (thin parts crowd; the hull needs > 0).
  double min_spacing = 0;
};

/// Places the points of the two disks on the unit sphere.
/// \pre analysis.size() == graph.size() == positions.size(); the analysis' normals are oriented
///      outward and its rings counter-clockwise about them (apply_orientation).
SpherePlacement place_on_sphere(const NeighbourhoodGraph& graph, std::span<const Eigen::Vector3d> positions,
                                const PointAnalysis& analysis, const Hemispheres& disks, const Equator& equator,
                                const SpherePlacementParams& params = {}, const RunControl& control = {});

/// Reversed fan triangles of a placement (step 5's test): their count, the number of fan
/// triangles tested, and per point whether it has one (`folded`, N entries).
std::size_t count_foldovers(std::span<const Eigen::Vector3d> sphere, std::span<const Eigen::Vector3d> positions,
                            const PointAnalysis& analysis, double max_fan_angle_deg, std::vector<std::uint8_t>* folded,
                            std::size_t* tested = nullptr);

}  // namespace onering
