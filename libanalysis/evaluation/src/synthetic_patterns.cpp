// The sampling patterns of section 7.1 (figure 5): grid, hexagonal grid, contours, random but
// evenly distributed, and random, in units of h with d at the origin.

#include "synthetic_patterns.hpp"

#include "onering/core/error.hpp"
#include "onering/core/rng.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace onering::synthetic::detail {

namespace {

constexpr double kPi = std::numbers::pi;

// A lattice point: exact integer squared distance (in h^2 for the grid; i^2 + ij + j^2 for the
// triangular lattice) and two tie-breaking keys.
struct LatticePoint {
  long long d2;
  long long key1, key2;
  long long row, col;  // for the final row-major order
  Eigen::Vector2d uv;
};

// Key of an angle modulo `period` (radians), so that the members of one symmetry orbit of a shell
// (equal distance, angles differing by multiples of `period`) get equal keys.
long long orbit_key(const Eigen::Vector2d& p, double period) {
  if (p.squaredNorm() == 0) return 0;
  double a = std::atan2(p.y(), p.x());
  if (a < 0) a += 2 * kPi;
  double r = std::fmod(a, period);
  if (period - r < 1e-9) r = 0;
  return std::llround(r * 1e6);
}

long long angle_key(const Eigen::Vector2d& p) {
  if (p.squaredNorm() == 0) return 0;
  double a = std::atan2(p.y(), p.x());
  if (a < 0) a += 2 * kPi;
  if (2 * kPi - a < 1e-9) a = 0;
  return std::llround(a * 1e6);
}

}  // namespace

Stream::Stream(std::uint64_t seed, std::uint64_t stream) : engine_(splitmix64(seed ^ splitmix64(stream))) {}

// The n lattice points nearest the origin (the origin included).
//  interior: whole lattice; ties broken by symmetry orbit (angle modulo 90 / 60 degrees), then
//            angle, so a partly used shell contributes whole orbits: the selection keeps the
//            lattice's rotational symmetry whenever it can.
//  boundary: rows v >= 0 (the grid also only the columns |u| <= (m - 1) / 2, m the smallest odd
//            number with m^2 >= n, which makes it the paper's m x m block with d in the middle of
//            its bottom row); ties broken by |u| then sign, keeping the mirror symmetry u -> -u.
Design lattice_design(bool hex, bool boundary, std::size_t n) {
  const auto root = static_cast<long long>(std::ceil(std::sqrt(static_cast<double>(n))));
  const long long window = 2 * root + 4;
  long long half_columns = window;
  if (!hex && boundary) half_columns = (root % 2 == 1 ? root : root + 1) / 2;  // (m - 1) / 2
  const double s3 = std::sqrt(3.0);
  std::vector<LatticePoint> cand;
  for (long long j = boundary ? 0 : -window; j <= window; ++j) {
    for (long long i = -half_columns; i <= half_columns; ++i) {
      LatticePoint p{};
      if (hex) {
        p.d2 = i * i + i * j + j * j;
        p.uv = {static_cast<double>(i) + 0.5 * static_cast<double>(j), 0.5 * s3 * static_cast<double>(j)};
        p.col = 2 * i + j;  // u in units of h / 2
      } else {
        p.d2 = i * i + j * j;
        p.uv = {static_cast<double>(i), static_cast<double>(j)};
        p.col = i;
      }
      p.row = j;
      if (boundary) {
        p.key1 = std::llabs(p.col);
        p.key2 = p.col;
      } else {
        p.key1 = orbit_key(p.uv, hex ? kPi / 3 : kPi / 2);
        p.key2 = angle_key(p.uv);
      }
      cand.push_back(p);
    }
  }
  std::sort(cand.begin(), cand.end(), [](const LatticePoint& a, const LatticePoint& b) {
    if (a.d2 != b.d2) return a.d2 < b.d2;
    if (a.key1 != b.key1) return a.key1 < b.key1;
    return a.key2 < b.key2;
  });
  cand.resize(n);
  // The candidate window must hold every point at least as near as the selected ones: those left
  // out lie at least (window + 1) sqrt3 / 2 away (the grid's strip: window + 1).
  ONERING_ASSERT(cand.back().uv.norm() < 0.85 * static_cast<double>(window));
  std::sort(cand.begin(), cand.end(), [](const LatticePoint& a, const LatticePoint& b) {
    return a.row != b.row ? a.row < b.row : a.col < b.col;
  });
  Design out;
  for (std::size_t i = 0; i < cand.size(); ++i) {
    if (cand[i].d2 == 0) out.centre = i;
    out.uv.push_back(cand[i].uv);
  }
  return out;
}

// contour_count lines of contour_samples samples, line by line. Interior: the lines run along u and
// d is the sample nearest the middle of the middle line (the lower one of two). Boundary: the lines
// run along v and d is the first sample of the middle line, so the pattern lies in v >= 0.
Design contour_design(const PatchParams& p) {
  const int count = p.contour_count, samples = p.contour_samples;
  const int mid_line = (count - 1) / 2;
  const int d_sample = p.boundary ? 0 : (samples - 1) / 2;
  const double s0 = d_sample - 0.5 * (samples - 1);
  const double t0 = (mid_line - 0.5 * (count - 1)) * p.contour_gap;
  Design out;
  for (int i = 0; i < count; ++i) {
    for (int j = 0; j < samples; ++j) {
      const double s = (j - 0.5 * (samples - 1)) - s0;  // along the line, from d
      const double t = (i - 0.5 * (count - 1)) * p.contour_gap - t0;
      if (i == mid_line && j == d_sample) out.centre = out.uv.size();
      out.uv.emplace_back(p.boundary ? Eigen::Vector2d(-t, s) : Eigen::Vector2d(s, t));
    }
  }
  out.uv[out.centre].setZero();  // exactly
  return out;
}

// d at the origin plus n - 1 samples in a region of area n (one h^2 per sample): the disk of radius
// sqrt(n / pi), or for the boundary case the half-disk v >= 0 of radius sqrt(2 n / pi) (for tiny n
// at least 2 min_distance, so that the darts have room). Random: uniform. EvenRandom: dart
// throwing with minimum distance `min_distance` (d included); after 10000 consecutive misses the
// throw starts over (deterministically, same stream).
Design random_design(bool even, bool boundary, std::size_t n, double min_distance, Stream& rng) {
  const double radius = std::max(std::sqrt((boundary ? 2.0 : 1.0) * static_cast<double>(n) / kPi), 2 * min_distance);
  const auto draw = [&] {
    Eigen::Vector2d w = radius * rng.in_unit_disk();
    if (boundary) w.y() = std::abs(w.y());  // folding the disk onto v >= 0 keeps it uniform
    return w;
  };
  const double min2 = min_distance * min_distance;
  for (int attempt = 0; attempt < 1000; ++attempt) {
    Design out;
    out.uv.reserve(n);
    out.uv.emplace_back(0.0, 0.0);
    int misses = 0;
    while (out.uv.size() < n && misses < 10000) {
      const Eigen::Vector2d w = draw();
      const bool ok = !even || std::none_of(out.uv.begin(), out.uv.end(),
                                            [&](const Eigen::Vector2d& q) { return (q - w).squaredNorm() < min2; });
      if (ok) {
        out.uv.push_back(w);
        misses = 0;
      } else {
        ++misses;
      }
    }
    if (out.uv.size() == n) return out;
  }
  throw ParameterError("make_patch: min_distance = " + std::to_string(min_distance) + " spacings leaves no room for " +
                       std::to_string(n) + " evenly spread samples");
}

}  // namespace onering::synthetic::detail
