// onering soup IN -o OUT.{ply,off,obj,stl}: the analysis, outward orientation, then every
// one-ring as a fan of triangles, merged into one soup over the distinct input points in input
// order, faces oriented by the normals. Also reports how OpenMesh holds it (duplicated vertices
// at complex edges).

#include "analysis_input.hpp"
#include "cmd_common.hpp"
#include "commands.hpp"
#include "progress.hpp"

#include "onering/core/error.hpp"
#include "onering/core/io/mesh_io.hpp"
#include "onering/reconstruct/triangle_soup.hpp"

#include <cstdio>

namespace onering::cli {

int run_soup(const SoupOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  if (!io::is_mesh_extension(o.output))
    throw InputError(o.output.string() + ": unsupported mesh format '" + o.output.extension().string() +
                     "' (expected .ply, .off, .obj or .stl)");
  AnalysedInput in = read_and_analyse(o.in, "analyze");
  orient_input(in, o.in);
  SoupReport r;
  const OneRingSoup s = one_ring_soup(in.read.points, in.analysis, o.soup, &r);
  if (s.soup.faces.empty())
    throw InputError(o.in.input.string() + ": no triangle left (every one-ring degenerate or below --min-confidence)");
  io::MeshWriteOptions wo;
  wo.ascii = o.ascii;
  wo.vertex_normals = &s.vertex_normals;
  io::write_mesh(o.output, s.soup, wo);
  if (o.in.common.quiet) return kOk;
  SoupToMeshReport om;
  const Mesh mesh = mesh_from_soup(s.soup, &om);
  const std::size_t n = in.read.points.size();
  std::printf("wrote %zu faces over %zu vertices to %s\n", s.soup.faces.size(), s.soup.positions.size(),
              o.output.string().c_str());
  std::printf("points in a face: %zu of %zu (%.2f%%); fan triangles %zu, merged %zu, gap wedges %zu, degenerate %zu",
              r.points_in_faces, n, 100.0 * static_cast<double>(r.points_in_faces) / static_cast<double>(n),
              r.fan_triangles, r.merged, r.gap_wedges, r.degenerate);
  if (r.low_confidence > 0) std::printf(", below --min-confidence %zu", r.low_confidence);
  std::printf("\nfaces against a vertex normal: %zu (%.2f%%)\n", r.faces_against_normals,
              100.0 * static_cast<double>(r.faces_against_normals) / static_cast<double>(r.faces));
  std::printf("soup edges: %zu boundary, %zu non-manifold, %zu inconsistently oriented; %zu non-manifold vertices\n",
              r.topology.boundary_edges, r.topology.non_manifold_edges, r.topology.inconsistent_edges,
              r.topology.non_manifold_vertices);
  std::printf("as an OpenMesh mesh: %zu faces, %zu vertices (%zu duplicated at complex edges or vertices)\n",
              mesh.n_faces(), mesh.n_vertices(), om.vertices_duplicated);
  print_orientation_summary(*in.orientation);
  std::printf("%.2f s\n", seconds_since(start));
  return kOk;
}

}  // namespace onering::cli
