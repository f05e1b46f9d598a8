#pragma once
/// \file analysis_report.hpp
/// What analyze() can report besides its results: time per stage (the paper's table 2) and the
/// count of points per PointStatus.

#include <array>
#include <cstddef>

namespace onering {

/// Time spent per stage, summed over threads, in seconds (the paper's table 2 columns).
struct StageTimes {
  double model = 0;       ///< fitting shape models
  double logic = 0;       ///< everything else: search control, removal choices, bookkeeping
  double one_ring = 0;    ///< projecting Q and building one-rings
  double validation = 0;  ///< validating (P, n) pairs
  double normal = 0;      ///< normals from one-rings
  double knn = 0;         ///< neighbour search (not in the paper's table)
  [[nodiscard]] double total() const { return model + logic + one_ring + validation + normal; }
  StageTimes& operator+=(const StageTimes& o);
};

/// Extra, optional outputs of analyze().
struct AnalysisReport {
  StageTimes times;                           ///< filled only when `measure_stages` was set
  bool measure_stages = false;                ///< set before the call to time the stages (costs a few %)
  std::array<std::size_t, 3> status_count{};  ///< points per PointStatus
  /// The noise refit (params noise_*): distinct points whose normal is a jet's over
  /// noise_scale_k neighbours (0 and 0 on clean data), and the median gate value over them.
  std::size_t noise_refitted = 0;
  int noise_scale_k = 0;
  double noise_gate_median = 0;
  std::size_t noise_went_up = 0;  ///< of those, points whose region took the larger size noise_up_k
  int noise_up_k = 0;
  /// The slight-noise stage (params low_noise_*; docs/decisions.md, "Slight noise"): the cloud's
  /// median gate value and its residual ratio of the two jet sizes (0 where not measured),
  /// whether the cloud passed both tests, and the distinct points whose normal it replaced.
  double low_noise_gate_median = 0;
  double low_noise_scale_ratio = 0;
  bool low_noise_ran = false;
  std::size_t low_noise_refitted = 0;
  /// Distinct points whose one-ring kept a gap after the retries and whose normal is a jet's over
  /// gap_jet_k neighbours (params gap_jet_*).
  std::size_t gap_jets = 0;
  /// Distinct points on one contour slice's curve that took the normal across the slices
  /// (docs/decisions.md, "Normals across slices").
  std::size_t slice_normals = 0;
  /// Distinct points labelled flat with a low confidence that took an agreement-weighted plane
  /// (params flat_refit_*; docs/decisions.md, "Uncertain flat points").
  std::size_t flat_planes = 0;
};

}  // namespace onering
