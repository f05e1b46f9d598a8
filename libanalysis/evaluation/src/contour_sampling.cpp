// The `contour` variant of the mesh cases: plane crossings chained into polylines, sampled at
// arclength spacing (contour_sampling.hpp).

#include "contour_sampling.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>
#include <vector>

namespace onering::evaluation::detail {

namespace {

// A crossing point of plane `plane` with the mesh edge (lo, hi), lo < hi: the same key in the two
// triangles that share the edge, so that their segments chain.
struct CrossKey {
  std::int64_t plane;
  std::uint32_t lo, hi;
  auto operator<=>(const CrossKey&) const = default;
};

struct Segment {
  std::size_t face;
  std::array<Eigen::Vector3d, 2> end;
  std::array<CrossKey, 2> key;
};

// All (triangle, plane) crossings for planes h_i = h0 + i dz. A vertex is above when z >= h; a
// triangle crosses plane i when some but not all of its vertices are above.
std::vector<Segment> plane_segments(const ReferenceSurface& m, int axis, double h0, double dz) {
  std::vector<Segment> out;
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    const auto& t = m.faces[f];
    const double z[3] = {m.positions[t[0]][axis], m.positions[t[1]][axis], m.positions[t[2]][axis]};
    const double zmin = std::min({z[0], z[1], z[2]}), zmax = std::max({z[0], z[1], z[2]});
    // candidate planes widened by one on each side against rounding; the exact test decides
    const auto i_lo = static_cast<std::int64_t>(std::floor((zmin - h0) / dz)) - 1;
    const auto i_hi = static_cast<std::int64_t>(std::floor((zmax - h0) / dz)) + 1;
    for (std::int64_t i = i_lo; i <= i_hi; ++i) {
      const double h = h0 + static_cast<double>(i) * dz;
      const bool above[3] = {z[0] >= h, z[1] >= h, z[2] >= h};
      if (above[0] == above[1] && above[1] == above[2]) continue;
      Segment s;
      s.face = f;
      int found = 0;
      for (int e = 0; e < 3 && found < 2; ++e) {
        const int e1 = (e + 1) % 3;
        if (above[e] == above[e1]) continue;
        const std::uint32_t a = t[static_cast<std::size_t>(e)], b = t[static_cast<std::size_t>(e1)];
        const std::uint32_t lo = std::min(a, b), hi = std::max(a, b);
        const double zl = m.positions[lo][axis], zh = m.positions[hi][axis];
        const double tt = (h - zl) / (zh - zl);
        s.end[static_cast<std::size_t>(found)] = m.positions[lo] + tt * (m.positions[hi] - m.positions[lo]);
        s.key[static_cast<std::size_t>(found)] = {i, lo, hi};
        ++found;
      }
      out.push_back(s);
    }
  }
  return out;
}

struct Chain {
  std::vector<std::size_t> segments;
  std::vector<int> entering_side;  // which end of each segment the traversal enters by
};

// Links segments sharing a crossing point into polylines (each key pairs its first two
// occurrences; a third, on a non-manifold edge, stays an open end).
std::vector<Chain> chain_segments(const std::vector<Segment>& segs) {
  const std::size_t m = segs.size();
  std::vector<std::size_t> order(2 * m);
  std::iota(order.begin(), order.end(), std::size_t{0});
  auto key = [&](std::size_t flat) { return segs[flat / 2].key[flat % 2]; };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return key(a) < key(b); });
  std::vector<std::int64_t> nbr(2 * m, -1);
  for (std::size_t i = 0; i + 1 < order.size(); ++i) {
    const bool group_start = i == 0 || key(order[i]) != key(order[i - 1]);
    if (group_start && key(order[i]) == key(order[i + 1])) {
      nbr[order[i]] = static_cast<std::int64_t>(order[i + 1]);
      nbr[order[i + 1]] = static_cast<std::int64_t>(order[i]);
    }
  }
  std::vector<char> visited(m, 0);
  std::vector<Chain> chains;
  for (std::size_t s = 0; s < m; ++s) {
    if (visited[s]) continue;
    visited[s] = 1;
    std::vector<std::size_t> fwd{s};
    std::vector<int> fwd_in{0};
    bool closed = false;
    std::size_t cur = s;
    int in_side = 0;
    for (;;) {
      const std::int64_t nb = nbr[2 * cur + static_cast<std::size_t>(1 - in_side)];
      if (nb < 0) break;
      const auto ns = static_cast<std::size_t>(nb) / 2;
      const int nside = static_cast<int>(nb % 2);
      if (visited[ns]) {
        closed = ns == s;
        break;
      }
      visited[ns] = 1;
      fwd.push_back(ns);
      fwd_in.push_back(nside);
      cur = ns;
      in_side = nside;
    }
    std::vector<std::size_t> bwd;
    std::vector<int> bwd_in;
    if (!closed) {
      cur = s;
      int out_side = 0;
      for (;;) {
        const std::int64_t nb = nbr[2 * cur + static_cast<std::size_t>(out_side)];
        if (nb < 0) break;
        const auto ns = static_cast<std::size_t>(nb) / 2;
        const int nside = static_cast<int>(nb % 2);
        if (visited[ns]) break;
        visited[ns] = 1;
        bwd.push_back(ns);
        bwd_in.push_back(1 - nside);
        cur = ns;
        out_side = 1 - nside;
      }
    }
    Chain c;
    c.segments.assign(bwd.rbegin(), bwd.rend());
    c.segments.insert(c.segments.end(), fwd.begin(), fwd.end());
    c.entering_side.assign(bwd_in.rbegin(), bwd_in.rend());
    c.entering_side.insert(c.entering_side.end(), fwd_in.begin(), fwd_in.end());
    chains.push_back(std::move(c));
  }
  return chains;
}

}  // namespace

void sample_contours(const ReferenceSurface& m, const MeshCaseParams& p, Rng rng, MeshCase& c) {
  const int axis = p.contour_axis;
  double zlo = m.positions.front()[axis], zhi = zlo;
  for (const Eigen::Vector3d& v : m.positions) {
    zlo = std::min(zlo, v[axis]);
    zhi = std::max(zhi, v[axis]);
  }
  const double area = std::accumulate(m.face_areas.begin(), m.face_areas.end(), 0.0);
  const double n = static_cast<double>(p.n);
  // points ~ ratio L / dz, and contour length L ~ (pi / 4) area / dz  =>  the first dz
  double dz = std::sqrt(p.contour_ratio * 0.785 * area / n);
  const double phase = rng.uniform();
  std::vector<Segment> segs;
  for (int iteration = 0;; ++iteration) {
    const double h0 = zlo + phase * dz - dz;  // plane 0 below the mesh, random phase
    segs = plane_segments(m, axis, h0, dz);
    double length = 0;
    for (const Segment& s : segs) length += (s.end[1] - s.end[0]).norm();
    const double estimate = p.contour_ratio * length / dz;
    // Unlike the referee, stop only right after sampling the planes, so that the planes are
    // exactly contour_ratio * s apart.
    if (iteration == 4 || std::abs(estimate / n - 1) < 0.01 || !(estimate > 0)) break;
    dz *= std::sqrt(estimate / n);
  }
  const double s = dz / p.contour_ratio;
  c.plane_spacing = dz;
  c.along_spacing = s;
  {
    std::vector<std::int64_t> planes;
    for (const Segment& g : segs) planes.push_back(g.key[0].plane);
    std::sort(planes.begin(), planes.end());
    c.planes_hit = static_cast<std::size_t>(std::unique(planes.begin(), planes.end()) - planes.begin());
  }
  const std::vector<Chain> chains = chain_segments(segs);
  c.contours = chains.size();
  for (const Chain& ch : chains) {
    const double offset = rng.uniform() * s;
    double start = 0;  // arclength at the current segment's start
    std::size_t k = 0;
    double g = offset;  // arclength of the next sample
    for (std::size_t j = 0; j < ch.segments.size(); ++j) {
      const Segment& sg = segs[ch.segments[j]];
      const auto in = static_cast<std::size_t>(ch.entering_side[j]);
      const Eigen::Vector3d& a = sg.end[in];
      const Eigen::Vector3d& b = sg.end[1 - in];
      const double len = (b - a).norm();
      while (g <= start + len) {
        const double t = len > 0 ? std::clamp((g - start) / len, 0.0, 1.0) : 0.0;
        c.points.positions.push_back(a + t * (b - a));
        c.truth.push_back(m.face_normals[sg.face]);
        ++k;
        g = offset + static_cast<double>(k) * s;
      }
      start += len;
    }
  }
}

}  // namespace onering::evaluation::detail
