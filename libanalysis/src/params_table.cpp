// The parameter table: names, values as text, and the setters behind `--set name=value`
// (`onering params`, docs/parameters.md); the checks of the values are in params.cpp.

#include "onering/analysis/params.hpp"

#include "onering/core/error.hpp"
#include "onering/core/param_table.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <functional>
#include <numbers>
#include <string>

namespace onering {

namespace {

template <class E>
struct EnumNames {
  std::vector<std::pair<E, std::string_view>> names;
  [[nodiscard]] std::string_view name(E e) const {
    for (const auto& [v, n] : names)
      if (v == e) return n;
    return "?";
  }
  E parse(std::string_view field, std::string_view text) const {
    std::string all;
    for (const auto& [v, n] : names) {
      if (n == text) return v;
      all += (all.empty() ? "" : ", ") + std::string(n);
    }
    throw ParameterError("parameter " + std::string(field) + ": '" + std::string(text) + "' is not one of " + all);
  }
};

const EnumNames<WedgeDistance> kWedge{{{WedgeDistance::Planar, "planar"}, {WedgeDistance::Spatial, "spatial"}}};
const EnumNames<NormalWeighting> kWeighting{{{NormalWeighting::Angle, "angle"},
                                             {NormalWeighting::SineEdge, "sine-edge"},
                                             {NormalWeighting::Validated, "validated"}}};
const EnumNames<RemovalCriterion> kRemoval{
    {{RemovalCriterion::RingScore, "ring-score"}, {RemovalCriterion::Combined, "combined"}}};
const EnumNames<ConvexityTerm> kConvexity{{{ConvexityTerm::Printed, "printed"}, {ConvexityTerm::Linear, "linear"}}};
const EnumNames<AngleReference> kAngleRef{
    {{AngleReference::RingMean, "ring-mean"}, {AngleReference::Hexagonal, "hexagonal"}}};
const EnumNames<AdaptiveK> kAdaptive{
    {{AdaptiveK::Auto, "auto"}, {AdaptiveK::Gaps, "gaps"}, {AdaptiveK::Full, "full"}, {AdaptiveK::Off, "off"}}};
const EnumNames<SaddleModel> kSaddle{{{SaddleModel::TwoBowls, "two-bowls"}, {SaddleModel::Principal, "principal"}}};

using Field = ParamField<AnalysisParams>;
constexpr auto int_field = [](const char* n, const char* sec, const char* d, auto AnalysisParams::*m) {
  return int_param<AnalysisParams>(n, sec, d, m);
};
constexpr auto real_field = real_param<AnalysisParams>;
constexpr auto bool_field = bool_param<AnalysisParams>;
template <class E>
Field enum_field(const char* n, const char* sec, const char* d, E AnalysisParams::*m, const EnumNames<E>& names) {
  return {n, sec, d, [m, &names](const AnalysisParams& p) { return std::string(names.name(p.*m)); },
          [m, n, &names](AnalysisParams& p, std::string_view v) { p.*m = names.parse(n, v); }};
}

const std::vector<Field>& fields() {
  static const std::vector<Field> table = {
      int_field("k", "3", "neighbours Q of d from which the one-ring is built", &AnalysisParams::k),
      int_field("shape_k", "8.2", "neighbours used by the shape models", &AnalysisParams::shape_k),
      int_field("wedges", "4", "equal angular wedges of the dense one-ring", &AnalysisParams::wedges),
      enum_field("wedge_distance", "4", "closest point of a wedge: planar or spatial distance",
                 &AnalysisParams::wedge_distance, kWedge),
      real_field("gap_fraction", "4", "wedges wider than this fraction of the total angle get a decreasing weight",
                 &AnalysisParams::gap_fraction),
      enum_field("normal_weighting", "4", "wedge normal weights: angle (paper) or sine-edge (Max 1999)",
                 &AnalysisParams::normal_weighting, kWeighting),
      real_field("min_normal_dot", "4", "validation: <n, n'> must exceed this", &AnalysisParams::min_normal_dot),
      int_field("max_iterations", "4", "ring <-> normal iterations per starting normal",
                &AnalysisParams::max_iterations),
      int_field("restarts", "4.2", "restarts of the removal from the initial one-ring", &AnalysisParams::restarts),
      real_field("removal_temperature", "4.2", "sampled removal: probability ~ exp(-delta e_p / this)",
                 &AnalysisParams::removal_temperature),
      enum_field("removal", "4.2", "score driving the removal: ring-score (e_p) or combined (e_p + e_s)",
                 &AnalysisParams::removal, kRemoval),
      enum_field("convexity", "eq. 4", "convexity term: linear (continuous) or printed (beta^2/pi)",
                 &AnalysisParams::convexity, kConvexity),
      enum_field("angle_reference", "eq. 1", "angle term reference: hexagonal (pi/3) or ring-mean (2 pi/n)",
                 &AnalysisParams::angle_reference, kAngleRef),
      real_field("refit_dot", "3", "normals within this dot reuse the shape models fitted for another",
                 &AnalysisParams::refit_dot),
      real_field("prune_factor", "3", "models worse than factor * best + margin after the initial pairs are dropped",
                 &AnalysisParams::prune_factor),
      real_field("prune_margin", "3", "see prune_factor", &AnalysisParams::prune_margin),
      real_field("weight_top", "eq. 7", "fall-off weight 1.1 - (|q - d| - l_a) / (max - l_a), capped at 1",
                 &AnalysisParams::weight_top),
      real_field("near_plane_fraction", "eq. 8", "on the tangent plane: |height| < this * l_a",
                 &AnalysisParams::near_plane_fraction),
      real_field("bowl_flat_angle", "5", "curving angle below which a bowl gets the full penalty",
                 &AnalysisParams::bowl_flat_angle),
      real_field("bowl_curved_angle", "5", "curving angle above which a bowl gets no penalty",
                 &AnalysisParams::bowl_curved_angle),
      real_field("bowl_penalty", "5", "penalty of a curved model at or below bowl_flat_angle",
                 &AnalysisParams::bowl_penalty),
      enum_field("saddle_model", "5", "saddle curves: principal (joint fit) or two-bowls (as printed)",
                 &AnalysisParams::saddle_model, kSaddle),
      real_field("saddle_bin_angle_k", "5", "saddle angle bins are this / k radians wide (4 pi)",
                 &AnalysisParams::saddle_bin_angle_k),
      real_field("saddle_bin_penalty", "5", "penalty per saddle bin with points above and below",
                 &AnalysisParams::saddle_bin_penalty),
      real_field("saddle_bin_noise_band", "5", "saddle bins count heights beyond this many RMS residuals of the saddle fit (not in the paper)",
                 &AnalysisParams::saddle_bin_noise_band),
      real_field("saddle_signal_ratio", "5", "flat over saddle squared residual from which the saddle bins allow for noise (not in the paper)",
                 &AnalysisParams::saddle_signal_ratio),
      {"features", "6", "specialised models: none, edges, corners, boundaries (comma list) or all",
       [](const AnalysisParams& p) { return features_name(p.features); },
       [](AnalysisParams& p, std::string_view v) { p.features = parse_features(v); }},
      real_field("edge_min_angle", "6", "wedge normals further apart than this may be two planes",
                 &AnalysisParams::edge_min_angle),
      real_field("corner_min_angle", "6", "wedge normals further apart than this may be three planes",
                 &AnalysisParams::corner_min_angle),
      real_field("boundary_wedge_angle", "6", "a wedge wider than this marks a boundary",
                 &AnalysisParams::boundary_wedge_angle),
      real_field("edge_fit_weight", "eq. 10", "weight of the plane fits in the edge score",
                 &AnalysisParams::edge_fit_weight),
      real_field("edge_shape_weight", "eq. 11", "weight of the angle/distance/height terms in the edge score",
                 &AnalysisParams::edge_shape_weight),
      real_field("edge_below_margin", "eq. 9", "heights above the tangent plane beyond this * l_a are penalised",
                 &AnalysisParams::edge_below_margin),
      real_field("feature_plane_angle", "6", "fitted planes closer than this are 'close to flat' (boundary)",
                 &AnalysisParams::feature_plane_angle),
      real_field("feature_on_fraction", "6", "d lies on the planes within this * l_a of its nearest plane",
                 &AnalysisParams::feature_on_fraction),
      real_field("feature_own_spread", "6",
                 "a plane's own points are farther than this * RMS scatter from every other plane",
                 &AnalysisParams::feature_own_spread),
      int_field("edge_face_min_points", "6", "each plane of an edge holds at least this many points of Q besides d",
                &AnalysisParams::edge_face_min_points),
      int_field("corner_face_min_points", "6", "each plane of a corner holds at least this many points of Q besides d",
                &AnalysisParams::corner_face_min_points),
      real_field("feature_noise_floor", "6",
                 "a model's dense ring need not split where its planes' RMS residual is above this * l_a ...",
                 &AnalysisParams::feature_noise_floor),
      real_field("feature_trend_ratio", "6", "... and the F statistic of a quadratic trend in it is below this (noise)",
                 &AnalysisParams::feature_trend_ratio),
      real_field("feature_noise_rms_ratio", "6", "... and no plane's RMS residual is above this times another's",
                 &AnalysisParams::feature_noise_rms_ratio),
      real_field("feature_on_spread", "6", "at a noisy fit d lies on the planes within this * their RMS residual",
                 &AnalysisParams::feature_on_spread),
      enum_field("adaptive_k", "6.1", "retries with other k: auto (gaps; full with features), gaps, full or off",
                 &AnalysisParams::adaptive_k, kAdaptive),
      int_field("sphere_directions", "6.1", "extra starting normals when every smooth model is a boundary",
                &AnalysisParams::sphere_directions),
      real_field("retry_score", "6.1", "best score above this retries with other k", &AnalysisParams::retry_score),
      real_field("misfit_jet_ratio", "-",
                 "a smooth result above retry_score after the retries, whose search tilted a half disk shut, takes a "
                 "jet normal whose models score below this x its score",
                 &AnalysisParams::misfit_jet_ratio),
      real_field("misfit_jet_conditioning", "-",
                 "... when the jet's normal equations (unit diagonal) have no eigenvalue below this",
                 &AnalysisParams::misfit_jet_conditioning),
      int_field("k_min", "6.1", "smallest k of the retries", &AnalysisParams::k_min),
      int_field("k_max", "6.1", "largest k of the retries", &AnalysisParams::k_max),
      real_field("k_step", "6.1", "k changes by this fraction of the current k per retry", &AnalysisParams::k_step),
      int_field("max_retries", "6.1", "at most this many retry sizes per point", &AnalysisParams::max_retries),
      real_field("retry_min_spread", "6.1", "a retry's neighbourhood must have variance ratio >= this (not thin)",
                 &AnalysisParams::retry_min_spread),
      int_field("gap_jet_k", "-",
                "a point whose ring keeps a gap after the retries takes a jet normal over this many nearest (0: off)",
                &AnalysisParams::gap_jet_k),
      real_field("gap_jet_max_residual", "-",
                 "... where the jet's RMS residual is at most this x the distance to the farthest of them",
                 &AnalysisParams::gap_jet_max_residual),
      real_field("gap_jet_max_offset", "-",
                 "... and the centroid of those neighbours is within this x that distance of the point",
                 &AnalysisParams::gap_jet_max_offset),
      real_field("gap_jet_min_conditioning", "-",
                 "... and the jet's normal equations (unit diagonal) have no eigenvalue below this",
                 &AnalysisParams::gap_jet_min_conditioning),
      int_field("slice_search_k", "-",
                "a point on one contour slice's curve (its k nearest coplanar, its nearest on a line) takes the "
                "normal of the strip to the nearest points of the slices on both sides, searched among this many "
                "nearest (0: off)",
                &AnalysisParams::slice_search_k),
      real_field("slice_plane_tolerance", "-", "... coplanar: every one within this x their spacing of the plane",
                 &AnalysisParams::slice_plane_tolerance),
      int_field("slice_line_k", "-", "... on a line: this many nearest", &AnalysisParams::slice_line_k),
      real_field("slice_line_spread", "-", "... whose second principal variance is below this x the first",
                 &AnalysisParams::slice_line_spread),
      real_field("slice_lift", "-", "... another slice's point: farther than this x the spacing from the plane",
                 &AnalysisParams::slice_lift),
      real_field("slice_side_agreement", "-", "... where the two sides' strip normals have at least this dot",
                 &AnalysisParams::slice_side_agreement),
      real_field("slice_max_along", "-", "... a side's step counts when its part along the curve is at most this x its length",
                 &AnalysisParams::slice_max_along),
      bool_field("noise_refit", "-",
                 "refit noisy points' normals by a jet over a larger neighbourhood, then their smooth shapes "
                 "(true/false)",
                 &AnalysisParams::noise_refit),
      int_field("noise_gate_k", "-", "neighbours of the noise gate's jet fit (residual / spacing)",
                &AnalysisParams::noise_gate_k),
      int_field("noise_gate_region", "-", "the gate pools its value over the point and this many neighbours",
                &AnalysisParams::noise_gate_region),
      real_field("noise_gate_quantile", "-", "... taking this quantile", &AnalysisParams::noise_gate_quantile),
      real_field("noise_gate_threshold", "-", "a point is refitted when its pooled gate value exceeds this",
                 &AnalysisParams::noise_gate_threshold),
      real_field("noise_min_share", "-", "no refit unless at least this share of the points is gated",
                 &AnalysisParams::noise_min_share),
      int_field("noise_fit_k_min", "-", "smallest jet size of the refit's ladder", &AnalysisParams::noise_fit_k_min),
      int_field("noise_fit_k_max", "-", "largest jet size of the refit's ladder", &AnalysisParams::noise_fit_k_max),
      real_field("noise_fit_k_step", "-", "factor between the ladder's sizes", &AnalysisParams::noise_fit_k_step),
      real_field("noise_fit_max_share", "-", "the ladder's sizes are at most this share of the cloud's points",
                 &AnalysisParams::noise_fit_max_share),
      real_field("noise_resolved_ratio", "-",
                 "noise amplitude: the residual of the smallest jet with residual / radius <= this",
                 &AnalysisParams::noise_resolved_ratio),
      bool_field("noise_fit_weighted", "-", "the refit's jets weight their points by 1 - (d / R)^2 (true/false)",
                 &AnalysisParams::noise_fit_weighted),
      real_field("noise_fit_frame_ratio", "-",
                 "... in all points' PCA frame where the weighted one's smallest / middle variance exceeds this",
                 &AnalysisParams::noise_fit_frame_ratio),
      real_field("noise_normal_error", "-",
                 "refit size: the smallest whose expected normal error from the noise (radians) is <= this",
                 &AnalysisParams::noise_normal_error),
      int_field("noise_scale_samples", "-", "gated points that choose the refit size",
                &AnalysisParams::noise_scale_samples),
      real_field("noise_bias_factor", "-",
                 "a refitted point whose residual exceeds this x the cloud's takes a smaller size",
                 &AnalysisParams::noise_bias_factor),
      int_field("noise_up_steps", "-", "a region without bias at the refit size takes the size this many steps up",
                &AnalysisParams::noise_up_steps),
      real_field("noise_up_bias", "-", "... when this x the slope bias it adds (from the normals' change) stays under the noise error",
                 &AnalysisParams::noise_up_bias),
      int_field("noise_up_region", "-", "... the change's median over the point and this many neighbours",
                &AnalysisParams::noise_up_region),
      real_field("noise_point_gate_threshold", "-",
                 "a single neighbourhood (no cloud) takes a jet normal over Q when its gate value exceeds this",
                 &AnalysisParams::noise_point_gate_threshold),
      real_field("noise_point_feature_ratio", "-",
                 "... unless its edge or corner scores below this x the jet's residual / mean distance",
                 &AnalysisParams::noise_point_feature_ratio),
      bool_field("low_noise_refit", "-",
                 "refit slightly noisy clouds' smooth points by a fit weighted by their neighbours' agreement (true/false)",
                 &AnalysisParams::low_noise_refit),
      real_field("low_noise_gate_min", "-", "... when the cloud's median gate value is at least this",
                 &AnalysisParams::low_noise_gate_min),
      int_field("low_noise_scale_k", "-", "the larger jet of the noise-or-detail test (the smaller: noise_gate_k)",
                &AnalysisParams::low_noise_scale_k),
      real_field("low_noise_scale_ratio", "-",
                 "... the cloud's median residual ratio of the two jets is at most this (noise, not detail)",
                 &AnalysisParams::low_noise_scale_ratio),
      int_field("low_noise_k", "-", "neighbours of the slight-noise fit", &AnalysisParams::low_noise_k),
      real_field("low_noise_agreement_deg", "-",
                 "a neighbour's weight falls to 0 where its jet normal is this many degrees from the point's",
                 &AnalysisParams::low_noise_agreement_deg),
      real_field("low_noise_min_weight", "-", "no fit under this many agreeing points' worth of weight",
                 &AnalysisParams::low_noise_min_weight),
      real_field("low_noise_consistency", "-",
                 "the fit is taken within this x the local median gate value (radians) of the ring's or an unbiased jet's normal",
                 &AnalysisParams::low_noise_consistency),
      bool_field("flat_refit", "-",
                 "refit uncertain flat points by a plane weighted by their neighbours' agreement (true/false)",
                 &AnalysisParams::flat_refit),
      real_field("flat_refit_max_confidence", "-", "... points labelled flat (under slight noise: any smooth label) with a confidence below this",
                 &AnalysisParams::flat_refit_max_confidence),
      int_field("flat_refit_k", "-", "neighbours of the plane", &AnalysisParams::flat_refit_k),
      real_field("flat_refit_agreement", "-", "a neighbour weighs exp(-((1 - abs(n . n_j)) / this)^2)",
                 &AnalysisParams::flat_refit_agreement),
      real_field("flat_refit_min_weight", "-", "no plane under this many agreeing neighbours' worth of weight",
                 &AnalysisParams::flat_refit_min_weight),
      real_field("flat_refit_max_angle_deg", "-", "the plane is taken within this many degrees of the point's normal ...",
                 &AnalysisParams::flat_refit_max_angle_deg),
      real_field("flat_refit_min_spread", "-", "... when its points' middle / largest eigenvalue is at least this ...",
                 &AnalysisParams::flat_refit_min_spread),
      real_field("flat_refit_max_residual", "-", "... and their RMS distance to it at most this x the spacing",
                 &AnalysisParams::flat_refit_max_residual),
      real_field("flat_refit_noise_residual", "-",
                 "on a slightly noisy cloud the limit adds this x its median gate value, in quadrature",
                 &AnalysisParams::flat_refit_noise_residual),
      bool_field("flat_refit_smooth_under_noise", "-",
                 "on a slightly noisy cloud, low-confidence ridge, bowl and saddle points are candidates too (true/false)",
                 &AnalysisParams::flat_refit_smooth_under_noise),
      real_field("confidence_noise_scale", "-", "confidence = exp(-e_s / this - e_p / confidence_ring_scale)",
                 &AnalysisParams::confidence_noise_scale),
      real_field("confidence_ring_scale", "-", "see confidence_noise_scale", &AnalysisParams::confidence_ring_scale),
      {"seed", "4.2", "seed of the per-point importance sampling",
       [](const AnalysisParams& p) { return std::to_string(p.seed); },
       [](AnalysisParams& p, std::string_view v) {
         std::uint64_t s = 0;
         const auto* end = v.data() + v.size();
         const auto r = std::from_chars(v.data(), end, s);
         if (r.ec != std::errc() || r.ptr != end)
           throw ParameterError("parameter seed: '" + std::string(v) + "' is not an unsigned integer");
         p.seed = s;
       }},
  };
  return table;
}

}  // namespace

std::vector<ParamInfo> describe_params(const AnalysisParams& p) { return describe_param_fields(fields(), p); }

void set_param(AnalysisParams& p, std::string_view name, std::string_view value) {
  set_param_field(fields(), p, name, value, "onering params");
}

Features parse_features(std::string_view text) {
  if (text == "none" || text.empty()) return Features::None;
  if (text == "all") return Features::All;
  Features f = Features::None;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    const std::string_view item = text.substr(start, comma - start);
    if (item == "edges")
      f = f | Features::Edges;
    else if (item == "corners")
      f = f | Features::Corners;
    else if (item == "boundaries")
      f = f | Features::Boundaries;
    else
      throw ParameterError("features: '" + std::string(item) + "' is not one of none, edges, corners, boundaries, all");
    start = comma + 1;
  }
  return f;
}

std::string features_name(Features f) {
  if (f == Features::None) return "none";
  if (f == Features::All) return "all";
  std::string s;
  if (has_feature(f, Features::Edges)) s += "edges";
  if (has_feature(f, Features::Corners)) s += s.empty() ? "corners" : ",corners";
  if (has_feature(f, Features::Boundaries)) s += s.empty() ? "boundaries" : ",boundaries";
  return s;
}

}  // namespace onering
