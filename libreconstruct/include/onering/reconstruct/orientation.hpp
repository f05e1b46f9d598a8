#pragma once
/// \file orientation.hpp
/// Consistently outward normals over the one-ring graph (docs/reconstruction.md, "Orientation").
///
/// The analysis leaves every normal with a local sign convention. Here the signs are made
/// consistent by propagation over the symmetrised one-ring graph: each edge votes for "same" or
/// "opposite" by the dot product of its two normals, by the convexity of the bend between them,
/// and, where both rings hold the edge, by whether the two rings wind the same way around it;
/// votes are weighted by the points' confidence. Each connected component is then turned outward
/// by the signed volume of its oriented one-ring soup, and components enclosed by others
/// (cavities) by the parity of their nesting, tested with the generalised winding number; where
/// the volume cannot decide, the soup's winding off each point finds closed parts that face
/// inward. On parts thinner than a few spacings, where the rings reach round and a whole side can
/// turn over with every vote agreeing, the uncertain points read their outside off what the lines
/// along their normals meet, and a minimum cut of those readings against the votes turns such
/// regions back. Last, a single point whose normal points into the soup around it is turned over.

#include "onering/analysis/point_analysis.hpp"
#include "onering/core/param_table.hpp"
#include "onering/core/point_set.hpp"
#include "onering/core/run_control.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

namespace onering {

struct OrientationParams {
  /// Weight of the ring-winding vote of an edge against the dot product of its normals (both
  /// in [-1, 1]). The winding is combinatorial and survives where the normals turn sharply.
  double winding_weight = 0.5;
  /// Weight of the convexity vote, 4 (u . n_i)(-u . n_j) / |u|^2 clamped to [-1, 1], with
  /// u = p_j - p_i: positive
  /// when each point lies on the same side of the other's tangent plane, as it does for two
  /// normals on the same side of a bend. It decides at sharp edges, where n_i . n_j is near 0
  /// (measured on fandisk contour slices: 73% outward without it, 99.5% with weight 1; the clamp
  /// takes bunny noise_low from 99.57% to 99.99%).
  double convexity_weight = 1.0;
  /// Under noise an offset counts only beyond convexity_noise_clearance sigmas of a height
  /// difference (sqrt 2 times the cloud's noise), shrunk towards 0 by that much
  /// (docs/reconstruction.md, "Convexity under noise"). The cloud's noise is the median over the
  /// points of their ring's rms height over their tangent plane over sqrt 2, in ring spacings,
  /// less convexity_clean_noise: what clean samples show (curvature, slices), so that on them
  /// nothing changes.
  double convexity_noise_clearance = 2.0;
  double convexity_clean_noise = 0.1;
  /// On clean samples an edge longer than its ends' mean ring spacing h votes with weight
  /// (h / length)^this. The long edges are the ones that bridge a thin part: on the cow's contour
  /// slices the edges that join a slice's two sides across its horns and tail are 1.3-1.6x as
  /// long as the right ones beside them, and vote wrong. 1 took those slices from 422 to 385
  /// points wrong; 0 is off (docs/reconstruction.md, "Long edges").
  double edge_length_power = 1.0;
  /// Under noise the rings' edge lengths are the noise's, not the shape's (at the referee's
  /// noise_low the weighting cost the cow 104 points of 100 000), so the power fades linearly to 0
  /// as the cloud's noise (above, in spacings) rises from 0 to this; 0 keeps it at any noise.
  double edge_length_fade = 0.02;
  /// Confidence given to the analysis' least confident points, so that they still vote.
  double confidence_floor = 0.05;
  /// Sweeps of local refinement after the propagation (each point takes the sign its weighted
  /// neighbours vote for), until nothing changes.
  int refine_sweeps = 10;
  /// A component whose oriented soup's signed volume is below this fraction of the sum of its
  /// triangles' absolute contributions has no decided outside (a flat or open sheet): flagged.
  double min_volume_ratio = 0.05;
  /// Such a component may be two closed parts joined across a gap by a few noisy rings, one of
  /// them turned inward (the facing walls' normals agree). Each point then reads the winding
  /// number of the component's oriented fan soup at winding_offset of its ring spacings on both
  /// sides of it: a part facing outward winds m (the fans' overlap) inside and 0 outside, one
  /// facing inward 0 and -m, so (w_in + w_out) / (w_in - w_out) reads +1 on the first, -1 on the
  /// second, about 0 on an open sheet or across a thin part (readings under winding_min_reading
  /// in size do not count). The readings, inward_part_weight each on the scale of an edge's
  /// vote, go into a minimum cut with the edge votes; the inward side turns over, and the turn is
  /// kept when the component's outside is then decided. 0 turns it off.
  double inward_part_weight = 0.1;
  /// 3 spacings: at 2 a region turned over that is wider than that reads as facing out (the
  /// cow's contour slices, 414 -> 498 points inward through the visibility veto below); at 4
  /// the offset crosses a gap of 2 spacings into the other part (two noisy balls: 401 inward).
  double winding_offset = 3.0;
  double winding_min_reading = 0.5;
  /// Visibility (docs/reconstruction.md, "Visibility"): a point whose confidence is below
  /// visibility_max_confidence looks along both directions of its normal, from visibility_start
  /// to visibility_reach of its ring spacings in steps of visibility_step; the line meets a point
  /// when one lies within visibility_radius spacings of a step. When exactly one side meets a
  /// point, the other is read as the outside, and the reading is a vote of visibility_weight (on
  /// the scale of an edge's vote) in a minimum cut with the edge votes, which can turn over a
  /// whole region. 0 turns the step off.
  double visibility_weight = 0.1;
  /// Every point's price for turning over in that cut, so that a region without readings (most
  /// of a thick part) is not the cheap side of a border.
  double visibility_anchor = 0.003;
  double visibility_max_confidence = 0.5;
  double visibility_start = 1.5;
  double visibility_reach = 6.0;
  double visibility_step = 1.0;
  double visibility_radius = 0.75;
  /// With this test on, the first point a line meets decides its side, and it counts only when
  /// the graph joins it to the looking point within visibility_geodesic_ratio times their
  /// distance, plus one spacing: the far wall of a thin part is a walk round its rim
  /// (pi/2 times the distance across a round part), another part across a gap is far round (on
  /// knot1, where its tube passes close by itself, such lines read the outside as the inside and
  /// turned a tenth of its noisy points over). Points within two edges count as joined. Below
  /// pi/2 the rim no longer counts (1.5 took the cow's contour slices from 414 to 519 points
  /// inward); 0 turns the test off.
  double visibility_geodesic_ratio = 2.0;
  /// A reading against a point's sign is dropped when the point its line met faces back along
  /// the line (a wall seen from outside, or a thin part turned over whole) and the winding of
  /// the point's component's soup (read as for inward_part_weight) says the point faces out of
  /// a closed part: the line crossed a gap to another part that a few noisy rings join, or met
  /// the body's own tail at a concave junction.
  bool visibility_winding_veto = true;
  /// Last, a point whose normal disagrees with its neighbours' (mean dot product with its graph
  /// neighbours' normals below winding_check_dot) is turned over when its normal points into the
  /// soup of the fans around it: the soup's winding winding_offset spacings behind it is lower
  /// than in front of it by at least winding_check_jump. The soup has about three layers (each
  /// triangle lies in the fans of its three corners); where the offsets cross a thin part or
  /// reach into another part, fewer lie between them. Measured on bench orient (docs/
  /// reconstruction.md, "Single points against the winding"): a jump of 0.5 cost the cow 9-17
  /// points on each variant, 2.5 gains it 9 on its contour slices and costs 2 on its uniform case.
  /// A point the winding decides is not flagged by the conflict test below: its neighbours' votes
  /// were what it overruled.
  bool winding_check = true;
  double winding_check_dot = -0.15;
  double winding_check_jump = 2.5;
  /// Components with fewer points (stray points and clusters, e.g. points without a valid
  /// one-ring that no other ring takes in) are oriented as a block by their nearest points of the
  /// large components. Such a point is flagged unless its nearest large-component point is within
  /// stray_reach of their ring spacings and their normals' dot is at least stray_agreement.
  std::size_t min_component = 20;
  double stray_reach = 3.0;
  double stray_agreement = 0.9;
  /// A stray that agrees with its nearest large-component point but lies beyond the reach is
  /// confident by a confident stray among its stray_chain_neighbours nearest strays, under the
  /// same two tests (chains of strays along a contour slice's straight stretch). A stray that
  /// disagrees with its nearest large-component point, or that the conflict test flags, is never
  /// chained.
  std::size_t stray_chain_neighbours = 8;
  /// A point is flagged as not confidently oriented when the weighted vote of its neighbours for
  /// its final sign is below this fraction of their total weight (a local conflict).
  double min_agreement = 0.0;

  /// \throws ParameterError naming the first field outside its range.
  void validate() const;
};

/// Every field of OrientationParams with its value, for `onering params` and docs/parameters.md.
std::vector<ParamInfo> describe_orientation_params(const OrientationParams& p);

/// Sets the field `name` from text (`--orient-set name=value`).
/// \throws ParameterError for an unknown name or a value that does not parse.
void set_orientation_param(OrientationParams& p, std::string_view name, std::string_view value);

struct OrientationResult {
  std::vector<Eigen::Vector3d> normals;  ///< N unit normals, oriented (copies as their first)
  std::vector<std::uint8_t> confident;   ///< N: 1 when oriented with confidence
  std::size_t unoriented = 0;            ///< points with confident == 0
  std::size_t components = 0;            ///< components of the one-ring graph with >= min_component points
  std::size_t small_components = 0;      ///< the others (isolated points, stray clusters): flagged
  std::size_t flipped_components = 0;    ///< turned over by the outward test
  std::size_t ambiguous_components = 0;  ///< whose outward test could not decide (open, flat)
  std::size_t visibility_turned = 0;     ///< points the visibility cut turned over
  std::size_t winding_turned = 0;        ///< single points turned over by the soup's winding around them
  std::size_t inward_parts_turned = 0;   ///< points of inward-facing parts of undecided components turned over
  double seconds = 0;                    ///< time of the orientation itself
};

/// Orients the normals of `analysis` (computed for `points`) consistently and outward.
/// \pre analysis.size() == points.size().
OrientationResult orient_normals(const PointSet& points, const PointAnalysis& analysis,
                                 const OrientationParams& params = {}, const RunControl& control = {});

/// Writes the orientation into the analysis: normals replaced, and the one-rings of flipped
/// points reversed so that every ring stays counter-clockwise about its point's normal.
void apply_orientation(PointAnalysis& analysis, const OrientationResult& orientation);

}  // namespace onering
