#include "bench_scoring.hpp"

#include "bench_report.hpp"
#include "progress.hpp"

#include "onering/core/error.hpp"
#include "onering/core/knn_index.hpp"

#include <omp.h>

namespace onering::cli {

using evaluation::Estimator;

std::vector<Scored> run_all(const std::vector<Estimator>& estimators, const PointSet& points, const std::string& label,
                            const CommonOptions& common) {
  const int threads = threads_of(common);
  KnnTable knn;
  if (const std::size_t k = evaluation::baselines_k(estimators); k > 0) {
    if (points.size() <= k)
      throw InputError(label + ": " + std::to_string(points.size()) +
                       " points, the baselines need more than k = " + std::to_string(k));
    Progress progress(label + ": kNN", common.quiet);
    const KnnIndex index(points.positions);
    knn = compute_knn(index, k, progress.control(threads));
  }
  std::vector<Scored> out;
  for (const Estimator& e : estimators) {
    Progress progress(label + ": " + e.label, common.quiet);
    Scored s;
    s.estimator = &e;
    s.result = evaluation::run_estimator(e, points, knn, progress.control(threads));
    out.push_back(std::move(s));
  }
  return out;
}

const Scored* find(const std::vector<Scored>& runs, const std::string& name) {
  for (const Scored& s : runs)
    if (s.estimator->name == name) return &s;
  return nullptr;
}

std::string metrics_csv(const evaluation::NormalMetrics& m) {
  return fmt("%zu,%.6f,%.6f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%zu", m.n, m.mean_absdot, m.sd_absdot, m.pct_below_095,
             m.pct_below_097, m.pct_below_099, m.rms_deg, m.mean_deg, m.pgp5, m.pgp10, m.n_bad);
}

std::string interior_faces_text(const evaluation::OuterBoundary& outer) {
  if (outer.interior_faces == 0) return "no face inside its solid";
  return fmt("%zu faces inside its solid not sampled (%.2f%% of its area; %zu faces cross another)",
             outer.interior_faces, 100 * outer.interior_area_share, outer.intersecting_faces);
}

int threads_of(const CommonOptions& c) { return c.threads > 0 ? c.threads : omp_get_max_threads(); }

}  // namespace onering::cli
