// Normal-accuracy metrics (table 1, figure 8, PCPNet); see the header.

#include "onering/evaluation/normal_metrics.hpp"

#include "onering/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace onering::evaluation {

namespace {

// Accumulates the metrics of a selection of points, one point at a time.
class Accumulator {
 public:
  void add(const Eigen::Vector3d& e, const Eigen::Vector3d& t) {
    const double le = e.norm();
    double d = 0;
    if (std::isfinite(le) && le > 1e-300) {
      d = std::min(1.0, std::abs(e.dot(t)) / (le * t.norm()));
    } else {
      ++bad_;
    }
    const double angle = std::acos(d) * 180.0 / std::numbers::pi;
    ++n_;
    const double delta = d - mean_;  // Welford: no cancellation when every d is close to 1
    mean_ += delta / static_cast<double>(n_);
    m2_ += delta * (d - mean_);
    angle_ += angle;
    angle2_ += angle * angle;
    below095_ += d < 0.95;
    below097_ += d < 0.97;
    below099_ += d < 0.99;
    pgp5_ += angle < 5.0;
    pgp10_ += angle < 10.0;
  }
  [[nodiscard]] NormalMetrics result() const {
    NormalMetrics m;
    m.n = n_;
    m.n_bad = bad_;
    if (n_ == 0) return m;
    const double n = static_cast<double>(n_);
    m.mean_absdot = mean_;
    m.sd_absdot = std::sqrt(std::max(0.0, m2_ / n));
    m.pct_below_095 = 100.0 * static_cast<double>(below095_) / n;
    m.pct_below_097 = 100.0 * static_cast<double>(below097_) / n;
    m.pct_below_099 = 100.0 * static_cast<double>(below099_) / n;
    m.rms_deg = std::sqrt(angle2_ / n);
    m.mean_deg = angle_ / n;
    m.mean_error = 1.0 - m.mean_absdot;
    m.pgp5 = 100.0 * static_cast<double>(pgp5_) / n;
    m.pgp10 = 100.0 * static_cast<double>(pgp10_) / n;
    return m;
  }

 private:
  std::size_t n_ = 0, bad_ = 0, below095_ = 0, below097_ = 0, below099_ = 0, pgp5_ = 0, pgp10_ = 0;
  double mean_ = 0, m2_ = 0, angle_ = 0, angle2_ = 0;
};

// Calls f(i) for every selected index.
template <class F>
void for_selected(std::size_t n, std::span<const std::uint32_t> subset, F&& f) {
  if (subset.empty()) {
    for (std::size_t i = 0; i < n; ++i) f(i);
  } else {
    for (const std::uint32_t i : subset) {
      ONERING_ASSERT(i < n);
      f(static_cast<std::size_t>(i));
    }
  }
}

}  // namespace

NormalMetrics normal_metrics(std::span<const Eigen::Vector3d> estimated, std::span<const Eigen::Vector3d> truth,
                             std::span<const std::uint32_t> subset) {
  ONERING_ASSERT(estimated.size() == truth.size());
  Accumulator a;
  for_selected(truth.size(), subset, [&](std::size_t i) { a.add(estimated[i], truth[i]); });
  return a.result();
}

std::array<NormalMetrics, kShapeClassCount> normal_metrics_by_class(std::span<const Eigen::Vector3d> estimated,
                                                                    std::span<const Eigen::Vector3d> truth,
                                                                    std::span<const ShapeClass> classes,
                                                                    std::span<const std::uint32_t> subset) {
  ONERING_ASSERT(estimated.size() == truth.size() && classes.size() == truth.size());
  std::array<Accumulator, kShapeClassCount> a;
  for_selected(truth.size(), subset, [&](std::size_t i) {
    const auto c = static_cast<std::size_t>(classes[i]);
    ONERING_ASSERT(c < a.size());
    a[c].add(estimated[i], truth[i]);
  });
  std::array<NormalMetrics, kShapeClassCount> out;
  for (std::size_t c = 0; c < out.size(); ++c) out[c] = a[c].result();
  return out;
}

std::array<NormalMetrics, 2> normal_metrics_flat_split(std::span<const Eigen::Vector3d> estimated,
                                                       std::span<const Eigen::Vector3d> truth,
                                                       std::span<const ShapeClass> classes,
                                                       std::span<const std::uint32_t> subset) {
  ONERING_ASSERT(estimated.size() == truth.size() && classes.size() == truth.size());
  std::array<Accumulator, 2> a;
  for_selected(truth.size(), subset,
               [&](std::size_t i) { a[classes[i] == ShapeClass::Flat ? 0 : 1].add(estimated[i], truth[i]); });
  return {a[0].result(), a[1].result()};
}

}  // namespace onering::evaluation
