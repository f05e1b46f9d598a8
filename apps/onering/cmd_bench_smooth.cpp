// onering bench smooth [MESH]: denoising by one-ring filtering, measured. Points are sampled on
// a sphere and, with MESH, on the mesh (20k each by default), isotropic Gaussian noise of sigma =
// 0.5% of the bounding-box diagonal is added per coordinate, and each filter runs 20 iterations.
// Reported: the RMS distance to the true surface before and after and its reduction, the mean
// radius change of the sphere (shrinkage), and the time, for the paper's filter, our default and
// its variants, a k-nearest-neighbour Laplacian of the same strength (neighbours once, and
// recomputed every iteration) and, when CGAL is built in, CGAL's jet_smooth_point_set.

#include "bench_report.hpp"
#include "bench_scoring.hpp"
#include "cmd_common.hpp"
#include "commands.hpp"
#include "progress.hpp"

#include "onering/analysis/analyze.hpp"
#include "onering/evaluation/mesh_cases.hpp"
#include "onering/evaluation/reference_surface.hpp"
#include "onering/evaluation/surface_distance.hpp"
#include "onering/reconstruct/filtering.hpp"
#ifdef ONERING_WITH_CGAL
#include "onering/repair/cgal_baselines.hpp"
#endif

#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

namespace onering::cli {

namespace {

struct Surface {
  std::string name;
  PointSet clean;
  std::function<double(const Eigen::Vector3d&)> distance;  // to the true surface
  double diagonal = 1, radius = 0;                         // radius: sphere only
};

Surface sphere_surface(std::size_t n, std::uint64_t seed) {
  Surface s;
  s.name = "sphere";
  s.radius = 1;
  s.diagonal = 2 * std::sqrt(3.0);  // of the sphere's bounding box
  const std::vector<Eigen::Vector3d> z = evaluation::gaussian_vectors(n, seed ^ 0x5350484552ULL);
  for (const Eigen::Vector3d& v : z) s.clean.positions.push_back(v.normalized());
  s.distance = [](const Eigen::Vector3d& p) { return std::abs(p.norm() - 1); };
  return s;
}

double rms_distance(const Surface& s, const PointSet& p) {
  double sum = 0;
  for (const Eigen::Vector3d& x : p.positions) sum += std::pow(s.distance(x), 2);
  return std::sqrt(sum / static_cast<double>(p.size()));
}

double mean_radius(const PointSet& p) {
  double sum = 0;
  for (const Eigen::Vector3d& x : p.positions) sum += x.norm();
  return sum / static_cast<double>(p.size());
}

struct Result {
  std::string surface, method;
  double before = 0, after = 0, seconds = 0, radius_change = 0;
  [[nodiscard]] double reduction() const { return before > 0 ? 1 - after / before : 0; }
};

}  // namespace

int run_bench_smooth(const BenchSmoothOptions& o) {
  make_output_dir(o.out);
  std::vector<Surface> surfaces{sphere_surface(o.n, o.seed)};
  std::vector<std::unique_ptr<evaluation::TriangleDistance>> keep;
  if (!o.mesh.empty()) {
    const ReferenceSurface m = evaluation::normalised_mesh(read_reference_surface(o.mesh));
    evaluation::MeshCaseParams cp;
    cp.n = o.n;
    cp.seed = o.seed;
    Surface s;
    s.name = o.mesh.stem().string();
    s.clean = evaluation::make_mesh_case(m, evaluation::MeshVariant::Uniform, cp).points;
    TriangleSoup soup;
    soup.positions = m.positions;
    soup.faces = m.faces;
    keep.push_back(std::make_unique<evaluation::TriangleDistance>(soup));
    const evaluation::TriangleDistance* d = keep.back().get();
    s.distance = [d](const Eigen::Vector3d& p) { return d->distance(p); };
    s.diagonal = m.bounding_box_diagonal();
    surfaces.push_back(std::move(s));
  }
  std::printf("onering bench smooth: %zu points per surface, Gaussian noise sigma = %.3g%% of the diagonal per "
              "coordinate, %d iterations, weight %.2g, %d thread(s)\n",
              o.n, 100 * o.noise, o.iterations, o.weight, threads_of(o.common));
  RunControl rc;
  rc.threads = o.common.threads;
  std::vector<Result> results;
  for (const Surface& s : surfaces) {
    PointSet noisy = s.clean;
    const std::vector<Eigen::Vector3d> z = evaluation::gaussian_vectors(noisy.size(), o.seed + 17);
    for (std::size_t i = 0; i < noisy.size(); ++i) noisy.positions[i] += o.noise * s.diagonal * z[i];
    const double before = rms_distance(s, noisy);
    std::printf("\n%s: RMS distance to the surface %.4g%% of the diagonal before filtering\n", s.name.c_str(),
                100 * before / s.diagonal);
    auto record = [&](const std::string& method, const std::function<PointSet()>& run) {
      const auto t0 = std::chrono::steady_clock::now();
      const PointSet out = run();
      Result r{s.name, method, before, rms_distance(s, out), seconds_since(t0), 0};
      if (s.radius > 0) r.radius_change = (mean_radius(out) - mean_radius(s.clean)) / s.radius;
      std::printf("  %-34s after %.4g%%  reduction %5.1f%%%s  %.1f s\n", method.c_str(), 100 * r.after / s.diagonal,
                  100 * r.reduction(),
                  s.radius > 0 ? fmt("  radius %+.3f%%", 100 * r.radius_change).c_str() : "", r.seconds);
      results.push_back(r);
    };
    auto ours = [&](const std::string& label, FilterParams fp) {
      fp.iterations = o.iterations;
      fp.weight = o.weight;
      record(label, [&] {
        Progress progress(s.name + ": " + label, o.common.quiet);
        PointAnalysis a = analyze(noisy, o.params, progress.control(o.common.threads));
        return filter_points(noisy, a, o.params, fp, progress.control(o.common.threads));
      });
    };
    FilterParams paper;
    paper.motion = FilterMotion::Free;
    paper.reanalyse_every = 0;
    paper.shrink_compensation = 0;
    paper.keep_features = false;
    ours("one-ring, the paper's (rings once)", paper);
    FilterParams p = paper;
    p.reanalyse_every = 1;
    ours("one-ring, the paper's, rings every step", p);
    ours("one-ring, default", FilterParams{});
    p = FilterParams{};
    p.motion = FilterMotion::AlongNormal;
    ours("one-ring, default along the normal", p);
    p = FilterParams{};
    p.shrink_compensation = 0;
    ours("one-ring, default without compensation", p);
    record("kNN Laplacian k=25, neighbours once",
           [&] { return knn_laplacian(noisy, 25, o.iterations, o.weight, 0, rc); });
    record("kNN Laplacian k=25, every step", [&] { return knn_laplacian(noisy, 25, o.iterations, o.weight, 1, rc); });
#ifdef ONERING_WITH_CGAL
    record("CGAL jet_smooth_point_set k=25, once", [&] { return cgal_jet_smooth(noisy, 25, 1); });
#else
    std::printf("  (CGAL jet smoothing: built without CGAL)\n");
#endif
  }
  CsvFile csv(o.out / "smooth.csv", "surface,method,rms_before,rms_after,reduction,radius_change,seconds");
  std::vector<Claim> claims;
  for (const Result& r : results) {
    csv.row(r.surface, csv_quote(r.method), fmt("%.6g", r.before), fmt("%.6g", r.after), fmt("%.4f", r.reduction()),
            fmt("%.6g", r.radius_change), fmt("%.3f", r.seconds));
    if (r.method != "one-ring, default") continue;
    claims.push_back({"reduction/" + r.surface, "20 iterations of the default reduce the RMS distance to the true "
                                                "surface by at least 55% (goal 65%)",
                      fmt("%.1f%%", 100 * r.reduction()), Claim::verdict(r.reduction() >= 0.55)});
  }
  csv.close();
  const int fails = report_claims(claims, o.out);
  return o.strict && fails > 0 ? kBadInput : kOk;
}

}  // namespace onering::cli
