// onering bench repair MESH: the volumetric repair, measured. MESH is a closed triangle mesh file
// or one of the built-in solids "torus", "genus2", "two-spheres". At each size (20k and 200k
// points by default) points are sampled uniformly on it (positions only), analysed, oriented,
// turned into the one-ring soup and wrapped. Reported: the wrap's topology (Euler characteristic,
// genus, components, against the truth's), self-intersections, the two-way distances on area
// samples (output to truth mean, truth to output max, as % of the diagonal), the time per stage and
// the process's peak memory.

#include "bench_report.hpp"
#include "bench_scoring.hpp"
#include "cmd_common.hpp"
#include "commands.hpp"
#include "progress.hpp"

#include "onering/analysis/analyze.hpp"
#include "onering/evaluation/mesh_cases.hpp"
#include "onering/evaluation/reference_surface.hpp"
#include "onering/evaluation/solids.hpp"
#include "onering/evaluation/surface_distance.hpp"
#include "onering/reconstruct/neighbourhood_graph.hpp"
#include "onering/reconstruct/orientation.hpp"
#include "onering/reconstruct/triangle_soup.hpp"
#include "onering/repair/repair.hpp"

#include <cstdio>
#include <fstream>
#include <string>

namespace onering::cli {

namespace {

// The process's peak resident memory so far, in MiB (/proc/self/status VmHWM).
double peak_mib() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  return 0;
}

long euler_of(const TriangleSoup& s) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> e;
  for (const auto& f : s.faces)
    for (std::size_t k = 0; k < 3; ++k) e.emplace_back(std::minmax(f[k], f[(k + 1) % 3]));
  std::sort(e.begin(), e.end());
  e.erase(std::unique(e.begin(), e.end()), e.end());
  std::vector<char> used(s.positions.size(), 0);
  for (const auto& f : s.faces)
    for (const auto v : f) used[v] = 1;
  const long v = std::count(used.begin(), used.end(), 1);
  return v - static_cast<long>(e.size()) + static_cast<long>(s.faces.size());
}

}  // namespace

int run_bench_repair(const BenchRepairOptions& o) {
  make_output_dir(o.out);
  const std::string name = o.mesh.string();
  TriangleSoup truth_soup = evaluation::named_solid(name);
  const bool builtin = !truth_soup.faces.empty();
  const ReferenceSurface truth = evaluation::normalised_mesh(builtin ? make_reference_surface(truth_soup)
                                                                     : read_reference_surface(o.mesh));
  truth_soup.positions = truth.positions;
  truth_soup.faces = truth.faces;
  const long truth_euler = euler_of(truth_soup);
  const double diag = truth.bounding_box_diagonal();
  std::printf("onering bench repair: %s (%zu faces, Euler characteristic %ld), sizes", name.c_str(), truth.face_count(),
              truth_euler);
  for (const std::size_t n : o.sizes) std::printf(" %zu", n);
  std::printf(", alpha %.2f x spacing (at least %.2g%% of the diagonal), %d thread(s)\n", o.repair.alpha_spacings,
              100 * o.repair.min_alpha_diagonal, threads_of(o.common));
  CsvFile csv(o.out / "repair.csv",
              "mesh,points,euler,truth_euler,genus,components,self_intersections,to_truth_mean,to_truth_max,"
              "from_truth_mean,from_truth_max,alpha,attempts,leaked,analysis_s,soup_s,wrap_s,peak_mib");
  std::vector<Claim> claims;
  const std::string mesh_name = builtin ? name : o.mesh.stem().string();
  for (const std::size_t n : o.sizes) {
    evaluation::MeshCaseParams cp;
    cp.n = n;
    cp.seed = o.seed;
    const PointSet points = evaluation::make_mesh_case(truth, evaluation::MeshVariant::Uniform, cp).points;
    RunControl rc;
    rc.threads = o.common.threads;
    const auto t0 = std::chrono::steady_clock::now();
    PointAnalysis a;
    {
      Progress progress(fmt("%zu: analyze", n), o.common.quiet);
      a = analyze(points, o.params, progress.control(o.common.threads));
    }
    apply_orientation(a, orient_normals(points, a, {}, rc));
    const double analysis_s = seconds_since(t0);
    const auto t1 = std::chrono::steady_clock::now();
    const OneRingSoup s = one_ring_soup(points, a);
    const double spacing = mean_edge_length(neighbourhood_graph(a), points.positions);
    const double soup_s = seconds_since(t1);
    RepairReport r;
    Mesh wrap;
    {
      Progress progress(fmt("%zu: wrap", n), o.common.quiet);
      wrap = repair_soup(s.soup, spacing, o.repair, &r);
    }
    const bool self = has_self_intersections(wrap);
    const evaluation::TwoWayDistance d = evaluation::two_way_distance(soup_from_mesh(wrap), truth_soup, o.samples, o.seed);
    const double peak = peak_mib();
    std::printf("  %7zu points: Euler %ld (truth %ld), genus %ld, %zu component(s), %s, %s; output->truth mean "
                "%.4f%% max %.3f%%, truth->output mean %.4f%% max %.3f%% of the diagonal; alpha %.3g%% of the "
                "diagonal, %d wrap(s)%s; analysis+orientation %.1f s, soup %.2f s, wrap %.1f s; peak %.0f MiB "
                "(%.0f bytes/point)\n",
                n, r.euler, truth_euler, r.genus, r.components, self ? "SELF-INTERSECTING" : "no self-intersection",
                r.outward ? "outward" : "NOT outward", 100 * d.to_truth.mean / diag, 100 * d.to_truth.max / diag,
                100 * d.from_truth.mean / diag, 100 * d.from_truth.max / diag, 100 * r.alpha / diag, r.attempts,
                r.leaked ? " LEAKED" : "", analysis_s, soup_s, r.seconds, peak, peak * 1048576.0 / static_cast<double>(n));
    csv.row(mesh_name, n, r.euler, truth_euler, r.genus, r.components, self ? 1 : 0, fmt("%.6g", d.to_truth.mean / diag),
            fmt("%.6g", d.to_truth.max / diag), fmt("%.6g", d.from_truth.mean / diag), fmt("%.6g", d.from_truth.max / diag),
            fmt("%.6g", r.alpha / diag), r.attempts, r.leaked ? 1 : 0, fmt("%.3f", analysis_s), fmt("%.3f", soup_s),
            fmt("%.3f", r.seconds), fmt("%.1f", peak));
    const std::string at = fmt("/%zu", n);
    claims.push_back({"topology" + at, "a closed 2-manifold without self-intersection, with the true Euler characteristic",
                      fmt("Euler %ld vs %ld, %s", r.euler, truth_euler, self ? "self-intersecting" : "no self-intersection"),
                      Claim::verdict(r.euler == truth_euler && !self && r.outward)});
    claims.push_back({"to-truth-mean" + at, "output to truth, mean distance under 0.1% of the diagonal (goal 0.05%)",
                      fmt("%.4f%%", 100 * d.to_truth.mean / diag), Claim::verdict(d.to_truth.mean < 0.001 * diag)});
    claims.push_back({"from-truth-max" + at, "truth to output, max distance under 2% of the diagonal (goal 1%)",
                      fmt("%.3f%%", 100 * d.from_truth.max / diag), Claim::verdict(d.from_truth.max < 0.02 * diag)});
  }
  csv.close();
  const int fails = report_claims(claims, o.out);
  return o.strict && fails > 0 ? kBadInput : kOk;
}

}  // namespace onering::cli
