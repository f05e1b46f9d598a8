#include "analysis_input.hpp"

#include "bench_report.hpp"
#include "cmd_common.hpp"
#include "progress.hpp"

#include "onering/analysis/analyze.hpp"

#include <array>
#include <chrono>
#include <cstdio>
#include <string>

namespace onering::cli {

AnalysedInput read_and_analyse(const AnalysisInput& o, const char* label) {
  const auto start = std::chrono::steady_clock::now();
  AnalysedInput a;
  a.read = read_input(o.input, o.drop_invalid, o.common.quiet);
  a.read_seconds = seconds_since(start);
  check_interrupt();
  Progress progress(label, o.common.quiet);
  a.analysis = with_file_context(
      o.input, [&] { return analyze(a.read.points, o.params, progress.control(o.common.threads), &a.report); });
  a.analysis_seconds = seconds_since(start) - a.read_seconds;
  return a;
}

void orient_input(AnalysedInput& a, const AnalysisInput& o) {
  Progress progress("orient", o.common.quiet);
  a.orientation = orient_normals(a.read.points, a.analysis, o.orientation, progress.control(o.common.threads));
  apply_orientation(a.analysis, *a.orientation);
  check_interrupt();
}

void print_analysis_summary(const PointAnalysis& result, const AnalysisReport& report) {
  const std::size_t n = result.size();
  std::array<std::size_t, kShapeClassCount> per_class{};
  std::array<std::size_t, 3> per_status{};
  double confidence = 0, ring = 0;
  for (std::size_t i = 0; i < n; ++i) {
    ++per_class[static_cast<std::size_t>(result.shape[i])];
    ++per_status[static_cast<std::size_t>(result.status[i])];
    confidence += result.confidence[i];
    ring += static_cast<double>(result.rings.ring(i).size());
  }
  std::printf("shapes:");
  for (int c = 0; c < kShapeClassCount; ++c)
    if (per_class[static_cast<std::size_t>(c)] > 0)
      std::printf(" %s %.1f%%", std::string(shape_name(static_cast<ShapeClass>(c))).c_str(),
                  100.0 * static_cast<double>(per_class[static_cast<std::size_t>(c)]) / static_cast<double>(n));
  std::printf("\nmean confidence %.3f, mean one-ring size %.2f", n ? confidence / static_cast<double>(n) : 0.0,
              n ? ring / static_cast<double>(n) : 0.0);
  if (per_status[1] > 0) std::printf(", %zu points without a valid one-ring", per_status[1]);
  if (per_status[2] > 0) std::printf(", %zu degenerate neighbourhoods", per_status[2]);
  if (result.duplicates_merged > 0) std::printf(", %zu exact duplicates merged", result.duplicates_merged);
  std::printf("\n");
  if (report.noise_refitted > 0) {
    std::printf("noise: %zu distinct points refitted by a jet over %d neighbours (median gate %.3f)",
                report.noise_refitted, report.noise_scale_k, report.noise_gate_median);
    if (report.noise_up_k > 0) std::printf(", %zu of them over %d", report.noise_went_up, report.noise_up_k);
    std::printf("\n");
  }
  if (report.low_noise_refitted > 0)
    std::printf("slight noise: %zu distinct points refitted by fits over their agreeing neighbours (median gate %.3f)\n",
                report.low_noise_refitted, report.low_noise_gate_median);
  if (report.gap_jets > 0)
    std::printf("gaps: %zu distinct points whose one-ring kept a gap took a jet's normal\n", report.gap_jets);
  if (report.slice_normals > 0)
    std::printf("slices: %zu distinct points on one slice's curve took the normal across the slices\n",
                report.slice_normals);
  if (report.flat_planes > 0)
    std::printf("flat: %zu distinct uncertain flat points took the plane of their agreeing neighbours\n",
                report.flat_planes);
}

void print_orientation_summary(const OrientationResult& o) {
  std::printf("orientation: %zu component(s), %zu turned outward", o.components, o.flipped_components);
  if (o.small_components > 0) std::printf(", %zu stray point(s) or cluster(s)", o.small_components);
  if (o.ambiguous_components > 0) std::printf(", %zu open or flat (no outside)", o.ambiguous_components);
  if (o.inward_parts_turned > 0)
    std::printf(", %zu point(s) of inward-facing closed parts turned over", o.inward_parts_turned);
  if (o.visibility_turned > 0) std::printf(", %zu point(s) of thin parts turned back by visibility", o.visibility_turned);
  if (o.winding_turned > 0)
    std::printf(", %zu single point(s) turned back by the winding around them", o.winding_turned);
  std::printf("; %zu point(s) could not be oriented with confidence (%.2f s)\n", o.unoriented, o.seconds);
}

std::string orientation_json(const OrientationResult& o) {
  return fmt(
      "{\"components\": %zu, \"stray_points_or_clusters\": %zu, \"turned_outward\": %zu, "
      "\"open_or_flat\": %zu, \"inward_parts_turned\": %zu, \"visibility_turned\": %zu, \"winding_turned\": %zu, "
      "\"unoriented\": %zu, \"seconds\": %.4f}",
      o.components, o.small_components, o.flipped_components, o.ambiguous_components, o.inward_parts_turned,
      o.visibility_turned, o.winding_turned, o.unoriented, o.seconds);
}

}  // namespace onering::cli
