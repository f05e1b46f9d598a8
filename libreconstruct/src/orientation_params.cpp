// The orientation's parameter table (`--orient-set name=value`, `onering params`) and its checks.
// What each value means, and how it was measured: orientation.hpp and docs/reconstruction.md.

#include "onering/reconstruct/orientation.hpp"

#include "onering/core/param_table.hpp"

#include <cmath>
#include <string>

namespace onering {

namespace {

using Field = ParamField<OrientationParams>;
using P = OrientationParams;

const std::vector<Field>& fields() {
  static const std::vector<Field> table = {
      real_param<P>("winding_weight", "-", "weight of an edge's ring-winding vote against its normals' dot product",
                    &P::winding_weight),
      real_param<P>("convexity_weight", "-",
                    "weight of an edge's convexity vote (each end on the same side of the other's tangent plane)",
                    &P::convexity_weight),
      real_param<P>("convexity_noise_clearance", "-",
                    "under noise an offset counts only beyond this many sigmas of a height difference",
                    &P::convexity_noise_clearance),
      real_param<P>("convexity_clean_noise", "-", "noise level (in spacings) that clean samples show, subtracted first",
                    &P::convexity_clean_noise),
      real_param<P>("edge_length_power", "-",
                    "an edge longer than its ends' mean ring spacing h votes with weight (h / length)^this (0: off)",
                    &P::edge_length_power),
      real_param<P>(
          "edge_length_fade", "-",
          "... on clean samples: it fades to 0 as the cloud's noise (in spacings) rises to this (0: at any noise)",
          &P::edge_length_fade),
      real_param<P>("confidence_floor", "-", "confidence given to the least confident points, so that they still vote",
                    &P::confidence_floor),
      int_param<P>("refine_sweeps", "-", "sweeps of local refinement after the propagation", &P::refine_sweeps),
      real_param<P>(
          "min_volume_ratio", "-",
          "a component whose soup's signed volume is below this share of its absolute sum is flagged (no outside)",
          &P::min_volume_ratio),
      real_param<P>("inward_part_weight", "-",
                    "weight of a winding reading when an undecided component's inward-facing parts are turned (0: off)",
                    &P::inward_part_weight),
      real_param<P>("winding_offset", "-",
                    "the soup's winding is read this many ring spacings off each point, both sides",
                    &P::winding_offset),
      real_param<P>("winding_min_reading", "-",
                    "winding readings (+1 faces out, -1 faces in) below this in size do not count",
                    &P::winding_min_reading),
      real_param<P>("visibility_weight", "-",
                    "weight of a visibility reading in the minimum cut (0: no visibility step)", &P::visibility_weight),
      real_param<P>("visibility_anchor", "-", "every point's price for turning over in that cut",
                    &P::visibility_anchor),
      real_param<P>("visibility_max_confidence", "-", "only points below this confidence cast visibility lines",
                    &P::visibility_max_confidence),
      real_param<P>("visibility_start", "-", "first step of a line, in ring spacings", &P::visibility_start),
      real_param<P>("visibility_reach", "-", "last step of a line, in ring spacings", &P::visibility_reach),
      real_param<P>("visibility_step", "-", "steps of a line, in ring spacings", &P::visibility_step),
      real_param<P>("visibility_radius", "-", "a step meets a point within this many ring spacings",
                    &P::visibility_radius),
      real_param<P>(
          "visibility_geodesic_ratio", "-",
          "a line's first hit counts when the graph joins it within this x their distance (0: any hit counts)",
          &P::visibility_geodesic_ratio),
      bool_param<P>("visibility_winding_veto", "-",
                    "a reading against a point's sign is dropped where its met point faces back and its soup's winding "
                    "says it faces out",
                    &P::visibility_winding_veto),
      bool_param<P>(
          "winding_check", "-",
          "a point at odds with its neighbours' normals is turned over when it points into the soup around it",
          &P::winding_check),
      real_param<P>("winding_check_dot", "-",
                    "... a point is at odds when its mean normal dot with its graph neighbours is below this",
                    &P::winding_check_dot),
      real_param<P>("winding_check_jump", "-",
                    "... and it turns when the soup winds at least this much more in front of it than behind",
                    &P::winding_check_jump),
      int_param<P>("min_component", "-", "components with fewer points are oriented as strays by their nearest points",
                   &P::min_component),
      real_param<P>("stray_reach", "-", "a stray is confident within this many ring spacings of a large component",
                    &P::stray_reach),
      real_param<P>("stray_agreement", "-", "... and with its normal's dot with that point at least this",
                    &P::stray_agreement),
      int_param<P>("stray_chain_neighbours", "-",
                   "nearest strays through which a confident stray passes its confidence on",
                   &P::stray_chain_neighbours),
      real_param<P>("min_agreement", "-",
                    "flagged when the neighbours' weighted vote for a point's sign is below this share",
                    &P::min_agreement),
  };
  return table;
}

}  // namespace

std::vector<ParamInfo> describe_orientation_params(const OrientationParams& p) {
  return describe_param_fields(fields(), p);
}

void set_orientation_param(OrientationParams& p, std::string_view name, std::string_view value) {
  set_param_field(fields(), p, name, value, "onering params");
}

void OrientationParams::validate() const {
  auto fail = [](const char* name, double v, const char* range) {
    throw ParameterError(std::string("orientation parameter ") + name + " = " + param_number_text(v) + ": must be " + range);
  };
  auto at_least_0 = [&](const char* name, double v) {
    if (!(std::isfinite(v) && v >= 0)) fail(name, v, "finite and >= 0");
  };
  at_least_0("winding_weight", winding_weight);
  at_least_0("convexity_weight", convexity_weight);
  at_least_0("convexity_noise_clearance", convexity_noise_clearance);
  at_least_0("convexity_clean_noise", convexity_clean_noise);
  at_least_0("edge_length_power", edge_length_power);
  at_least_0("edge_length_fade", edge_length_fade);
  at_least_0("visibility_weight", visibility_weight);
  at_least_0("visibility_anchor", visibility_anchor);
  at_least_0("visibility_start", visibility_start);
  at_least_0("visibility_reach", visibility_reach);
  at_least_0("visibility_radius", visibility_radius);
  at_least_0("visibility_geodesic_ratio", visibility_geodesic_ratio);
  at_least_0("stray_reach", stray_reach);
  at_least_0("inward_part_weight", inward_part_weight);
  at_least_0("winding_offset", winding_offset);
  at_least_0("winding_check_jump", winding_check_jump);
  if (!(winding_check_dot >= -1 && winding_check_dot <= 1)) fail("winding_check_dot", winding_check_dot, "in [-1, 1]");
  if (!(winding_min_reading >= 0 && winding_min_reading <= 1))
    fail("winding_min_reading", winding_min_reading, "in [0, 1]");
  if (!(confidence_floor >= 0 && confidence_floor <= 1)) fail("confidence_floor", confidence_floor, "in [0, 1]");
  if (!(min_volume_ratio >= 0 && min_volume_ratio <= 1)) fail("min_volume_ratio", min_volume_ratio, "in [0, 1]");
  if (!(visibility_max_confidence >= 0 && visibility_max_confidence <= 1))
    fail("visibility_max_confidence", visibility_max_confidence, "in [0, 1]");
  if (!(visibility_step > 0 && std::isfinite(visibility_step))) fail("visibility_step", visibility_step, "finite and > 0");
  if (!(stray_agreement >= -1 && stray_agreement <= 1)) fail("stray_agreement", stray_agreement, "in [-1, 1]");
  if (!(min_agreement >= -1 && min_agreement <= 1)) fail("min_agreement", min_agreement, "in [-1, 1]");
  if (refine_sweeps < 0) fail("refine_sweeps", refine_sweeps, ">= 0");
  // Each visibility line takes (reach - start) / step + 1 steps: a step far below the reach would
  // make every point cast millions of queries.
  if (visibility_reach >= visibility_start && (visibility_reach - visibility_start) / visibility_step > 1000)
    fail("visibility_step", visibility_step, "at least (visibility_reach - visibility_start) / 1000");
}

}  // namespace onering
