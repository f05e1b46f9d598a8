// Fits over a point's nearest in the cloud (local_fit.hpp).

#include "local_fit.hpp"

#include "onering/core/error.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace onering::method {

std::size_t gather_nearest(const KnnIndex& index, std::span<const Eigen::Vector3d> points, std::uint32_t i,
                           std::size_t k, JetBuffers& b) {
  const std::size_t found = index.neighbours_of(i, k, b.idx.data(), b.d2.data());
  b.pts[0] = points[i];
  for (std::size_t j = 0; j < found; ++j) b.pts[j + 1] = points[b.idx[j]];
  return found;
}

JetFit fit_jet(std::span<const Eigen::Vector3d> pts, bool weighted, bool conditioning, std::span<const double> extra,
               double max_frame_ratio) {
  JetFit out;
  const std::size_t n = pts.size();
  if (n < 7) return out;
  // Epanechnikov weights 1 - (d / R)^2, d the distance to the point, R just beyond the farthest:
  // a kernel that fades to the rim fits the curvature inside the neighbourhood with less bias
  // than the box, so a larger neighbourhood pays (docs/decisions.md, "Noise", item 3).
  double inv_r2 = 0;
  if (weighted) {
    double r2 = 0;
    for (const Eigen::Vector3d& q : pts) r2 = std::max(r2, (q - pts[0]).squaredNorm());
    if (!(r2 > 0)) return out;
    inv_r2 = 1.0 / (r2 * (1 + 1e-4));
  }
  ONERING_ASSERT(extra.empty() || extra.size() == n);
  auto weight_at = [&](std::size_t j) {
    const double w = weighted ? 1.0 - (pts[j] - pts[0]).squaredNorm() * inv_r2 : 1.0;
    return extra.empty() ? w : w * extra[j];
  };
  double wsum = 0;
  for (std::size_t j = 0; j < n; ++j) wsum += weight_at(j);
  if (!(wsum > 0)) return out;
  // The frame: PCA of the neighbourhood; its smallest axis is the height direction.
  auto covariance = [&](auto weight) {
    double sum = 0;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (std::size_t j = 0; j < n; ++j) c += weight(j) * pts[j], sum += weight(j);
    c /= sum;
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (std::size_t j = 0; j < n; ++j) cov.noalias() += weight(j) * (pts[j] - c) * (pts[j] - c).transpose();
    return cov;
  };
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(covariance(weight_at));
  // Under strong noise the points the kernel weights most, the nearest, can be a blob of noise
  // whose PCA hardly knows the surface; the whole neighbourhood's does (docs/decisions.md,
  // "Noise", the jet's frame).
  if (weighted && es.eigenvalues()[0] > max_frame_ratio * es.eigenvalues()[1])
    es.compute(covariance([](std::size_t) { return 1.0; }));
  const Eigen::Vector3d ev = es.eigenvalues();
  // Coincident or collinear points: no surface to fit (the caller keeps its normal).
  if (!(ev[2] > 0) || !(ev[1] > 1e-12 * ev[2])) return out;
  const Eigen::Vector3d nz = es.eigenvectors().col(0), u = es.eigenvectors().col(2), v = es.eigenvectors().col(1);
  out.plane_normal = nz;
  // Heights over the point's own position; x and y scaled to unit RMS so that the normal
  // equations are well conditioned at any coordinate scale.
  double s2 = 0;
  for (std::size_t j = 0; j < n; ++j) {
    const Eigen::Vector3d r = pts[j] - pts[0];
    s2 += weight_at(j) * (r.dot(u) * r.dot(u) + r.dot(v) * r.dot(v));
  }
  const double sc = std::sqrt(s2 / wsum);
  if (!(sc > 0)) return out;
  Eigen::Matrix<double, 6, 6> ata = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> atz = Eigen::Matrix<double, 6, 1>::Zero();
  auto row = [&](const Eigen::Vector3d& q, double& z) {
    const Eigen::Vector3d r = q - pts[0];
    const double x = r.dot(u) / sc, y = r.dot(v) / sc;
    z = r.dot(nz);
    Eigen::Matrix<double, 6, 1> a;
    a << x * x, x * y, y * y, x, y, 1.0;
    return a;
  };
  for (std::size_t j = 0; j < n; ++j) {
    double z = 0;
    const Eigen::Matrix<double, 6, 1> a = row(pts[j], z);
    const double w = weight_at(j);
    ata.noalias() += w * a * a.transpose();
    atz.noalias() += w * a * z;
  }
  if (conditioning) {
    const Eigen::Matrix<double, 6, 1> scale = ata.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
    const Eigen::Matrix<double, 6, 6> unit = scale.asDiagonal() * ata * scale.asDiagonal();
    out.conditioning =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>>(unit, Eigen::EigenvaluesOnly).eigenvalues()[0];
  }
  ata.diagonal().array() += 1e-12 * (ata.trace() + 1.0);  // a flat or regular lattice stays solvable
  const Eigen::Matrix<double, 6, 1> coef = ata.ldlt().solve(atz);
  if (!coef.allFinite()) return out;
  double ssr = 0;
  for (std::size_t j = 0; j < n; ++j) {
    double z = 0;
    const Eigen::Matrix<double, 6, 1> a = row(pts[j], z);
    const double e = z - a.dot(coef);
    ssr += weight_at(j) * e * e;
  }
  const Eigen::Vector3d g = nz - (coef[3] / sc) * u - (coef[4] / sc) * v;
  const double len = g.norm();
  if (!(len > 0) || !std::isfinite(len)) return out;
  out.normal = g / len;
  // Weighted: the weighted mean square, with the box's correction for the six coefficients.
  out.residual = weighted ? std::sqrt(ssr / wsum * static_cast<double>(n) / static_cast<double>(n - 6))
                          : std::sqrt(ssr / static_cast<double>(n - 6));
  out.ok = true;
  return out;
}

double point_spacing(std::span<const Eigen::Vector3d> pts) {
  const std::size_t c = pts.empty() ? 0 : std::min(pts.size() - 1, kSpacingNeighbours);
  double h = 0;
  for (std::size_t j = 1; j <= c; ++j) h += (pts[j] - pts[0]).norm();
  return c == 0 ? 0.0 : h / static_cast<double>(c);
}

std::vector<std::uint32_t> take_fitted(std::span<const std::uint8_t> take, std::span<const Eigen::Vector3d> fitted,
                                       std::span<Eigen::Vector3d> normals) {
  ONERING_ASSERT(take.size() == normals.size() && fitted.size() == normals.size());
  std::vector<std::uint32_t> taken;
  for (std::size_t i = 0; i < take.size(); ++i)
    if (take[i]) {
      normals[i] = fitted[i];
      taken.push_back(static_cast<std::uint32_t>(i));
    }
  return taken;
}

}  // namespace onering::method
