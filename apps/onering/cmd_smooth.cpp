// onering smooth IN -o OUT.ply: one-ring filtering (section 8.1, figure 10), then the analysis of
// the filtered points, written like `analyze` writes it (same points, same order).

#include "analysis_input.hpp"
#include "cmd_common.hpp"
#include "commands.hpp"
#include "progress.hpp"

#include "onering/analysis/io/analysis_io.hpp"
#include "onering/reconstruct/filtering.hpp"

#include <cstdio>

namespace onering::cli {

int run_smooth(const SmoothOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  AnalysedInput in = read_and_analyse(o.in, "analyze");
  FilterReport report;
  PointSet smoothed;
  {
    Progress progress("smooth", o.in.common.quiet);
    smoothed = with_file_context(o.in.input, [&] {
      return filter_points(in.read.points, in.analysis, o.in.params, o.filter, progress.control(o.in.common.threads),
                           &report);
    });
  }
  io::WriteOptions wo;
  wo.ascii = o.ascii;
  io::write_analysis_ply(o.output, smoothed, in.analysis, wo);
  if (o.in.common.quiet) return kOk;
  std::printf("wrote %zu smoothed points to %s (%s PLY)\n", smoothed.size(), o.output.string().c_str(),
              o.ascii ? "ascii" : "binary");
  std::printf("%d iteration(s), weight %.3g, motion %s, one-rings recomputed every %d, shrink compensation %.3g, "
              "%zu feature point(s) kept in place; mean motion per iteration: first %.4g, last %.4g\n",
              o.filter.iterations, o.filter.weight, o.filter.motion == FilterMotion::Free ? "free" : "along the normal",
              o.filter.reanalyse_every, o.filter.shrink_compensation, report.fixed_points,
              report.mean_motion.empty() ? 0.0 : report.mean_motion.front(),
              report.mean_motion.empty() ? 0.0 : report.mean_motion.back());
  print_analysis_summary(in.analysis, in.report);
  std::printf("%.2f s (%zu analyses)\n", seconds_since(start), report.analyses + 1);
  return kOk;
}

}  // namespace onering::cli
