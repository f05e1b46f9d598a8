// The estimators of the real-data evaluation (section 7.2); see the header.

#include "onering/evaluation/estimators.hpp"

#include "onering/analysis/analyze.hpp"
#include "onering/core/error.hpp"

#include <algorithm>
#include <chrono>

namespace onering::evaluation {

std::vector<Estimator> table1_estimators(const AnalysisParams& ours, bool with_features) {
  std::vector<Estimator> out;
  Estimator o;
  o.name = "ours";
  o.label = "ours";
  o.kind = Estimator::Kind::Ours;
  o.params = ours;
  out.push_back(o);
  if (with_features && ours.features != Features::All) {
    Estimator f = o;
    f.name = "ours_features";
    f.label = "ours+feat";
    f.params.features = Features::All;
    out.push_back(f);
  }
  auto baseline = [&](BaselineMethod m, int rounds, const char* name, const char* label) {
    Estimator b;
    b.name = name;
    b.label = label;
    b.kind = Estimator::Kind::Baseline;
    b.baseline.method = m;
    b.baseline.k = static_cast<std::size_t>(ours.k);
    b.baseline.reweight_rounds = rounds;
    out.push_back(b);
  };
  baseline(BaselineMethod::Svd, 1, "svd_rw1", "SVD+1");
  baseline(BaselineMethod::Quadratic, 1, "quadratic_rw1", "quad+1");
  baseline(BaselineMethod::Cubic, 0, "cubic", "cubic");
  baseline(BaselineMethod::Cubic, 1, "cubic_rw1", "cubic+1");
  return out;
}

std::size_t baselines_k(const std::vector<Estimator>& methods) {
  std::size_t k = 0;
  for (const Estimator& m : methods)
    if (m.kind == Estimator::Kind::Baseline) k = std::max(k, m.baseline.k);
  return k;
}

EstimatorResult run_estimator(const Estimator& method, const PointSet& points, const KnnTable& knn,
                              const RunControl& control) {
  EstimatorResult r;
  const auto t0 = std::chrono::steady_clock::now();
  if (method.kind == Estimator::Kind::Ours) {
    PointAnalysis a = analyze(points, method.params, control);
    r.normals = std::move(a.normals);
    r.shape = std::move(a.shape);
    r.noise_score = std::move(a.noise_score);
  } else {
    ONERING_ASSERT(knn.k >= method.baseline.k && knn.size() == points.size());
    r.normals = baseline_normals(points.positions, knn, method.baseline, control);
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace onering::evaluation
