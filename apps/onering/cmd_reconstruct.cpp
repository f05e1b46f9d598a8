// onering reconstruct IN -o OUT.{ply,off,obj,stl} [--sphere SPHERE.ply] [--report FILE.json]:
// the analysis, the outward orientation, then the watertight genus-0 reconstruction of section
// 8.1 (libreconstruct, spherical_embedding.hpp).

#include "analysis_input.hpp"
#include "bench_report.hpp"
#include "cmd_common.hpp"
#include "commands.hpp"
#include "progress.hpp"
#include "reconstruct_report.hpp"

#include "onering/core/error.hpp"
#include "onering/core/io/mesh_io.hpp"
#include "onering/core/io/point_io.hpp"
#include "onering/reconstruct/spherical_embedding.hpp"

#include <cstdio>

namespace onering::cli {

int run_reconstruct(const ReconstructOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  // Fail before the work, not after it.
  if (!io::is_mesh_extension(o.output))
    throw InputError(o.output.string() + ": unknown mesh extension (use .ply, .off, .obj or .stl)");
  if (!o.sphere.empty() && o.sphere.extension() != ".ply" && o.sphere.extension() != ".PLY")
    throw InputError(o.sphere.string() + ": the sphere parameterisation is written as PLY (.ply)");

  AnalysedInput in = read_and_analyse(o.in, "reconstruct");
  orient_input(in, o.in);
  Progress progress("embed", o.in.common.quiet);
  const SphericalEmbedding s = with_file_context(o.in.input, [&] {
    return spherical_embedding(in.read.points, in.analysis, o.params, progress.control(o.in.common.threads));
  });
  progress.done();

  io::write_mesh(o.output, s.mesh, true, in.read.points.precision, o.ascii);
  if (!o.sphere.empty()) {
    io::PointTable t;
    t.positions = &s.sphere;
    t.precision = Precision::Float64;
    t.normals = &s.sphere;  // the outward normal of the unit sphere at each point
    io::WriteOptions wo;
    wo.ascii = o.ascii;
    io::write_point_ply(o.sphere, t, wo);
  }
  const double total = seconds_since(start);
  if (!o.report.empty())
    write_text_atomically(o.report, embedding_json(s.report, fmt("\"read_s\": %.4f, \"analysis_s\": %.4f, \"orientation_s\": %.4f, "
                                                                 "\"command_s\": %.4f, \"orientation\": %s",
                                                                 in.read_seconds, in.analysis_seconds,
                                                                 in.orientation->seconds, total,
                                                                 orientation_json(*in.orientation).c_str())));
  if (o.in.common.quiet) return kOk;
  std::printf("wrote the mesh to %s", o.output.string().c_str());
  if (!o.sphere.empty()) std::printf(", its sphere to %s", o.sphere.string().c_str());
  if (!o.report.empty()) std::printf(", the report to %s", o.report.string().c_str());
  std::printf("\n");
  print_analysis_summary(in.analysis, in.report);
  if (in.orientation) print_orientation_summary(*in.orientation);
  print_embedding_report(s.report);
  std::printf("%.2f s in all (read %.2f s, analysis %.2f s, orientation %.2f s, reconstruction %.2f s)\n", total,
              in.read_seconds, in.analysis_seconds, in.orientation ? in.orientation->seconds : 0.0,
              s.report.seconds.total());
  return kOk;
}

}  // namespace onering::cli
