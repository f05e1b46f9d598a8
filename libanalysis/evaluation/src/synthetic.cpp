// The synthetic test shapes of paper section 7.1: a 2-D sampling pattern in a parameter plane,
// mapped onto one of six shapes, with tangential and normal noise.
//
// Order of work in make_patch: design the pattern (in units of h, d at the origin), slide the
// samples (tangential noise), map them onto the surface, displace them along the normal (normal
// noise), pick d's nearest neighbours. Three independent random streams (pattern, tangential,
// normal), so e.g. raising the normal noise scales the same displacements and leaves the pattern
// and the tangential noise alone.
#include "onering/evaluation/synthetic.hpp"

#include "synthetic_patterns.hpp"

#include "onering/core/error.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <string>

namespace onering::synthetic {

using detail::contour_design;
using detail::Design;
using detail::lattice_design;
using detail::random_design;
using detail::Stream;

namespace {

constexpr double kPi = std::numbers::pi;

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
    case Shape::Flat:
      return "flat";
    case Shape::Cylinder:
      return "cylinder";
    case Shape::Sphere:
      return "sphere";
    case Shape::Saddle:
      return "saddle";
    case Shape::Edge:
      return "edge";
    case Shape::Corner:
      return "corner";
  }
  return "?";
}

std::string_view pattern_name(Pattern p) {
  switch (p) {
    case Pattern::Grid:
      return "grid";
    case Pattern::Hexagonal:
      return "hex";
    case Pattern::Contours:
      return "contours";
    case Pattern::EvenRandom:
      return "even";
    case Pattern::Random:
      return "random";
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
    case Shape::Flat:
      return ShapeClass::Flat;
    case Shape::Cylinder:
      return ShapeClass::Ridge;
    case Shape::Sphere:
      return ShapeClass::Bowl;
    case Shape::Saddle:
      return ShapeClass::Saddle;
    case Shape::Edge:
      return ShapeClass::Edge;
    case Shape::Corner:
      return ShapeClass::Corner;
  }
  return ShapeClass::Flat;
}

SurfacePoint surface_point(Shape shape, double curvature, double half_width, const Eigen::Vector2d& uv,
                           double feature_tolerance) {
  const double u = uv.x(), v = uv.y();
  const double kappa = curvature / (kRadiusPerHalfWidth * half_width);  // 1 / R
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  switch (shape) {
    case Shape::Flat:
      return {{u, v, 0}, up, ShapeClass::Flat};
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
    case Shape::Corner:
      return corner_point(curvature, uv, feature_tolerance);
  }
  return {{u, v, 0}, up, ShapeClass::Flat};
}

PatchParams sample_params(Shape shape, Pattern pattern, double curvature, double tangential_noise, double normal_noise,
                          int neighbours, std::uint64_t seed, bool boundary) {
  PatchParams p;
  p.shape = shape;
  p.pattern = pattern;
  p.curvature = curvature;
  p.tangential_noise = tangential_noise;
  p.normal_noise = normal_noise;
  p.boundary = boundary;
  p.neighbours = neighbours;
  p.seed = seed;
  return p;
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
    case Pattern::Grid:
      design = lattice_design(false, p.boundary, n);
      break;
    case Pattern::Hexagonal:
      design = lattice_design(true, p.boundary, n);
      break;
    case Pattern::Contours:
      design = contour_design(p);
      break;
    case Pattern::EvenRandom:
      design = random_design(true, p.boundary, n, p.min_distance, pattern_rng);
      break;
    case Pattern::Random:
      design = random_design(false, p.boundary, n, p.min_distance, pattern_rng);
      break;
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
