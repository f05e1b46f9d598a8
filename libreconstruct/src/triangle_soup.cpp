// The one-ring triangle soup (triangle_soup.hpp): fans of every distinct point, merged.

#include "onering/reconstruct/triangle_soup.hpp"

#include "onering/core/error.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <tuple>

namespace onering {

namespace {

double diagonal(const std::vector<Eigen::Vector3d>& p) {
  if (p.empty()) return 0;
  Eigen::Vector3d lo = p.front(), hi = p.front();
  for (const Eigen::Vector3d& x : p) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  return (hi - lo).norm();
}

}  // namespace

OneRingSoup one_ring_soup(const PointSet& points, const PointAnalysis& a, const SoupParams& p, SoupReport* report) {
  ONERING_ASSERT(a.size() == points.size());
  const std::size_t n = points.size();
  const std::vector<Eigen::Vector3d>& x = points.positions;
  OneRingSoup out;
  out.vertex_of.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    if (a.is_distinct(i)) {
      out.vertex_of[i] = static_cast<std::uint32_t>(out.point_of.size());
      out.point_of.push_back(static_cast<std::uint32_t>(i));
    }
  for (std::size_t i = 0; i < n; ++i)
    if (!a.is_distinct(i)) out.vertex_of[i] = out.vertex_of[a.first_of[i]];
  out.soup.precision = points.precision;
  out.soup.positions.reserve(out.point_of.size());
  out.vertex_normals.reserve(out.point_of.size());
  for (const std::uint32_t i : out.point_of) {
    out.soup.positions.push_back(x[i]);
    out.vertex_normals.push_back(a.normals[i]);
  }

  SoupReport r;
  const double min_area2 = 4 * std::pow(p.degenerate_area * diagonal(x) * diagonal(x), 2);  // (2 * area)^2
  // Every kept fan triangle with its sorted key, then one per key.
  struct Fan {
    std::array<std::uint32_t, 3> key;  // sorted vertex indices
    std::array<std::uint32_t, 3> tri;  // as the fan orients it
  };
  std::vector<Fan> fans;
  fans.reserve(a.rings.indices.size());
  auto sure = [&](std::uint32_t i) { return a.confidence[i] >= p.min_confidence; };
  for (const std::uint32_t i : out.point_of) {
    const auto ring = a.rings.ring(i);
    if (ring.size() < 2) continue;
    for (std::size_t k = 0; k < ring.size(); ++k) {
      const std::uint32_t b = ring[k], c = ring[(k + 1) % ring.size()];
      ++r.fan_triangles;
      if (!sure(i) || !sure(b) || !sure(c)) {
        ++r.low_confidence;
        continue;
      }
      const std::array<std::uint32_t, 3> t{out.vertex_of[i], out.vertex_of[b], out.vertex_of[c]};
      const Eigen::Vector3d f = (x[b] - x[i]).cross(x[c] - x[i]);
      if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2] || f.squaredNorm() <= min_area2) {
        ++r.degenerate;
        continue;
      }
      if (f.dot(a.normals[i]) < 0) {  // the wedge across a gap: not part of the surface
        ++r.gap_wedges;
        continue;
      }
      std::array<std::uint32_t, 3> key = t;
      std::sort(key.begin(), key.end());
      fans.push_back({key, t});
    }
  }
  std::sort(fans.begin(), fans.end(), [](const Fan& u, const Fan& v) {
    return std::tie(u.key, u.tri) < std::tie(v.key, v.tri);
  });
  const std::vector<Eigen::Vector3d>& v = out.soup.positions;
  const std::vector<Eigen::Vector3d>& vn = out.vertex_normals;
  for (std::size_t s = 0; s < fans.size();) {
    std::size_t e = s + 1;
    while (e < fans.size() && fans[e].key == fans[s].key) ++e;
    r.merged += e - s - 1;
    std::array<std::uint32_t, 3> t = fans[s].tri;
    const Eigen::Vector3d f = (v[t[1]] - v[t[0]]).cross(v[t[2]] - v[t[0]]);
    if (f.dot(vn[t[0]] + vn[t[1]] + vn[t[2]]) < 0) std::swap(t[1], t[2]);
    out.soup.faces.push_back(t);
    s = e;
  }
  r.faces = out.soup.faces.size();
  std::vector<char> used(out.point_of.size(), 0);
  for (const auto& t : out.soup.faces) {
    for (const std::uint32_t k : t) used[k] = 1;
    const Eigen::Vector3d f = (v[t[1]] - v[t[0]]).cross(v[t[2]] - v[t[0]]);
    if (f.dot(vn[t[0]]) < 0 || f.dot(vn[t[1]]) < 0 || f.dot(vn[t[2]]) < 0) ++r.faces_against_normals;
  }
  for (std::size_t i = 0; i < n; ++i) r.points_in_faces += used[out.vertex_of[i]];
  if (report) {
    r.topology = soup_topology(out.soup);
    *report = r;
  }
  return out;
}

}  // namespace onering
