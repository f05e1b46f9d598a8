// The spherical embedding's report on stdout and as JSON (reconstruct_report.hpp).

#include "reconstruct_report.hpp"

#include "bench_report.hpp"

#include "onering/core/error.hpp"
#include "onering/core/io/point_io.hpp"

#include <cstdio>
#include <fstream>
#include <system_error>

namespace onering::cli {

void print_embedding_report(const EmbeddingReport& r) {
  const double share = r.points ? 100.0 * static_cast<double>(r.vertices) / static_cast<double>(r.points) : 0.0;
  std::printf("mesh: %zu vertices (%.2f%% of %zu input points; %zu distinct), %zu faces, %zu edges, Euler characteristic %ld\n",
              r.vertices, share, r.points, r.distinct, r.faces, r.edges, r.euler);
  std::printf("topology: %zu boundary edges, %zu non-manifold edges, %zu non-manifold vertices, %zu unreferenced vertices%s\n",
              r.boundary_edges, r.non_manifold_edges, r.non_manifold_vertices, r.unreferenced_vertices,
              r.boundary_edges + r.non_manifold_edges + r.non_manifold_vertices == 0 && r.euler == 2
                  ? " (closed 2-manifold, genus 0)"
                  : "");
  std::printf("faces against the analysis normals: %zu (%.3f%%); edges not in the one-ring graph: %zu (%.2f%%)\n",
              r.faces_against_normals, r.faces ? 100.0 * static_cast<double>(r.faces_against_normals) / static_cast<double>(r.faces) : 0.0,
              r.edges_not_in_graph, r.edges ? 100.0 * static_cast<double>(r.edges_not_in_graph) / static_cast<double>(r.edges) : 0.0);
  std::printf("edge length / point spacing: mean %.3f, max %.2f, %zu edges above %g\n", r.mean_edge_ratio,
              r.max_edge_ratio, r.long_edges, r.long_edge_ratio);
  const SpherePlacement& s = r.sphere_stats;
  std::printf(
      "steps: disks %zu + %zu points, band %zu (Isomap: %zu landmarks, lambda2/lambda1 %.3f, largest gap %.3f rad); "
      "sphere: %d sweeps%s, fold-overs %zu -> %zu of %zu fan triangles%s, closest neighbours %.2g x mean spacing; "
      "hull: %zu faces, %zu points inserted after it%s, %zu stray points; swaps: %zu ring, %zu Delaunay, %zu untangling%s; "
      "fold repair: %zu vertices moved, faces against the analysis normals %zu -> %zu\n",
      r.north, r.south, r.band, r.landmarks, r.equator_eigen_ratio, r.equator_largest_gap, s.sweeps,
      s.converged ? " (converged)" : "", s.foldovers_before, s.foldovers, s.fan_triangles, s.mirrored ? ", mirrored" : "",
      s.min_spacing, r.hull_faces, r.hull_missing, r.hull_joggled ? " (joggled)" : "", r.stray_points, r.swaps.ring,
      r.swaps.delaunay, r.swaps.untangling, r.swaps.budget_spent ? " (budget spent)" : "", r.folds.moved,
      r.folds.against_before, r.folds.against_after);
  const EmbeddingTimes& t = r.seconds;
  std::printf(
      "time: graph %.2f s, check %.2f s, disks %.2f s, Isomap %.2f s, sphere %.2f s, hull %.2f s, insertion %.2f s, "
      "swaps %.2f s, finish %.2f s; total %.2f s\n",
      t.graph, t.check, t.disks, t.isomap, t.placement, t.hull, t.insertion, t.swaps, t.finish, t.total());
}

std::string embedding_json(const EmbeddingReport& r, const std::string& extra) {
  const SpherePlacement& s = r.sphere_stats;
  const EmbeddingTimes& t = r.seconds;
  std::string j = "{\n";
  auto add = [&j](const std::string& member) { j += "  " + member + ",\n"; };
  add(fmt("\"points\": %zu", r.points));
  add(fmt("\"distinct_points\": %zu", r.distinct));
  add(fmt("\"vertices\": %zu", r.vertices));
  add(fmt("\"faces\": %zu", r.faces));
  add(fmt("\"edges\": %zu", r.edges));
  add(fmt("\"boundary_edges\": %zu", r.boundary_edges));
  add(fmt("\"non_manifold_edges\": %zu", r.non_manifold_edges));
  add(fmt("\"non_manifold_vertices\": %zu", r.non_manifold_vertices));
  add(fmt("\"unreferenced_vertices\": %zu", r.unreferenced_vertices));
  add(fmt("\"euler_characteristic\": %ld", r.euler));
  add(fmt("\"faces_against_analysis_normals\": %zu", r.faces_against_normals));
  add(fmt("\"edges_not_in_one_ring_graph\": %zu", r.edges_not_in_graph));
  add(fmt("\"edge_length_over_spacing\": {\"mean\": %.6g, \"max\": %.6g, \"long\": %zu, \"long_above\": %g}",
          r.mean_edge_ratio, r.max_edge_ratio, r.long_edges, r.long_edge_ratio));
  add(fmt("\"signed_volume\": %.17g", r.volume));
  add(fmt("\"faces_reversed\": %s", r.reversed ? "true" : "false"));
  add(fmt("\"input\": {\"components\": %zu, \"stray_points\": %zu, \"boundary_points\": %zu, \"longest_boundary_run\": %zu, "
          "\"level_set_cycles\": %zu, \"handles\": %zu}",
          r.input.components, r.stray_points, r.input.boundary_points, r.input.longest_boundary_run,
          r.input.level_cycles, r.input.handles));
  add(fmt("\"disks\": {\"north\": %zu, \"south\": %zu, \"band\": %zu, \"diameter\": %.9g}", r.north, r.south, r.band,
          r.diameter));
  add(fmt("\"isomap\": {\"landmarks\": %zu, \"eigen_ratio\": %.6g, \"largest_gap_rad\": %.6g}", r.landmarks,
          r.equator_eigen_ratio, r.equator_largest_gap));
  add(fmt("\"sphere\": {\"sweeps\": %d, \"converged\": %s, \"last_move\": %.6g, \"mirrored\": %s, \"fan_triangles\": %zu, "
          "\"foldovers_before\": %zu, \"foldovers\": %zu, \"folded_points\": %zu, \"min_spacing\": %.6g}",
          s.sweeps, s.converged ? "true" : "false", s.last_move, s.mirrored ? "true" : "false", s.fan_triangles,
          s.foldovers_before, s.foldovers, s.folded_points, s.min_spacing));
  add(fmt("\"hull\": {\"faces\": %zu, \"inserted_after\": %zu, \"joggled\": %s}", r.hull_faces, r.hull_missing,
          r.hull_joggled ? "true" : "false"));
  add(fmt("\"swaps\": {\"ring\": %zu, \"delaunay\": %zu, \"untangling\": %zu, \"refused\": %zu, \"budget_spent\": %s}",
          r.swaps.ring, r.swaps.delaunay, r.swaps.untangling, r.swaps.refused, r.swaps.budget_spent ? "true" : "false"));
  add(fmt("\"fold_repair\": {\"moved\": %zu, \"rounds\": %d, \"against_before\": %zu, \"against_after\": %zu}",
          r.folds.moved, r.folds.rounds, r.folds.against_before, r.folds.against_after));
  if (!extra.empty()) add(extra);
  j += fmt("  \"seconds\": {\"graph\": %.4f, \"check\": %.4f, \"disks\": %.4f, \"isomap\": %.4f, \"sphere\": %.4f, "
           "\"hull\": %.4f, \"insertion\": %.4f, \"swaps\": %.4f, \"finish\": %.4f, \"total\": %.4f}\n}\n",
           t.graph, t.check, t.disks, t.isomap, t.placement, t.hull, t.insertion, t.swaps, t.finish, t.total());
  return j;
}

void write_text_atomically(const std::filesystem::path& file, const std::string& text) {
  io::before_write();
  std::filesystem::path tmp = file;
  tmp += ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.close();
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw InputError(file.string() + ": cannot write file");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw InputError(file.string() + ": cannot write file");
  }
}

}  // namespace onering::cli
