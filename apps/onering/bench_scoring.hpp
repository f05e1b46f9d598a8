#pragma once
// What the benches share: running the table-1 estimators on a point set (one kNN for the
// baselines), the normal metrics as CSV columns, and how much of a truth mesh lies inside its solid.

#include "commands.hpp"

#include "onering/evaluation/estimators.hpp"
#include "onering/evaluation/normal_metrics.hpp"
#include "onering/evaluation/outer_boundary.hpp"

#include <string>
#include <vector>

namespace onering::cli {

/// One estimator's run on a case.
struct Scored {
  const evaluation::Estimator* estimator = nullptr;
  evaluation::EstimatorResult result;
  evaluation::NormalMetrics overall;
};

/// Runs every estimator on `points` (progress on stderr, one line per estimator).
std::vector<Scored> run_all(const std::vector<evaluation::Estimator>& estimators, const PointSet& points,
                            const std::string& label, const CommonOptions& common);

/// The run of the estimator named `name`, or null.
const Scored* find(const std::vector<Scored>& runs, const std::string& name);

/// The metrics as CSV fields, in the order of kMetricsHeader.
std::string metrics_csv(const evaluation::NormalMetrics& m);
inline constexpr const char* kMetricsHeader =
    "n_scored,mean_absdot,sd_absdot,pct_lt_0.95,pct_lt_0.97,pct_lt_0.99,rms_deg,mean_deg,pgp5,pgp10,n_bad";

/// The threads a command runs with (its --threads, else all cores).
int threads_of(const CommonOptions& c);

/// "no face inside its solid", or how many faces outer_boundary dropped and their share of the area.
std::string interior_faces_text(const evaluation::OuterBoundary& outer);

/// Classes with fewer scored points than this are not compared by a claim.
inline constexpr std::size_t kMinClassPoints = 50;

}  // namespace onering::cli
