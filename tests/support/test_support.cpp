#include "test_support.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <unistd.h>

namespace onering::test {

PointAnalysis with_rings(const std::vector<std::vector<std::uint32_t>>& rings) {
  PointAnalysis a;
  a.resize(rings.size());
  a.rings.offsets.assign(1, 0);
  for (const auto& r : rings) {
    a.rings.indices.insert(a.rings.indices.end(), r.begin(), r.end());
    a.rings.offsets.push_back(static_cast<std::uint32_t>(a.rings.indices.size()));
  }
  return a;
}

std::vector<Eigen::Vector3d> random_cloud(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Vector3d> p(n);
  for (auto& q : p) q = {u(rng), u(rng), u(rng)};
  return p;
}

std::vector<Eigen::Vector3d> sphere_points(std::size_t n, double r, std::uint64_t seed, bool fibonacci) {
  std::vector<Eigen::Vector3d> p(n);
  if (fibonacci) {
    const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
    for (std::size_t i = 0; i < n; ++i) {
      const double z = 1.0 - 2.0 * (static_cast<double>(i) + 0.5) / static_cast<double>(n);
      const double rho = std::sqrt(1.0 - z * z);
      const double t = golden * static_cast<double>(i);
      p[i] = r * Eigen::Vector3d(rho * std::cos(t), rho * std::sin(t), z);
    }
    return p;
  }
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  for (auto& q : p) {
    Eigen::Vector3d v(g(rng), g(rng), g(rng));
    while (v.norm() < 1e-9) v = {g(rng), g(rng), g(rng)};
    q = r * v.normalized();
  }
  return p;
}

PointSet noisy_sphere(std::size_t n, double sigma, std::uint64_t seed) {
  PointSet ps;
  ps.positions = sphere_points(n, 1.0, seed);
  std::mt19937_64 rng(seed + 1);
  std::normal_distribution<double> g(0.0, sigma);
  for (Eigen::Vector3d& p : ps.positions) p *= 1.0 + g(rng);
  return ps;
}

PointSet bumpy_height_field(std::size_t n, std::uint64_t seed, double tilt) {
  PointSet ps;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double h = 1.0 / std::sqrt(static_cast<double>(n)), wave = 4 * h, amplitude = 0.3 * h;
  for (std::size_t i = 0; i < n; ++i) {
    const double x = u(rng), y = u(rng);
    ps.positions.emplace_back(x, y,
                              tilt * x + amplitude * std::sin(2 * std::numbers::pi * x / wave) *
                                             std::sin(2 * std::numbers::pi * y / wave));
  }
  return ps;
}

double unoriented_angle_deg(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const double c = std::min(1.0, std::abs(a.normalized().dot(b.normalized())));
  return std::acos(c) * 180.0 / std::numbers::pi;
}

TempDir::TempDir() {
  static std::atomic<int> counter{0};
  path_ = std::filesystem::temp_directory_path() /
          ("onering-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  std::filesystem::remove_all(path_);
  std::filesystem::create_directories(path_);
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

std::vector<std::string> TempDir::files() const {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(path_))
    if (e.is_regular_file()) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

void write_file(const std::filesystem::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
}

std::string read_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<Eigen::Vector3d> plane_points(std::size_t n, const Eigen::Vector3d& centre, const Eigen::Vector3d& normal,
                                          double half, std::uint64_t seed) {
  // Tangent axes by Gram-Schmidt from the coordinate axis least aligned with the normal.
  const Eigen::Vector3d w = normal.normalized();
  Eigen::Index least = 0;
  w.cwiseAbs().minCoeff(&least);
  const Eigen::Vector3d e = Eigen::Vector3d::Unit(least);
  const Eigen::Vector3d a = (e - e.dot(w) * w).normalized();
  const Eigen::Vector3d b(w.y() * a.z() - w.z() * a.y(), w.z() * a.x() - w.x() * a.z(), w.x() * a.y() - w.y() * a.x());
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-half, half);
  std::vector<Eigen::Vector3d> p(n);
  for (auto& q : p) {
    const double s = u(rng);
    const double t = u(rng);
    q = centre + s * a + t * b;
  }
  return p;
}

}  // namespace onering::test
