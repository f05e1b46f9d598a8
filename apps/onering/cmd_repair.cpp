// onering repair IN -o OUT.{ply,off,obj,stl}: the analysis, outward orientation and the one-ring
// soup, wrapped into a watertight, 2-manifold, outward mesh of any genus by CGAL's alpha
// wrapping, with alpha and offset from the point spacing of the one-rings (built with CGAL).

#include "analysis_input.hpp"
#include "cmd_common.hpp"
#include "commands.hpp"
#include "progress.hpp"
#include "reconstruct_report.hpp"

#include "onering/core/error.hpp"
#include "onering/core/io/mesh_io.hpp"
#include "onering/reconstruct/neighbourhood_graph.hpp"
#include "onering/reconstruct/triangle_soup.hpp"
#include "onering/repair/repair.hpp"

#include <cstdio>
#include <sstream>

namespace onering::cli {

namespace {

// The report as text, for stdout.
std::string fmt_report(const RepairReport& r, const std::string& output, double seconds) {
  char buf[1024];
  char topology[256];
  if (r.watertight())
    std::snprintf(topology, sizeof topology, "a watertight mesh");
  else  // CGAL guarantees a closed 2-manifold; if the written mesh is not one, say so, with its counts
    std::snprintf(topology, sizeof topology,
                  "a mesh that is NOT watertight (%zu boundary, %zu non-manifold, %zu inconsistent edges, %zu "
                  "non-manifold vertices)",
                  r.boundary_edges, r.non_manifold_edges, r.inconsistent_edges, r.non_manifold_vertices);
  std::snprintf(buf, sizeof buf,
                "wrote %s to %s: %zu vertices, %zu faces, %zu component(s), Euler characteristic %ld, "
                "genus %ld, %s\nalpha %.4g (%.2f x the spacing %.4g), offset %.4g, %d wrap(s)%s; volume %.4g "
                "(soup %.4g); %.2f s wrapping, %.2f s in all\n",
                topology, output.c_str(), r.vertices, r.faces, r.components, r.euler, r.genus,
                r.outward ? "outward" : "NOT outward", r.alpha, r.alpha / r.spacing, r.spacing, r.offset, r.attempts,
                r.leaked ? " -- WARNING: the wrap still looks leaked (volume far below the soup's); try a larger "
                           "--alpha"
                         : (r.attempts > 1 ? " (alpha grown after a leak)" : ""),
                r.volume, r.soup_volume, r.seconds, seconds);
  return buf;
}

}  // namespace

int run_repair(const RepairOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  if (!io::is_mesh_extension(o.output))
    throw InputError(o.output.string() + ": unsupported mesh format '" + o.output.extension().string() +
                     "' (expected .ply, .off, .obj or .stl)");
  AnalysedInput in = read_and_analyse(o.in, "analyze");
  orient_input(in, o.in);
  const OneRingSoup s = one_ring_soup(in.read.points, in.analysis);
  const double spacing = mean_edge_length(neighbourhood_graph(in.analysis), in.read.points.positions);
  if (s.soup.faces.empty() || !(spacing > 0))
    throw InputError(o.in.input.string() + ": no one-ring triangles to wrap (too few or degenerate points)");
  RepairReport r;
  Mesh mesh;
  {
    Progress progress("wrap", o.in.common.quiet);
    mesh = repair_soup(s.soup, spacing, o.params, &r, progress.control(o.in.common.threads));
  }
  if (mesh.n_faces() == 0)  // CGAL's wrap gave nothing (it should not): never write an empty "watertight" mesh
    throw InputError(o.in.input.string() + ": the alpha wrap returned no faces");
  check_interrupt();
  mesh.update_normals();
  io::write_mesh(o.output, mesh, true, in.read.points.precision, o.ascii);
  const std::string summary = fmt_report(r, o.output.string(), seconds_since(start));
  if (!o.report.empty()) {
    std::ostringstream json;
    json << "{\"vertices\": " << r.vertices << ", \"faces\": " << r.faces << ", \"components\": " << r.components
         << ", \"euler\": " << r.euler << ", \"genus\": " << r.genus << ", \"boundary_edges\": " << r.boundary_edges
         << ", \"non_manifold_edges\": " << r.non_manifold_edges << ", \"inconsistent_edges\": " << r.inconsistent_edges
         << ", \"non_manifold_vertices\": " << r.non_manifold_vertices
         << ", \"watertight\": " << (r.watertight() ? "true" : "false") << ", \"alpha\": " << r.alpha
         << ", \"offset\": " << r.offset << ", \"spacing\": " << r.spacing << ", \"attempts\": " << r.attempts
         << ", \"leaked\": " << (r.leaked ? "true" : "false") << ", \"outward\": " << (r.outward ? "true" : "false")
         << ", \"volume\": " << r.volume << ", \"soup_volume\": " << r.soup_volume << ", \"wrap_seconds\": " << r.seconds
         << ", \"orientation\": " << orientation_json(*in.orientation) << ", \"seconds\": " << seconds_since(start) << "}\n";
    write_text_atomically(o.report, json.str());
  }
  if (!o.in.common.quiet) std::fputs(summary.c_str(), stdout);
  return kOk;
}


}  // namespace onering::cli
