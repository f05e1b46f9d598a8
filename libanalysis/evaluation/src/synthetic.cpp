// The synthetic test shapes of paper section 7.1: a 2-D sampling pattern in a parameter plane,
// mapped onto one of six shapes, with tangential and normal noise.
//
// Order of work in make_patch: design the pattern (in units of h, d at the origin), slide the
// samples (tangential noise), map them onto the surface, displace them along the normal (normal
// noise), pick d's nearest neighbours. Three independent random streams (pattern, tangential,
// normal), so e.g. raising the normal noise scales the same displacements and leaves the pattern
// and the tangential noise alone.
#include "onering/evaluation/synthetic.hpp"

#include "onering/core/error.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <string>

namespace onering::synthetic {

namespace {

constexpr double kPi = std::numbers::pi;

// ---------------------------------------------------------------------------------------------
// Random numbers: std::mt19937_64 is specified bit for bit by the standard; the distributions of
// <random> are not, so uniform doubles are made here from the top 53 bits.

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

class Stream {
 public:
  Stream(std::uint64_t seed, std::uint64_t stream) : engine_(splitmix64(seed ^ splitmix64(stream))) {}
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform in the closed unit disk (rejection from the square: no trigonometry).
  Eigen::Vector2d in_unit_disk() {
    for (;;) {
      const Eigen::Vector2d w(uniform(-1, 1), uniform(-1, 1));
      if (w.squaredNorm() <= 1.0) return w;
    }
  }

 private:
  std::mt19937_64 engine_;
};

// ---------------------------------------------------------------------------------------------
// Patterns, in units of h, with d at the origin.

struct Design {
  std::vector<Eigen::Vector2d> uv;
  std::size_t centre = 0;
};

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
  const double radius =
      std::max(std::sqrt((boundary ? 2.0 : 1.0) * static_cast<double>(n) / kPi), 2 * min_distance);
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
      const bool ok = !even || std::none_of(out.uv.begin(), out.uv.end(), [&](const Eigen::Vector2d& q) {
        return (q - w).squaredNorm() < min2;
      });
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

// ---------------------------------------------------------------------------------------------
// The corner: three faces, adjacent normals c * 90 degrees apart, symmetric about +z.

struct CornerFrame {
  std::array<Eigen::Vector3d, 3> normal;  // face k lies between rays k and k + 1
  std::array<Eigen::Vector3d, 3> ray;     // edge ray k, in the parameter plane at angle ray_angle(k)
  double omega;                           // the angle between adjacent rays, the faces' opening
};

double ray_angle(int k) { return kPi / 6 + k * (2 * kPi / 3); }  // 30, 150, 270 degrees

CornerFrame corner_frame(double c) {
  // Face normal k: (sin g cos psi_k, sin g sin psi_k, cos g), psi_k = ray_angle(k) + 60 degrees.
  // Adjacent normals at angle phi: cos phi = 1 - 1.5 sin^2 g. Rays (sin b cos theta, sin b sin
  // theta, -cos b) lie in both neighbouring faces when tan b tan g = 2.
  const double phi = c * kPi / 2;
  const double g = std::asin(std::sqrt(std::clamp((2.0 / 3.0) * (1 - std::cos(phi)), 0.0, 1.0)));
  const double b = std::atan2(2 * std::cos(g), std::sin(g));
  CornerFrame f{};
  for (int k = 0; k < 3; ++k) {
    const double psi = ray_angle(k) + kPi / 3, theta = ray_angle(k);
    f.normal[k] = {std::sin(g) * std::cos(psi), std::sin(g) * std::sin(psi), std::cos(g)};
    f.ray[k] = {std::sin(b) * std::cos(theta), std::sin(b) * std::sin(theta), -std::cos(b)};
  }
  f.omega = std::acos(std::clamp(f.ray[0].dot(f.ray[1]), -1.0, 1.0));
  return f;
}

SurfacePoint corner_point(double c, const Eigen::Vector2d& uv, double tol) {
  const CornerFrame f = corner_frame(c);
  const double r = uv.norm();
  double a = std::atan2(uv.y(), uv.x());
  while (a < ray_angle(0)) a += 2 * kPi;
  while (a >= ray_angle(0) + 2 * kPi) a -= 2 * kPi;
  const int k = std::clamp(static_cast<int>((a - ray_angle(0)) / (2 * kPi / 3)), 0, 2);
  const int k1 = (k + 1) % 3;
  const double t = std::clamp((a - ray_angle(k)) / (2 * kPi / 3), 0.0, 1.0);
  const Eigen::Vector3d dir =
      (std::sin((1 - t) * f.omega) * f.ray[k] + std::sin(t * f.omega) * f.ray[k1]) / std::sin(f.omega);
  SurfacePoint out{r * dir, f.normal[k], ShapeClass::Flat};
  if (r <= tol) {
    out.normal = (f.normal[0] + f.normal[1] + f.normal[2]).normalized();
    out.label = ShapeClass::Corner;
    return out;
  }
  for (const int m : {k, k1}) {  // on the ray m, between faces m - 1 and m?
    const Eigen::Vector2d along(std::cos(ray_angle(m)), std::sin(ray_angle(m)));
    const double perp = std::abs(along.x() * uv.y() - along.y() * uv.x());
    if (uv.dot(along) > 0 && perp <= tol) {
      out.normal = (f.normal[(m + 2) % 3] + f.normal[m]).normalized();
      out.label = ShapeClass::Edge;
    }
  }
  return out;
}

void check(bool ok, const std::string& what) {
  if (!ok) throw ParameterError("make_patch: " + what);
}

std::string num(double x) {
  std::string s = std::to_string(x);
  while (s.size() > 1 && s.back() == '0' && s[s.size() - 2] != '.') s.pop_back();
  return s;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

std::string_view shape_name(Shape s) {
  switch (s) {
    case Shape::Flat: return "flat";
    case Shape::Cylinder: return "cylinder";
    case Shape::Sphere: return "sphere";
    case Shape::Saddle: return "saddle";
    case Shape::Edge: return "edge";
    case Shape::Corner: return "corner";
  }
  return "?";
}

std::string_view pattern_name(Pattern p) {
  switch (p) {
    case Pattern::Grid: return "grid";
    case Pattern::Hexagonal: return "hex";
    case Pattern::Contours: return "contours";
    case Pattern::EvenRandom: return "even";
    case Pattern::Random: return "random";
  }
  return "?";
}

std::optional<Shape> parse_shape(std::string_view name) {
  for (const Shape s : kShapes)
    if (shape_name(s) == name) return s;
  return std::nullopt;
}

std::optional<Pattern> parse_pattern(std::string_view name) {
  for (const Pattern p : kPatterns)
    if (pattern_name(p) == name) return p;
  return std::nullopt;
}

ShapeClass expected_class(Shape s) {
  switch (s) {
    case Shape::Flat: return ShapeClass::Flat;
    case Shape::Cylinder: return ShapeClass::Ridge;
    case Shape::Sphere: return ShapeClass::Bowl;
    case Shape::Saddle: return ShapeClass::Saddle;
    case Shape::Edge: return ShapeClass::Edge;
    case Shape::Corner: return ShapeClass::Corner;
  }
  return ShapeClass::Flat;
}

SurfacePoint surface_point(Shape shape, double curvature, double half_width, const Eigen::Vector2d& uv,
                           double feature_tolerance) {
  const double u = uv.x(), v = uv.y();
  const double kappa = curvature / (kRadiusPerHalfWidth * half_width);  // 1 / R
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  switch (shape) {
    case Shape::Flat: return {{u, v, 0}, up, ShapeClass::Flat};
    case Shape::Cylinder: {
      if (kappa == 0) return {{u, v, 0}, up, ShapeClass::Ridge};
      const double a = kappa * u, s = std::sin(a), h = std::sin(a / 2);
      // (R sin(u/R), v, R cos(u/R) - R), written without the cancellation of cos - 1.
      return {{s / kappa, v, -2 * h * h / kappa}, {s, 0, std::cos(a)}, ShapeClass::Ridge};
    }
    case Shape::Sphere: {
      const double r = uv.norm();
      if (kappa == 0) return {{u, v, 0}, up, ShapeClass::Bowl};
      if (r == 0) return {{0, 0, 0}, up, ShapeClass::Bowl};
      const double a = kappa * r, s = std::sin(a), h = std::sin(a / 2);
      const double cu = u / r, cv = v / r;
      return {{s / kappa * cu, s / kappa * cv, -2 * h * h / kappa}, {s * cu, s * cv, std::cos(a)}, ShapeClass::Bowl};
    }
    case Shape::Saddle: {
      const double z = 0.5 * kappa * (u * u - v * v);
      return {{u, v, z}, Eigen::Vector3d(-kappa * u, kappa * v, 1).normalized(), ShapeClass::Saddle};
    }
    case Shape::Edge: {
      const double half = curvature * kPi / 4;  // half the angle between the face normals
      const double sa = std::sin(half), ca = std::cos(half);
      SurfacePoint out{{u * ca, v, -std::abs(u) * sa}, {u < 0 ? -sa : sa, 0, ca}, ShapeClass::Flat};
      if (std::abs(u) <= feature_tolerance) {
        out.normal = up;  // the average of (-sa, 0, ca) and (sa, 0, ca), normalised
        out.label = ShapeClass::Edge;
      }
      return out;
    }
    case Shape::Corner: return corner_point(curvature, uv, feature_tolerance);
  }
  return {{u, v, 0}, up, ShapeClass::Flat};
}

Patch make_patch(const PatchParams& p) {
  const double c = p.curvature, h = p.spacing;
  check(std::isfinite(h) && h > 0, "spacing = " + num(h) + " must be > 0");
  check(std::isfinite(c) && c >= 0, "curvature = " + num(c) + " must be >= 0");
  check(p.shape != Shape::Edge || c < 2, "curvature = " + num(c) + " must be < 2 for the edge (faces would fold)");
  check(p.shape != Shape::Corner || c < 4.0 / 3.0,
        "curvature = " + num(c) + " must be < 4/3 for the corner (faces would fold)");
  check(std::isfinite(p.tangential_noise) && p.tangential_noise >= 0,
        "tangential_noise = " + num(p.tangential_noise) + " must be >= 0");
  check(std::isfinite(p.normal_noise) && p.normal_noise >= 0,
        "normal_noise = " + num(p.normal_noise) + " must be >= 0");
  check(p.neighbours >= 1 && p.neighbours <= 100000,
        "neighbours = " + std::to_string(p.neighbours) + " must be in [1, 100000]");
  if (p.pattern == Pattern::Contours) {
    const long long total = static_cast<long long>(p.contour_samples) * p.contour_count;
    check(p.contour_samples >= 1 && p.contour_count >= 1 && total <= 1000000,
          "contour_samples and contour_count must be >= 1, with at most 1000000 samples in all");
    check(std::isfinite(p.contour_gap) && p.contour_gap > 0, "contour_gap = " + num(p.contour_gap) + " must be > 0");
    check(total > p.neighbours, "neighbours = " + std::to_string(p.neighbours) + " needs more than the " +
                                    std::to_string(total) + " samples of the contour pattern");
  }
  if (p.pattern == Pattern::EvenRandom || p.pattern == Pattern::Random)  // Random: sizes the region of tiny samples
    check(std::isfinite(p.min_distance) && p.min_distance > 0 && p.min_distance < 1,
          "min_distance = " + num(p.min_distance) + " must be in (0, 1)");

  // 1. The pattern, in units of h.
  const auto n = static_cast<std::size_t>(p.neighbours) + 1;
  Stream pattern_rng(p.seed, 0), tangential_rng(p.seed, 1), normal_rng(p.seed, 2);
  Design design;
  switch (p.pattern) {
    case Pattern::Grid: design = lattice_design(false, p.boundary, n); break;
    case Pattern::Hexagonal: design = lattice_design(true, p.boundary, n); break;
    case Pattern::Contours: design = contour_design(p); break;
    case Pattern::EvenRandom: design = random_design(true, p.boundary, n, p.min_distance, pattern_rng); break;
    case Pattern::Random: design = random_design(false, p.boundary, n, p.min_distance, pattern_rng); break;
  }

  Patch out;
  out.on_boundary = p.boundary;
  out.label = expected_class(p.shape);
  out.centre_index = design.centre;
  out.half_width = p.pattern == Pattern::Contours
                       ? 0.5 * h * std::max(p.contour_samples - 1.0, (p.contour_count - 1.0) * p.contour_gap)
                       : 0.5 * h * (std::sqrt(static_cast<double>(n)) - 1);
  if (out.half_width <= 0) out.half_width = 0.5 * h;  // one-sample contours, a single neighbour
  const double L = out.half_width;

  // 2. Tangential noise: the samples slide along the surface. One draw per sample, d included,
  // whether used or not, so the stream does not depend on tangential_noise_at_d.
  const std::size_t count = design.uv.size();
  out.uv.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    const Eigen::Vector2d w = tangential_rng.in_unit_disk();
    out.uv[i] = h * design.uv[i];
    if (i != design.centre || p.tangential_noise_at_d) out.uv[i] += (0.5 * p.tangential_noise * h) * w;
  }

  // Cylinder and sphere must not wrap around.
  if ((p.shape == Shape::Cylinder || p.shape == Shape::Sphere) && c > 0) {
    double reach = 0;
    for (const auto& w : out.uv) reach = std::max(reach, p.shape == Shape::Cylinder ? std::abs(w.x()) : w.norm());
    const double turn = reach * c / (kRadiusPerHalfWidth * L);
    check(turn < kPi, "curvature = " + num(c) + " wraps the sample around the " + std::string(shape_name(p.shape)) +
                          " (largest distance / R = " + num(turn) + " >= pi)");
  }

  // 3. Onto the surface, 4. normal noise.
  const double normal_amplitude = p.normal_noise * (2 * L) / 10;
  out.points.resize(count);
  out.normals.resize(count);
  out.labels.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    const SurfacePoint s = surface_point(p.shape, c, L, out.uv[i], 1e-9 * h);
    const double e = normal_rng.uniform(-1, 1);
    out.points[i] = s.position + (normal_amplitude * e) * s.normal;
    out.normals[i] = s.normal;
    out.labels[i] = s.label;
  }
  out.d = out.points[out.centre_index];
  out.normal = out.normals[out.centre_index];

  // 5. d's nearest neighbours (3-D distance, ties by index).
  std::vector<std::pair<double, std::uint32_t>> order;
  order.reserve(count - 1);
  for (std::size_t i = 0; i < count; ++i)
    if (i != out.centre_index) order.emplace_back((out.points[i] - out.d).squaredNorm(), static_cast<std::uint32_t>(i));
  std::sort(order.begin(), order.end());
  order.resize(static_cast<std::size_t>(p.neighbours));
  for (const auto& [dist2, i] : order) {
    out.neighbour_indices.push_back(i);
    out.neighbours.push_back(out.points[i]);
  }
  return out;
}

}  // namespace onering::synthetic
