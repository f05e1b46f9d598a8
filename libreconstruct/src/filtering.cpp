// One-ring filtering (filtering.hpp): the paper's 80/20 filter over the one-rings, with the
// rings recomputed on the moved points now and then, optional motion along the normal only, fixed
// sharp features, and a compensation of the shrinking that every Laplacian filter has.

#include "onering/reconstruct/filtering.hpp"

#include "onering/analysis/analyze.hpp"
#include "onering/core/error.hpp"
#include "onering/core/knn_index.hpp"
#include "onering/core/parallel_for.hpp"

#include <chrono>
#include <cmath>
#include <string>

namespace onering {

namespace {

void validate(const FilterParams& p) {
  if (p.iterations < 0) throw ParameterError("filter iterations = " + std::to_string(p.iterations) + " must be >= 0");
  if (!(p.weight > 0 && p.weight <= 1)) throw ParameterError("filter weight must be in (0, 1]");
  if (p.reanalyse_every < 0) throw ParameterError("filter reanalyse_every must be >= 0");
  if (!(p.shrink_compensation >= 0 && p.shrink_compensation <= 1))
    throw ParameterError("filter shrink_compensation must be in [0, 1]");
}

// The mean of the positions at `members`, or the zero vector for none.
Eigen::Vector3d mean_of(std::span<const std::uint32_t> members, const std::vector<Eigen::Vector3d>& x) {
  Eigen::Vector3d m = Eigen::Vector3d::Zero();
  for (const std::uint32_t j : members) m += x[j];
  return members.empty() ? m : Eigen::Vector3d(m / static_cast<double>(members.size()));
}

}  // namespace

PointSet filter_points(const PointSet& points, PointAnalysis& analysis, const AnalysisParams& ap,
                       const FilterParams& p, const RunControl& control, FilterReport* report) {
  validate(p);
  ONERING_ASSERT(analysis.size() == points.size());
  const std::size_t n = points.size();
  PointSet out = points;
  std::vector<Eigen::Vector3d>& x = out.positions;
  std::vector<Eigen::Vector3d> target(n), step(n);
  std::vector<char> fixed(n, 0);
  FilterReport r;
  auto mark_fixed = [&] {
    r.fixed_points = 0;
    for (std::size_t i = 0; i < n; ++i) {
      fixed[i] = p.keep_features && !is_smooth(analysis.shape[i]);
      r.fixed_points += fixed[i];
    }
  };
  mark_fixed();
  const int analyses = p.reanalyse_every > 0 ? (p.iterations - 1) / p.reanalyse_every + 1 : 1;
  const double share = 1.0 / (analyses + 1.0);  // of the progress, per analysis; the steps are cheap
  RunControl inner;
  inner.threads = control.threads;
  // The steps report (and can be cancelled) too, every ~200 ms: with many iterations and few
  // re-analyses they are most of the time.
  auto last_report = std::chrono::steady_clock::now();
  for (int it = 0; it < p.iterations; ++it) {
    if (control.progress && std::chrono::steady_clock::now() - last_report > std::chrono::milliseconds(200)) {
      last_report = std::chrono::steady_clock::now();
      if (!control.progress((1 - share) * static_cast<double>(it) / static_cast<double>(p.iterations)))
        throw Cancelled();
    }
    if (it > 0 && p.reanalyse_every > 0 && it % p.reanalyse_every == 0) {
      const double at = share * static_cast<double>(it / p.reanalyse_every - 1);
      analysis = analyze(out, ap, part_of(control, at, at + share));
      mark_fixed();
      ++r.analyses;
    }
    // One step towards the one-ring mean; copies move with their first point.
    parallel_for(n, inner, [&](std::size_t i, int) {
      step[i] = Eigen::Vector3d::Zero();
      if (fixed[i] || !analysis.is_distinct(i)) return;
      const auto ring = analysis.rings.ring(i);
      if (ring.empty()) return;
      Eigen::Vector3d d = p.weight * (mean_of(ring, x) - x[i]);
      if (p.motion == FilterMotion::AlongNormal) d = d.dot(analysis.normals[i]) * analysis.normals[i];
      step[i] = d;
    });
    // The part of the step that a point's one-ring shares (curvature, not noise) is taken back.
    parallel_for(n, inner, [&](std::size_t i, int) {
      target[i] = x[i] + step[i];
      if (p.shrink_compensation > 0 && step[i].squaredNorm() > 0)
        target[i] -= p.shrink_compensation * mean_of(analysis.rings.ring(i), step);
    });
    double moved = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (analysis.is_distinct(i) && !fixed[i]) {
        moved += (target[i] - x[i]).norm();
        x[i] = target[i];
      }
    for (std::size_t i = 0; i < n; ++i)
      if (!analysis.is_distinct(i)) x[i] = x[analysis.first_of[i]];
    r.mean_motion.push_back(n ? moved / static_cast<double>(n) : 0.0);
  }
  // The analysis of the final state.
  analysis = analyze(out, ap, part_of(control, 1 - share, 1));
  ++r.analyses;
  if (report) *report = r;
  return out;
}

PointSet knn_laplacian(const PointSet& points, std::size_t k, int iterations, double weight, int requery_every,
                       const RunControl& control) {
  PointSet out = points;
  const std::size_t n = points.size();
  if (n < 2) return out;
  k = std::min(k, n - 1);
  std::vector<Eigen::Vector3d> next(n);
  KnnTable knn;
  for (int it = 0; it < iterations; ++it) {
    if (it == 0 || (requery_every > 0 && it % requery_every == 0)) {
      const KnnIndex index(out.positions);
      RunControl quiet;
      quiet.threads = control.threads;
      knn = compute_knn(index, k, quiet);
    }
    RunControl inner;
    inner.threads = control.threads;
    parallel_for(n, inner, [&](std::size_t i, int) {
      Eigen::Vector3d m = Eigen::Vector3d::Zero();
      for (const std::uint32_t j : knn.row(i)) m += out.positions[j];
      next[i] = (1 - weight) * out.positions[i] + weight * m / static_cast<double>(k);
    });
    out.positions.swap(next);
  }
  return out;
}

}  // namespace onering
