#pragma once
/// \file evaluation/synthetic_sweep.hpp
/// The known-surface evaluation of paper section 7.1 (figures 6 and 7) and the per-stage timings
/// of section 7.4 (table 2): every shape x sampling pattern x {interior, boundary} x tangential
/// noise x normal noise, and for each sample the |dot| of the found and the true normal at d for
/// our method and the three fitting baselines, our shape class against the truth, our one-ring's
/// size and the time of each method and stage.
///
/// Protocol:
///  - each sample is synthetic::make_patch with the sweep's curvature, neighbourhood and contour
///    size; its seed (pattern and noise streams, and our importance sampling) is derived from the
///    sweep's seed and the sample's coordinates (shape, pattern, position, noise levels, repeat),
///    so every sample is an independent draw and the sweep is identical for any thread count;
///  - ours: analyze_neighbourhood(d, Q, SweepParams::analysis);
///  - SVD, quadratic, cubic: fit_normal(method, d, Q), with no re-weighting: the paper's "one round
///    of normal-based weighting" (table 1) re-weights neighbour j by the previous round's normal
///    *at j*, and a synthetic sample only has d's neighbourhood, not the neighbours' own;
///  - the truth of a boundary sample is still its shape (synthetic::expected_class); a Boundary
///    label (section 6) is counted in its own column of the confusion matrix.

#include "onering/analysis/analyze.hpp"
#include "onering/analysis/params.hpp"
#include "onering/analysis/point_analysis.hpp"
#include "onering/core/run_control.hpp"
#include "onering/evaluation/synthetic.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <limits>
#include <string_view>
#include <vector>

namespace onering::evaluation {

/// The estimators compared in figures 6 and 7, in the figures' column order.
enum class Method : std::uint8_t { Svd = 0, Quadratic = 1, Cubic = 2, Ours = 3 };
inline constexpr int kMethodCount = 4;
inline constexpr Method kMethods[] = {Method::Svd, Method::Quadratic, Method::Cubic, Method::Ours};
/// "svd", "quadratic", "cubic", "ours".
std::string_view method_name(Method m);

/// Which noise a curve of figures 6 and 7 varies (the other one is averaged over).
enum class NoiseKind : std::uint8_t { Tangential = 0, Normal = 1 };
/// "tangential", "normal".
std::string_view noise_name(NoiseKind k);

/// `steps` + 1 levels 0, 1/steps, ..., 1 (each exactly i / steps). \pre steps >= 1.
std::vector<double> noise_levels(int steps);

/// The seed of one synthetic sample, from the sweep's `seed` and the sample's coordinates (not its
/// position in a sweep), so a sample is the same draw in every sweep that contains it. Used for
/// PatchParams::seed and as the point seed of our importance sampling.
std::uint64_t sample_seed(std::uint64_t seed, synthetic::Shape shape, synthetic::Pattern pattern, bool boundary,
                          double tangential, double normal, int repeat);

/// Our method's parameters for the sweep: AnalysisParams{} with k = shape_k = 24 (the paper's
/// 5 x 5 grid) and every feature model of section 6 on (Features::All).
AnalysisParams sweep_analysis_params();

struct SweepParams {
  std::vector<synthetic::Shape> shapes{std::begin(synthetic::kShapes), std::end(synthetic::kShapes)};
  std::vector<synthetic::Pattern> patterns{std::begin(synthetic::kPatterns), std::end(synthetic::kPatterns)};
  bool interior = true;  ///< d in the middle of the sample (figure 6)
  bool boundary = true;  ///< d on its side (figure 7)
  /// Tangential and normal noise levels, each in [0, 1] (synthetic::PatchParams); every pair is
  /// sampled. The paper: 0 to 1 in steps of 0.1.
  std::vector<double> tangential_levels = noise_levels(10);
  std::vector<double> normal_levels = noise_levels(10);
  int repeats = 1;           ///< independent samples per (shape, pattern, position, noise pair), >= 1
  std::uint64_t seed = 1;    ///< the sweep's seed; each sample's is derived from it
  double curvature = 1.0;    ///< synthetic::PatchParams::curvature
  int neighbours = 24;       ///< |Q| (the paper: 24, a 5 x 5 grid)
  int contour_samples = 10;  ///< the contour pattern: contour_count lines of contour_samples
  int contour_count = 3;
  AnalysisParams analysis = sweep_analysis_params();  ///< ours
  bool measure_stages = true;                         ///< fill SweepSample::stages (costs a few percent of our time)

  /// \throws ParameterError naming the first field outside its range.
  void validate() const;
  /// Number of samples the sweep makes.
  [[nodiscard]] std::size_t sample_count() const;
};

/// One sample of the sweep.
struct SweepSample {
  synthetic::Shape shape = synthetic::Shape::Flat;
  synthetic::Pattern pattern = synthetic::Pattern::Grid;
  bool boundary = false;
  double tangential = 0, normal = 0;  ///< noise levels
  int repeat = 0;
  std::uint64_t seed = 0;                      ///< the sample's PatchParams::seed and our point seed
  std::size_t points = 0;                      ///< size of the whole sample (d included)
  std::array<double, kMethodCount> dot{};      ///< |<found, true>| per Method
  std::array<double, kMethodCount> seconds{};  ///< wall time of each method's call
  ShapeClass truth = ShapeClass::Flat;         ///< synthetic::expected_class(shape), for boundary samples too
  ShapeClass found = ShapeClass::Flat;         ///< our class
  PointStatus status = PointStatus::Ok;
  int ring_size = 0;      ///< our one-ring's size
  double confidence = 0;  ///< ours
  /// Noise-free grid and hexagonal interior samples only (claim (c)), NaN elsewhere: e_p of our
  /// ring and of the lattice's own ring (d's 8 or 6 nearest), ordered about our normal and scored
  /// as the method scores the chosen candidate: unfolded when ours is an edge or corner
  /// (docs/decisions.md, "One-ring score at features"), projected otherwise. The lattice ring's
  /// is NaN also when it is not valid under our normal.
  double ring_score = std::numeric_limits<double>::quiet_NaN();
  double lattice_ring_score = std::numeric_limits<double>::quiet_NaN();
  StageTimes stages;  ///< our stage times (SweepParams::measure_stages), seconds
};

struct SweepResult {
  SweepParams params;
  std::vector<SweepSample> samples;  ///< in a fixed order: shape, pattern, position, tangential, normal, repeat
  double seconds = 0;                ///< wall time of the sweep
  int threads = 1;
};

/// Runs the sweep, parallel over samples (RunControl::threads; progress and cancellation through
/// RunControl::progress). Every field but the times is identical for any thread count.
/// \throws ParameterError for invalid params, Cancelled when the progress callback asks to stop.
SweepResult run_synthetic_sweep(const SweepParams& params, const RunControl& control = {});

/// Mean and (population) standard deviation of a set of values.
struct MeanSd {
  double mean = 0, sd = 0;
  std::size_t count = 0;
};
MeanSd mean_sd(const std::vector<double>& values);

/// One point of a curve of figures 6 and 7: the |dot| of `method` on `shape` (interior or
/// boundary) at `level` of noise `kind`, averaged over the patterns, the other noise's levels and
/// the repeats.
struct CurvePoint {
  Method method = Method::Ours;
  synthetic::Shape shape = synthetic::Shape::Flat;
  bool boundary = false;
  NoiseKind kind = NoiseKind::Tangential;
  double level = 0;
  MeanSd dot;
};

/// Every curve point of the sweep, ordered by position, method, kind, shape, level.
std::vector<CurvePoint> figure_curves(const SweepResult& sweep);

/// Which samples a statistic covers; an empty list means "all".
struct SampleFilter {
  std::vector<synthetic::Shape> shapes;
  std::vector<synthetic::Pattern> patterns;
  int boundary = -1;              ///< -1 either, 0 interior, 1 boundary
  double max_tangential = 1e300;  ///< samples with tangential noise <= this
  double max_normal = 1e300;      ///< ... and normal noise <= this
  [[nodiscard]] bool accepts(const SweepSample& s) const;
};

/// |dot| of `method` over the samples `filter` accepts.
MeanSd dot_statistics(const SweepResult& sweep, Method method, const SampleFilter& filter = {});

/// Our shape labels against the truth: counts[truth shape][found class], rows in the order of
/// synthetic::kShapes, columns in the order of ShapeClass (Boundary last).
struct ConfusionMatrix {
  std::array<std::array<std::size_t, kShapeClassCount>, std::size(synthetic::kShapes)> counts{};
  [[nodiscard]] std::size_t total() const;
  [[nodiscard]] std::size_t correct() const;  ///< found == truth (Boundary is never correct)
  [[nodiscard]] std::size_t row_total(synthetic::Shape truth) const;
  [[nodiscard]] std::size_t of(synthetic::Shape truth, ShapeClass found) const;
};

/// The confusion matrix of the samples `filter` accepts.
ConfusionMatrix confusion_matrix(const SweepResult& sweep, const SampleFilter& filter = {});

/// Mean and standard deviation of each stage time (table 2), in seconds per point, over the
/// samples `filter` accepts; `total` is StageTimes::total().
struct StageStatistics {
  MeanSd model, logic, one_ring, validation, normal, total;
  std::array<MeanSd, kMethodCount> method;  ///< wall time of each method's call
};
StageStatistics stage_statistics(const SweepResult& sweep, const SampleFilter& filter = {});

}  // namespace onering::evaluation
