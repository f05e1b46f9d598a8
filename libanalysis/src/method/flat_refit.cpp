// Uncertain flat points: an agreement-weighted plane (flat_refit.hpp).

#include "flat_refit.hpp"

#include "local_fit.hpp"
#include "onering/analysis/local_frame.hpp"
#include "onering/core/parallel_for.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>

namespace onering::method {

namespace {

// Per-thread, so that the loop over the points allocates nothing.
struct Buffers {
  JetBuffers nearest;
  std::vector<double> weight;
  explicit Buffers(std::size_t k) : nearest(k), weight(k + 1) {}
};

}  // namespace

std::vector<std::uint32_t> refit_uncertain_flat(const KnnIndex& index, std::span<const Eigen::Vector3d> points,
                                                std::span<const ShapeClass> shape, std::span<const double> confidence,
                                                std::span<const PointStatus> status, std::span<const std::uint8_t> skip,
                                                std::span<Eigen::Vector3d> normals, double noise,
                                                const AnalysisParams& p, const RunControl& control) {
  const std::size_t m = points.size();
  const auto k = static_cast<std::size_t>(p.flat_refit_k);
  if (!p.flat_refit) return {};
  const int threads = thread_count(control);
  std::vector<std::unique_ptr<Buffers>> buf(static_cast<std::size_t>(threads));
  for (auto& b : buf) b = std::make_unique<Buffers>(k);
  const double cos_max = std::cos(p.flat_refit_max_angle_deg * std::numbers::pi / 180);
  // Under noise a flat point beside a crease often gets another smooth label, of low confidence
  // too (docs/decisions.md, "Slight noise and the flat planes"): the plane's tests decide. Such a
  // point keeps its label, e_s and confidence, as every point of this stage does.
  if (!std::isfinite(noise) || noise < 0) noise = 0;  // no figure: the clean path
  const bool smooth_too = noise > 0 && p.flat_refit_smooth_under_noise;
  // The noise's RMS distance adds to the bias allowed on clean data in quadrature.
  const double max_residual = std::hypot(p.flat_refit_max_residual, p.flat_refit_noise_residual * noise);
  std::vector<Eigen::Vector3d> fitted(m);
  std::vector<std::uint8_t> take(m, 0);
  parallel_for(m, control, [&](std::size_t i, int t) {
    // A fallback's normal (no valid ring, degenerate neighbours) is no reference to weigh the
    // neighbours by, and its status would no longer describe it.
    if (!(shape[i] == ShapeClass::Flat || (smooth_too && is_smooth(shape[i]))) || status[i] != PointStatus::Ok ||
        !(confidence[i] < p.flat_refit_max_confidence) || (!skip.empty() && skip[i]))
      return;
    Buffers& b = *buf[static_cast<std::size_t>(t)];
    const std::size_t found = gather_nearest(index, points, static_cast<std::uint32_t>(i), k, b.nearest);
    const std::span<const Eigen::Vector3d> pts(b.nearest.pts.data(), found + 1);
    // Weighted by agreement with the point's own normal, so that a crease's other face, whose
    // points a plane through both faces would average in, hardly counts.
    b.weight[0] = 1;
    double total = 1;
    Eigen::Vector3d centroid = pts[0];
    for (std::size_t j = 1; j <= found; ++j) {
      const double e = (1 - std::abs(normals[b.nearest.idx[j - 1]].dot(normals[i]))) / p.flat_refit_agreement;
      b.weight[j] = std::exp(-e * e);
      total += b.weight[j];
      centroid += b.weight[j] * pts[j];
    }
    // Three points always fit a plane: the residual test means something only with more agreeing
    // neighbours than that (beside a crease whose other face holds nearly all of them, the ring
    // stays).
    if (total - 1 < p.flat_refit_min_weight) return;
    centroid /= total;
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (std::size_t j = 0; j <= found; ++j) {
      const Eigen::Vector3d x = pts[j] - centroid;
      cov.noalias() += b.weight[j] * x * x.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    if (eig.info() != Eigen::Success) return;
    const Eigen::Vector3d ev = eig.eigenvalues();  // ascending
    // Spread in two directions (not the points of one contour slice), flat at this scale.
    if (!(ev(2) > 0) || ev(1) < p.flat_refit_min_spread * ev(2)) return;
    const double h = point_spacing(pts);
    if (!(h > 0) || std::sqrt(std::max(ev(0), 0.0) / total) > max_residual * h) return;
    const Eigen::Vector3d n = eig.eigenvectors().col(0);
    if (std::abs(n.dot(normals[i])) < cos_max) return;
    fitted[i] = on_side_of(n, normals[i]);
    take[i] = 1;
  });
  return take_fitted(take, fitted, normals);
}

}  // namespace onering::method
