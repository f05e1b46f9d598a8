// Slight noise: the cloud's tests, then the agreement-weighted fits (low_noise.hpp).

#include "low_noise.hpp"

#include "local_fit.hpp"
#include "onering/analysis/local_frame.hpp"
#include "onering/core/parallel_for.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>

namespace onering::method {

namespace {

double median_of(std::vector<double>& v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// Per-thread room for the neighbours and the agreement weights.
struct Buffers {
  JetBuffers jet;
  std::vector<double> extra;
  explicit Buffers(std::size_t k) : jet(k), extra(k + 1) {}
};

}  // namespace

LowNoiseReport refit_slightly_noisy(const KnnIndex& index, std::span<const Eigen::Vector3d> points,
                                    std::span<const float> gate_raw, std::span<const std::uint8_t> gated,
                                    std::span<const ShapeClass> shape,
                                    std::span<Eigen::Vector3d> normals, const AnalysisParams& p,
                                    const RunControl& control) {
  LowNoiseReport rep;
  const std::size_t m = points.size();
  const auto k = static_cast<std::size_t>(p.low_noise_k), gate_k = static_cast<std::size_t>(p.noise_gate_k),
             scale_k = static_cast<std::size_t>(p.low_noise_scale_k);
  // The noise-or-detail test needs a larger jet than the gate's.
  if (!p.noise_refit || !p.low_noise_refit || gate_raw.size() != m || scale_k <= gate_k || m < std::max(k, scale_k) + 1)
    return rep;
  {
    std::vector<double> g(gate_raw.begin(), gate_raw.end());
    rep.gate_median = median_of(g);
  }
  if (!(rep.gate_median >= p.low_noise_gate_min && rep.gate_median < p.noise_gate_threshold)) return rep;

  const int threads = thread_count(control);
  std::vector<std::unique_ptr<Buffers>> buf(static_cast<std::size_t>(threads));
  for (auto& b : buf) b = std::make_unique<Buffers>(std::max(k, scale_k));

  // Noise or detail: noise leaves the same residual at both sizes, a surface's detail beyond the
  // quadric grows with the size.
  const std::size_t samples = std::min(m, static_cast<std::size_t>(p.noise_scale_samples));
  std::vector<double> ratio(samples, std::numeric_limits<double>::quiet_NaN());
  parallel_for(samples, part_of(control, 0.0, 0.1), [&](std::size_t s, int t) {
    JetBuffers& b = buf[static_cast<std::size_t>(t)]->jet;
    const auto i = static_cast<std::uint32_t>(s * m / samples);
    const std::size_t found = gather_nearest(index, points, i, scale_k, b);
    if (found < scale_k) return;
    const JetFit small = fit_jet(std::span<const Eigen::Vector3d>(b.pts.data(), gate_k + 1));
    const JetFit large = fit_jet(std::span<const Eigen::Vector3d>(b.pts.data(), scale_k + 1));
    if (small.ok && large.ok && small.residual > 0) ratio[s] = large.residual / small.residual;
  });
  std::vector<double> finite;
  for (const double r : ratio)
    if (std::isfinite(r)) finite.push_back(r);
  rep.scale_ratio = finite.empty() ? 0 : median_of(finite);
  if (finite.empty() || !(rep.scale_ratio <= p.low_noise_scale_ratio)) return rep;
  rep.ran = true;

  // The plain jets' normals, which weigh the neighbours' agreement, and their residuals over the
  // spacing (the gate's).
  std::vector<Eigen::Vector3d> plain(m);
  std::vector<float> plain_residual(m, std::numeric_limits<float>::infinity());
  parallel_for(m, part_of(control, 0.1, 0.5), [&](std::size_t i, int t) {
    JetBuffers& b = buf[static_cast<std::size_t>(t)]->jet;
    const std::size_t found = gather_nearest(index, points, static_cast<std::uint32_t>(i), k, b);
    const JetFit f = fit_jet(std::span<const Eigen::Vector3d>(b.pts.data(), found + 1), true);
    plain[i] = f.ok ? f.normal : normals[i];
    const double h = point_spacing(std::span<const Eigen::Vector3d>(b.pts.data(), found + 1));
    if (f.ok && h > 0) plain_residual[i] = static_cast<float>(f.residual / h);
  });

  const double cos_agree = std::cos(p.low_noise_agreement_deg * std::numbers::pi / 180);
  std::vector<Eigen::Vector3d> fitted(m);
  std::vector<std::uint8_t> take(m, 0);
  parallel_for(m, part_of(control, 0.5, 1.0), [&](std::size_t i, int t) {
    if (!is_smooth(shape[i]) || (!gated.empty() && gated[i])) return;
    Buffers& bb = *buf[static_cast<std::size_t>(t)];
    JetBuffers& b = bb.jet;
    const std::size_t found = gather_nearest(index, points, static_cast<std::uint32_t>(i), k, b);
    // The noise here: the median gate value of the point and its neighbours. A clean part of the
    // cloud is left alone, and the noise sets how far the fit may move the normal.
    b.values[0] = gate_raw[i];
    for (std::size_t j = 0; j < found; ++j) b.values[j + 1] = gate_raw[b.idx[j]];
    const auto mid = static_cast<std::ptrdiff_t>((found + 1) / 2);
    std::nth_element(b.values.begin(), b.values.begin() + mid, b.values.begin() + static_cast<std::ptrdiff_t>(found + 1));
    const double local = b.values[static_cast<std::size_t>(mid)];
    if (!(local >= p.low_noise_gate_min)) return;
    double total = 1;
    bb.extra[0] = 1;
    for (std::size_t j = 0; j < found; ++j) {
      const double dot = std::abs(plain[b.idx[j]].dot(plain[i]));
      bb.extra[j + 1] = std::clamp((dot - cos_agree) / (1 - cos_agree), 0.0, 1.0);
      total += bb.extra[j + 1];
    }
    // Too few agreeing neighbours (beside a crease whose other face holds most of them): the
    // ring stays.
    if (total < p.low_noise_min_weight) return;
    const JetFit f = fit_jet(std::span<const Eigen::Vector3d>(b.pts.data(), found + 1), true, false,
                             std::span<const double>(bb.extra.data(), found + 1));
    if (!f.ok) return;
    const Eigen::Vector3d n = shape[i] == ShapeClass::Flat ? f.plane_normal : f.normal;
    // Taken where it agrees, within what the noise explains, with the ring's normal, or with the
    // plain jet's where that jet shows no bias (its residual within noise_bias_factor of the
    // noise here): under noise a ring can fail on a smooth surface (a tenth of a sphere's
    // rings 13-40 degrees off at noise of 8% of the spacing), and there the plain jet is right.
    const double cos_tol = std::cos(std::min(p.low_noise_consistency * std::min(local, rep.gate_median), std::numbers::pi / 2));
    const bool near_ring = std::abs(n.dot(normals[i])) >= cos_tol;
    const bool near_plain = plain_residual[i] <= p.noise_bias_factor * local && std::abs(n.dot(plain[i])) >= cos_tol;
    if (!near_ring && !near_plain) return;
    fitted[i] = on_side_of(n, normals[i]);
    take[i] = 1;
  });
  rep.refitted = take_fitted(take, fitted, normals);
  return rep;
}

}  // namespace onering::method
