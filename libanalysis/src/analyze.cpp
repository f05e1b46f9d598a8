#include "onering/analysis/analyze.hpp"

#include "onering/core/error.hpp"
#include "onering/core/knn_index.hpp"

#include "method/gap_jet.hpp"
#include "method/flat_refit.hpp"
#include "method/low_noise.hpp"
#include "method/noise_refit.hpp"
#include "method/slice_normal.hpp"
#include "method/search_state.hpp"
#include "onering/core/parallel_for.hpp"
#include "onering/core/rng.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

namespace onering {

StageTimes& StageTimes::operator+=(const StageTimes& o) {
  model += o.model;
  logic += o.logic;
  one_ring += o.one_ring;
  validation += o.validation;
  normal += o.normal;
  knn += o.knn;
  return *this;
}

namespace {
// The indices of the set flags, ascending: the points a later stage takes.
std::vector<std::uint32_t> flagged(const std::vector<std::uint8_t>& flags) {
  std::vector<std::uint32_t> out;
  for (std::size_t i = 0; i < flags.size(); ++i)
    if (flags[i]) out.push_back(static_cast<std::uint32_t>(i));
  return out;
}

// Per-thread state of the parallel loop: allocated once per thread, reused for every point.
struct ThreadState {
  explicit ThreadState(const AnalysisParams& p) : search(p) {
    const auto kmax = static_cast<std::size_t>(p.max_neighbours());
    idx.resize(kmax);
    d2.resize(kmax);
    positions.reserve(kmax);
    result.ring.reserve(kmax);
    nearest.reserve(static_cast<std::size_t>(p.noise_gate_k) + 1);
  }
  method::SearchState search;
  std::vector<std::uint32_t> idx;
  std::vector<double> d2;
  std::vector<Eigen::Vector3d> positions;
  PointResult result;
  std::vector<Eigen::Vector3d> nearest;  // the point and its nearest neighbours, for the noise gate
  Neighbourhood shape_nb;                 // a refitted point's shape_k nearest, for its shape
  StageTimes times;
};
}  // namespace

// Squared distances, the covariances and the scores must stay finite and normal doubles: refuse
// coordinates so large that they overflow, and clouds so small that they underflow (denormals),
// rather than return NaN normals (docs/robustness.md). Real data sits far inside both limits.
void check_coordinate_range(const std::vector<Eigen::Vector3d>& p) {
  if (p.empty()) return;
  constexpr double kMaxAbs = 1e100, kMinExtent = 1e-100;
  Eigen::Vector3d lo = p.front(), hi = p.front();
  double max_abs = 0;
  for (const Eigen::Vector3d& x : p) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
    max_abs = std::max(max_abs, x.cwiseAbs().maxCoeff());
  }
  char buf[200];
  if (!(max_abs <= kMaxAbs)) {
    std::snprintf(buf, sizeof buf, "a coordinate of magnitude %.3g is beyond what the analysis handles (at most %.0e)",
                  max_abs, kMaxAbs);
    throw InputError(buf);
  }
  const double extent = (hi - lo).maxCoeff();
  if (!(extent >= kMinExtent)) {
    std::snprintf(buf, sizeof buf,
                  "the points span only %.3g, too small for squared distances in double precision (at least %.0e); "
                  "scale the coordinates",
                  extent, kMinExtent);
    throw InputError(buf);
  }
}

PointResult analyze_neighbourhood(const Eigen::Vector3d& d, std::span<const Eigen::Vector3d> neighbours,
                                  const AnalysisParams& params, std::uint64_t point_seed, StageTimes* times) {
  params.validate();
  method::SearchState search(params);
  PointResult r;
  method::analyse_point(search, d, neighbours, point_seed, r, times);
  method::refit_noisy_neighbourhood(d, neighbours, params, r);
  return r;
}

PointAnalysis analyze(const PointSet& points, const AnalysisParams& params, const RunControl& control,
                      AnalysisReport* report) {
  params.validate();
  const DuplicateMerge merge = merge_exact_duplicates(points.positions);
  const std::size_t m = merge.unique.size();
  const auto kq = static_cast<std::size_t>(params.max_neighbours());
  const auto k = static_cast<std::size_t>(std::max(params.k, params.shape_k));
  if (m < k + 1)
    throw InputError(std::to_string(m) + " distinct points, but k = " + std::to_string(k) + " needs at least " +
                     std::to_string(k + 1) + "; use a smaller k");
  const std::size_t kn = std::min(kq, m - 1);  // neighbours fetched per point
  check_coordinate_range(merge.unique);

  const KnnIndex index(merge.unique);
  const int threads = thread_count(control);
  std::vector<std::unique_ptr<ThreadState>> state(static_cast<std::size_t>(threads));
  for (auto& s : state) s = std::make_unique<ThreadState>(params);
  const bool timed = report && report->measure_stages;

  // Results per unique point; rings in a fixed stride of kn entries, compacted afterwards.
  PointAnalysis u;
  u.resize(m);
  std::vector<std::uint32_t> ring_flat(m * kn);
  std::vector<std::uint8_t> ring_len(m, 0);
  std::vector<float> gate_raw(params.noise_refit ? m : 0, 0.0f);
  std::vector<std::uint8_t> gap(params.gap_jet_k > 0 ? m : 0, 0);  // the ring kept a gap after the retries
  std::vector<std::uint8_t> one_slice(params.slice_search_k > 0 ? m : 0, 0);  // its k nearest in its normal's plane
  const auto gate_k = static_cast<std::size_t>(params.noise_gate_k);
  auto gate_value = [&](std::size_t i, ThreadState& ts, std::size_t found) {
    if (found < gate_k) return;
    ts.nearest.assign(1, merge.unique[i]);
    ts.nearest.insert(ts.nearest.end(), ts.positions.begin(), ts.positions.begin() + static_cast<std::ptrdiff_t>(gate_k));
    gate_raw[i] = static_cast<float>(method::noise_gate_value(ts.nearest, params));
  };
  // With feature models or the full retries of section 6.1, the gate runs first: a noisy point's
  // retries cannot resolve its noise score, so they stop at the gap retries (adaptive_retry.cpp),
  // and it is offered no edge or corner models (feature_search.cpp). Otherwise the gate reuses
  // the analysis' neighbour query.
  const bool gate_first =
      params.noise_refit && (params.features != Features::None || method::retry_mode(params) == AdaptiveK::Full);
  std::vector<std::uint8_t> gated;
  // Progress: the gate values and the gate (when first), the per-point analysis, the refit.
  const double gate_end = gate_first ? 0.07 : 0.0, analysis_end = params.noise_refit ? 0.9 : 1.0;
  if (gate_first) {
    parallel_for(m, part_of(control, 0, 0.05), [&](std::size_t i, int thread) {
      ThreadState& ts = *state[static_cast<std::size_t>(thread)];
      // At most kn, as in the analysis' own query (the buffers' size): a gate_k above it gives
      // no gate value either way.
      const std::size_t found =
          index.neighbours_of(static_cast<std::uint32_t>(i), std::min(gate_k, kn), ts.idx.data(), ts.d2.data());
      ts.positions.resize(found);
      for (std::size_t j = 0; j < found; ++j) ts.positions[j] = merge.unique[ts.idx[j]];
      gate_value(i, ts, found);
    });
    gated = method::gate_noisy_points(index, gate_raw, params, part_of(control, 0.05, gate_end));
  }

  parallel_for(m, part_of(control, gate_end, analysis_end), [&](std::size_t i, int thread) {
    ThreadState& ts = *state[static_cast<std::size_t>(thread)];
    const auto t0 = timed ? std::chrono::steady_clock::now() : std::chrono::steady_clock::time_point{};
    const std::size_t found = index.neighbours_of(static_cast<std::uint32_t>(i), kn, ts.idx.data(), ts.d2.data());
    ts.positions.resize(found);
    for (std::size_t j = 0; j < found; ++j) ts.positions[j] = merge.unique[ts.idx[j]];
    if (timed) ts.times.knn += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ts.search.noisy = !gated.empty() && gated[i] != 0;
    method::analyse_point(ts.search, merge.unique[i], ts.positions, point_seed(params.seed, merge.first_input[i]),
                          ts.result, timed ? &ts.times : nullptr);
    if (params.noise_refit && !gate_first) gate_value(i, ts, found);
    const PointResult& r = ts.result;
    // Edges and corners keep their faces' normals (docs/decisions.md, "Rings across a gap").
    if (!gap.empty())
      gap[i] = ts.search.final_gap && r.status == PointStatus::Ok &&
               (is_smooth(r.shape) || r.shape == ShapeClass::Boundary);
    if (!one_slice.empty()) one_slice[i] = method::on_one_slice(merge.unique[i], ts.positions, r.normal, params);
    u.normals[i] = r.normal;
    u.shape[i] = r.shape;
    u.feature_size[i] = r.feature_size;
    u.noise_score[i] = r.noise_score;
    u.ring_score[i] = r.ring_score;
    u.confidence[i] = r.confidence;
    u.status[i] = r.status;
    u.k_used[i] = static_cast<std::uint8_t>(r.k_used);
    const std::size_t len = std::min(r.ring.size(), kn);
    ring_len[i] = static_cast<std::uint8_t>(len);
    for (std::size_t j = 0; j < len; ++j)
      ring_flat[i * kn + j] = merge.first_input[ts.idx[static_cast<std::size_t>(r.ring[j])]];
  });

  method::NoiseRefitReport noise;
  method::LowNoiseReport low_noise;
  // The smooth shapes of refitted points, at their new normals.
  auto redecide_shapes = [&](const std::vector<std::uint32_t>& refitted, const RunControl& rc) {
    if (refitted.empty()) return;
    const auto ks = std::min(static_cast<std::size_t>(params.shape_k), kn);
    parallel_for(refitted.size(), rc, [&](std::size_t s, int thread) {
      const std::uint32_t i = refitted[s];
      if (!is_smooth(u.shape[i])) return;
      ThreadState& ts = *state[static_cast<std::size_t>(thread)];
      const std::size_t found = index.neighbours_of(i, ks, ts.idx.data(), ts.d2.data());
      ts.positions.resize(found);
      for (std::size_t j = 0; j < found; ++j) ts.positions[j] = merge.unique[ts.idx[j]];
      ts.shape_nb.assign(merge.unique[i], ts.positions, params);
      method::redecide_smooth_shape(ts.shape_nb, u.normals[i], params, u.shape[i], u.noise_score[i], u.feature_size[i]);
    });
  };
  if (params.noise_refit) {
    const double refit_start = gate_first ? analysis_end : analysis_end + 0.02;
    if (!gate_first) gated = method::gate_noisy_points(index, gate_raw, params, part_of(control, analysis_end, refit_start));
    noise = method::refit_noisy_normals(index, merge.unique, gate_raw, gated, u.normals, params,
                                        part_of(control, refit_start, 0.95));
    redecide_shapes(noise.refitted, part_of(control, 0.95, 0.96));
    // Slight noise: the points the refit left (docs/decisions.md, "Slight noise").
    low_noise = method::refit_slightly_noisy(index, merge.unique, gate_raw, gated, u.shape, u.normals, params,
                                             part_of(control, 0.96, 0.99));
    redecide_shapes(low_noise.refitted, part_of(control, 0.99, 1));
  }

  // The later stages leave the points whose normal either noise stage already replaced.
  auto mark_refitted = [&](std::vector<std::uint8_t>& flags, std::uint8_t value) {
    for (const auto* list : {&noise.refitted, &low_noise.refitted})
      for (const std::uint32_t i : *list) flags[i] = value;
  };

  // Rings across a gap: where the noise refit did not already give a jet's normal.
  std::size_t gap_jets = 0;
  if (!gap.empty()) {
    mark_refitted(gap, 0);
    for (const std::uint32_t i : method::fit_gap_jets(index, merge.unique, flagged(gap), u.normals, params,
                                                      part_of(control, 1.0, 1.0))) {
      ++gap_jets;
      if (!one_slice.empty()) one_slice[i] = 0;
    }
  }

  // Normals across contour slices: where the search could only see one slice's curve (and no
  // jet has replaced its normal since).
  std::size_t slice_normals = 0;
  if (!one_slice.empty()) {
    mark_refitted(one_slice, 0);
    slice_normals =
        method::fit_slice_normals(index, merge.unique, flagged(one_slice), u.normals, params, part_of(control, 1.0, 1.0))
            .size();
  }

  // Uncertain flat points: last, so that the planes weigh every other stage's normals; the
  // noise stages' points keep their fits. A gap jet's or slice normal may be replaced: leaving
  // them out was measured to change nothing but one cell by 0.001 degrees (docs/decisions.md,
  // "Uncertain flat points").
  std::size_t flat_planes = 0;
  if (params.flat_refit) {
    std::vector<std::uint8_t> skip(m, 0);
    mark_refitted(skip, 1);
    // The slight-noise stage's figure: where it found noise, the planes' points lie off them by it.
    const double cloud_noise = low_noise.ran ? low_noise.gate_median : 0.0;
    flat_planes = method::refit_uncertain_flat(index, merge.unique, u.shape, u.confidence, u.status, skip, u.normals,
                                               cloud_noise, params, part_of(control, 1.0, 1.0))
                      .size();
  }

  // Scatter to input order; duplicates share their representative's result.
  const std::size_t n = points.size();
  PointAnalysis out;
  out.resize(n);
  out.duplicates_merged = merge.duplicates();
  out.rings.offsets.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i)
    out.rings.offsets[i + 1] = out.rings.offsets[i] + ring_len[merge.representative[i]];
  out.rings.indices.resize(out.rings.offsets[n]);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t r = merge.representative[i];
    out.normals[i] = u.normals[r];
    out.shape[i] = u.shape[r];
    out.feature_size[i] = u.feature_size[r];
    out.noise_score[i] = u.noise_score[r];
    out.ring_score[i] = u.ring_score[r];
    out.confidence[i] = u.confidence[r];
    out.status[i] = u.status[r];
    out.k_used[i] = u.k_used[r];
    out.first_of[i] = merge.first_input[r];
    std::copy_n(ring_flat.begin() + static_cast<std::ptrdiff_t>(r * kn), ring_len[r],
                out.rings.indices.begin() + static_cast<std::ptrdiff_t>(out.rings.offsets[i]));
  }
  if (report) {
    report->times = {};
    for (const auto& s : state) report->times += s->times;
    report->gap_jets = gap_jets;
    report->slice_normals = slice_normals;
    report->flat_planes = flat_planes;
    report->noise_refitted = noise.refitted.size();
    report->noise_scale_k = noise.scale_k;
    report->noise_gate_median = noise.gate_median;
    report->noise_went_up = noise.went_up;
    report->noise_up_k = noise.up_k;
    report->low_noise_gate_median = low_noise.gate_median;
    report->low_noise_scale_ratio = low_noise.scale_ratio;
    report->low_noise_ran = low_noise.ran;
    report->low_noise_refitted = low_noise.refitted.size();
    report->status_count = {};
    for (PointStatus s : out.status) ++report->status_count[static_cast<std::size_t>(s)];
  }
  return out;
}

}  // namespace onering
