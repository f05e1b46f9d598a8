// onering analyze IN -o OUT.ply [--rings RINGS.ply] [--orient]: the full analysis of sections 3-6.

#include "analysis_input.hpp"
#include "cmd_common.hpp"
#include "commands.hpp"
#include "progress.hpp"

#include "onering/analysis/io/analysis_io.hpp"

#include <cstdio>

namespace onering::cli {

int run_analyze(const AnalyzeOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  AnalysedInput in = read_and_analyse(o.in, "analyze");
  if (o.orient) orient_input(in, o.in);
  io::WriteOptions wo;
  wo.ascii = o.ascii;
  std::vector<io::PlyColumn> extra;
  if (in.orientation)
    extra.push_back(io::PlyColumn::of_bytes("oriented", io::PlyType::UInt8, in.orientation->confident.data(), 1));
  io::write_analysis_ply(o.output, in.read.points, in.analysis, wo, extra);
  if (!o.rings.empty()) io::write_rings_ply(o.rings, in.read.points, in.analysis, wo);
  if (o.in.common.quiet) return kOk;

  const std::size_t n = in.analysis.size();
  const double secs = seconds_since(start);
  std::printf("wrote %zu points to %s (%s PLY)\n", n, o.output.string().c_str(), o.ascii ? "ascii" : "binary");
  if (!o.rings.empty()) std::printf("wrote their one-rings to %s\n", o.rings.string().c_str());
  print_analysis_summary(in.analysis, in.report);
  if (in.orientation) print_orientation_summary(*in.orientation);
  std::printf("%.2f s (%s points/s, including reading and writing)\n", secs,
              rate_text(static_cast<double>(n) / secs).c_str());
  return kOk;
}

int run_orient(const OrientOptions& o) {
  AnalyzeOptions a;
  a.in = o.in;
  a.output = o.output;
  a.rings = o.rings;
  a.ascii = o.ascii;
  a.orient = true;
  return run_analyze(a);
}

}  // namespace onering::cli
