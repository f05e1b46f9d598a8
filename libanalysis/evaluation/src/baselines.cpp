// The fitting baselines of section 7: SVD plane fit (Mitra & Nguyen 2003) and quadratic / cubic
// height-field fits (Vanco & Brunnett 2007), with optional normal-based re-weighting.
//
// Every fit accumulates fixed-size sums (a 3x3 covariance, a 6x6 or 10x10 normal-equation matrix),
// so a fit allocates nothing, whatever k is.
#include "onering/evaluation/baselines.hpp"

#include "onering/analysis/local_frame.hpp"
#include "onering/core/error.hpp"
#include "onering/core/parallel_for.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>

#include <cmath>
#include <string>

namespace onering {

namespace {

// Points spanning less than this (smallest / largest non-normal covariance eigenvalue, i.e. a width
// under 1e-6 of the length) count as collinear: their plane, and so the SVD normal, is undefined.
constexpr double kCollinearRatio = 1e-12;
// A monomial whose weighted mean square (in mean-distance units, where a spread-out monomial is
// O(1)) is below this is numerically zero at every point: rounding noise, e.g. xy on a cross-shaped
// neighbourhood. Such a column must not be Jacobi-scaled up to unit size, so it makes the fit
// rank deficient.
constexpr double kZeroColumn = 1e-20;
// Rank threshold of the column-pivoted QR of the Jacobi-scaled (unit-diagonal) normal-equation
// matrix. Its pivots behave like squared singular values of the design matrix, so this rejects
// height fields whose design matrix has a relative singular value below about 1e-5.
constexpr double kRankThreshold = 1e-10;

// A neighbourhood as the kernels see it: size(), point(j), weight(j). Two views: the spans of
// fit_normal, and rows of a KnnTable with an optional per-thread weight buffer.
struct ListNeighbourhood {
  std::span<const Eigen::Vector3d> pts;
  std::span<const double> w;
  [[nodiscard]] std::size_t size() const { return pts.size(); }
  [[nodiscard]] const Eigen::Vector3d& point(std::size_t j) const { return pts[j]; }
  [[nodiscard]] double weight(std::size_t j) const { return w.empty() ? 1.0 : w[j]; }
};

struct TableNeighbourhood {
  std::span<const Eigen::Vector3d> cloud;
  std::span<const std::uint32_t> idx;
  const double* w = nullptr;  // null: all weights 1
  [[nodiscard]] std::size_t size() const { return idx.size(); }
  [[nodiscard]] const Eigen::Vector3d& point(std::size_t j) const { return cloud[idx[j]]; }
  [[nodiscard]] double weight(std::size_t j) const { return w == nullptr ? 1.0 : w[j]; }
};

struct PlaneFit {
  bool defined = false;
  Eigen::Vector3d u, v, w;      // tangent axes (u: largest spread) and normal, right-handed
  std::size_t support = 1;      // points with positive weight, d included
  double neighbour_weight = 0;  // total weight of the neighbours (d excluded)
  double mean_distance = 0;     // weighted mean |q - d| over the neighbours
};

// Weighted least-squares plane of {d} (weight 1) and the neighbours, about their weighted centroid.
// Coordinates are taken relative to d, so coincident points give an exactly zero covariance.
template <class Neighbourhood>
PlaneFit fit_plane(const Eigen::Vector3d& d, const Neighbourhood& nb) {
  PlaneFit fit;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double dist_sum = 0;
  for (std::size_t j = 0; j < nb.size(); ++j) {
    const double wj = nb.weight(j);
    if (!(wj > 0)) continue;
    const Eigen::Vector3d q = nb.point(j) - d;
    fit.neighbour_weight += wj;
    sum += wj * q;
    dist_sum += wj * q.norm();
    ++fit.support;
  }
  if (fit.support < 3 || !(dist_sum > 0)) return fit;  // fewer than 3 points, or all coincide
  fit.mean_distance = dist_sum / fit.neighbour_weight;
  const double total = 1.0 + fit.neighbour_weight;  // d has weight 1

  const Eigen::Vector3d c = sum / total;
  Eigen::Matrix3d cov = c * c.transpose();  // d at q = 0, weight 1
  for (std::size_t j = 0; j < nb.size(); ++j) {
    const double wj = nb.weight(j);
    if (!(wj > 0)) continue;
    const Eigen::Vector3d q = nb.point(j) - d - c;
    cov.noalias() += wj * q * q.transpose();
  }
  // Scale-free: divide by mean_distance^2 so the eigen solver sees O(1) entries.
  cov /= total * fit.mean_distance * fit.mean_distance;

  // The iterative solver, not computeDirect: on thin strips (eigenvalues 0, 1e-8, 1) the closed
  // form returned normals 0.2 (1 - |cos|) off, where compute() stays within 1e-15.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  if (eig.info() != Eigen::Success) return fit;
  const Eigen::Vector3d& lambda = eig.eigenvalues();  // ascending
  if (!(lambda[2] > 0) || lambda[1] <= kCollinearRatio * lambda[2]) return fit;
  fit.w = eig.eigenvectors().col(0).normalized();
  fit.u = eig.eigenvectors().col(2).normalized();
  fit.v = fit.w.cross(fit.u).normalized();
  fit.defined = fit.w.allFinite() && fit.u.allFinite() && fit.v.allFinite();
  return fit;
}

// Monomials of total degree <= 2 (Terms = 6) or <= 3 (Terms = 10):
// 1, x, y, x^2, xy, y^2, x^3, x^2 y, x y^2, y^3.
template <int Terms>
Eigen::Matrix<double, Terms, 1> monomials(double x, double y) {
  Eigen::Matrix<double, Terms, 1> m;
  m[0] = 1;
  m[1] = x;
  m[2] = y;
  m[3] = x * x;
  m[4] = x * y;
  m[5] = y * y;
  if constexpr (Terms == 10) {
    m[6] = x * x * x;
    m[7] = x * x * y;
    m[8] = x * y * y;
    m[9] = y * y * y;
  }
  return m;
}

// Weighted least-squares height field z = sum c_i m_i(x, y) over the plane frame, origin d, lengths
// in units of the (weighted) mean neighbour distance, so x, y, z are O(1) (the slope, and so the
// normal, does not depend on that scale). Writes the normal at x = y = 0 and returns true, or
// returns false when the system is under-determined or rank deficient.
template <int Terms, class Neighbourhood>
bool fit_height_field(const Eigen::Vector3d& d, const Neighbourhood& nb, const PlaneFit& plane, Eigen::Vector3d& n) {
  using Vec = Eigen::Matrix<double, Terms, 1>;
  using Mat = Eigen::Matrix<double, Terms, Terms>;
  if (plane.support < static_cast<std::size_t>(Terms)) return false;
  const double inv_h = 1.0 / plane.mean_distance;

  Mat normal_matrix = Mat::Zero();
  Vec rhs = Vec::Zero();
  normal_matrix(0, 0) = 1.0;  // d: x = y = z = 0, weight 1
  for (std::size_t j = 0; j < nb.size(); ++j) {
    const double wj = nb.weight(j);
    if (!(wj > 0)) continue;
    const Eigen::Vector3d q = (nb.point(j) - d) * inv_h;
    const Vec m = monomials<Terms>(q.dot(plane.u), q.dot(plane.v));
    normal_matrix.noalias() += (wj * m) * m.transpose();
    rhs += (wj * q.dot(plane.w)) * m;
  }

  // Jacobi scaling to a unit diagonal, so the rank test does not depend on the monomials' sizes
  // (a thin strip has small y-monomials that are still informative).
  Vec scale;
  for (int i = 0; i < Terms; ++i) {
    if (!(normal_matrix(i, i) > kZeroColumn * plane.neighbour_weight)) return false;
    scale[i] = 1.0 / std::sqrt(normal_matrix(i, i));
  }
  const Mat scaled = scale.asDiagonal() * normal_matrix * scale.asDiagonal();
  Eigen::ColPivHouseholderQR<Mat> qr(scaled);
  qr.setThreshold(kRankThreshold);
  if (qr.rank() < Terms) return false;
  const Vec coeffs = scale.asDiagonal() * qr.solve(scale.asDiagonal() * rhs);

  // z = c0 + c1 x + c2 y + ...: the gradient at the origin is (c1, c2).
  const Eigen::Vector3d g = plane.w - coeffs[1] * plane.u - coeffs[2] * plane.v;
  const double len = g.norm();
  if (!std::isfinite(len) || len == 0) return false;
  n = g / len;
  return true;
}

template <class Neighbourhood>
Eigen::Vector3d fit_normal_impl(BaselineMethod method, const Eigen::Vector3d& d, const Neighbourhood& nb) {
  const PlaneFit plane = fit_plane(d, nb);
  if (!plane.defined) return Eigen::Vector3d::UnitZ();
  Eigen::Vector3d n = plane.w;
  switch (method) {
    case BaselineMethod::Svd:
      break;
    case BaselineMethod::Quadratic:
      if (!fit_height_field<6>(d, nb, plane, n)) n = plane.w;
      break;
    case BaselineMethod::Cubic:
      if (!fit_height_field<10>(d, nb, plane, n)) n = plane.w;
      break;
  }
  if (!n.allFinite()) return Eigen::Vector3d::UnitZ();  // non-finite input coordinates
  return canonical_sign(n);
}

// Neighbours besides the point needed for the method's fit to be determined at all.
std::size_t min_k(BaselineMethod m) {
  switch (m) {
    case BaselineMethod::Svd:
      return 2;  // 3 points span a plane
    case BaselineMethod::Quadratic:
      return 5;  // 6 coefficients
    case BaselineMethod::Cubic:
      return 9;  // 10 coefficients
  }
  return 2;
}

void validate(std::span<const Eigen::Vector3d> points, const KnnTable& knn, const BaselineParams& params) {
  const std::string name(method_name(params.method));
  if (params.k < min_k(params.method))
    throw ParameterError("baseline_normals: k = " + std::to_string(params.k) + " is too small for " + name +
                         " (needs k >= " + std::to_string(min_k(params.method)) + ")");
  if (params.reweight_rounds < 0)
    throw ParameterError("baseline_normals: reweight_rounds = " + std::to_string(params.reweight_rounds) +
                         " must be >= 0");
  if (!(params.reweight_sigma > 0) || !std::isfinite(params.reweight_sigma))
    throw ParameterError("baseline_normals: reweight_sigma = " + std::to_string(params.reweight_sigma) +
                         " must be finite and > 0");
  if (points.empty() && knn.indices.empty()) return;
  if (knn.k < params.k)
    throw ParameterError("baseline_normals: the neighbour table has k = " + std::to_string(knn.k) +
                         ", fewer than k = " + std::to_string(params.k));
  if (knn.size() != points.size() || knn.indices.size() != points.size() * knn.k)
    throw ParameterError("baseline_normals: the neighbour table has " + std::to_string(knn.size()) + " rows for " +
                         std::to_string(points.size()) + " points");
  for (const std::uint32_t j : knn.indices)
    if (j >= points.size())
      throw ParameterError("baseline_normals: neighbour index " + std::to_string(j) + " out of range for " +
                           std::to_string(points.size()) + " points");
}

}  // namespace

std::string_view method_name(BaselineMethod m) {
  switch (m) {
    case BaselineMethod::Svd:
      return "svd";
    case BaselineMethod::Quadratic:
      return "quadratic";
    case BaselineMethod::Cubic:
      return "cubic";
  }
  return "unknown";
}

std::optional<BaselineMethod> parse_baseline_method(std::string_view name) {
  for (const BaselineMethod m : {BaselineMethod::Svd, BaselineMethod::Quadratic, BaselineMethod::Cubic})
    if (name == method_name(m)) return m;
  return std::nullopt;
}

Eigen::Vector3d fit_normal(BaselineMethod method, const Eigen::Vector3d& d, std::span<const Eigen::Vector3d> neighbours,
                           std::span<const double> weights) {
  if (!weights.empty() && weights.size() != neighbours.size())
    throw ParameterError("fit_normal: " + std::to_string(weights.size()) + " weights for " +
                         std::to_string(neighbours.size()) + " neighbours");
  for (const double w : weights)
    if (!(w >= 0) || !std::isfinite(w))
      throw ParameterError("fit_normal: weight " + std::to_string(w) + " is negative or not finite");
  return fit_normal_impl(method, d, ListNeighbourhood{neighbours, weights});
}

std::vector<Eigen::Vector3d> baseline_normals(std::span<const Eigen::Vector3d> points, const KnnTable& knn,
                                              const BaselineParams& params, const RunControl& control) {
  validate(points, knn, params);
  const std::size_t n = points.size();
  const std::size_t k = params.k;
  std::vector<Eigen::Vector3d> normals(n);
  if (n == 0) return normals;

  // One progress range per pass, so the caller sees a single 0 -> 1 sweep. parallel_for ignores the
  // answer to its final progress(1.0) call, so a cancel request is also checked between passes.
  const int passes = params.reweight_rounds + 1;
  bool stop = false;
  auto pass_control = [&](int pass) {
    if (stop) throw Cancelled();
    RunControl c;
    c.threads = control.threads;
    if (control.progress)
      c.progress = [&control, &stop, pass, passes](double f) {
        const bool go_on = control.progress((pass + f) / passes);
        if (!go_on) stop = true;
        return go_on;
      };
    return c;
  };

  // Round 0: unweighted fits.
  parallel_for(n, pass_control(0), [&](std::size_t i, int /*thread*/) {
    normals[i] = fit_normal_impl(params.method, points[i], TableNeighbourhood{points, knn.row(i).first(k)});
  });

  // Re-weighting rounds: our reading of Vanco & Brunnett's normal-based weighting. Neighbour j of
  // point i gets weight exp(-((1 - |n_i . n_j|) / sigma)^2) from the previous round's normals (|.|:
  // the normals are unoriented), and every point is refitted. Each round reads only the previous
  // round's buffer, so the result does not depend on the schedule.
  std::vector<Eigen::Vector3d> previous;
  std::vector<std::vector<double>> weights(static_cast<std::size_t>(thread_count(control)), std::vector<double>(k));
  for (int round = 1; round <= params.reweight_rounds; ++round) {
    previous.swap(normals);
    normals.resize(n);
    parallel_for(n, pass_control(round), [&](std::size_t i, int thread) {
      const auto row = knn.row(i).first(k);
      double* w = weights[static_cast<std::size_t>(thread)].data();
      for (std::size_t j = 0; j < k; ++j) {
        const double t = (1.0 - std::abs(previous[i].dot(previous[row[j]]))) / params.reweight_sigma;
        w[j] = std::exp(-t * t);
      }
      normals[i] = fit_normal_impl(params.method, points[i], TableNeighbourhood{points, row, w});
    });
  }
  if (stop) throw Cancelled();
  return normals;
}

}  // namespace onering
