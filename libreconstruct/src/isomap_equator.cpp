// The band between the two disks sorted around a circle by Isomap (isomap_equator.hpp). The
// only file that includes Spectra.

#include "onering/reconstruct/isomap_equator.hpp"

#include "onering/core/error.hpp"

#include <Spectra/MatOp/DenseSymMatProd.h>
#include <Spectra/SymEigsSolver.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <queue>
#include <utility>

namespace onering {

namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

// The graph restricted to a set of points, in local indices.
struct Subgraph {
  std::vector<std::uint32_t> points;  // local -> input index
  std::vector<std::uint32_t> offsets{0}, targets;
  std::vector<double> lengths;
};

Subgraph restrict_to(const NeighbourhoodGraph& g, std::span<const Eigen::Vector3d> pos,
                     const std::vector<std::uint8_t>& member, std::vector<std::uint32_t>& local) {
  Subgraph s;
  local.assign(g.size(), kNone);
  for (std::size_t i = 0; i < g.size(); ++i)
    if (member[i]) {
      local[i] = static_cast<std::uint32_t>(s.points.size());
      s.points.push_back(static_cast<std::uint32_t>(i));
    }
  for (const std::uint32_t i : s.points) {
    for (const std::uint32_t j : g.neighbours(i))
      if (local[j] != kNone) {
        s.targets.push_back(local[j]);
        s.lengths.push_back((pos[j] - pos[i]).norm());
      }
    s.offsets.push_back(static_cast<std::uint32_t>(s.targets.size()));
  }
  return s;
}

std::size_t component_count(const Subgraph& s) {
  std::vector<std::uint8_t> seen(s.points.size(), 0);
  std::vector<std::uint32_t> stack;
  std::size_t count = 0;
  for (std::uint32_t r = 0; r < s.points.size(); ++r) {
    if (seen[r]) continue;
    ++count;
    seen[r] = 1;
    stack.assign(1, r);
    while (!stack.empty()) {
      const std::uint32_t v = stack.back();
      stack.pop_back();
      for (std::uint32_t e = s.offsets[v]; e < s.offsets[v + 1]; ++e)
        if (!seen[s.targets[e]]) {
          seen[s.targets[e]] = 1;
          stack.push_back(s.targets[e]);
        }
    }
  }
  return count;
}

void dijkstra(const Subgraph& s, std::uint32_t source, std::vector<double>& dist) {
  dist.assign(s.points.size(), std::numeric_limits<double>::infinity());
  using Entry = std::pair<double, std::uint32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
  dist[source] = 0;
  heap.push({0.0, source});
  while (!heap.empty()) {
    const auto [d, v] = heap.top();
    heap.pop();
    if (d > dist[v]) continue;
    for (std::uint32_t e = s.offsets[v]; e < s.offsets[v + 1]; ++e) {
      const double dw = d + s.lengths[e];
      if (dw < dist[s.targets[e]]) {
        dist[s.targets[e]] = dw;
        heap.push({dw, s.targets[e]});
      }
    }
  }
}

// The top two eigenpairs of the symmetric m x m matrix b (descending). Spectra's Lanczos for
// anything but tiny matrices, with extra pairs requested (DEPENDENCIES.md: init() before
// compute(); a repeated eigenvalue can be missed otherwise).
void top_two(const Eigen::MatrixXd& b, int extra, Eigen::Vector2d& values, Eigen::Matrix<double, Eigen::Dynamic, 2>& vectors) {
  const auto m = static_cast<int>(b.rows());
  const int nev = std::min(2 + std::max(extra, 0), m - 1);
  const int ncv = std::min(m, std::max(2 * nev + 1, 20));
  if (nev >= 2 && ncv > nev) {
    Spectra::DenseSymMatProd<double> op(b);
    Spectra::SymEigsSolver<Spectra::DenseSymMatProd<double>> eigs(op, nev, ncv);
    eigs.init();
    eigs.compute(Spectra::SortRule::LargestAlge);
    if (eigs.info() == Spectra::CompInfo::Successful) {
      values = eigs.eigenvalues().head<2>();
      vectors = eigs.eigenvectors().leftCols<2>();
      return;
    }
  }
  // Tiny bands, or Lanczos did not converge: the dense solver (ascending order).
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> dense(b);
  values = Eigen::Vector2d(dense.eigenvalues()[m - 1], dense.eigenvalues()[m - 2]);
  vectors.col(0) = dense.eigenvectors().col(m - 1);
  vectors.col(1) = dense.eigenvectors().col(m - 2);
}

}  // namespace

Equator isomap_equator(const NeighbourhoodGraph& g, std::span<const Eigen::Vector3d> pos,
                       std::span<const std::uint8_t> band, const IsomapParams& p) {
  ONERING_ASSERT(band.size() == g.size() && pos.size() == g.size());
  std::vector<std::uint8_t> member(band.begin(), band.end());
  std::vector<std::uint32_t> local;
  Subgraph s = restrict_to(g, pos, member, local);
  ONERING_ASSERT(s.points.size() >= 3);
  Equator eq;
  eq.band_components = component_count(s);
  const std::vector<std::uint32_t> band_points = s.points;
  if (eq.band_components > 1) {
    // A band two points wide can break where the disks meet at a sharp angle: its geodesics
    // then go through the band's one-ring neighbours as well.
    for (const std::uint32_t i : band_points)
      for (const std::uint32_t j : g.neighbours(i)) member[j] = 1;
    s = restrict_to(g, pos, member, local);
    if (component_count(s) > 1)
      // Disks grown on a surface with a handle need not meet in one loop, and the handle test of
      // step 0 misses some handles (the bundled kitten's, at 5 210 points).
      throw InputError(
          "the band where the two disks meet is not connected (a handle, or parts the one-rings do not join; the "
          "spherical embedding needs one closed genus-0 surface); run 'onering repair' for a watertight mesh of it");
  }
  const std::size_t nb = band_points.size();

  // Landmarks by farthest-point sampling from the lowest-index band point.
  const std::size_t m = std::min(std::max<std::size_t>(p.landmarks, 3), nb);
  std::vector<std::uint32_t> landmark;               // band-local indices (into band_points)
  Eigen::MatrixXd delta(static_cast<Eigen::Index>(m), static_cast<Eigen::Index>(nb));  // squared geodesics
  std::vector<double> nearest(nb, std::numeric_limits<double>::infinity()), dist;
  std::uint32_t next = 0;
  for (std::size_t k = 0; k < m; ++k) {
    landmark.push_back(next);
    dijkstra(s, local[band_points[next]], dist);
    for (std::size_t b = 0; b < nb; ++b) {
      const double d = dist[local[band_points[b]]];
      delta(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(b)) = d * d;
      nearest[b] = std::min(nearest[b], d);
    }
    if (m == nb) {
      next = static_cast<std::uint32_t>(k + 1);
      continue;
    }
    next = static_cast<std::uint32_t>(std::max_element(nearest.begin(), nearest.end()) - nearest.begin());
  }
  eq.landmarks = m;

  // Classical MDS of the landmarks: B = -1/2 J D2 J.
  const auto mi = static_cast<Eigen::Index>(m);
  Eigen::MatrixXd d2(mi, mi);
  for (Eigen::Index a = 0; a < mi; ++a)
    for (Eigen::Index b = 0; b < mi; ++b) d2(a, b) = delta(a, static_cast<Eigen::Index>(landmark[static_cast<std::size_t>(b)]));
  d2 = 0.5 * (d2 + d2.transpose()).eval();  // Dijkstra is exact both ways; this removes rounding asymmetry
  const Eigen::VectorXd mean = d2.rowwise().mean();
  // B = -1/2 (D2 - 1 mean^T - mean 1^T + overall mean): the double-centred matrix, written out.
  Eigen::MatrixXd bmat = -0.5 * d2;
  bmat.rowwise() += 0.5 * mean.transpose();
  bmat.colwise() += 0.5 * mean;
  bmat.array() -= 0.5 * mean.mean();
  Eigen::Vector2d lambda;
  Eigen::Matrix<double, Eigen::Dynamic, 2> v(mi, 2);
  top_two(bmat, p.extra_eigenpairs, lambda, v);
  eq.lambda1 = lambda[0];
  eq.lambda2 = lambda[1];

  // Every band point by the landmarks' distance-based triangulation: y = -1/2 L# (delta_i - mean).
  Eigen::Matrix<double, 2, Eigen::Dynamic> pseudo(2, mi);
  for (int c = 0; c < 2; ++c) pseudo.row(c) = v.col(c).transpose() / std::sqrt(std::max(lambda[c], 1e-300));
  std::vector<std::pair<double, std::uint32_t>> by_angle(nb);
  for (std::size_t b = 0; b < nb; ++b) {
    const Eigen::Vector2d y = -0.5 * pseudo * (delta.col(static_cast<Eigen::Index>(b)) - mean);
    double a = std::atan2(y[1], y[0]);
    if (a < 0) a += 2 * std::numbers::pi;
    if (!std::isfinite(a)) a = 0;
    by_angle[b] = {a, band_points[b]};
  }
  std::sort(by_angle.begin(), by_angle.end());
  for (const auto& [a, i] : by_angle) {
    eq.order.push_back(i);
    eq.angle.push_back(a);
  }
  for (std::size_t k = 0; k < nb; ++k) {
    const double next_angle = k + 1 < nb ? eq.angle[k + 1] : eq.angle[0] + 2 * std::numbers::pi;
    eq.largest_gap = std::max(eq.largest_gap, next_angle - eq.angle[k]);
  }
  return eq;
}

}  // namespace onering
