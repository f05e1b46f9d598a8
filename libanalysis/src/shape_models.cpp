#include "onering/analysis/shape_models.hpp"

#include "detail/fast_math.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <bit>
#include <numbers>

namespace onering {

namespace {
constexpr double kPi = std::numbers::pi;
constexpr std::size_t kMaxK = 512;  // neighbourhoods are <= k_max (50) in practice; validate() caps k

double alpha_penalty(double alpha, const AnalysisParams& p) {
  // The printed 0.1 (pi/8 - alpha) / (pi/16 - pi/8) is negative on (pi/16, pi/8); we use the
  // positive reading: full penalty at pi/16 and below, none from pi/8 (docs/decisions.md).
  const double t = (p.bowl_curved_angle - alpha) / (p.bowl_curved_angle - p.bowl_flat_angle);
  return p.bowl_penalty * std::clamp(t, 0.0, 1.0);
}

// Fit of y = a x^2 + b over the points j with use[j], plus d = (0, 0, weight 1).
// alpha = atan(a * xmax) with xmax = max_i |q_i - d| for every model: "the ending point
// x = max_i ||q_i - d||" of section 5, so that curving angles compare across models.
ModelFit fall_off(const double* x, const double* y, const double* w, const bool* use, std::size_t k, double scale,
                  double xmax, const AnalysisParams& p) {
  // weighted sums with X = x^2; d contributes (X=0, y=0, w=1)
  double sw = 1, sX = 0, sXX = 0, sy = 0, sXy = 0;
  for (std::size_t j = 0; j < k; ++j) {
    if (use && !use[j]) continue;
    const double X = x[j] * x[j];
    sw += w[j];
    sX += w[j] * X;
    sXX += w[j] * X * X;
    sy += w[j] * y[j];
    sXy += w[j] * X * y[j];
  }
  double a = 0, b = sy / sw;
  const double det = sXX * sw - sX * sX;
  if (det > 1e-14 * sXX * sw) {
    a = (sXy * sw - sX * sy) / det;
    b = (sXX * sy - sX * sXy) / det;
    if (a < 0) {  // the constrained optimum lies on a = 0
      a = 0;
      b = sy / sw;
    }
  }
  double r2 = b * b;  // d's residual (y = 0 at x = 0)
  for (std::size_t j = 0; j < k; ++j) {
    if (use && !use[j]) continue;
    const double e = y[j] - a * x[j] * x[j] - b;
    r2 += w[j] * e * e;
  }
  ModelFit f;
  f.alpha = std::atan(a * xmax);
  f.residual = std::sqrt(r2 / sw) / scale;
  f.score = f.residual + alpha_penalty(f.alpha, p);
  return f;
}

// Best of both sides of a one-sided fall-off model (x given, y = -h or +h).
ModelFit two_sided(const double* x, const double* h, double* y, const double* w, std::size_t k, double scale,
                   double xmax, const AnalysisParams& p) {
  for (std::size_t j = 0; j < k; ++j) y[j] = -h[j];
  ModelFit below = fall_off(x, y, w, nullptr, k, scale, xmax, p);
  below.side = 1;
  for (std::size_t j = 0; j < k; ++j) y[j] = h[j];
  ModelFit above = fall_off(x, y, w, nullptr, k, scale, xmax, p);
  above.side = -1;
  return above.score < below.score ? above : below;
}

// The saddle's up and down curves fitted jointly: h = A x^2 + B x y + C y^2 + D by weighted least
// squares (d included), whose quadratic form has principal values k1 >= k2. A saddle needs
// k1 > 0 > k2; otherwise the weaker side is forced flat (the form keeps only its dominant
// principal direction), which leaves that side's alpha at 0 and its full penalty.
// Four parameters, like the paper's "two each for the up and down curves" (docs/decisions.md).
ModelFit principal_saddle(const double* x, const double* y, const double* h, const double* w, std::size_t k,
                          double scale, double xmax, const AnalysisParams& p, double& direction) {
  Eigen::Matrix4d ata = Eigen::Matrix4d::Zero();
  Eigen::Vector4d atb = Eigen::Vector4d::Zero();
  ata(3, 3) = 1;  // d: (0, 0, h = 0, w = 1)
  for (std::size_t j = 0; j < k; ++j) {
    const Eigen::Vector4d row(x[j] * x[j], x[j] * y[j], y[j] * y[j], 1.0);
    ata.noalias() += w[j] * row * row.transpose();
    atb.noalias() += w[j] * h[j] * row;
  }
  Eigen::Vector4d c = ata.ldlt().solve(atb);
  if (!c.allFinite()) c.setZero();
  // principal values and directions of [[A, B/2], [B/2, C]]
  const double a = c[0], b = 0.5 * c[1], cc = c[2];
  const double mid = 0.5 * (a + cc), rad = std::hypot(0.5 * (a - cc), b);
  double k1 = mid + rad, k2 = mid - rad;
  const double theta = 0.5 * std::atan2(2 * b, a - cc);  // direction of k1
  direction = theta;
  const double ct = std::cos(theta), st = std::sin(theta);
  double offset = c[3];
  if (!(k1 > 0 && k2 < 0)) {
    // Not a saddle: keep the dominant direction only, refit its curvature and the offset.
    const bool up = std::abs(k1) >= std::abs(k2);
    const double dx = up ? ct : -st, dy = up ? st : ct;  // the dominant principal direction
    double sw = 1, sX = 0, sXX = 0, sh = 0, sXh = 0;
    for (std::size_t j = 0; j < k; ++j) {
      const double t = dx * x[j] + dy * y[j], X = t * t;
      sw += w[j];
      sX += w[j] * X;
      sXX += w[j] * X * X;
      sh += w[j] * h[j];
      sXh += w[j] * X * h[j];
    }
    const double det = sXX * sw - sX * sX;
    double kd = 0;
    offset = sh / sw;
    if (det > 1e-14 * sXX * sw) {
      kd = (sXh * sw - sX * sh) / det;
      offset = (sXX * sh - sX * sXh) / det;
    }
    if (up) {
      k1 = kd;
      k2 = 0;
    } else {
      k1 = 0;
      k2 = kd;
    }
    if (up && k1 < 0) std::swap(k1, k2);
    if (!up && k2 > 0) std::swap(k1, k2);
  }
  double r2 = offset * offset;  // d
  for (std::size_t j = 0; j < k; ++j) {
    const double u = ct * x[j] + st * y[j], v = -st * x[j] + ct * y[j];
    const double e = h[j] - (k1 * u * u + k2 * v * v + offset);
    r2 += w[j] * e * e;
  }
  double sw = 1;
  for (std::size_t j = 0; j < k; ++j) sw += w[j];
  // k1, k2 are the coefficients of y = a x^2 along each principal direction: alpha as the bowl's.
  const double alpha_up = std::atan(std::max(0.0, k1) * xmax);
  const double alpha_down = std::atan(std::max(0.0, -k2) * xmax);
  ModelFit f;
  f.alpha = 0.5 * (alpha_up + alpha_down);
  f.residual = std::sqrt(r2 / sw) / scale;
  f.score = f.residual + 0.5 * (alpha_penalty(alpha_up, p) + alpha_penalty(alpha_down, p));
  return f;
}
}  // namespace

double ShapeFit::feature_size() const {
  if (best != SmoothModel::Flat) return of(best).alpha;
  const ModelFit* b = nullptr;
  for (SmoothModel m : {SmoothModel::Ridge, SmoothModel::Bowl, SmoothModel::Saddle})
    if (std::isfinite(of(m).score) && (!b || of(m).score < b->score)) b = &of(m);
  return b ? b->alpha : 0.0;
}

double ShapeFit::min_residual() const {
  double r = std::numeric_limits<double>::infinity();
  for (const ModelFit& m : model) r = std::min(r, m.residual);
  return std::isfinite(r) ? r : 0.0;
}

ModelFit fit_fall_off(std::span<const double> x, std::span<const double> y, std::span<const double> w, double scale,
                      const AnalysisParams& params) {
  const std::size_t k = std::min({x.size(), y.size(), w.size()});
  double xmax = 0;
  for (std::size_t j = 0; j < k; ++j) xmax = std::max(xmax, std::abs(x[j]));
  return fall_off(x.data(), y.data(), w.data(), nullptr, k, scale, xmax, params);
}

ShapeFit fit_shape_models(const Neighbourhood& q, const Eigen::Vector3d& n, const AnalysisParams& params,
                          const ModelMask& mask, std::span<const Eigen::Vector3d> extra_ridge_directions) {
  const std::size_t k = std::min(q.size(), kMaxK);
  const double scale = q.mean_distance > 0 ? q.mean_distance : 1.0;
  const double near = params.near_plane_fraction * q.mean_distance;  // eq. 8
  double h[kMaxK], rho[kMaxK], tx[kMaxK], ty[kMaxK], y[kMaxK], xr[kMaxK];
  bool use[kMaxK];
  Eigen::Vector3d u, v;
  tangent_frame(n, u, v);
  for (std::size_t j = 0; j < k; ++j) {
    const Eigen::Vector3d& o = q.offset[j];
    h[j] = o.dot(n);
    tx[j] = o.dot(u);
    ty[j] = o.dot(v);
    rho[j] = std::sqrt(tx[j] * tx[j] + ty[j] * ty[j]);
  }
  const double* w = q.weight.data();
  ShapeFit fit;

  // Flat: one dof, the plane's offset along n.
  if (mask[0]) {
    double sw = 1, sh = 0;
    for (std::size_t j = 0; j < k; ++j) {
      sw += w[j];
      sh += w[j] * h[j];
    }
    const double c = sh / sw;
    double r2 = c * c;
    for (std::size_t j = 0; j < k; ++j) r2 += w[j] * (h[j] - c) * (h[j] - c);
    fit.model[0].score = fit.model[0].residual = std::sqrt(r2 / sw) / scale;
  }

  // Bowl: y = a rho^2 + b, both sides.
  if (mask[2]) fit.model[2] = two_sided(rho, h, y, w, k, scale, q.max_distance, params);

  // Ridge: y = a x^2 + b with x the distance to the line d + t in the tangent plane.
  if (mask[1]) {
    // Direction 1: the line through d fitted to the points on or near the tangent plane (eq. 8).
    double sxx = 0, sxy = 0, syy = 0;
    int count = 0;
    for (std::size_t j = 0; j < k; ++j) {
      if (std::abs(h[j]) >= near) continue;
      sxx += w[j] * tx[j] * tx[j];
      sxy += w[j] * tx[j] * ty[j];
      syy += w[j] * ty[j] * ty[j];
      ++count;
    }
    double phi;
    if (count > 0) {
      phi = 0.5 * std::atan2(2 * sxy, sxx - syy);
    } else {  // nothing near the plane: the flattest direction, towards the neighbour of least slope
      std::size_t best = 0;
      double best_slope = std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j < k; ++j) {
        const double s = rho[j] > 0 ? std::abs(h[j]) / rho[j] : std::numeric_limits<double>::infinity();
        if (s < best_slope) {
          best_slope = s;
          best = j;
        }
      }
      phi = std::atan2(ty[best], tx[best]);
    }
    auto try_direction = [&](double ct, double st) {
      // distance to the line = |component along the in-plane perpendicular (-st, ct)|
      for (std::size_t j = 0; j < k; ++j) xr[j] = std::abs(-st * tx[j] + ct * ty[j]);
      const ModelFit f = two_sided(xr, h, y, w, k, scale, q.max_distance, params);
      if (f.score < fit.model[1].score) {
        fit.model[1] = f;
        fit.ridge_direction = ct * u + st * v;
      }
    };
    try_direction(std::cos(phi), std::sin(phi));
    for (const Eigen::Vector3d& t : extra_ridge_directions) {
      const double ct = t.dot(u), st = t.dot(v), len = std::hypot(ct, st);
      if (len > 1e-9) try_direction(ct / len, st / len);
    }
  }

  // Saddle: points above and below the plane; curving up in some radial directions and down in
  // the others, plus the angle-bin check against noise.
  if (mask[3]) {
    double bin_start = -kPi;
    if (params.saddle_model == SaddleModel::TwoBowls) {
      // As printed: a bowl each for the above and below groups, near-plane points in both.
      for (std::size_t j = 0; j < k; ++j) {
        use[j] = h[j] > -near;
        y[j] = h[j];
      }
      const ModelFit up = fall_off(rho, y, w, use, k, scale, q.max_distance, params);
      for (std::size_t j = 0; j < k; ++j) {
        use[j] = h[j] < near;
        y[j] = -h[j];
      }
      const ModelFit down = fall_off(rho, y, w, use, k, scale, q.max_distance, params);
      fit.model[3].score = 0.5 * (up.score + down.score);
      fit.model[3].residual = 0.5 * (up.residual + down.residual);
      fit.model[3].alpha = 0.5 * (up.alpha + down.alpha);
    } else {
      fit.model[3] = principal_saddle(tx, ty, h, w, k, scale, q.max_distance, params, bin_start);
      // Bins start on a zero line of the fitted saddle (pi/4 from a principal direction), where
      // points are near the plane and not counted: lattice points, which sit at multiples of
      // 15 or 30 degrees, then never straddle a bin boundary along the up or down directions.
      bin_start += kPi / 4;
    }
    // Bins of saddle_bin_angle_k / k radians (4 pi / k: about two points per bin); a bin is bad
    // when it holds a point clearly above and one clearly below the plane.
    const double bin_width = params.saddle_bin_angle_k / static_cast<double>(q.size());
    const auto bins = static_cast<std::size_t>(std::clamp(std::floor(2 * kPi / bin_width), 1.0, 64.0));
    // "Clearly" above or below: outside the near-plane band of eq. 8, widened to
    // saddle_bin_noise_band times the saddle fit's RMS residual where the saddle explains Q
    // much better than the plane (flat residual^2 >= saddle_signal_ratio times the saddle's).
    // Under normal noise, points scatter across the plane in every direction and fill the bins
    // with both signs, which penalised true saddles as noise; pure noise, which the saddle fits
    // hardly better than the plane, keeps the printed test (docs/decisions.md, "Saddle bins
    // under noise").
    const double flat_r = fit.model[0].residual, saddle_r = fit.model[3].residual;
    const bool saddle_signal = mask[0] && flat_r * flat_r >= params.saddle_signal_ratio * saddle_r * saddle_r;
    const double clear = saddle_signal ? std::max(near, params.saddle_bin_noise_band * saddle_r * scale) : near;
    std::uint64_t above = 0, below = 0;
    for (std::size_t j = 0; j < k; ++j) {
      if (std::abs(h[j]) < clear || rho[j] <= 0) continue;
      double t = detail::fast_atan2(ty[j], tx[j]) - bin_start;
      t -= 2 * kPi * std::floor(t / (2 * kPi));  // in [0, 2 pi)
      auto b = static_cast<std::size_t>(t / (2 * kPi) * static_cast<double>(bins));
      if (b >= bins) b = bins - 1;
      (h[j] > 0 ? above : below) |= std::uint64_t{1} << b;
    }
    fit.model[3].score += params.saddle_bin_penalty * std::popcount(above & below);
    fit.model[3].side = 1;
  }

  int best = 0;
  for (int m = 1; m < kSmoothModelCount; ++m)
    if (fit.model[static_cast<std::size_t>(m)].score < fit.model[static_cast<std::size_t>(best)].score) best = m;
  fit.best = static_cast<SmoothModel>(best);
  return fit;
}

}  // namespace onering
