#pragma once
// Shared helpers for the test suite: seeded random clouds, analytic surfaces, temp folders.

#include "onering/analysis/analyze.hpp"

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <random>
#include <span>
#include <string>
#include <vector>

namespace onering::test {

/// n points uniform in the cube [-1, 1]^3, seeded.
std::vector<Eigen::Vector3d> random_cloud(std::size_t n, std::uint64_t seed);

/// n points uniform on the sphere of radius r about the origin, seeded (Fibonacci when jitter = 0).
std::vector<Eigen::Vector3d> sphere_points(std::size_t n, double r, std::uint64_t seed, bool fibonacci = false);

/// n points on the unit sphere about the origin (sphere_points), each moved along the radius by
/// Gaussian noise of sigma, seeded.
PointSet noisy_sphere(std::size_t n, double sigma, std::uint64_t seed);

/// n points uniform in the unit square, lifted to the clean height field
/// z = tilt x + 0.3 h sin(2 pi x / 4h) sin(2 pi y / 4h), h = 1 / sqrt(n) their spacing: bumps four
/// spacings across, whose jets leave residuals like slight noise's but growing with the fit's size.
PointSet bumpy_height_field(std::size_t n, std::uint64_t seed, double tilt = 0);

/// Unit angle between two directions, ignoring sign, in degrees.
double unoriented_angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

/// The RMS of unoriented_angle_deg(normals[i], truth(i)) over the i where use(i); 0 when none.
template <class Truth, class Use>
double rms_angle_deg(std::span<const Eigen::Vector3d> normals, Truth truth, Use use) {
  double s = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < normals.size(); ++i) {
    if (!use(i)) continue;
    const double e = unoriented_angle_deg(normals[i], truth(i));
    s += e * e;
    ++n;
  }
  return n ? std::sqrt(s / static_cast<double>(n)) : 0.0;
}

/// An analysis holding only the given one-rings (every other field at its default), for tests of
/// what is built from the rings: the graph, the disks, the embedding's input check.
PointAnalysis with_rings(const std::vector<std::vector<std::uint32_t>>& rings);

/// A fresh, empty folder under the system temp dir, removed when the object dies.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  [[nodiscard]] std::filesystem::path operator/(const std::string& name) const { return path_ / name; }
  /// Names of the regular files inside, sorted.
  [[nodiscard]] std::vector<std::string> files() const;

 private:
  std::filesystem::path path_;
};

/// Writes `text` to `file` verbatim (binary mode).
void write_file(const std::filesystem::path& file, const std::string& text);
/// Reads a whole file (binary mode).
std::string read_file(const std::filesystem::path& file);

/// n points uniform on the square [-half, half]^2 of the plane through `centre` with normal
/// `normal` (need not be unit; the square's sides are not axis-aligned unless the normal is), seeded.
std::vector<Eigen::Vector3d> plane_points(std::size_t n, const Eigen::Vector3d& centre, const Eigen::Vector3d& normal,
                                          double half, std::uint64_t seed);

}  // namespace onering::test
