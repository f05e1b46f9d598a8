#include "embedding_cases.hpp"

#include "onering/analysis/analyze.hpp"
#include "onering/core/knn_index.hpp"
#include "onering/core/rng.hpp"
#include "onering/evaluation/surface_distance.hpp"
#include "onering/reconstruct/orientation.hpp"

#include "test_support.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace onering::test {

Eigen::Vector3d Ellipsoid::normal(const Eigen::Vector3d& q) const {
  return q.cwiseQuotient(radii.cwiseProduct(radii)).normalized();
}

double Ellipsoid::distance(const Eigen::Vector3d& q) const {
  if (radii.x() == radii.y() && radii.y() == radii.z()) return std::abs(q.norm() - radii.x());
  const Eigen::Vector3d s = q.cwiseQuotient(radii);
  const double f = s.squaredNorm() - 1;
  const Eigen::Vector3d grad = 2 * q.cwiseQuotient(radii.cwiseProduct(radii));
  return std::abs(f) / grad.norm();
}

std::vector<Eigen::Vector3d> Ellipsoid::sample(std::size_t n, std::uint64_t seed) const {
  // Uniform on the sphere, mapped by the radii, kept with probability proportional to the area
  // stretch of the map (|grad f| scaled): uniform by area on the ellipsoid.
  Rng rng(seed);
  std::vector<Eigen::Vector3d> out;
  out.reserve(n);
  const double max_stretch = radii.prod() / std::min({radii.x(), radii.y(), radii.z()});
  while (out.size() < n) {
    const std::vector<Eigen::Vector3d> u = sphere_points(1, 1.0, rng.next());
    const Eigen::Vector3d p = u[0].cwiseProduct(radii);
    const double stretch = radii.prod() * u[0].cwiseQuotient(radii).norm();
    if (rng.uniform() * max_stretch <= stretch) out.push_back(p);
  }
  return out;
}

std::vector<Eigen::Vector3d> torus_points(std::size_t n, double big, double small, std::uint64_t seed) {
  Rng rng(seed);
  std::vector<Eigen::Vector3d> p;
  p.reserve(n);
  while (p.size() < n) {
    const double u = 2 * std::numbers::pi * rng.uniform(), v = 2 * std::numbers::pi * rng.uniform();
    if (rng.uniform() * (big + small) > big + small * std::cos(v)) continue;  // the area element
    p.emplace_back((big + small * std::cos(v)) * std::cos(u), (big + small * std::cos(v)) * std::sin(u), small * std::sin(v));
  }
  return p;
}

PointAnalysis oriented_analysis(const PointSet& points, int threads) {
  RunControl rc;
  rc.threads = threads;
  PointAnalysis a = analyze(points, {}, rc);
  const OrientationResult o = orient_normals(points, a, {}, rc);
  apply_orientation(a, o);
  return a;
}

PointAnalysis knn_analysis(const std::vector<Eigen::Vector3d>& points, const std::vector<Eigen::Vector3d>& normals,
                           std::size_t k) {
  const KnnIndex index(points);
  const KnnTable t = compute_knn(index, k);
  PointAnalysis a;
  a.resize(points.size());
  a.rings.offsets.assign(1, 0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    a.normals[i] = normals[i];
    std::vector<std::uint32_t> ring(t.row(i).begin(), t.row(i).end());
    const Eigen::Vector3d n = normals[i];
    const Eigen::Vector3d u = n.unitOrthogonal(), v = n.cross(u);
    std::sort(ring.begin(), ring.end(), [&](std::uint32_t x, std::uint32_t y) {
      const Eigen::Vector3d dx = points[x] - points[i], dy = points[y] - points[i];
      return std::atan2(dx.dot(v), dx.dot(u)) < std::atan2(dy.dot(v), dy.dot(u));
    });
    a.rings.indices.insert(a.rings.indices.end(), ring.begin(), ring.end());
    a.rings.offsets.push_back(static_cast<std::uint32_t>(a.rings.indices.size()));
    a.confidence[i] = 1;
  }
  return a;
}

AnalyticScore score_against(const Mesh& mesh, const Ellipsoid& e, std::size_t samples, std::uint64_t seed) {
  AnalyticScore s;
  const TriangleSoup soup = soup_from_mesh(mesh);
  const double diag = e.diagonal();
  for (const Eigen::Vector3d& q : evaluation::area_samples(soup, samples, seed)) {
    const double d = e.distance(q) / diag;
    s.mean_to_truth += d;
    s.max_to_truth = std::max(s.max_to_truth, d);
  }
  s.mean_to_truth /= static_cast<double>(samples);
  const evaluation::TriangleDistance to_mesh(soup);
  for (const Eigen::Vector3d& q : e.sample(samples, seed + 1)) {
    const double d = to_mesh.distance(q) / diag;
    s.mean_from_truth += d;
    s.max_from_truth = std::max(s.max_from_truth, d);
  }
  s.mean_from_truth /= static_cast<double>(samples);
  for (const auto& f : soup.faces) {
    const Eigen::Vector3d a = soup.positions[f[0]], b = soup.positions[f[1]], c = soup.positions[f[2]];
    s.faces_against += (b - a).cross(c - a).dot(e.normal((a + b + c) / 3)) < 0;
  }
  return s;
}

}  // namespace onering::test
