#include "onering/evaluation/reference_surface.hpp"

#include "onering/core/error.hpp"
#include "onering/core/io/mesh_io.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace onering {

namespace {

// Triangles -> face normals, areas, vertex normals; drops degenerate triangles.
ReferenceSurface from_triangles(std::vector<Eigen::Vector3d> positions,
                                const std::vector<std::array<std::uint32_t, 3>>& tris) {
  ReferenceSurface m;
  m.positions = std::move(positions);
  std::vector<Eigen::Vector3d> cross(tris.size());
  double largest = 0;
  for (std::size_t f = 0; f < tris.size(); ++f) {
    const auto& t = tris[f];
    const Eigen::Vector3d& a = m.positions[t[0]];
    cross[f] = (m.positions[t[1]] - a).cross(m.positions[t[2]] - a);
    const double dbl = cross[f].norm();
    if (std::isfinite(dbl)) largest = std::max(largest, dbl);
  }
  // The referee's rule (make_cases.py): twice the area must exceed 1e-14 of the largest.
  const double min_double_area = 1e-14 * std::max(largest, 1e-300);
  m.faces.reserve(tris.size());
  m.face_normals.reserve(tris.size());
  m.face_areas.reserve(tris.size());
  std::vector<Eigen::Vector3d> sum(m.positions.size(), Eigen::Vector3d::Zero());
  std::vector<double> magnitude(m.positions.size(), 0.0);
  for (std::size_t f = 0; f < tris.size(); ++f) {
    const auto& t = tris[f];
    const double dbl = cross[f].norm();
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || !(dbl > min_double_area)) {
      ++m.degenerate_faces_dropped;
      continue;
    }
    m.faces.push_back(t);
    m.face_normals.push_back(cross[f] / dbl);
    m.face_areas.push_back(0.5 * dbl);
    for (const std::uint32_t v : t) {  // sum of 2 * area * n: the area-weighted average
      sum[v] += cross[f];
      magnitude[v] += dbl;
    }
  }
  m.vertex_normals.assign(m.positions.size(), Eigen::Vector3d::Zero());
  for (std::size_t v = 0; v < sum.size(); ++v) {
    const double len = sum[v].norm();
    // Faces that cancel (a vertex between two opposite sheets) leave rounding noise only.
    if (magnitude[v] > 0 && len > 1e-12 * magnitude[v]) m.vertex_normals[v] = sum[v] / len;
  }
  return m;
}

}  // namespace

double ReferenceSurface::mean_edge_length() const {
  if (faces.empty()) return 0;
  double total = 0;
  for (const auto& t : faces)
    for (std::size_t e = 0; e < 3; ++e) total += (positions[t[(e + 1) % 3]] - positions[t[e]]).norm();
  return total / (3.0 * static_cast<double>(faces.size()));
}

double ReferenceSurface::bounding_box_diagonal() const {
  if (positions.empty()) return 0;
  Eigen::Vector3d lo = positions.front(), hi = positions.front();
  for (const Eigen::Vector3d& p : positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).norm();
}

ReferenceSurface make_reference_surface(TriangleSoup soup) {
  for (const auto& t : soup.faces)
    for (const std::uint32_t v : t) ONERING_ASSERT(v < soup.positions.size());
  return from_triangles(std::move(soup.positions), soup.faces);
}

ReferenceSurface with_positions(const ReferenceSurface& surface, std::vector<Eigen::Vector3d> positions) {
  ONERING_ASSERT(positions.size() == surface.positions.size());
  ReferenceSurface m = from_triangles(std::move(positions), surface.faces);
  m.degenerate_faces_dropped += surface.degenerate_faces_dropped;
  return m;
}

ReferenceSurface read_reference_surface(const std::filesystem::path& file) {
  ReferenceSurface m = make_reference_surface(io::read_mesh(file));
  if (m.faces.empty()) throw InputError(file.string() + ": mesh has no faces: every face is degenerate (zero area)");
  return m;
}

}  // namespace onering
