// The incremental e_p of section 4.2's optimisation: every single removal scored in O(1).

#include "ring_scorer.hpp"

#include "detail/fast_math.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace onering {

namespace {
inline std::size_t wrap_prev(std::size_t i, std::size_t n) { return i == 0 ? n - 1 : i - 1; }
inline std::size_t wrap_next(std::size_t i, std::size_t n) { return i + 1 == n ? 0 : i + 1; }
}  // namespace

void RingScorer::reset(const TangentProjection& proj, const RingMembers& ring, const AnalysisParams& params) {
  params_ = &params;
  const std::size_t n = ring.size();
  x_.resize(n);
  y_.resize(n);
  r_.resize(n);
  theta_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto j = static_cast<std::size_t>(ring[i]);
    x_[i] = proj.x[j];
    y_[i] = proj.y[j];
    r_[i] = proj.radius[j];
    theta_[i] = proj.angle[j];
  }
  rebuild();
}

void RingScorer::rebuild() {
  const std::size_t n = x_.size();
  wedge_.resize(n);
  er_.resize(n);
  ex_.resize(n);
  d_er_.resize(n);
  d_ex_.resize(n);
  for (std::size_t i = 0; i < n; ++i) wedge_[i] = ccw_angle(theta_[i], theta_[wrap_next(i, n)]);
  sum_sq_ = sum_er_ = sum_ex_ = cx_ = cy_ = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t p = wrap_prev(i, n), q = wrap_next(i, n);
    sum_sq_ += wedge_[i] * wedge_[i];
    er_[i] = radius_term(p, i, q, wedge_[p], wedge_[i]);
    ex_[i] = convexity_term(p, i, q);
    sum_er_ += er_[i];
    sum_ex_ += ex_[i];
    cx_ += x_[i];
    cy_ += y_[i];
  }
  for (std::size_t i = 0; i < n; ++i) refresh_delta(i);
  refresh_max();
}

void RingScorer::refresh_max() {
  rmax_ = rmax2_ = 0;
  imax_ = 0;
  for (std::size_t i = 0; i < r_.size(); ++i) {
    if (r_[i] > rmax_) {
      rmax2_ = rmax_;
      rmax_ = r_[i];
      imax_ = i;
    } else if (r_[i] > rmax2_) {
      rmax2_ = r_[i];
    }
  }
}

void RingScorer::refresh_delta(std::size_t i) {
  // e_r and e_x change at the removed member and its two neighbours only.
  const std::size_t n = size();
  if (n <= 3) {
    d_er_[i] = d_ex_[i] = 0;
    return;
  }
  const std::size_t p = wrap_prev(i, n), q = wrap_next(i, n);
  const std::size_t pp = wrap_prev(p, n), qq = wrap_next(q, n);
  const double merged = wedge_[p] + wedge_[i];
  d_er_[i] =
      radius_term(pp, p, q, wedge_[pp], merged) + radius_term(p, q, qq, merged, wedge_[q]) - er_[p] - er_[i] - er_[q];
  d_ex_[i] = convexity_term(pp, p, q) + convexity_term(p, q, qq) - ex_[p] - ex_[i] - ex_[q];
}

double RingScorer::radius_term(std::size_t prev, std::size_t cur, std::size_t next, double a_prev,
                               double a_next) const {
  const double predicted = (a_next * r_[prev] + a_prev * r_[next]) / (a_prev + a_next);
  const double dr = (r_[cur] - predicted) / (r_[prev] + r_[cur] + r_[next]);
  return dr * dr;
}

double RingScorer::convexity_term(std::size_t prev, std::size_t cur, std::size_t next) const {
  const double e1x = x_[cur] - x_[prev], e1y = y_[cur] - y_[prev];
  const double e2x = x_[next] - x_[cur], e2y = y_[next] - y_[cur];
  const double cross = e1x * e2y - e1y * e2x;
  if (cross >= 0) return 0;
  const double beta = std::numbers::pi - detail::fast_atan2(cross, e1x * e2x + e1y * e2y);
  return params_->convexity == ConvexityTerm::Printed ? beta * beta / std::numbers::pi
                                                      : (beta - std::numbers::pi) / std::numbers::pi;
}

double RingScorer::angle_mean(double sum_sq, std::size_t n) const {
  // (1/n) sum ((a_i - c) / c)^2 with sum a_i = 2 pi, from sum a_i^2 alone.
  const double two_pi = 2 * std::numbers::pi;
  const double dn = static_cast<double>(n);
  const double c = params_->angle_reference == AngleReference::Hexagonal ? std::numbers::pi / 3 : two_pi / dn;
  return std::max(0.0, (sum_sq - 2 * c * two_pi + dn * c * c) / (c * c * dn));
}

double RingScorer::combine(double angle, double radius, double cx, double cy, double rmax, double convex,
                           std::size_t n) const {
  const double inv = 1.0 / static_cast<double>(n);
  const double centre = rmax > 0 ? std::sqrt(cx * cx + cy * cy) * inv / rmax : 0.0;
  return convex + (centre + angle + radius * inv) / 3.0;
}

double RingScorer::total() const {
  const std::size_t n = size();
  return combine(angle_mean(sum_sq_, n), sum_er_, cx_, cy_, rmax_, sum_ex_, n);
}

double RingScorer::without(std::size_t i) const {
  const std::size_t n = size();
  if (n <= 3) return 1e9;  // two members left: degenerate, as ring_score reports for fewer than 3
  const std::size_t p = wrap_prev(i, n);
  const double merged = wedge_[p] + wedge_[i];
  const double sum_sq = sum_sq_ - wedge_[p] * wedge_[p] - wedge_[i] * wedge_[i] + merged * merged;
  const double rmax = i == imax_ ? rmax2_ : rmax_;
  return combine(angle_mean(sum_sq, n - 1), sum_er_ + d_er_[i], cx_ - x_[i], cy_ - y_[i], rmax, sum_ex_ + d_ex_[i],
                 n - 1);
}

void RingScorer::remove(std::size_t i) {
  const std::size_t n = size();
  if (n <= 3) {  // too small for the local update: recompute
    const auto at = static_cast<std::ptrdiff_t>(i);
    x_.erase(x_.begin() + at);
    y_.erase(y_.begin() + at);
    r_.erase(r_.begin() + at);
    theta_.erase(theta_.begin() + at);
    rebuild();
    return;
  }
  const std::size_t p = wrap_prev(i, n);
  const double merged = wedge_[p] + wedge_[i];
  sum_sq_ += merged * merged - wedge_[p] * wedge_[p] - wedge_[i] * wedge_[i];
  sum_er_ += d_er_[i];
  sum_ex_ += d_ex_[i];
  cx_ -= x_[i];
  cy_ -= y_[i];
  wedge_[p] = merged;
  const auto at = static_cast<std::ptrdiff_t>(i);
  for (auto* v : {&x_, &y_, &r_, &theta_, &wedge_, &er_, &ex_, &d_er_, &d_ex_}) v->erase(v->begin() + at);
  const std::size_t m = n - 1;
  // the two neighbours' terms, now with each other as neighbour
  const std::size_t a = i == 0 ? m - 1 : i - 1;  // old p
  const std::size_t b = i == m ? 0 : i;          // old q
  er_[a] = radius_term(wrap_prev(a, m), a, b, wedge_[wrap_prev(a, m)], wedge_[a]);
  ex_[a] = convexity_term(wrap_prev(a, m), a, b);
  er_[b] = radius_term(a, b, wrap_next(b, m), wedge_[a], wedge_[b]);
  ex_[b] = convexity_term(a, b, wrap_next(b, m));
  // removal deltas depend on members up to two positions away
  std::size_t j = wrap_prev(wrap_prev(a, m), m);
  for (int c = 0; c < 5 && c < static_cast<int>(m); ++c, j = wrap_next(j, m)) refresh_delta(j);
  refresh_max();
}

}  // namespace onering
