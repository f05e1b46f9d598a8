// onering normals IN -o OUT.ply --method onering|svd|quadratic|cubic

#include "analysis_input.hpp"
#include "cmd_common.hpp"
#include "commands.hpp"
#include "progress.hpp"

#include "onering/analysis/analyze.hpp"
#include "onering/core/knn_index.hpp"
#include "onering/evaluation/baselines.hpp"

#include <omp.h>

#include <cstdio>

namespace onering::cli {

namespace {
int detail_threads(int requested) { return requested > 0 ? requested : omp_get_max_threads(); }
}  // namespace

int run_normals(const NormalsOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  if (o.orient && o.method != "onering")
    throw ParameterError("--orient needs --method onering (the orientation walks the one-rings)");
  io::ReadResult in;
  double load_s = 0;
  std::vector<Eigen::Vector3d> normals;
  if (o.method == "onering") {
    AnalysedInput a = read_and_analyse(o.in, "normals");
    if (o.orient) orient_input(a, o.in);
    in = std::move(a.read);
    load_s = a.read_seconds;
    normals = std::move(a.analysis.normals);
  } else {
    in = read_input(o.in.input, o.in.drop_invalid, o.in.common.quiet);
    load_s = seconds_since(start);
    BaselineParams bp;
    bp.method = *parse_baseline_method(o.method);
    bp.k = static_cast<std::size_t>(o.in.params.k);
    bp.reweight_rounds = o.reweight;
    if (in.points.size() < bp.k + 1)
      throw InputError(o.in.input.string() + ": " + std::to_string(in.points.size()) + " points, but k = " +
                       std::to_string(bp.k) + " needs at least " + std::to_string(bp.k + 1) + "; use a smaller --k");
    with_file_context(o.in.input, [&] { check_coordinate_range(in.points.positions); });
    Progress progress("normals", o.in.common.quiet);
    const RunControl rc = progress.control(o.in.common.threads);
    const KnnIndex index(in.points.positions);
    const KnnTable knn = compute_knn(index, bp.k, rc);
    normals = baseline_normals(in.points.positions, knn, bp, rc);
  }
  const double compute_s = seconds_since(start) - load_s;
  io::WriteOptions wo;
  wo.ascii = o.ascii;
  io::write_normals_ply(o.output, in.points, normals, wo);
  if (o.timing)
    std::printf("TIMING load_s=%.6f compute_s=%.6f write_s=%.6f n=%zu parallel=1 threads=%d\n", load_s, compute_s,
                seconds_since(start) - load_s - compute_s, normals.size(), detail_threads(o.in.common.threads));
  if (!o.in.common.quiet) {
    const double secs = seconds_since(start);
    std::printf("wrote %zu %s normals to %s (%.2f s, %s points/s including I/O)\n", normals.size(), o.method.c_str(),
                o.output.string().c_str(), secs, rate_text(static_cast<double>(normals.size()) / secs).c_str());
  }
  return kOk;
}

}  // namespace onering::cli
