// Normals under noise: the gate, the cloud's jet size, the refit (noise_refit.hpp).

#include "noise_refit.hpp"

#include "local_fit.hpp"
#include "onering/analysis/local_frame.hpp"
#include "onering/analysis/shape_models.hpp"
#include "onering/core/error.hpp"
#include "onering/core/parallel_for.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

namespace onering::method {

namespace {

// The ladder of jet sizes, each at most `cap` (the neighbours a point has).
std::vector<int> jet_ladder(const AnalysisParams& p, std::size_t cap) {
  std::vector<int> ladder;
  for (double k = p.noise_fit_k_min; k <= p.noise_fit_k_max + 1e-9; k *= p.noise_fit_k_step) {
    const int ki = static_cast<int>(std::lround(k));
    if (static_cast<std::size_t>(ki) > cap) break;
    if (ladder.empty() || ki > ladder.back()) ladder.push_back(ki);
  }
  return ladder;
}

}  // namespace

double noise_gate_value(std::span<const Eigen::Vector3d> nearest, const AnalysisParams& p) {
  const auto k = static_cast<std::size_t>(p.noise_gate_k);
  if (nearest.size() < k + 1 || nearest.size() < kSpacingNeighbours + 1) return 0;
  const double h = point_spacing(nearest);
  if (!(h > 0)) return 0;
  const JetFit f = fit_jet(nearest.first(k + 1));
  return f.ok ? f.residual / h : 0.0;
}

void refit_noisy_neighbourhood(const Eigen::Vector3d& d, std::span<const Eigen::Vector3d> neighbours,
                               const AnalysisParams& p, PointResult& r) {
  const auto gate_k = static_cast<std::size_t>(p.noise_gate_k);
  const std::size_t kq = std::min(neighbours.size(), static_cast<std::size_t>(std::max(p.k, p.shape_k)));
  if (!p.noise_refit || kq < gate_k) return;
  std::vector<Eigen::Vector3d> pts(1, d);
  pts.insert(pts.end(), neighbours.begin(), neighbours.begin() + static_cast<std::ptrdiff_t>(kq));
  if (!(noise_gate_value(std::span(pts).first(gate_k + 1), p) > p.noise_point_gate_threshold)) return;
  const JetFit jet = fit_jet(pts, p.noise_fit_weighted, false, {}, p.noise_fit_frame_ratio);
  if (!jet.ok) return;
  if (r.shape == ShapeClass::Edge || r.shape == ShapeClass::Corner) {
    // The bias test compares like with like: the feature's score is a residual over l_a, so the
    // jet's is too (unweighted, as the feature fit is).
    const JetFit box = fit_jet(pts, false);
    double la = 0;
    for (std::size_t j = 1; j < pts.size(); ++j) la += (pts[j] - d).norm();
    la /= static_cast<double>(pts.size() - 1);
    if (box.ok && la > 0 && r.noise_score < p.noise_point_feature_ratio * box.residual / la) return;
  }
  r.normal = on_side_of(jet.normal, r.normal);
  if (!is_smooth(r.shape)) return;
  Neighbourhood q;
  q.assign(d, neighbours.first(std::min(neighbours.size(), static_cast<std::size_t>(p.shape_k))), p);
  redecide_smooth_shape(q, r.normal, p, r.shape, r.noise_score, r.feature_size);
}

void redecide_smooth_shape(const Neighbourhood& q, const Eigen::Vector3d& n, const AnalysisParams& p,
                           ShapeClass& shape, double& noise_score, double& feature_size) {
  if (!is_smooth(shape)) return;
  const ShapeFit fit = fit_shape_models(q, n, p);
  shape = static_cast<ShapeClass>(fit.best);
  noise_score = fit.best_score();
  feature_size = fit.feature_size();
}

std::vector<std::uint8_t> gate_noisy_points(const KnnIndex& index, std::span<const float> gate_raw,
                                            const AnalysisParams& p, const RunControl& control) {
  const std::size_t m = gate_raw.size();
  std::vector<std::uint8_t> gated;
  if (!p.noise_refit || m < 8) return gated;
  gated.assign(m, 0);
  const int threads = thread_count(control);
  const auto region = std::min(static_cast<std::size_t>(p.noise_gate_region), m - 1);
  std::vector<std::unique_ptr<JetBuffers>> buf(static_cast<std::size_t>(threads));
  for (auto& b : buf) b = std::make_unique<JetBuffers>(region);
  // A quantile of the gate values of the point and its region.
  parallel_for(m, control, [&](std::size_t i, int t) {
    // A point whose own value is under half the threshold is not looked at: in a noisy cloud
    // that is a chi-square tail of about 1e-4 (7 degrees of freedom at a quarter of the noise),
    // and on clean data it spares almost every point the region's neighbour query.
    constexpr float kCandidate = 0.5f;  // of the threshold
    if (gate_raw[i] <= kCandidate * static_cast<float>(p.noise_gate_threshold)) return;
    JetBuffers& b = *buf[static_cast<std::size_t>(t)];
    const std::size_t found = index.neighbours_of(static_cast<std::uint32_t>(i), region, b.idx.data(), b.d2.data());
    b.values[0] = gate_raw[i];
    for (std::size_t j = 0; j < found; ++j) b.values[j + 1] = gate_raw[b.idx[j]];
    const auto nth = static_cast<std::size_t>(std::floor(p.noise_gate_quantile * static_cast<double>(found)));
    std::nth_element(b.values.begin(), b.values.begin() + static_cast<std::ptrdiff_t>(nth),
                     b.values.begin() + static_cast<std::ptrdiff_t>(found + 1));
    gated[i] = b.values[nth] > p.noise_gate_threshold;
  });
  // A few scattered gated points are geometry the gate mistakes for noise (creases, anisotropic
  // mesh vertices: 11 of fandisk's 6 475 vertices, 3% of the dragon's); noise covers regions.
  std::size_t count = 0;
  for (const std::uint8_t g : gated) count += g;
  if (count == 0 || static_cast<double>(count) < p.noise_min_share * static_cast<double>(m)) gated.clear();
  return gated;
}

NoiseRefitReport refit_noisy_normals(const KnnIndex& index, std::span<const Eigen::Vector3d> points,
                                     std::span<const float> gate_raw, std::span<const std::uint8_t> gated,
                                     std::span<Eigen::Vector3d> normals, const AnalysisParams& p,
                                     const RunControl& control) {
  NoiseRefitReport rep;
  const std::size_t m = points.size();
  if (!p.noise_refit || gated.size() != m) return rep;
  // A jet over more than noise_fit_max_share of the cloud is no longer local (and on a small
  // cloud of pure 3-D noise the sizes up to noise_fit_k_max would cost the most for nothing).
  const auto cap = std::min(m - 1, static_cast<std::size_t>(std::max(static_cast<double>(p.noise_fit_k_min),
                                                                     p.noise_fit_max_share * static_cast<double>(m))));
  const std::vector<int> ladder = jet_ladder(p, cap);
  if (ladder.empty()) return rep;
  const int threads = thread_count(control);
  const auto kmax = static_cast<std::size_t>(ladder.back());
  std::vector<std::unique_ptr<JetBuffers>> buf(static_cast<std::size_t>(threads));
  for (auto& b : buf) b = std::make_unique<JetBuffers>(kmax);

  std::vector<std::uint32_t> members;
  for (std::size_t i = 0; i < m; ++i)
    if (gated[i]) members.push_back(static_cast<std::uint32_t>(i));
  if (members.empty()) return rep;
  {
    std::vector<float> g;
    g.reserve(members.size());
    for (const std::uint32_t i : members) g.push_back(gate_raw[i]);
    std::nth_element(g.begin(), g.begin() + static_cast<std::ptrdiff_t>(g.size() / 2), g.end());
    rep.gate_median = g[g.size() / 2];
  }

  // 1. The cloud's jet size, from evenly spread gated points: residual over radius per size.
  const std::size_t samples = std::min(members.size(), static_cast<std::size_t>(p.noise_scale_samples));
  const std::size_t L = ladder.size();
  // The noise amplitude comes from box fits (their residual is the noise's RMS); the bias test of
  // step 2 compares a point's fit with the median of the same kind of fit, so with weighted
  // refits the samples' weighted residuals are kept too.
  const bool weighted = p.noise_fit_weighted;
  const double frame = p.noise_fit_frame_ratio;
  std::vector<double> ratio(samples * L, std::numeric_limits<double>::quiet_NaN()), residual(samples * L, 0.0),
      refit_residual(samples * L, 0.0);
  std::vector<Eigen::Vector3d> refit_normal(samples * L, Eigen::Vector3d::Zero());
  parallel_for(samples, part_of(control, 0.0, 0.4), [&](std::size_t s, int t) {
    JetBuffers& b = *buf[static_cast<std::size_t>(t)];
    const std::uint32_t i = members[s * members.size() / samples];
    const std::size_t found = gather_nearest(index, points, i, kmax, b);
    for (std::size_t l = 0; l < L; ++l) {
      const auto k = static_cast<std::size_t>(ladder[l]);
      if (k > found) break;
      const std::span<const Eigen::Vector3d> nb(b.pts.data(), k + 1);
      const JetFit f = fit_jet(nb);
      const double radius = std::sqrt(b.d2[k - 1]);
      if (f.ok && radius > 0) {
        const JetFit fw = weighted ? fit_jet(nb, true, false, {}, frame) : f;
        ratio[s * L + l] = f.residual / radius, residual[s * L + l] = f.residual;
        refit_residual[s * L + l] = fw.ok ? fw.residual : f.residual;
        refit_normal[s * L + l] = fw.ok ? fw.normal : f.normal;
      }
    }
  });
  // Medians over the samples, per size: residual / radius, residual, radius.
  std::vector<double> med_ratio(L, std::numeric_limits<double>::infinity()), med_residual(L, 0.0),
      med_refit_residual(L, 0.0), med_radius(L, 0.0), col;
  col.reserve(samples);
  // The median of value(s) over the samples s that `use`; NaN when none does.
  auto median_over = [&](auto use, auto value) {
    col.clear();
    for (std::size_t s = 0; s < samples; ++s)
      if (use(s)) col.push_back(value(s));
    if (col.empty()) return std::numeric_limits<double>::quiet_NaN();
    std::nth_element(col.begin(), col.begin() + static_cast<std::ptrdiff_t>(col.size() / 2), col.end());
    return col[col.size() / 2];
  };
  // ... of value(s * L + l) over the samples fitted at size l.
  auto median_of = [&](std::size_t l, auto value) {
    return median_over([&](std::size_t s) { return std::isfinite(ratio[s * L + l]); },
                       [&](std::size_t s) { return value(s * L + l); });
  };
  for (std::size_t l = 0; l < L; ++l) {
    med_ratio[l] = median_of(l, [&](std::size_t x) { return ratio[x]; });
    med_residual[l] = median_of(l, [&](std::size_t x) { return residual[x]; });
    med_refit_residual[l] = median_of(l, [&](std::size_t x) { return refit_residual[x]; });
    med_radius[l] = median_of(l, [&](std::size_t x) { return residual[x] / ratio[x]; });
  }
  // The noise amplitude: the residual at the smallest size whose fit resolves the noise (a
  // residual under noise_resolved_ratio of the radius). Smaller fits follow the noise and
  // leave less than its amplitude; larger ones add the surface's own curvature.
  std::size_t resolved = L - 1;
  for (std::size_t l = 0; l < L; ++l)
    if (med_ratio[l] <= p.noise_resolved_ratio) {
      resolved = l;
      break;
    }
  const double sigma = med_residual[resolved];
  if (!std::isfinite(sigma) || !(sigma > 0)) return rep;  // no size could be fitted: keep every normal
  // The cloud's size: the smallest whose expected normal error from the noise, the slope error
  // 2 sigma / (r sqrt(k)) of a least-squares plane over k points in a disk of radius r, is at
  // most noise_normal_error; the largest size when none is. Epanechnikov weights raise the
  // slope's variance by int w^2 x^2 * int x^2 / (int w x^2)^2 = 1.5 over a uniformly sampled
  // disk (w = 1 - rho^2), as if the fit had two thirds of its points.
  constexpr double kWeightedVariance = 1.5;
  const double efficiency = weighted ? 1.0 / kWeightedVariance : 1.0;
  std::size_t chosen = L - 1;
  for (std::size_t l = 0; l < L; ++l)
    if (med_radius[l] > 0 &&
        2 * sigma / (med_radius[l] * std::sqrt(efficiency * static_cast<double>(ladder[l]))) <= p.noise_normal_error) {
      chosen = l;
      break;
    }
  rep.scale_k = ladder[chosen];

  // Where a point's own fit at the cloud's size leaves much more than the cloud's median
  // residual there (a crease or a tight bend inside its neighbourhood: bias, not noise), the
  // point takes the largest smaller size whose fit is within noise_bias_factor of it.
  const double allowed = p.noise_bias_factor * med_refit_residual[chosen];

  // 2. The refit, keeping each normal's side. Where the cloud's size passes the bias test, the
  // point also fits the size noise_up_steps further up, for step 3, but only when the samples'
  // median change of the normal between the two sizes passes step 3's test (see there): where
  // it does not, fewer than half the regions would, and the larger fits cost 1.4x the whole
  // analysis at 0.6% noise.
  const std::size_t up = chosen + static_cast<std::size_t>(std::max(p.noise_up_steps, 0));
  bool try_up = p.noise_up_steps > 0 && up < L;
  double change_scale = 0;  // the normal's squared change expected from the noise alone (step 3)
  const double change_max = 1 + 1 / (p.noise_up_bias * p.noise_up_bias);
  if (try_up) {
    const double F = static_cast<double>(ladder[up]) / static_cast<double>(ladder[chosen]);
    const double e_c =
        2 * sigma / (med_radius[chosen] * std::sqrt(efficiency * static_cast<double>(ladder[chosen])));
    change_scale = 2 * e_c * e_c * (1 - 1 / (F * F));
    // |n_up - n|^2 for unit normals on the same side is 2 - 2 |n_up . n|.
    const double sample_change = median_over(
        [&](std::size_t x) { return std::isfinite(ratio[x * L + up]) && std::isfinite(ratio[x * L + chosen]); },
        [&](std::size_t x) {
          return (2 - 2 * std::abs(refit_normal[x * L + up].dot(refit_normal[x * L + chosen]))) / change_scale;
        });
    try_up = change_scale > 0 && sample_change <= change_max;  // false for NaN (no sample)
  }
  const auto k_gather = static_cast<std::size_t>(ladder[try_up ? up : chosen]);
  std::vector<std::uint8_t> refitted(members.size(), 0);
  std::vector<float> change(try_up ? members.size() : 0, std::numeric_limits<float>::infinity());
  std::vector<Eigen::Vector3d> up_normal(try_up ? members.size() : 0);
  parallel_for(members.size(), part_of(control, 0.4, 1.0), [&](std::size_t s, int t) {
    JetBuffers& b = *buf[static_cast<std::size_t>(t)];
    const std::uint32_t i = members[s];
    const std::size_t found = gather_nearest(index, points, i, k_gather, b);
    JetFit best;
    bool at_chosen = false;
    for (std::size_t l = chosen + 1; l-- > 0;) {
      const std::size_t k = std::min(static_cast<std::size_t>(ladder[l]), found);
      const JetFit f = fit_jet(std::span<const Eigen::Vector3d>(b.pts.data(), k + 1), weighted, false, {}, frame);
      if (!f.ok) continue;
      best = f;  // the smallest size is the last resort
      if (f.residual <= allowed) {
        at_chosen = l == chosen;
        break;
      }
    }
    if (!best.ok) return;
    normals[i] = on_side_of(best.normal, normals[i]);
    refitted[s] = 1;
    if (try_up && at_chosen) {
      const std::size_t k = std::min(static_cast<std::size_t>(ladder[up]), found);
      const JetFit f = fit_jet(std::span<const Eigen::Vector3d>(b.pts.data(), k + 1), weighted, false, {}, frame);
      if (f.ok) {
        up_normal[s] = on_side_of(f.normal, normals[i]);
        change[s] = static_cast<float>((up_normal[s] - normals[i]).squaredNorm() / change_scale);
      }
    }
  });
  // 3. Larger where it pays. The size rule asks only what the noise needs; on flat or gently
  // bent parts a larger jet averages more noise at no cost in bias. Going up by a factor F of
  // points lowers the slope's noise error from e_c to about e_c / F (r grows as sqrt F, per
  // slope component e_c = 2 sigma / (r sqrt(k_eff))); it pays while noise_up_bias times the slope
  // bias b it adds stays under what it saves, |b|^2 < 2 e_c^2 (1 - 1/F^2) / noise_up_bias^2. The
  // change of the normal between the two sizes shows b: for nested fits its expected square is
  // 2 e_c^2 (1 - 1/F^2) + |b|^2, so the test is change^2 / (2 e_c^2 (1 - 1/F^2)) <= 1 + 1 /
  // noise_up_bias^2. One point's change is as noisy as the thing it tests, so the test takes the
  // median over the point and its noise_up_region nearest; points that fell back to a smaller
  // size count as infinite there (a crease nearby). Until stop 25 the test used the ratio of
  // the two fits' residuals, which also grows with terms that do not bias the slope and never
  // passed at 0.6% noise, not even on a noisy plane (docs/decisions.md, "Noise", item 3).
  if (try_up) {
    constexpr auto kNone = std::numeric_limits<std::uint32_t>::max();
    std::vector<std::uint32_t> slot(m, kNone);
    for (std::size_t s = 0; s < members.size(); ++s) slot[members[s]] = static_cast<std::uint32_t>(s);
    const auto region = std::min(static_cast<std::size_t>(p.noise_up_region), m - 1);
    if (region > kmax) {  // the buffers hold kmax neighbours
      for (auto& b : buf) b = std::make_unique<JetBuffers>(region);
    }
    std::vector<std::uint8_t> take(members.size(), 0);
    parallel_for(members.size(), control, [&](std::size_t s, int t) {
      if (!std::isfinite(change[s])) return;
      JetBuffers& b = *buf[static_cast<std::size_t>(t)];
      const std::size_t found = index.neighbours_of(members[s], region, b.idx.data(), b.d2.data());
      std::size_t c = 0;
      b.values[c++] = change[s];
      for (std::size_t j = 0; j < found; ++j)
        if (slot[b.idx[j]] != kNone) b.values[c++] = change[slot[b.idx[j]]];
      const auto mid = static_cast<std::ptrdiff_t>(c / 2);
      std::nth_element(b.values.begin(), b.values.begin() + mid, b.values.begin() + static_cast<std::ptrdiff_t>(c));
      take[s] = b.values[static_cast<std::size_t>(mid)] <= change_max;
    });
    for (std::size_t s = 0; s < members.size(); ++s)
      if (take[s]) normals[members[s]] = up_normal[s], ++rep.went_up;
    rep.up_k = ladder[up];
  }
  for (std::size_t s = 0; s < members.size(); ++s)
    if (refitted[s]) rep.refitted.push_back(members[s]);
  return rep;
}

}  // namespace onering::method
