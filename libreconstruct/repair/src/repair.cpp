// Volumetric repair by CGAL's 3D alpha wrapping (repair.hpp). The only translation unit of the
// project, with cgal_baselines.cpp, that includes CGAL.

#include "onering/repair/repair.hpp"

#include "onering/core/error.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/alpha_wrap_3.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

namespace onering {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
namespace PMP = CGAL::Polygon_mesh_processing;

double soup_volume(const TriangleSoup& s) {
  double v = 0;
  for (const auto& f : s.faces) v += s.positions[f[0]].dot(s.positions[f[1]].cross(s.positions[f[2]]));
  return v / 6.0;
}

double soup_area(const TriangleSoup& s) {
  double a = 0;
  for (const auto& f : s.faces)
    a += (s.positions[f[1]] - s.positions[f[0]]).cross(s.positions[f[2]] - s.positions[f[0]]).norm();
  return a / 2.0;
}

// CGAL's wrapping visitor (the hooks of CGAL::Alpha_wraps_3::internal::Wrapping_default_visitor):
// progress and cancellation between two facets of the flood fill.
struct ProgressVisitor {
  const RunControl* control = nullptr;
  double expected = 1;  // facets a wrap of this soup is guessed to treat (for the fraction only)
  std::size_t facets = 0;
  std::chrono::steady_clock::time_point last = std::chrono::steady_clock::now();

  template <typename W>
  void on_alpha_wrapping_begin(const W&) {}
  template <typename W>
  void on_flood_fill_begin(const W&) {}
  template <typename W, typename G>
  void before_facet_treatment(const W&, const G&) {
    if (++facets % 1024 != 0 || !control->progress) return;
    const auto now = std::chrono::steady_clock::now();
    if (now - last < std::chrono::milliseconds(200)) return;
    last = now;
    const double f = static_cast<double>(facets) / (static_cast<double>(facets) + expected);
    if (!control->progress(f)) throw Cancelled();
  }
  template <typename W, typename P>
  void before_Steiner_point_insertion(const W&, const P&) {}
  template <typename W, typename V>
  void after_Steiner_point_insertion(const W&, V) {}
  template <typename W>
  void on_flood_fill_end(const W&) {}
  template <typename W>
  void on_alpha_wrapping_end(const W&) {}
};

Mesh to_mesh(const SurfaceMesh& sm) {
  TriangleSoup soup;
  std::vector<std::uint32_t> index(sm.number_of_vertices() + sm.number_of_removed_vertices(), 0);
  for (const auto v : sm.vertices()) {
    index[static_cast<std::size_t>(v)] = static_cast<std::uint32_t>(soup.positions.size());
    const Point& p = sm.point(v);
    soup.positions.emplace_back(p.x(), p.y(), p.z());
  }
  for (const auto f : sm.faces()) {
    std::array<std::uint32_t, 3> t{};
    std::size_t k = 0;
    for (const auto v : CGAL::vertices_around_face(sm.halfedge(f), sm))
      if (k < 3) t[k++] = index[static_cast<std::size_t>(v)];
    soup.faces.push_back(t);
  }
  return mesh_from_soup(soup);
}

}  // namespace

Mesh repair_soup(const TriangleSoup& soup, double spacing, const RepairParams& p, RepairReport* report,
                 const RunControl& control) {
  const auto t0 = std::chrono::steady_clock::now();
  if (soup.faces.empty()) throw InputError("the soup has no faces: nothing to repair");
  if (!(spacing > 0) || !std::isfinite(spacing)) throw InputError("the point spacing is not positive: nothing to repair");
  for (const Eigen::Vector3d& x : soup.positions)
    if (!x.allFinite()) throw InputError("the soup has a NaN or infinite vertex: nothing to repair");
  std::vector<Point> points;
  points.reserve(soup.positions.size());
  for (const Eigen::Vector3d& x : soup.positions) points.emplace_back(x.x(), x.y(), x.z());
  std::vector<std::array<std::size_t, 3>> faces;
  faces.reserve(soup.faces.size());
  for (const auto& f : soup.faces) faces.push_back({f[0], f[1], f[2]});

  RepairReport r;
  r.spacing = spacing;
  // The one-rings' fans overlap, so the soup covers the surface about m = soup area / surface
  // area times: its volume is m times the enclosed one. The wrap's area stands in for the surface's.
  const double volume_of_soup = soup_volume(soup), area_of_soup = soup_area(soup);
  Eigen::Vector3d lo = soup.positions.front(), hi = lo;
  for (const Eigen::Vector3d& x : soup.positions) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  double alpha = std::max(p.alpha_spacings * spacing, p.min_alpha_diagonal * (hi - lo).norm());
  SurfaceMesh wrap;
  for (int attempt = 0; attempt <= p.max_retries; ++attempt) {
    wrap.clear();
    r.alpha = alpha;
    r.offset = p.offset_fraction * alpha;
    ProgressVisitor visitor;
    visitor.control = &control;
    visitor.expected = 20.0 * static_cast<double>(faces.size());
    CGAL::alpha_wrap_3(points, faces, r.alpha, r.offset, wrap, CGAL::parameters::default_values(),
                       CGAL::parameters::visitor(visitor));
    r.attempts = attempt + 1;
    r.volume = wrap.number_of_faces() > 0 ? PMP::volume(wrap) : 0.0;
    const double wrap_area = wrap.number_of_faces() > 0 ? PMP::area(wrap) : 0.0;
    r.soup_volume = area_of_soup > 0 ? volume_of_soup * wrap_area / area_of_soup : 0.0;
    // A wrap that slipped through a gap in the soup hugs both sides of it: a thin shell whose
    // volume is a small part of what the soup encloses.
    r.leaked = r.soup_volume > 0 && r.volume < p.leak_volume_ratio * r.soup_volume;
    if (!r.leaked) break;
    alpha *= p.alpha_growth;
  }
  r.outward = wrap.number_of_faces() > 0 && PMP::is_outward_oriented(wrap);
  auto fcc = wrap.add_property_map<SurfaceMesh::Face_index, std::size_t>("f:cc").first;
  r.components = PMP::connected_components(wrap, fcc);
  r.vertices = wrap.number_of_vertices();
  r.faces = wrap.number_of_faces();
  r.euler = static_cast<long>(wrap.number_of_vertices()) - static_cast<long>(wrap.number_of_edges()) +
            static_cast<long>(wrap.number_of_faces());
  r.genus = (2 * static_cast<long>(r.components) - r.euler) / 2;
  Mesh out = to_mesh(wrap);
  const SoupTopology t = soup_topology(soup_from_mesh(out));
  r.boundary_edges = t.boundary_edges;
  r.non_manifold_edges = t.non_manifold_edges;
  r.inconsistent_edges = t.inconsistent_edges;
  r.non_manifold_vertices = t.non_manifold_vertices;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (report) *report = r;
  return out;
}

bool has_self_intersections(const Mesh& mesh) {
  const TriangleSoup s = soup_from_mesh(mesh);
  SurfaceMesh sm;
  std::vector<SurfaceMesh::Vertex_index> v;
  v.reserve(s.positions.size());
  for (const Eigen::Vector3d& x : s.positions) v.push_back(sm.add_vertex(Point(x.x(), x.y(), x.z())));
  for (const auto& f : s.faces) sm.add_face(v[f[0]], v[f[1]], v[f[2]]);
  return PMP::does_self_intersect(sm);
}

}  // namespace onering
