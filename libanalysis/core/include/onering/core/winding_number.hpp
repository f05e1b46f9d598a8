#pragma once
/// \file winding_number.hpp
/// The generalised winding number (Jacobson et al. 2013) of triangles about a point: the signed
/// solid angle of each triangle seen from q (Van Oosterom & Strackee 1983) over 4 pi. A closed
/// surface oriented outward winds 1 about a point inside it and 0 about one outside; where two
/// parts of a surface overlap it winds 2.

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>

namespace onering {

/// The winding of triangle (a, b, c) about q, signed by its orientation.
inline double triangle_winding(const Eigen::Vector3d& q, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                               const Eigen::Vector3d& c) {
  const Eigen::Vector3d x = a - q, y = b - q, z = c - q;
  const double lx = x.norm(), ly = y.norm(), lz = z.norm();
  const double num = x.dot(y.cross(z));
  const double den = lx * ly * lz + x.dot(y) * lz + x.dot(z) * ly + y.dot(z) * lx;
  return std::atan2(num, den) / (2 * std::numbers::pi);
}

}  // namespace onering
