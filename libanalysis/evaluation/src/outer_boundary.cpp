// The truth's outer boundary (outer_boundary.hpp).

#include "onering/evaluation/outer_boundary.hpp"

#include "onering/core/error.hpp"
#include "onering/core/parallel_for.hpp"
#include "onering/evaluation/orientation_metrics.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <tuple>
#include <unordered_map>

namespace onering::evaluation {

namespace {

using V3 = Eigen::Vector3d;

// Whether the closed segment p-q crosses triangle (a, b, c) (Moller-Trumbore); a segment in the
// triangle's plane does not.
bool segment_crosses(const V3& p, const V3& q, const V3& a, const V3& b, const V3& c) {
  const V3 e1 = b - a, e2 = c - a, d = q - p;
  const V3 h = d.cross(e2);
  const double det = e1.dot(h);
  if (std::abs(det) <= 1e-12 * e1.norm() * e2.norm() * d.norm()) return false;
  const double f = 1 / det;
  const V3 s = p - a;
  const double u = f * s.dot(h);
  if (u < 0 || u > 1) return false;
  const V3 qv = s.cross(e1);
  const double v = f * d.dot(qv);
  if (v < 0 || u + v > 1) return false;
  const double t = f * e2.dot(qv);
  return t >= 0 && t <= 1;
}

// Two triangles in general position meet where an edge of one crosses the other.
bool triangles_cross(const std::array<V3, 3>& s, const std::array<V3, 3>& t) {
  for (int k = 0; k < 3; ++k) {
    if (segment_crosses(s[k], s[(k + 1) % 3], t[0], t[1], t[2])) return true;
    if (segment_crosses(t[k], t[(k + 1) % 3], s[0], s[1], s[2])) return true;
  }
  return false;
}

// Faces that cross a face they share no vertex with, found through a uniform grid of the faces'
// bounding boxes; each pair is tested once, in the cell of its boxes' overlap's lowest corner.
std::vector<std::uint8_t> crossing_faces(const ReferenceSurface& m) {
  const std::size_t nf = m.face_count();
  std::vector<std::uint8_t> crossing(nf, 0);
  if (nf < 2) return crossing;
  std::vector<Eigen::AlignedBox3d> box(nf);
  Eigen::AlignedBox3d all;
  for (std::size_t f = 0; f < nf; ++f) {
    for (const std::uint32_t v : m.faces[f]) box[f].extend(m.positions[v]);
    all.extend(box[f]);
  }
  const V3 lo = all.min();
  // Twice the mean edge, but never so small that the grid has far more cells than faces (a mesh
  // of very uneven faces would fill a cube of cells with each large one).
  const double cell = std::max(2 * m.mean_edge_length(), all.diagonal().norm() / std::cbrt(static_cast<double>(nf)));
  auto index = [&](const V3& p) {
    return ((p - lo) / cell).array().floor().cast<std::int64_t>().matrix().eval();
  };
  auto key = [](const Eigen::Matrix<std::int64_t, 3, 1>& c) {
    return (c.x() << 42) ^ (c.y() << 21) ^ c.z();
  };
  std::unordered_map<std::int64_t, std::vector<std::uint32_t>> grid;
  for (std::size_t f = 0; f < nf; ++f) {
    const auto a = index(box[f].min()), b = index(box[f].max());
    for (std::int64_t x = a.x(); x <= b.x(); ++x)
      for (std::int64_t y = a.y(); y <= b.y(); ++y)
        for (std::int64_t z = a.z(); z <= b.z(); ++z) grid[key({x, y, z})].push_back(static_cast<std::uint32_t>(f));
  }
  for (const auto& [cell_key, faces] : grid) {
    for (std::size_t i = 0; i < faces.size(); ++i) {
      for (std::size_t j = i + 1; j < faces.size(); ++j) {
        const std::uint32_t f = faces[i], g = faces[j];
        if (!box[f].intersects(box[g])) continue;
        if (key(index(box[f].intersection(box[g]).min())) != cell_key) continue;
        const auto& s = m.faces[f];
        const auto& t = m.faces[g];
        // Shared by position, not index: an unwelded mesh's faces meet at copies of a vertex.
        bool shared = false;
        for (const std::uint32_t u : s)
          for (const std::uint32_t v : t) shared = shared || m.positions[u] == m.positions[v];
        if (shared) continue;
        const std::array<V3, 3> ps{m.positions[s[0]], m.positions[s[1]], m.positions[s[2]]};
        const std::array<V3, 3> pt{m.positions[t[0]], m.positions[t[1]], m.positions[t[2]]};
        if (triangles_cross(ps, pt)) crossing[f] = crossing[g] = 1;
      }
    }
  }
  return crossing;
}

}  // namespace

OuterBoundary outer_boundary(const ReferenceSurface& mesh) {
  const std::size_t nf = mesh.face_count();
  const std::vector<std::uint8_t> crossing = crossing_faces(mesh);
  // Away from the crossings the surface's outer side moves through no other part of it, so faces
  // joined by shared edges there are inside or outside as a whole. Near them they are not: a
  // part can pass through faces it shares a vertex with (which the crossing search skips), and
  // on cow.off regions joined right up to the crossings misjudged 7 of its 32 buried faces. So
  // faces within kBand rings of a crossing face are tested one by one.
  constexpr int kBand = 8;
  std::vector<std::tuple<std::uint32_t, std::uint32_t, std::uint32_t>> edges;
  edges.reserve(3 * nf);
  for (std::size_t f = 0; f < nf; ++f)
    for (int k = 0; k < 3; ++k) {
      const auto [u, v] = std::minmax(mesh.faces[f][static_cast<std::size_t>(k)], mesh.faces[f][static_cast<std::size_t>((k + 1) % 3)]);
      edges.emplace_back(u, v, static_cast<std::uint32_t>(f));
    }
  std::sort(edges.begin(), edges.end());
  std::vector<std::vector<std::uint32_t>> adjacent(nf);
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i;
    while (j < edges.size() && std::get<0>(edges[j]) == std::get<0>(edges[i]) && std::get<1>(edges[j]) == std::get<1>(edges[i])) ++j;
    for (std::size_t a = i; a < j; ++a)
      for (std::size_t b = i; b < j; ++b)
        if (a != b) adjacent[std::get<2>(edges[a])].push_back(std::get<2>(edges[b]));
    i = j;
  }
  std::vector<int> rings(nf, kBand + 1);
  std::vector<std::uint32_t> front;
  for (std::size_t f = 0; f < nf; ++f)
    if (crossing[f]) {
      rings[f] = 0;
      front.push_back(static_cast<std::uint32_t>(f));
    }
  for (std::size_t head = 0; head < front.size(); ++head)
    for (const std::uint32_t g : adjacent[front[head]])
      if (rings[g] > rings[front[head]] + 1 && rings[front[head]] < kBand) {
        rings[g] = rings[front[head]] + 1;
        front.push_back(g);
      }
  const InsideSolid inside(mesh);
  auto face_inside = [&](std::uint32_t f) {
    const auto& t = mesh.faces[f];
    return inside((mesh.positions[t[0]] + mesh.positions[t[1]] + mesh.positions[t[2]]) / 3, f);
  };
  // Regions first (a face near the crossings is a region of its own), then every winding test
  // at once, in parallel: each is a pass over all the faces.
  std::vector<std::uint32_t> region_of(nf, 0), voters;
  std::vector<std::uint8_t> seen(nf, 0);
  std::vector<std::uint32_t> region;
  std::vector<std::size_t> first_voter(1, 0);
  for (std::size_t start = 0; start < nf; ++start) {
    if (seen[start]) continue;
    seen[start] = 1;
    region.assign(1, static_cast<std::uint32_t>(start));
    if (rings[start] > kBand) {
      for (std::size_t head = 0; head < region.size(); ++head)
        for (const std::uint32_t g : adjacent[region[head]])
          if (!seen[g] && rings[g] > kBand) {
            seen[g] = 1;
            region.push_back(g);
          }
    }
    // Three faces spread over a region vote: one offset point can read inside at a sharp
    // concave crease (InsideSolid).
    const std::size_t n = region.size();
    if (n >= 3)
      voters.insert(voters.end(), {region[0], region[n / 2], region[n - 1]});
    else
      voters.push_back(region[0]);
    for (const std::uint32_t f : region) region_of[f] = static_cast<std::uint32_t>(first_voter.size() - 1);
    first_voter.push_back(voters.size());
  }
  std::vector<std::uint8_t> reads_inside(voters.size(), 0);
  parallel_for(voters.size(), RunControl{}, [&](std::size_t v, int) { reads_inside[v] = face_inside(voters[v]) ? 1 : 0; }, 1);
  std::vector<std::uint8_t> interior(nf, 0);
  for (std::size_t f = 0; f < nf; ++f) {
    const std::size_t r = region_of[f], a = first_voter[r], b = first_voter[r + 1];
    std::size_t votes = 0;
    for (std::size_t v = a; v < b; ++v) votes += reads_inside[v];
    interior[f] = 2 * votes > b - a ? 1 : 0;
  }
  OuterBoundary out;
  TriangleSoup kept;
  kept.positions = mesh.positions;
  double area = 0, dropped = 0;
  for (std::size_t f = 0; f < nf; ++f) {
    area += mesh.face_areas[f];
    out.intersecting_faces += crossing[f];
    if (interior[f]) {
      ++out.interior_faces;
      dropped += mesh.face_areas[f];
    } else {
      kept.faces.push_back(mesh.faces[f]);
      out.kept_faces.push_back(static_cast<std::uint32_t>(f));
    }
  }
  out.interior_area_share = area > 0 ? dropped / area : 0;
  // Nothing dropped: the input itself, so that the benches sample exactly the points they did.
  out.surface = out.interior_faces == 0 ? mesh : make_reference_surface(std::move(kept));
  ONERING_ASSERT(out.surface.face_count() == out.kept_faces.size());
  return out;
}

}  // namespace onering::evaluation
