// The known-surface sweep of section 7.1 (figures 6 and 7) and the stage timings of table 2.
#include "onering/evaluation/synthetic_sweep.hpp"

#include "onering/analysis/one_ring.hpp"
#include "onering/analysis/ring_score.hpp"
#include "onering/core/error.hpp"
#include "onering/evaluation/baselines.hpp"

#include "onering/core/parallel_for.hpp"
#include "onering/core/rng.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <string>

namespace onering::evaluation {

namespace {
using Clock = std::chrono::steady_clock;
using synthetic::Pattern;
using synthetic::Shape;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

void check(bool ok, const std::string& what) {
  if (!ok) throw ParameterError("synthetic sweep: " + what);
}

// e_p of `ring` (indices into Q) ordered about `normal`, scored as the method scores the chosen
// candidate of class `found`: a feature's ring unfolded onto its faces, a smooth one projected.
// NaN when the ring is not valid under the normal.
double ring_score_as_chosen(const Neighbourhood& q, RingMembers ring, const Eigen::Vector3d& normal, ShapeClass found,
                            const AnalysisParams& params) {
  TangentProjection proj;
  proj.project(q, normal);
  order_by_angle(proj, ring);
  std::vector<int> scratch;
  if (ring.size() < 3 || !ring_is_valid_under(q, proj, ring, scratch)) return std::numeric_limits<double>::quiet_NaN();
  if (found != ShapeClass::Edge && found != ShapeClass::Corner) return ring_score(proj, ring, params).total;
  TangentProjection unfolded;
  unfold_ring(q, ring, unfolded);
  return ring_score(unfolded, ring, params).total;
}

// Claim (c)'s figures: on a noise-free interior lattice sample, e_p of the returned ring and of
// the lattice's own (the 8 or 6 nearest), both under the returned normal. Q is rebuilt here, as
// the analysis does not hand its own out; only the 36 such samples of a full run pay for it.
void score_lattice_rings(const synthetic::Patch& patch, const PointResult& r, const AnalysisParams& params,
                         SweepSample& x) {
  const bool lattice = x.pattern == Pattern::Grid || x.pattern == Pattern::Hexagonal;
  if (!lattice || x.boundary || x.tangential != 0 || x.normal != 0 || r.ring.size() < 3) return;
  const std::size_t want = x.pattern == Pattern::Grid ? 8 : 6;
  Neighbourhood q;
  q.assign(patch.d,
           std::span(patch.neighbours)
               .first(std::min<std::size_t>(patch.neighbours.size(), static_cast<std::size_t>(params.k))),
           params);
  RingMembers nearest;
  for (std::size_t j = 0; j < want && j < q.size(); ++j) nearest.push_back(static_cast<int>(j));
  x.ring_score = ring_score_as_chosen(q, RingMembers(r.ring.begin(), r.ring.end()), r.normal, r.shape, params);
  x.lattice_ring_score = ring_score_as_chosen(q, nearest, r.normal, r.shape, params);
}

template <class T>
bool contains_or_empty(const std::vector<T>& list, T x) {
  return list.empty() || std::find(list.begin(), list.end(), x) != list.end();
}
}  // namespace

std::uint64_t sample_seed(std::uint64_t seed, Shape s, Pattern p, bool boundary, double t, double n, int repeat) {
  std::uint64_t h = splitmix64(seed);
  for (const std::uint64_t v : {static_cast<std::uint64_t>(s), static_cast<std::uint64_t>(p),
                                static_cast<std::uint64_t>(boundary), static_cast<std::uint64_t>(std::llround(t * 1e6)),
                                static_cast<std::uint64_t>(std::llround(n * 1e6)), static_cast<std::uint64_t>(repeat)})
    h = splitmix64(h ^ splitmix64(v + 0x51ed2701ULL));
  return h;
}

std::string_view method_name(Method m) {
  switch (m) {
    case Method::Svd:
      return "svd";
    case Method::Quadratic:
      return "quadratic";
    case Method::Cubic:
      return "cubic";
    case Method::Ours:
      return "ours";
  }
  return "?";
}

std::string_view noise_name(NoiseKind k) { return k == NoiseKind::Tangential ? "tangential" : "normal"; }

std::vector<double> noise_levels(int steps) {
  check(steps >= 1, "noise steps must be >= 1");
  std::vector<double> out;
  for (int i = 0; i <= steps; ++i) out.push_back(static_cast<double>(i) / steps);
  return out;
}

AnalysisParams sweep_analysis_params() {
  AnalysisParams p;
  p.k = p.shape_k = 24;
  p.features = Features::All;
  return p;
}

void SweepParams::validate() const {
  check(!shapes.empty() && !patterns.empty(), "needs at least one shape and one pattern");
  check(interior || boundary, "needs the interior or the boundary position (or both)");
  check(!tangential_levels.empty() && !normal_levels.empty(), "needs at least one level of each noise");
  for (const auto* levels : {&tangential_levels, &normal_levels})
    for (const double l : *levels) check(std::isfinite(l) && l >= 0, "noise levels must be finite and >= 0");
  check(repeats >= 1, "repeats must be >= 1");
  check(neighbours >= 3, "neighbours must be >= 3");
  check(contour_samples >= 1 && contour_count >= 1, "contour_samples and contour_count must be >= 1");
  analysis.validate();
}

std::size_t SweepParams::sample_count() const {
  return shapes.size() * patterns.size() * (static_cast<std::size_t>(interior) + static_cast<std::size_t>(boundary)) *
         tangential_levels.size() * normal_levels.size() * static_cast<std::size_t>(std::max(repeats, 0));
}

SweepResult run_synthetic_sweep(const SweepParams& params, const RunControl& control) {
  params.validate();
  const auto t0 = Clock::now();
  SweepResult out;
  out.params = params;
  out.threads = thread_count(control);

  // The samples' coordinates, in the documented order.
  for (const Shape s : params.shapes)
    for (const Pattern p : params.patterns)
      for (const bool b : {false, true}) {
        if ((b && !params.boundary) || (!b && !params.interior)) continue;
        for (const double t : params.tangential_levels)
          for (const double n : params.normal_levels)
            for (int r = 0; r < params.repeats; ++r) {
              SweepSample x;
              x.shape = s;
              x.pattern = p;
              x.boundary = b;
              x.tangential = t;
              x.normal = n;
              x.repeat = r;
              x.seed = sample_seed(params.seed, s, p, b, t, n, r);
              x.truth = synthetic::expected_class(s);
              out.samples.push_back(x);
            }
      }

  parallel_for(
      out.samples.size(), control,
      [&](std::size_t i, int) {
        SweepSample& x = out.samples[i];
        synthetic::PatchParams pp = synthetic::sample_params(x.shape, x.pattern, params.curvature, x.tangential,
                                                             x.normal, params.neighbours, x.seed, x.boundary);
        pp.contour_samples = params.contour_samples;
        pp.contour_count = params.contour_count;
        const synthetic::Patch patch = synthetic::make_patch(pp);
        x.points = patch.points.size();

        const auto c0 = Clock::now();
        const PointResult r = analyze_neighbourhood(patch.d, patch.neighbours, params.analysis, x.seed,
                                                    params.measure_stages ? &x.stages : nullptr);
        x.seconds[static_cast<std::size_t>(Method::Ours)] = seconds_since(c0);
        x.dot[static_cast<std::size_t>(Method::Ours)] = std::abs(r.normal.dot(patch.normal));
        x.found = r.shape;
        x.status = r.status;
        x.ring_size = static_cast<int>(r.ring.size());
        x.confidence = r.confidence;
        score_lattice_rings(patch, r, params.analysis, x);
        for (const auto& [m, b] :
             {std::pair{Method::Svd, BaselineMethod::Svd}, std::pair{Method::Quadratic, BaselineMethod::Quadratic},
              std::pair{Method::Cubic, BaselineMethod::Cubic}}) {
          const auto c1 = Clock::now();
          const Eigen::Vector3d nb = fit_normal(b, patch.d, patch.neighbours);
          x.seconds[static_cast<std::size_t>(m)] = seconds_since(c1);
          x.dot[static_cast<std::size_t>(m)] = std::abs(nb.dot(patch.normal));
        }
      },
      8);
  out.seconds = seconds_since(t0);
  return out;
}

MeanSd mean_sd(const std::vector<double>& values) {
  MeanSd r;
  r.count = values.size();
  if (values.empty()) return r;
  double sum = 0;
  for (const double v : values) sum += v;
  r.mean = sum / static_cast<double>(values.size());
  double ss = 0;
  for (const double v : values) ss += (v - r.mean) * (v - r.mean);
  r.sd = std::sqrt(ss / static_cast<double>(values.size()));
  return r;
}

std::vector<CurvePoint> figure_curves(const SweepResult& sweep) {
  const SweepParams& p = sweep.params;
  std::vector<CurvePoint> out;
  std::vector<double> values;
  for (const bool b : {false, true}) {
    if ((b && !p.boundary) || (!b && !p.interior)) continue;
    for (const Method m : kMethods)
      for (const NoiseKind kind : {NoiseKind::Tangential, NoiseKind::Normal})
        for (const Shape s : p.shapes) {
          const std::vector<double>& levels = kind == NoiseKind::Tangential ? p.tangential_levels : p.normal_levels;
          for (const double level : levels) {
            values.clear();
            for (const SweepSample& x : sweep.samples)
              if (x.boundary == b && x.shape == s && (kind == NoiseKind::Tangential ? x.tangential : x.normal) == level)
                values.push_back(x.dot[static_cast<std::size_t>(m)]);
            out.push_back({m, s, b, kind, level, mean_sd(values)});
          }
        }
  }
  return out;
}

bool SampleFilter::accepts(const SweepSample& s) const {
  return contains_or_empty(shapes, s.shape) && contains_or_empty(patterns, s.pattern) &&
         (boundary < 0 || (boundary == 1) == s.boundary) && s.tangential <= max_tangential && s.normal <= max_normal;
}

MeanSd dot_statistics(const SweepResult& sweep, Method method, const SampleFilter& filter) {
  std::vector<double> values;
  for (const SweepSample& x : sweep.samples)
    if (filter.accepts(x)) values.push_back(x.dot[static_cast<std::size_t>(method)]);
  return mean_sd(values);
}

std::size_t ConfusionMatrix::total() const {
  std::size_t t = 0;
  for (const auto& row : counts)
    for (const std::size_t c : row) t += c;
  return t;
}

std::size_t ConfusionMatrix::correct() const {
  std::size_t t = 0;
  for (const Shape s : synthetic::kShapes) t += of(s, synthetic::expected_class(s));
  return t;
}

std::size_t ConfusionMatrix::row_total(Shape truth) const {
  std::size_t t = 0;
  for (const std::size_t c : counts[static_cast<std::size_t>(truth)]) t += c;
  return t;
}

std::size_t ConfusionMatrix::of(Shape truth, ShapeClass found) const {
  return counts[static_cast<std::size_t>(truth)][static_cast<std::size_t>(found)];
}

ConfusionMatrix confusion_matrix(const SweepResult& sweep, const SampleFilter& filter) {
  ConfusionMatrix m;
  for (const SweepSample& x : sweep.samples)
    if (filter.accepts(x)) ++m.counts[static_cast<std::size_t>(x.shape)][static_cast<std::size_t>(x.found)];
  return m;
}

StageStatistics stage_statistics(const SweepResult& sweep, const SampleFilter& filter) {
  StageStatistics st;
  std::vector<double> v[6];
  std::array<std::vector<double>, kMethodCount> mv;
  for (const SweepSample& x : sweep.samples) {
    if (!filter.accepts(x)) continue;
    v[0].push_back(x.stages.model);
    v[1].push_back(x.stages.logic);
    v[2].push_back(x.stages.one_ring);
    v[3].push_back(x.stages.validation);
    v[4].push_back(x.stages.normal);
    v[5].push_back(x.stages.total());
    for (std::size_t m = 0; m < mv.size(); ++m) mv[m].push_back(x.seconds[m]);
  }
  st.model = mean_sd(v[0]);
  st.logic = mean_sd(v[1]);
  st.one_ring = mean_sd(v[2]);
  st.validation = mean_sd(v[3]);
  st.normal = mean_sd(v[4]);
  st.total = mean_sd(v[5]);
  for (std::size_t m = 0; m < mv.size(); ++m) st.method[m] = mean_sd(mv[m]);
  return st;
}

}  // namespace onering::evaluation
