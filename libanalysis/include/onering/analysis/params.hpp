#pragma once
/// \file params.hpp
/// AnalysisParams: every constant of the method, with the paper's value as default and the
/// section or equation it comes from. Where the paper is ambiguous or misprinted, the field's
/// comment says what we chose; docs/decisions.md says why. docs/parameters.md lists them all.

#include "onering/core/param_table.hpp"

#include <cstdint>
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

namespace onering {

/// The specialised models of section 6, opt-in because they cost time (section 3 item 3).
enum class Features : std::uint8_t { None = 0, Edges = 1, Corners = 2, Boundaries = 4, All = 7 };
constexpr Features operator|(Features a, Features b) {
  return static_cast<Features>(static_cast<std::uint8_t>(a) | static_cast<std::uint8_t>(b));
}
constexpr bool has_feature(Features set, Features f) {
  return (static_cast<std::uint8_t>(set) & static_cast<std::uint8_t>(f)) != 0;
}

/// Which distance picks the point kept in each of the 32 wedges (section 4, "one-ring from normal").
enum class WedgeDistance : std::uint8_t {
  Planar,  ///< distance of the projection in the tangent plane
  Spatial  ///< 3-D distance |q - d|
};

/// Which score drives the choice of the point removed from a one-ring (section 4.2).
enum class RemovalCriterion : std::uint8_t {
  RingScore,  ///< change of e_p alone (section 4.2 as printed)
  Combined    ///< change of e_p + min_s e_s at the new ring's normal (the score of figure 2)
};

/// How the convexity term e_x of eq. 4 grows with a reflex interior angle beta > pi.
enum class ConvexityTerm : std::uint8_t {
  Printed,  ///< sum beta^2 / pi as printed: jumps from 0 to >= pi at the first reflex vertex
  Linear    ///< sum (beta - pi) / pi: zero for convex rings, continuous (our default)
};

/// How the saddle model of section 5 measures the up and down curves.
enum class SaddleModel : std::uint8_t {
  TwoBowls,   ///< as printed: an independent bowl fitted to the points above and to those below
  Principal   ///< the two curves fitted jointly along orthogonal principal directions (our default)
};

/// Which reference angle the angle term e_a (eq. 1) compares each wedge with.
enum class AngleReference : std::uint8_t {
  RingMean,   ///< the ring's own mean angle 2 pi / n, as printed
  Hexagonal   ///< 2 pi / 6, the valence of a regular triangulation
};

/// How the wedge normals of a one-ring are weighted into its normal (section 4).
enum class NormalWeighting : std::uint8_t {
  Angle,      ///< the wedge's angle at d (Meek & Walton's angle weights), as in the paper
  SineEdge,   ///< sin(angle) / (|p_i - d| |p_i+1 - d|) (Max 1999): exact for points on a sphere
  Validated   ///< both, for the chosen one-ring; the one whose shape models fit Q better is kept
};

/// When section 6.1's retries with a smaller and a larger neighbourhood run.
enum class AdaptiveK : std::uint8_t {
  Auto,  ///< Gaps without feature models, Full with them (section 6.1 belongs to section 6)
  Gaps,  ///< retry when the one-ring has a gap (fails the no-gap test) or no pair is valid
  Full,  ///< also when the point is a boundary or its model score exceeds retry_score (section 6.1)
  Off
};

struct AnalysisParams {
  // --- Neighbourhoods (section 3; section 8.2 for a separate shape neighbourhood) ---------------
  int k = 25;        ///< |Q|: neighbours of d (d excluded) from which the one-ring is built. >= 3.
  int shape_k = 25;  ///< neighbours used by the shape models (section 8.2, fig. 12 uses 10 and 35). >= 3.

  // --- One-ring from normal (section 4) ---------------------------------------------------------
  int wedges = 32;  ///< equal angular wedges; the closest point of each starts the dense ring
  WedgeDistance wedge_distance = WedgeDistance::Planar;  ///< docs/decisions.md, "Closest in each wedge"

  // --- Normal from one-ring (section 4; Meek & Walton 2000 angle weights) ------------------------
  /// Wedges whose angle exceeds this fraction of the total get a decreasing weight
  /// w = (f T)^2 / angle instead of w = angle (T = sum of wedge angles): they are gaps.
  double gap_fraction = 0.25;
  NormalWeighting normal_weighting = NormalWeighting::Angle;

  // --- Validation of (P, n) (section 4) -----------------------------------------------------------
  double min_normal_dot = 0.95;  ///< <n, n'> must exceed this, n' = normal from the ring
  int max_iterations = 4;        ///< ring <-> normal iterations per starting normal

  // --- Optimisation by removal (section 4.2) -----------------------------------------------------
  /// Restarts from the initial dense ring: the first removes greedily, the others by importance
  /// sampling. Each removes points until none improves e_p, then validates (docs/decisions.md,
  /// "Optimisation by removal": the paper's "removes several points at once before evaluating").
  int restarts = 3;
  /// Importance sampling of the sampled restarts: member i is removed with probability
  /// proportional to exp(-delta_i / removal_temperature), delta_i the change of e_p. The walk
  /// also takes removals that worsen e_p, so it can leave local minima (docs/decisions.md).
  double removal_temperature = 0.05;
  RemovalCriterion removal = RemovalCriterion::RingScore;  ///< docs/decisions.md, "Removal criterion"

  // --- One-ring score e_p (eqs. 1-5) ------------------------------------------------------------
  ConvexityTerm convexity = ConvexityTerm::Linear;
  AngleReference angle_reference = AngleReference::Hexagonal;  /// docs/decisions.md, "Ring size"

  // --- Speed-ups (section 3) --------------------------------------------------------------------
  /// Shape models are not refitted for a candidate normal within this dot of one already fitted.
  double refit_dot = 0.98;
  /// After the initial pairs, a model family whose best score exceeds
  /// prune_factor * best + prune_margin is not fitted again for this point.
  double prune_factor = 4.0;
  double prune_margin = 0.05;

  // --- Shape models (section 5) -----------------------------------------------------------------
  /// Eq. 7 fall-off: w_i = min(1, weight_top - (|q_i - d| - l_a) / (max |q - d| - l_a)).
  /// The paper prints max(1, ...), which makes every weight >= 1; the text says "fall-off".
  double weight_top = 1.1;
  double near_plane_fraction = 0.1;  ///< eq. 8: "on the tangent plane" if |height| < this * l_a
  double bowl_flat_angle = std::numbers::pi / 16;  ///< alpha below this: a plane, full penalty
  double bowl_curved_angle = std::numbers::pi / 8; ///< alpha above this: no penalty
  double bowl_penalty = 0.1;  ///< penalty at alpha <= bowl_flat_angle, falling linearly to 0 at bowl_curved_angle
  SaddleModel saddle_model = SaddleModel::Principal;
  double saddle_bin_angle_k = 4 * std::numbers::pi;  ///< saddle bins are saddle_bin_angle_k / k radians wide
  double saddle_bin_penalty = 0.1;                   ///< per bin holding points both above and below
  /// Where the saddle explains Q much better than the plane (see saddle_signal_ratio), a point
  /// counts for a bin only when its height is beyond max(eq. 8's near band, this times the
  /// saddle fit's RMS residual): three noise deviations. Not in the paper (docs/decisions.md,
  /// "Saddle bins under noise"); 0 gives the printed test. With saddle_model = two-bowls the
  /// residual is the mean of the two bowls' RMS residuals.
  double saddle_bin_noise_band = 3;
  /// The flat model's squared residual over the saddle's from which the saddle is signal, not
  /// noise (pure noise: about 1.1 with 25 points).
  double saddle_signal_ratio = 4;

  // --- Edges, corners, boundaries (section 6) ---------------------------------------------------
  Features features = Features::None;
  double edge_min_angle = std::numbers::pi / 3;    ///< wedge normals further apart than this may be two planes
  double corner_min_angle = std::numbers::pi / 4;  ///< ... three planes
  double boundary_wedge_angle = 0.8 * std::numbers::pi;  ///< a wedge wider than this marks a boundary
  double edge_fit_weight = 0.25;    ///< eq. 10
  double edge_shape_weight = 0.75;  ///< eq. 11
  double edge_below_margin = 0.1;   ///< eq. 9: heights above the tangent plane beyond this * l_a are penalised

  /// Fitted planes closer than this (angle between normals) are "close to flat" (section 6): the
  /// edge / corner is a boundary with boundaries on, else the best smooth model is kept instead.
  /// Also the least plane angle for a face normal near a feature (docs/decisions.md).
  double feature_plane_angle = std::numbers::pi / 6;
  /// d lies on every fitted plane within this fraction of l_a of the plane nearest to it: the
  /// reported normal of a point near (not on) an edge is its face's (docs/decisions.md).
  double feature_on_fraction = 0.03;
  /// A point is a feature plane's own only if every other plane is farther than this many times
  /// that plane's RMS scatter (and the eq. 8 distance). Not in the paper (docs/decisions.md).
  double feature_own_spread = 3.0;
  /// Each plane of an edge holds at least this many points of Q besides d, its shared points
  /// included. Three points fit a plane exactly: a face of d and two more scores 0 in eq. 10
  /// whatever lies there (d and three leave one degree of freedom), and under noise such faces
  /// (a row of samples through d, the samples of one contour slice) made false corners at
  /// boundary edges and false edges on smooth patches. Checked in every assign-and-fit round.
  /// Counts, not shares of Q: below shape_k of about 12 no corner can fit. Not in the paper,
  /// which says nothing of a minimum; decided by measurement (docs/decisions.md, "Points per face").
  int edge_face_min_points = 5;
  /// The same for each plane of a corner. A corner's faces hold fewer points than an edge's (a
  /// third of Q, not a half): 5 cost true corners (claim (h) 92% -> 89%).
  int corner_face_min_points = 4;
  /// A model whose dense ring does not split into its planes' wedge groups is still tried, with
  /// the split asked of every ring it optimises, where the residual of its planes is noise: above
  /// feature_noise_floor * l_a (RMS) and without a trend: the F statistic of a quadratic trend
  /// over each plane (residual_trend_ratio) below feature_trend_ratio (a curved surface or a
  /// misfit leaves a trend). Under noise the thin wedges of a dense ring are far from both faces
  /// (docs/decisions.md, "Which ring must split"). Not in the paper.
  double feature_noise_floor = 0.01;
  double feature_trend_ratio = 4;
  /// ... and no plane's RMS residual is above this times another's: noise is the same on every
  /// face, a plane that collects another face's points is not. 3, not 2: a corner's faces hold
  /// 4-10 points each, and RMS estimates from so few scatter by a factor 2 between faces of
  /// equal noise (docs/decisions.md, "Small faces under noise").
  double feature_noise_rms_ratio = 3;
  /// At such a noisy fit, d lies on every plane within this many times the plane's RMS residual
  /// of the nearest (and within feature_on_fraction * l_a, as on clean data).
  double feature_on_spread = 2;

  // --- Modified search (section 6.1) ------------------------------------------------------------
  AdaptiveK adaptive_k = AdaptiveK::Auto;  ///< docs/decisions.md, "Adaptive neighbourhoods"
  int sphere_directions = 12;  ///< extra starting normals when every smooth model is a boundary
  double retry_score = 0.1;    ///< best score above this (or a boundary) retries with other k
  /// A smooth or boundary result whose score is still above retry_score after the retries takes the
  /// normal of a jet over d and Q where the search closed a half disk by tilting its projection
  /// and the smooth models score below this fraction of its score at the jet's normal
  /// (docs/decisions.md, "Misfits the retries leave"). Not in the paper; 0 turns it off.
  double misfit_jet_ratio = 0.5;
  /// ... and the jet is well posed: the smallest eigenvalue of its normal equations with unit
  /// diagonal is at least this (two contour slices make it singular).
  double misfit_jet_conditioning = 0.007;
  int k_min = 6;
  int k_max = 50;
  double k_step = 0.25;        ///< k changes by this fraction of the current k per retry
  /// At most this many retry sizes per point (nearest first). Noise raises e_s above retry_score
  /// at every size, so without a cap noisy data ran nine searches per point.
  int max_retries = 6;
  /// A retry's neighbourhood counts only when its second principal variance is at least this
  /// fraction of the first: thinner ones (one scan line or contour) fit a plane trivially.
  double retry_min_spread = 0.05;

  // --- Rings across a gap (not in the paper: docs/decisions.md, "Rings across a gap") -----------
  /// A smooth or boundary point whose one-ring still has a gap after the retries (contour slices
  /// farther apart than k_max neighbours reach; with adaptive_k = off, any ring with a gap) takes
  /// the normal of a jet over its gap_jet_k nearest where the three tests below pass. The ring
  /// and the shape stay the search's. analyze() only; 0 turns it off. It should exceed k_max:
  /// the retries have tried every size up to that.
  int gap_jet_k = 100;
  /// The jet fits them: RMS residual at most this times the distance to the farthest of them (a
  /// smooth surface across the slices, not a crease or detail the jet would bend over).
  double gap_jet_max_residual = 0.025;
  /// The point lies inside that neighbourhood: its centroid within this times the same distance
  /// of the point. Slices on both sides leave it near 0; at a real boundary, or the edge of a
  /// dense band, the neighbourhood is one-sided (a half disk: 0.42) and the jet's normal there
  /// an extrapolation.
  double gap_jet_max_offset = 0.3;
  /// The jet is well posed: the smallest eigenvalue of its normal equations with unit diagonal is
  /// at least this. Points of one or two slices only fit a jet trivially (all heights 0 on one
  /// slice, whose normal is then the slicing plane's).
  double gap_jet_min_conditioning = 0.001;

  // --- Normals across slices (not in the paper: docs/decisions.md, "Normals across slices") ------
  /// A point whose k nearest lie in the plane of its normal (all within slice_plane_tolerance of
  /// their spacing: as on one contour slice, exactly or to the coordinates' rounding) and whose slice_line_k nearest run along a
  /// line (second principal variance below slice_line_spread of the first) has the slicing
  /// plane's normal, not the surface's. Among its slice_search_k nearest, the nearest point on
  /// each side of the plane (farther than slice_lift spacings from it) spans with the line a strip
  /// of the surface; where the two strips' normals agree to slice_side_agreement (a dot product)
  /// the point takes their mean. analyze() only; slice_search_k = 0 turns it off.
  int slice_search_k = 200;
  double slice_plane_tolerance = 1e-4;
  int slice_line_k = 10;
  double slice_line_spread = 0.05;
  double slice_lift = 0.5;
  double slice_side_agreement = 0.94;
  /// A side's point counts only when the step to it runs across the curve: its component along
  /// the curve's tangent at most slice_max_along of its length.
  double slice_max_along = 0.5;

  // --- Confidence (docs/decisions.md, "Confidence") ---------------------------------------------
  /// confidence = exp(-e_s / confidence_noise_scale - e_p / confidence_ring_scale)
  double confidence_noise_scale = 0.1;
  double confidence_ring_scale = 1.0;

  // --- Noise (issue 12; not in the paper: docs/decisions.md, "Noise") -----------------------------
  /// Refit the normals of noisy points with a jet over a larger neighbourhood, and re-decide
  /// their smooth shapes at the new normals. A one-ring of 5-7 points cannot average noise that
  /// a fit over tens or hundreds of points averages.
  bool noise_refit = true;
  int noise_gate_k = 12;  ///< neighbours of the gate's jet fit (residual / spacing)
  /// The gate pools the values of the point and this many neighbours, so that one point's
  /// neighbourhood that happens to look noisy (a crease, a thin part) does not open it.
  int noise_gate_region = 100;
  double noise_gate_quantile = 0.25;   ///< ... taking this quantile of them
  /// Gated when the pooled value exceeds this. Measured on the referee's cases: clean variants
  /// <= 0.017 (99th percentile), noise_low (sigma 0.125% of the diagonal) >= 0.227 (1st); on
  /// the bundled kitten scan up to 0.146, on 9 points whose one-ring normals the refit made
  /// worse (docs/decisions.md, "Noise").
  double noise_gate_threshold = 0.15;
  /// No refit unless at least this share of the points is gated: scattered gated points are
  /// creases, anisotropic sampling or undersampled detail, not noise. The referee's dragon mesh
  /// vertices (clean, 10 000 points) gate 3.0% and the refit made them worse (RMS 12.33 ->
  /// 13.16 deg); its noisy cases gate over 99.9%.
  double noise_min_share = 0.05;
  int noise_fit_k_min = 12;   ///< the ladder of jet sizes: from this ...
  int noise_fit_k_max = 800;  ///< ... to this (capped by the cloud's size) ...
  double noise_fit_k_step = 1.189207115002721;  ///< ... by this factor (2^(1/4))
  double noise_fit_max_share = 0.05;  ///< ... and at most this share of the cloud's points
  /// The noise amplitude is the residual of the smallest jet whose residual is at most this
  /// fraction of its radius (smaller jets follow the noise).
  double noise_resolved_ratio = 0.25;
  /// The refit's jets weight their points by 1 - (d / R)^2 (Epanechnikov; d the distance to the
  /// point, R the neighbourhood's radius); false: unweighted (box) jets.
  bool noise_fit_weighted = true;
  /// ... in the PCA frame of the weighted points, unless its smallest variance exceeds this
  /// fraction of the middle one: then in the frame of all of them alike (1: never; 0: always).
  /// Under strong noise the nearest points, which the kernel weights most, can be a blob whose
  /// PCA hardly knows the surface. Measured a trade, so off (docs/decisions.md, "Noise", the
  /// jet's frame): at 0 the referee's cow at noise_med 22.07 -> 21.62 deg, the dragon's 26.44 -> 26.73.
  double noise_fit_frame_ratio = 1.0;
  /// The cloud's jet size: the smallest of the ladder whose expected normal error from the
  /// noise, 2 sigma / (r sqrt(k)) radians (weighted: as if over two thirds of k), is at most this.
  double noise_normal_error = 0.04;
  int noise_scale_samples = 2000;  ///< gated points (evenly spread by index) that choose the size
  /// A point whose fit at the cloud's size leaves a residual above this times the cloud's median
  /// residual there (a crease or tight bend: bias, not noise) takes the largest smaller size of
  /// the ladder that does not, or the smallest size.
  double noise_bias_factor = 1.5;
  /// Larger where it pays: a refitted point whose region shows no bias at the cloud's size takes
  /// the size this many ladder steps further up (0: never). The region (the point and its
  /// noise_up_region nearest) goes up when the median of the squared change of the normal between
  /// the two sizes, over its expected value from the noise alone, 2 e_c^2 (1 - 1/F^2), is at most
  /// 1 + 1 / noise_up_bias^2 (F the ratio of the sizes, e_c the cloud size's slope error per
  /// component): noise_up_bias times the slope bias the larger jet adds stays under the noise
  /// error it removes.
  int noise_up_steps = 4;
  double noise_up_bias = 1.5;
  int noise_up_region = 100;
  /// analyze_neighbourhood has no cloud to pool the gate over or to choose a jet size from, so it
  /// gates the point alone: when its gate value (noise_gate_k nearest) exceeds this, the normal is
  /// a jet over Q (the first max(k, shape_k) neighbours) and the smooth shape is re-decided at it.
  /// Measured on the synthetic sweep (docs/decisions.md, "Noise at a single neighbourhood"):
  /// noise-free smooth patches gate about 0.01. analyze() does not use this.
  double noise_point_gate_threshold = 0.04;
  /// ... but a sharp edge or corner whose model score is below this times the jet's residual
  /// (relative to the mean neighbour distance) keeps its own normal: a crease that its planes fit
  /// far better than a quadric does is bias, not noise.
  double noise_point_feature_ratio = 0.3;
  /// Slightly noisy clouds (not in the paper; docs/decisions.md, "Slight noise"). Where the gate
  /// finds too few noisy points for the refit, noise of 4-15% of the spacing still tilts each
  /// ring's normal by about that fraction in radians, where a fit over tens of points averages
  /// it. The stage runs on the points the refit left, when the cloud's median gate value is at
  /// least low_noise_gate_min and below noise_gate_threshold, and the median ratio of box-jet
  /// residuals over low_noise_scale_k and noise_gate_k neighbours (noise_scale_samples points
  /// spread by index) is at most low_noise_scale_ratio: noise leaves the same residual at both
  /// sizes, a surface's own detail grows with the size (1.65-2.2 on every clean cloud measured,
  /// 1.06-1.19 under noise). The floor only keeps out exact data, whose residuals are rounding:
  /// coordinates rounded to a few decimals are noise too (fandisk.off's four give 0.0017), and
  /// the ratio test tells detail from noise at any level. The same floor applies per point below
  /// (docs/decisions.md, "Slight noise and the flat planes").
  bool low_noise_refit = true;
  double low_noise_gate_min = 0.001;
  int low_noise_scale_k = 24;
  double low_noise_scale_ratio = 1.3;
  /// Each smooth point then takes a fit over its low_noise_k nearest, weighted by distance
  /// (Epanechnikov) and by how well each neighbour's plain jet normal agrees with its own
  /// (falling from 1 at 0 degrees to 0 at low_noise_agreement_deg): a plane where the point is
  /// labelled flat, a jet elsewhere; none under low_noise_min_weight points' worth of weight ...
  int low_noise_k = 36;
  double low_noise_agreement_deg = 25;
  double low_noise_min_weight = 7;
  /// ... where the median gate value of the point and those neighbours (the noise there) is at
  /// least low_noise_gate_min too, and the fit lies within low_noise_consistency x that median,
  /// capped by the cloud's (radians), of the ring's normal, or of the plain jet's where that
  /// jet's residual over the spacing is within noise_bias_factor of the noise there (no bias).
  double low_noise_consistency = 3;
  /// Uncertain flat points (not in the paper; docs/decisions.md, "Uncertain flat points"). A
  /// point labelled flat whose confidence is below flat_refit_max_confidence (beside a crease,
  /// or on a mesh's long thin triangles) can keep a ring normal several degrees off, where a
  /// plane over its flat_refit_k nearest that counts only the neighbours whose normals agree
  /// with its own is exact. Each neighbour j weighs exp(-((1 - |n . n_j|) / flat_refit_agreement)^2)
  /// (the normal-based weighting of Vanco & Brunnett that the paper's baselines use), the point
  /// itself 1; with less than flat_refit_min_weight of neighbours' weight the ring stays. The
  /// plane is taken, signed as before, when it lies within flat_refit_max_angle_deg of the
  /// point's normal, its weighted points spread in two directions (middle over largest
  /// eigenvalue at least flat_refit_min_spread: not along one contour slice), and their RMS
  /// distance to it is at most flat_refit_max_residual of the spacing (the part is flat at this
  /// scale). A refitted point keeps its label, e_s and confidence (its ring is unchanged). On a
  /// slightly noisy cloud (the slight-noise stage found noise, not detail) the
  /// points also lie off the plane by the noise: the limit is then sqrt(flat_refit_max_residual^2
  /// + (flat_refit_noise_residual x the cloud's median gate value)^2), the bias allowed on clean
  /// data and the noise's RMS added in quadrature; and with flat_refit_smooth_under_noise a point
  /// labelled ridge, bowl or saddle below that confidence is a candidate too (noise gives flat
  /// points beside a crease those labels). The noise stages' points and the fallbacks
  /// (status other than Ok) are left alone. analyze() only: a single neighbourhood has no
  /// neighbours' normals.
  bool flat_refit = true;
  double flat_refit_max_confidence = 0.2;
  int flat_refit_k = 25;
  double flat_refit_agreement = 0.1;
  double flat_refit_min_weight = 3;
  double flat_refit_max_angle_deg = 30;
  double flat_refit_min_spread = 0.1;
  double flat_refit_max_residual = 0.03;
  double flat_refit_noise_residual = 3;
  bool flat_refit_smooth_under_noise = true;

  // --- Randomness (section 4.2 importance sampling) ----------------------------------------------
  /// The generator of point i is seeded from (seed, i): results do not depend on thread count.
  std::uint64_t seed = 0x6f6e6572696e67ULL;

  /// \throws ParameterError naming the first field outside its range.
  void validate() const;
  /// The largest neighbourhood any stage may ask for (k, shape_k, and k_max when 6.1 retries are on).
  [[nodiscard]] int max_neighbours() const;
};


/// Every field of `p` with its value (docs/parameters.md and `onering params` are made from it).
std::vector<ParamInfo> describe_params(const AnalysisParams& p);

/// Sets the field `name` from text ("32", "0.95", "pi/16", "true", "hexagonal", "edges,corners").
/// \throws ParameterError for an unknown name or a value that does not parse.
void set_param(AnalysisParams& p, std::string_view name, std::string_view value);

/// "none", "edges", "corners", "boundaries" or a comma list, "all".
Features parse_features(std::string_view text);
std::string features_name(Features f);

}  // namespace onering
