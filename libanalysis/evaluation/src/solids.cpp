#include "onering/evaluation/solids.hpp"

#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <utility>

namespace onering::evaluation {

TriangleSoup torus_mesh(double R, double r, int nu, int nv) {
  TriangleSoup s;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * std::numbers::pi * i / nu, v = 2 * std::numbers::pi * j / nv;
      s.positions.emplace_back((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v));
    }
  auto id = [&](int i, int j) { return static_cast<std::uint32_t>(((i + nu) % nu) * nv + (j + nv) % nv); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      s.faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      s.faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  return s;
}

TriangleSoup sphere_mesh(const Eigen::Vector3d& centre, double radius, int levels) {
  const double g = (1 + std::sqrt(5.0)) / 2;
  std::vector<Eigen::Vector3d> v = {{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0}, {0, -1, g}, {0, 1, g},
                                    {0, -1, -g}, {0, 1, -g}, {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
  std::vector<std::array<std::uint32_t, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                                 {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                                 {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                                 {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (auto& x : v) x.normalize();
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
    auto middle = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      const auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back((v[a] + v[b]).normalized());
      return mid[key] = static_cast<std::uint32_t>(v.size() - 1);
    };
    std::vector<std::array<std::uint32_t, 3>> next;
    for (const auto& t : f) {
      const std::uint32_t a = middle(t[0], t[1]), b = middle(t[1], t[2]), c = middle(t[2], t[0]);
      next.push_back({t[0], a, c});
      next.push_back({t[1], b, a});
      next.push_back({t[2], c, b});
      next.push_back({a, b, c});
    }
    f = std::move(next);
  }
  TriangleSoup s;
  for (const auto& x : v) s.positions.push_back(centre + radius * x);
  s.faces = std::move(f);
  return s;
}

TriangleSoup plate_with_two_holes(double cell) {
  // A grid of cells over [0, 5] x [0, 3] x [0, 1]; a voxel is solid unless it lies in a hole.
  // The boundary faces of the solid voxels, with shared vertices, make the closed polyhedron.
  const int nx = static_cast<int>(std::lround(5 / cell)), ny = static_cast<int>(std::lround(3 / cell)),
            nz = static_cast<int>(std::lround(1 / cell));
  auto solid = [&](int i, int j, int k) {
    if (i < 0 || j < 0 || k < 0 || i >= nx || j >= ny || k >= nz) return false;
    const double x = (i + 0.5) * cell, y = (j + 0.5) * cell;
    const bool hole = y > 1 && y < 2 && ((x > 1 && x < 2) || (x > 3 && x < 4));
    return !hole;
  };
  TriangleSoup s;
  std::map<std::array<int, 3>, std::uint32_t> index;
  auto vertex = [&](int i, int j, int k) {
    const std::array<int, 3> key{i, j, k};
    const auto it = index.find(key);
    if (it != index.end()) return it->second;
    s.positions.emplace_back(i * cell, j * cell, k * cell);
    return index[key] = static_cast<std::uint32_t>(s.positions.size() - 1);
  };
  // For a face of voxel (i, j, k) normal to `axis` on side `dir`, its four corners counter-clockwise
  // seen from outside.
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k) {
        if (!solid(i, j, k)) continue;
        for (int axis = 0; axis < 3; ++axis)
          for (const int dir : {-1, 1}) {
            std::array<int, 3> n{i, j, k};
            n[static_cast<std::size_t>(axis)] += dir;
            if (solid(n[0], n[1], n[2])) continue;
            const int a = (axis + 1) % 3, b = (axis + 2) % 3;
            std::array<std::array<int, 3>, 4> c;
            for (int q = 0; q < 4; ++q) {
              std::array<int, 3> p{i, j, k};
              p[static_cast<std::size_t>(axis)] += dir > 0 ? 1 : 0;
              const int da = (q == 1 || q == 2) ? 1 : 0, db = (q >= 2) ? 1 : 0;
              p[static_cast<std::size_t>(a)] += da;
              p[static_cast<std::size_t>(b)] += db;
              c[static_cast<std::size_t>(q)] = p;
            }
            std::array<std::uint32_t, 4> w;
            for (std::size_t q = 0; q < 4; ++q) w[q] = vertex(c[q][0], c[q][1], c[q][2]);
            // (a, b, axis) is right-handed: the order 0-1-2-3 winds about +axis.
            if (dir > 0) {
              s.faces.push_back({w[0], w[1], w[2]});
              s.faces.push_back({w[0], w[2], w[3]});
            } else {
              s.faces.push_back({w[0], w[2], w[1]});
              s.faces.push_back({w[0], w[3], w[2]});
            }
          }
      }
  return s;
}

TriangleSoup merge_soups(const TriangleSoup& a, const TriangleSoup& b) {
  TriangleSoup s = a;
  const auto shift = static_cast<std::uint32_t>(a.positions.size());
  s.positions.insert(s.positions.end(), b.positions.begin(), b.positions.end());
  for (auto f : b.faces) {
    for (auto& v : f) v += shift;
    s.faces.push_back(f);
  }
  return s;
}

TriangleSoup named_solid(std::string_view name) {
  if (name == "torus") return torus_mesh(1.0, 0.4);
  if (name == "genus2") return plate_with_two_holes();
  if (name == "two-spheres")
    return merge_soups(sphere_mesh({0, 0, 0}, 1.0), sphere_mesh({3, 0, 0}, 1.0));
  return {};
}

}  // namespace onering::evaluation
