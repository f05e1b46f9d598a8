#include "onering/analysis/params.hpp"

#include "onering/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace onering {

namespace {
void require(bool ok, const char* field, const std::string& range) {
  if (!ok) throw ParameterError(std::string("parameter ") + field + " must be " + range);
}
}  // namespace

void AnalysisParams::validate() const {
  constexpr double pi = std::numbers::pi;
  require(k >= 3 && k <= 255, "k", "in [3, 255]");
  require(shape_k >= 3 && shape_k <= 255, "shape_k", "in [3, 255]");
  require(wedges >= 3 && wedges <= 1024, "wedges", "in [3, 1024]");
  require(gap_fraction > 0 && gap_fraction <= 1, "gap_fraction", "in (0, 1]");
  require(min_normal_dot > -1 && min_normal_dot < 1, "min_normal_dot", "in (-1, 1)");
  require(max_iterations >= 1, "max_iterations", ">= 1");
  require(restarts >= 0, "restarts", ">= 0");
  require(removal_temperature > 0, "removal_temperature", "> 0");
  require(refit_dot > 0 && refit_dot <= 1, "refit_dot", "in (0, 1]");
  require(prune_factor >= 1, "prune_factor", ">= 1");
  require(prune_margin >= 0, "prune_margin", ">= 0");
  require(weight_top >= 1, "weight_top", ">= 1");
  require(near_plane_fraction > 0, "near_plane_fraction", "> 0");
  require(feature_own_spread >= 0, "feature_own_spread", ">= 0");
  require(edge_face_min_points >= 2, "edge_face_min_points", ">= 2");
  require(corner_face_min_points >= 2, "corner_face_min_points", ">= 2");
  require(feature_noise_floor >= 0, "feature_noise_floor", ">= 0");
  require(feature_trend_ratio >= 0, "feature_trend_ratio", ">= 0");
  require(feature_noise_rms_ratio >= 1, "feature_noise_rms_ratio", ">= 1");
  require(feature_on_spread >= 0, "feature_on_spread", ">= 0");
  require(bowl_flat_angle >= 0 && bowl_flat_angle < bowl_curved_angle && bowl_curved_angle < pi / 2,
          "bowl_flat_angle/bowl_curved_angle", "0 <= flat < curved < pi/2");
  require(bowl_penalty >= 0, "bowl_penalty", ">= 0");
  require(saddle_bin_angle_k > 0, "saddle_bin_angle_k", "> 0");
  require(saddle_bin_penalty >= 0, "saddle_bin_penalty", ">= 0");
  require(saddle_bin_noise_band >= 0, "saddle_bin_noise_band", ">= 0");
  require(saddle_signal_ratio >= 0, "saddle_signal_ratio", ">= 0");
  require(edge_min_angle > 0 && edge_min_angle < pi, "edge_min_angle", "in (0, pi)");
  require(corner_min_angle > 0 && corner_min_angle < pi, "corner_min_angle", "in (0, pi)");
  require(boundary_wedge_angle > 0 && boundary_wedge_angle < 2 * pi, "boundary_wedge_angle", "in (0, 2 pi)");
  require(sphere_directions >= 0 && sphere_directions <= 12, "sphere_directions", "in [0, 12]");
  require(feature_on_fraction >= 0, "feature_on_fraction", ">= 0");
  require(feature_plane_angle >= 0 && feature_plane_angle < pi, "feature_plane_angle", "in [0, pi)");
  require(retry_score >= 0, "retry_score", ">= 0");
  require(misfit_jet_ratio >= 0 && misfit_jet_ratio <= 1, "misfit_jet_ratio", "in [0, 1]");
  require(misfit_jet_conditioning >= 0 && misfit_jet_conditioning <= 1, "misfit_jet_conditioning", "in [0, 1]");
  require(k_min >= 3 && k_min <= k && k <= k_max && k_max <= 255, "k_min/k_max", "3 <= k_min <= k <= k_max <= 255");
  require(k_step > 0 && k_step <= 1, "k_step", "in (0, 1]");
  require(max_retries >= 0, "max_retries", ">= 0");
  require(gap_jet_k == 0 || (gap_jet_k >= 7 && gap_jet_k <= 10000), "gap_jet_k", "0 or in [7, 10000]");
  require(gap_jet_max_residual >= 0, "gap_jet_max_residual", ">= 0");
  require(gap_jet_max_offset >= 0, "gap_jet_max_offset", ">= 0");
  require(gap_jet_min_conditioning >= 0 && gap_jet_min_conditioning <= 1, "gap_jet_min_conditioning", "in [0, 1]");
  require(slice_search_k == 0 || (slice_search_k >= 2 && slice_search_k <= 10000), "slice_search_k", "0 or in [2, 10000]");
  require(slice_plane_tolerance >= 0, "slice_plane_tolerance", ">= 0");
  require(slice_line_k >= 2 && slice_line_k <= 255, "slice_line_k", "in [2, 255]");
  require(slice_line_spread >= 0 && slice_line_spread <= 1, "slice_line_spread", "in [0, 1]");
  require(slice_lift >= 0, "slice_lift", ">= 0");
  require(slice_side_agreement >= -1 && slice_side_agreement <= 1, "slice_side_agreement", "in [-1, 1]");
  require(slice_max_along >= 0 && slice_max_along <= 1, "slice_max_along", "in [0, 1]");
  require(retry_min_spread >= 0 && retry_min_spread <= 1, "retry_min_spread", "in [0, 1]");
  require(noise_gate_k >= 7 && noise_gate_k <= 255, "noise_gate_k", "in [7, 255]");
  require(noise_gate_region >= 0 && noise_gate_region <= 1000, "noise_gate_region", "in [0, 1000]");
  require(noise_gate_quantile >= 0 && noise_gate_quantile <= 1, "noise_gate_quantile", "in [0, 1]");
  require(noise_gate_threshold >= 0, "noise_gate_threshold", ">= 0");
  require(noise_min_share >= 0 && noise_min_share <= 1, "noise_min_share", "in [0, 1]");
  require(noise_fit_k_min >= 7 && noise_fit_k_min <= noise_fit_k_max && noise_fit_k_max <= 10000,
          "noise_fit_k_min/noise_fit_k_max", "7 <= noise_fit_k_min <= noise_fit_k_max <= 10000");
  require(noise_fit_k_step > 1, "noise_fit_k_step", "> 1");
  require(noise_fit_max_share > 0 && noise_fit_max_share <= 1, "noise_fit_max_share", "in (0, 1]");
  require(noise_resolved_ratio > 0, "noise_resolved_ratio", "> 0");
  require(noise_normal_error > 0, "noise_normal_error", "> 0");
  require(noise_scale_samples >= 1, "noise_scale_samples", ">= 1");
  require(noise_bias_factor >= 1, "noise_bias_factor", ">= 1");
  require(noise_up_steps >= 0 && noise_up_steps <= 64, "noise_up_steps", "in [0, 64]");
  require(noise_up_bias > 0, "noise_up_bias", "> 0");
  require(noise_up_region >= 1, "noise_up_region", ">= 1");
  require(noise_fit_frame_ratio >= 0 && noise_fit_frame_ratio <= 1, "noise_fit_frame_ratio", "in [0, 1]");
  require(noise_point_gate_threshold >= 0, "noise_point_gate_threshold", ">= 0");
  require(noise_point_feature_ratio >= 0, "noise_point_feature_ratio", ">= 0");
  require(low_noise_gate_min >= 0, "low_noise_gate_min", ">= 0");
  require(low_noise_scale_k >= 7 && low_noise_scale_k <= 1000, "low_noise_scale_k", "in [7, 1000]");
  require(low_noise_scale_ratio > 0, "low_noise_scale_ratio", "> 0");
  require(low_noise_min_weight >= 7, "low_noise_min_weight", ">= 7 (a jet's six coefficients and one)");
  require(low_noise_k >= 7 && low_noise_k <= 1000, "low_noise_k", "in [7, 1000]");
  require(low_noise_agreement_deg > 0 && low_noise_agreement_deg <= 90, "low_noise_agreement_deg", "in (0, 90]");
  require(low_noise_consistency > 0, "low_noise_consistency", "> 0");
  require(flat_refit_max_confidence >= 0 && flat_refit_max_confidence <= 1, "flat_refit_max_confidence", "in [0, 1]");
  require(flat_refit_k >= 3 && flat_refit_k <= 1000, "flat_refit_k", "in [3, 1000]");
  require(flat_refit_agreement > 0, "flat_refit_agreement", "> 0");
  require(flat_refit_min_weight >= 2, "flat_refit_min_weight", ">= 2 (a plane through the point needs two more)");
  require(flat_refit_max_angle_deg > 0 && flat_refit_max_angle_deg <= 90, "flat_refit_max_angle_deg", "in (0, 90]");
  require(flat_refit_min_spread >= 0 && flat_refit_min_spread <= 1, "flat_refit_min_spread", "in [0, 1]");
  require(flat_refit_max_residual >= 0 && std::isfinite(flat_refit_max_residual), "flat_refit_max_residual",
          ">= 0 and finite");
  require(flat_refit_noise_residual >= 0 && std::isfinite(flat_refit_noise_residual), "flat_refit_noise_residual",
          ">= 0 and finite");
  require(confidence_noise_scale > 0, "confidence_noise_scale", "> 0");
  require(confidence_ring_scale > 0, "confidence_ring_scale", "> 0");
}

int AnalysisParams::max_neighbours() const {
  const bool retries = adaptive_k != AdaptiveK::Off;
  return std::max({k, shape_k, retries ? k_max : 0});
}

}  // namespace onering
