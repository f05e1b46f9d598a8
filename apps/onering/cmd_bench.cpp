// onering bench [knn|baselines|analyze|all]: points per second on a sampled surface, with the
// machine, per-stage times of the analysis (the paper's table 2) and ratios to the SVD baseline
// measured in the same run. A benchmark, not a test: nothing here asserts a time.

#include "bench_report.hpp"
#include "cmd_common.hpp"
#include "commands.hpp"

#include "onering/analysis/analyze.hpp"
#include "onering/core/knn_index.hpp"
#include "onering/evaluation/baselines.hpp"

#include <malloc.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <numbers>
#include <random>
#include <string>

namespace onering::cli {

namespace {

// A torus (R = 1, r = 0.4) sampled uniformly by area: flat-ish, bowl, ridge-like and saddle regions.
PointSet sample_torus(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const double two_pi = 2 * std::numbers::pi, big = 1.0, small = 0.4;
  auto uniform = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  PointSet p;
  p.positions.reserve(n);
  while (p.positions.size() < n) {
    const double u = two_pi * uniform(), v = two_pi * uniform();
    if (uniform() * (big + small) > big + small * std::cos(v)) continue;  // area element
    p.positions.emplace_back((big + small * std::cos(v)) * std::cos(u), (big + small * std::cos(v)) * std::sin(u),
                             small * std::sin(v));
  }
  return p;
}

// The unit cube's surface sampled uniformly: flat faces, 12 sharp edges, 8 corners.
PointSet sample_cube(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto uniform = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  PointSet p;
  p.positions.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto face = static_cast<int>(rng() % 6);
    Eigen::Vector3d q;
    q[face / 2] = face % 2;
    q[(face / 2 + 1) % 3] = uniform();
    q[(face / 2 + 2) % 3] = uniform();
    p.positions.push_back(q);
  }
  return p;
}

// Peak resident memory since the last reset, in bytes (Linux: VmHWM, reset through clear_refs).
void reset_peak_memory() {
  ::malloc_trim(0);  // hand memory freed by earlier measurements back, so it does not hide the peak
  std::ofstream f("/proc/self/clear_refs");
  f << "5";
}
std::size_t status_kib(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind(key, 0) == 0) return std::stoul(line.substr(std::strlen(key)));
  return 0;
}

template <class F>
double best_time(int repeats, F&& f) {
  double best = std::numeric_limits<double>::infinity();
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

void row(const char* what, std::size_t n, double secs, double svd_secs) {
  std::printf("  %-28s %9.3f s  %12s points/s", what, secs, rate_text(static_cast<double>(n) / secs).c_str());
  if (svd_secs > 0) std::printf("  %6.2fx SVD", secs / svd_secs);
  std::printf("\n");
}

}  // namespace

int run_bench(const BenchOptions& o) {
  const int threads = o.common.threads > 0 ? o.common.threads : omp_get_max_threads();
  RunControl rc;
  rc.threads = threads;
  std::printf("onering bench: %s, %d thread(s) of %d cores, %s build\n", cpu_model().c_str(), threads,
              omp_get_num_procs(), build_kind());
  const bool cube = o.surface == "cube";
  std::printf("surface: %s; k = %d; features %s; times are the best of %d run(s)\n\n",
              cube ? "unit cube, uniform on its faces" : "torus R = 1, r = 0.4, uniform by area", o.params.k,
              features_name(o.params.features).c_str(), o.repeats);
  const bool all = o.what == "all";
  for (const std::size_t n : o.sizes) {
    const PointSet pts = cube ? sample_cube(n, 7) : sample_torus(n, 7);
    std::printf("%zu points\n", n);
    const auto k = static_cast<std::size_t>(o.params.k);
    // The SVD baseline with its own kNN: the reference every ratio is quoted against.
    BaselineParams svd;
    svd.k = k;
    // only the baselines and the analysis quote ratios to it: `bench knn` does not pay for it
    const bool ratios = all || o.what == "baselines" || o.what == "analyze";
    const double svd_secs = !ratios ? 0.0 : best_time(o.repeats, [&] {
      const KnnIndex index(pts.positions);
      const KnnTable knn = compute_knn(index, k, rc);
      (void)baseline_normals(pts.positions, knn, svd, rc);
    });
    if (all || o.what == "knn") {
      const double build = best_time(o.repeats, [&] { const KnnIndex index(pts.positions); });
      const KnnIndex index(pts.positions);
      const double query = best_time(o.repeats, [&] { (void)compute_knn(index, k, rc); });
      row("kd-tree build", n, build, 0);
      row("kNN queries", n, query, 0);
    }
    if (all || o.what == "baselines") {
      const KnnIndex index(pts.positions);
      const KnnTable knn = compute_knn(index, k, rc);
      for (BaselineMethod m : {BaselineMethod::Svd, BaselineMethod::Quadratic, BaselineMethod::Cubic})
        for (int rounds : {0, 1}) {
          BaselineParams bp;
          bp.method = m;
          bp.k = k;
          bp.reweight_rounds = rounds;
          const double t = best_time(o.repeats, [&] { (void)baseline_normals(pts.positions, knn, bp, rc); });
          const std::string label = std::string(method_name(m)) + (rounds ? " + 1 reweight" : "") + " (fit only)";
          row(label.c_str(), n, t, 0);
        }
      row("svd incl. kNN (reference)", n, svd_secs, svd_secs);
    }
    if (all || o.what == "analyze") {
      AnalysisReport report;
      reset_peak_memory();
      const std::size_t rss_before = status_kib("VmRSS:");
      const double t = best_time(o.repeats, [&] { (void)analyze(pts, o.params, rc); });
      const std::size_t peak = status_kib("VmHWM:");
      row("analyze (incl. kNN)", n, t, svd_secs);
      // stage times from one extra, instrumented run (the clock calls cost a few percent)
      report.measure_stages = true;
      (void)analyze(pts, o.params, rc, &report);
      const StageTimes& s = report.times;
      const double per = 1e6 / static_cast<double>(n);
      std::printf(
          "  stages (thread-seconds, us/point): model %.2f  logic %.2f  one-ring %.2f  validation %.2f  "
          "normal %.2f  kNN %.2f\n",
          s.model * per, s.logic * per, s.one_ring * per, s.validation * per, s.normal * per, s.knn * per);
      std::printf("  peak memory above the input: %.0f bytes/point (%.1f MiB)\n",
                  1024.0 * static_cast<double>(peak > rss_before ? peak - rss_before : 0) / static_cast<double>(n),
                  static_cast<double>(peak > rss_before ? peak - rss_before : 0) / 1024.0);
    }
    std::printf("\n");
  }
  return kOk;
}

}  // namespace onering::cli
