// onering analyze IN -o OUT.ply [--rings RINGS.ply]: the full analysis of sections 3-6.

#include "cmd_common.hpp"
#include "commands.hpp"
#include "progress.hpp"

#include "onering/analysis/analyze.hpp"
#include "onering/analysis/io/analysis_io.hpp"

#include <array>
#include <cstdio>

namespace onering::cli {

int run_analyze(const AnalyzeOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const io::ReadResult in = read_input(o.input, o.drop_invalid, o.common.quiet);
  PointAnalysis result;
  {
    Progress progress("analyze", o.common.quiet);
    result =
        with_file_context(o.input, [&] { return analyze(in.points, o.params, progress.control(o.common.threads)); });
  }
  io::WriteOptions wo;
  wo.ascii = o.ascii;
  io::write_analysis_ply(o.output, in.points, result, wo);
  if (!o.rings.empty()) io::write_rings_ply(o.rings, in.points, result, wo);
  if (o.common.quiet) return kOk;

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
  const double secs = seconds_since(start);
  std::printf("wrote %zu points to %s (%s PLY)\n", n, o.output.string().c_str(), o.ascii ? "ascii" : "binary");
  if (!o.rings.empty()) std::printf("wrote their one-rings to %s\n", o.rings.string().c_str());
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
  std::printf("\n%.2f s (%s points/s, including reading and writing)\n", secs,
              rate_text(static_cast<double>(n) / secs).c_str());
  return kOk;
}

}  // namespace onering::cli
