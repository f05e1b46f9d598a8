// onering bench reconstruct MESH: the reconstruction of section 8.1 (spherical embedding) on
// points sampled uniformly from a mesh, xyz only, scored against the mesh as issue 11 asks:
// topology (closed 2-manifold, Euler characteristic), the share of input points that are
// vertices, two-way distances on area samples (fraction of the bounding-box diagonal), faces
// against the true normal, and the time per step at several sizes with how it scales. Where
// python3-open3d is installed, Open3D's Poisson (depth 8, MST-oriented estimated normals) runs
// on the same points and is scored the same way. Writes quality.csv, timing.csv, claims.csv
// and the scored run's mesh.

#include "bench_report.hpp"
#include "bench_scoring.hpp"
#include "cmd_common.hpp"
#include "commands.hpp"
#include "progress.hpp"
#include "reconstruct_report.hpp"

#include "onering/analysis/analyze.hpp"
#include "onering/core/error.hpp"
#include "onering/core/io/mesh_io.hpp"
#include "onering/evaluation/mesh_cases.hpp"
#include "onering/evaluation/orientation_metrics.hpp"
#include "onering/evaluation/outer_boundary.hpp"
#include "onering/evaluation/reference_surface.hpp"
#include "onering/evaluation/surface_distance.hpp"
#include "onering/reconstruct/orientation.hpp"
#include "onering/reconstruct/spherical_embedding.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace onering::cli {

namespace {

// Issue 11's acceptance for real genus-0 models and its goal (fractions of the diagonal).
constexpr double kVertexShare = 0.95, kMeanLimit = 0.001, kMaxLimit = 0.02, kAgainstLimit = 0.01;
constexpr double kGoalMean = 0.0003, kGoalMax = 0.007;
constexpr std::size_t kSpeedPoints = 200000;
constexpr double kSpeedSeconds = 60;

struct Truth {
  TriangleSoup soup;                        // the outer boundary, normalised (diagonal 1), faces outward
  std::vector<Eigen::Vector3d> normals;     // per face of soup, outward
  bool genus0 = false;                      // the whole mesh is closed, manifold, Euler characteristic 2
  long euler = 0;                           // of the whole mesh
};

// Scored against the outer boundary; the whole mesh says which inputs the method must refuse.
Truth make_truth(const ReferenceSurface& m, const ReferenceSurface& outer) {
  Truth t;
  const bool outward = evaluation::signed_volume(m) >= 0;
  t.soup.positions = outer.positions;
  for (std::size_t f = 0; f < outer.face_count(); ++f) {
    auto face = outer.faces[f];
    if (!outward) std::swap(face[1], face[2]);
    t.soup.faces.push_back(face);
    t.normals.push_back(outward ? outer.face_normals[f] : Eigen::Vector3d(-outer.face_normals[f]));
  }
  TriangleSoup whole;
  whole.positions = m.positions;
  whole.faces = m.faces;
  const SoupTopology topo = soup_topology(whole);
  std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (const auto& f : whole.faces)
    for (int k = 0; k < 3; ++k)
      edges.insert(std::minmax(f[static_cast<std::size_t>(k)], f[static_cast<std::size_t>((k + 1) % 3)]));
  t.euler = static_cast<long>(whole.positions.size() - topo.unreferenced_vertices) - static_cast<long>(edges.size()) +
            static_cast<long>(whole.faces.size());
  t.genus0 = topo.boundary_edges == 0 && topo.non_manifold_edges == 0 && topo.non_manifold_vertices == 0 && t.euler == 2;
  return t;
}

struct Scores {
  bool ok = false;  // there is a mesh to score
  std::size_t vertices = 0, faces = 0, against_truth = 0;
  SoupTopology topo;
  long euler = 0;
  evaluation::TwoWayDistance d;
  [[nodiscard]] bool closed_genus0() const {
    return ok && topo.boundary_edges == 0 && topo.non_manifold_edges == 0 && topo.inconsistent_edges == 0 &&
           topo.non_manifold_vertices == 0 && euler == 2;
  }
  [[nodiscard]] double against_share() const { return faces ? static_cast<double>(against_truth) / static_cast<double>(faces) : 0; }
};

Scores score(const TriangleSoup& out, const Truth& t, const evaluation::TriangleDistance& truth_distance,
             std::size_t samples, std::uint64_t seed) {
  Scores s;
  s.ok = !out.faces.empty();
  if (!s.ok) return s;
  s.topo = soup_topology(out);
  s.vertices = out.positions.size() - s.topo.unreferenced_vertices;
  s.faces = out.faces.size();
  std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (const auto& f : out.faces) {
    for (int k = 0; k < 3; ++k)
      edges.insert(std::minmax(f[static_cast<std::size_t>(k)], f[static_cast<std::size_t>((k + 1) % 3)]));
    const Eigen::Vector3d a = out.positions[f[0]], b = out.positions[f[1]], c = out.positions[f[2]];
    std::size_t face = 0;
    (void)truth_distance.closest((a + b + c) / 3, &face);
    if ((b - a).cross(c - a).dot(t.normals[face]) < 0) ++s.against_truth;
  }
  s.euler = static_cast<long>(s.vertices) - static_cast<long>(edges.size()) + static_cast<long>(s.faces);
  s.d = evaluation::two_way_distance(out, t.soup, samples, seed);
  return s;
}

struct Run {
  std::size_t n = 0;
  bool refused = false;
  std::string reason;
  double analysis_s = 0, orientation_s = 0;
  EmbeddingReport report;
  Scores ours;
  bool o3d_ran = false;
  double o3d_s = 0;
  Scores o3d;
  [[nodiscard]] double total_s() const { return analysis_s + orientation_s + report.seconds.total(); }
};

Run run_size(const ReferenceSurface& mesh, const Truth& truth, const evaluation::TriangleDistance& td,
             const BenchReconstructOptions& o, std::size_t n, bool open3d,
             const std::filesystem::path& mesh_out) {
  evaluation::MeshCaseParams cp;
  cp.n = n;
  cp.seed = o.seed;
  cp.eval_n = 0;
  evaluation::MeshCase c = evaluation::make_mesh_case(mesh, evaluation::MeshVariant::Uniform, cp);
  if (o.noise > 0) {
    const std::vector<Eigen::Vector3d> z = evaluation::gaussian_vectors(c.points.size(), o.seed + 1);
    for (std::size_t i = 0; i < c.points.size(); ++i) c.points.positions[i] += o.noise * z[i];
  }
  Run r;
  r.n = c.points.size();
  RunControl rc;
  rc.threads = o.common.threads;
  auto t0 = std::chrono::steady_clock::now();
  PointAnalysis a;
  {
    Progress progress(fmt("analyze %zu", r.n), o.common.quiet);
    a = analyze(c.points, o.params, progress.control(o.common.threads));
  }
  r.analysis_s = seconds_since(t0);
  const OrientationResult orientation = orient_normals(c.points, a, {}, rc);
  apply_orientation(a, orientation);
  r.orientation_s = orientation.seconds;
  try {
    const SphericalEmbedding s = spherical_embedding(c.points, a, {}, rc);
    r.report = s.report;
    const TriangleSoup soup = soup_from_mesh(s.mesh);
    r.ours = score(soup, truth, td, o.samples, o.seed + 2);
    if (!mesh_out.empty()) io::write_mesh(mesh_out, s.mesh, true);
  } catch (const InputError& e) {
    r.refused = true;
    r.reason = e.what();
  }
  if (open3d) {
    const std::filesystem::path xyz = o.out / fmt("open3d_%zu.xyz", r.n), ply = o.out / fmt("open3d_%zu.ply", r.n),
                                log = o.out / fmt("open3d_%zu.log", r.n);
    write_vectors(xyz, c.points.positions);
    std::filesystem::remove(log);
    const int code = run_logged("/usr/bin/python3 " + shell_quote(find_script("open3d_poisson.py").string()) + " " +
                                    shell_quote(xyz.string()) + " " + shell_quote(ply.string()) + " --depth 8",
                                log);
    const auto secs = timing_value(log, "compute_s");
    if (code == 0 && secs && std::filesystem::exists(ply)) {
      r.o3d_ran = true;
      r.o3d_s = *secs;
      r.o3d = score(io::read_mesh(ply), truth, td, o.samples, o.seed + 2);
    }
    std::filesystem::remove(xyz);
  }
  return r;
}

std::string pct(double fraction) { return fmt("%.4f%%", 100 * fraction); }

void print_scores(const char* who, const Scores& s, std::size_t n) {
  std::printf("  %-16s chi %3ld, %zu boundary / %zu non-manifold edges, %zu non-manifold vertices; vertices %.2f%% of "
              "the points; to truth mean %s max %s; from truth mean %s max %s; faces against the true normal %zu "
              "(%s)\n",
              who, s.euler, s.topo.boundary_edges, s.topo.non_manifold_edges + s.topo.inconsistent_edges,
              s.topo.non_manifold_vertices, 100.0 * static_cast<double>(s.vertices) / static_cast<double>(n),
              pct(s.d.to_truth.mean).c_str(), pct(s.d.to_truth.max).c_str(), pct(s.d.from_truth.mean).c_str(),
              pct(s.d.from_truth.max).c_str(), s.against_truth, pct(s.against_share()).c_str());
}

void claims_for(const Run& r, const Truth& t, const std::string& name, std::vector<Claim>& claims) {
  auto add = [&](const std::string& id, const std::string& text, bool ok, const std::string& figures, bool applicable = true) {
    claims.push_back({name + "." + id, text, figures, Claim::verdict(ok, applicable)});
  };
  if (!t.genus0) {
    add("refused", "input that is not one closed genus-0 surface is refused with a one-line reason", r.refused,
        r.refused ? r.reason : fmt("reconstructed, chi %ld (the truth has chi %ld)", r.ours.euler, t.euler));
    return;
  }
  const bool ran = !r.refused && r.ours.ok;
  const Scores& s = r.ours;
  add("closed", "a closed 2-manifold with Euler characteristic 2", ran && s.closed_genus0(),
      ran ? fmt("chi %ld, %zu boundary, %zu non-manifold edges, %zu non-manifold vertices", s.euler,
                s.topo.boundary_edges, s.topo.non_manifold_edges + s.topo.inconsistent_edges, s.topo.non_manifold_vertices)
          : r.reason);
  if (!ran) return;
  const double share = static_cast<double>(s.vertices) / static_cast<double>(r.n);
  add("vertices", "at least 95% of the input points are vertices", share >= kVertexShare, pct(share));
  add("mean", "output-to-truth mean distance under 0.1% of the diagonal", s.d.to_truth.mean < kMeanLimit,
      pct(s.d.to_truth.mean));
  add("max", "output-to-truth max distance under 2% of the diagonal", s.d.to_truth.max < kMaxLimit, pct(s.d.to_truth.max));
  add("against", "under 1% of the faces point against the true normal", s.against_share() < kAgainstLimit,
      fmt("%zu of %zu faces (%s)", s.against_truth, s.faces, pct(s.against_share()).c_str()));
  add("goal", "advancing-front accuracy: mean <= 0.03%, max <= 0.7% (both directions)",
      std::max(s.d.to_truth.mean, s.d.from_truth.mean) <= kGoalMean && std::max(s.d.to_truth.max, s.d.from_truth.max) <= kGoalMax,
      fmt("mean %s / %s, max %s / %s", pct(s.d.to_truth.mean).c_str(), pct(s.d.from_truth.mean).c_str(),
          pct(s.d.to_truth.max).c_str(), pct(s.d.from_truth.max).c_str()));
}

}  // namespace

int run_bench_reconstruct(const BenchReconstructOptions& o) {
  const ReferenceSurface whole = evaluation::normalised_mesh(read_reference_surface(o.mesh));
  // Points are sampled from, and scored against, the part of the mesh that bounds its solid.
  const evaluation::OuterBoundary outer = evaluation::outer_boundary(whole);
  const ReferenceSurface& mesh = outer.surface;
  make_output_dir(o.out);
  const Truth truth = make_truth(whole, mesh);
  const evaluation::TriangleDistance td(truth.soup);
  const std::string name = o.mesh.stem().string();
  const bool open3d = !o.no_open3d && run_logged("/usr/bin/python3 -c 'import open3d'", o.out / "open3d-check.log") == 0;
  std::printf("onering bench reconstruct: %s (%s, chi %ld; %s): %zu points scored, timing at", o.mesh.string().c_str(),
              truth.genus0 ? "closed genus 0" : "not closed genus 0", truth.euler, interior_faces_text(outer).c_str(), o.n);
  for (const std::size_t s : o.sizes) std::printf(" %zu", s);
  std::printf("; noise %g of the diagonal; %d thread(s), %s build; Open3D Poisson: %s\n", o.noise, threads_of(o.common),
              build_kind(), open3d ? "yes" : "no (python3-open3d not importable, or --no-open3d)");

  std::vector<std::size_t> sizes = o.sizes;
  sizes.push_back(o.n);
  std::sort(sizes.begin(), sizes.end());
  sizes.erase(std::unique(sizes.begin(), sizes.end()), sizes.end());
  std::vector<Run> runs;
  for (const std::size_t n : sizes) {
    const std::filesystem::path out_mesh = n == o.n ? o.out / fmt("%s_%zu.ply", name.c_str(), n) : std::filesystem::path();
    runs.push_back(run_size(mesh, truth, td, o, n, open3d, out_mesh));
    const Run& r = runs.back();
    std::printf("\n%zu points: analysis %.2f s, orientation %.2f s, reconstruction %.2f s, total %.2f s\n", r.n,
                r.analysis_s, r.orientation_s, r.report.seconds.total(), r.total_s());
    if (r.refused) {
      std::printf("  refused: %s\n", r.reason.c_str());
    } else {
      print_scores("spherical", r.ours, r.n);
      if (!o.common.quiet) print_embedding_report(r.report);
    }
    if (r.o3d_ran) {
      std::printf("  Open3D Poisson %.2f s:\n", r.o3d_s);
      print_scores("open3d poisson", r.o3d, r.n);
    }
  }

  CsvFile q(o.out / "quality.csv",
            "mesh,method,n,noise,refused,vertices,vertex_share,faces,boundary_edges,non_manifold_edges,"
            "non_manifold_vertices,euler,to_truth_mean,to_truth_max,from_truth_mean,from_truth_max,faces_against_truth,"
            "faces_against_share,seconds",
            "# distances as fractions of the bounding-box diagonal, on area samples of both surfaces\n");
  auto row = [&](const Run& r, const char* method, const Scores& s, bool refused, double secs) {
    q.row(name, method, r.n, o.noise, refused ? 1 : 0, s.vertices,
          fmt("%.6f", static_cast<double>(s.vertices) / static_cast<double>(r.n)), s.faces, s.topo.boundary_edges,
          s.topo.non_manifold_edges + s.topo.inconsistent_edges, s.topo.non_manifold_vertices, s.euler,
          fmt("%.8f", s.d.to_truth.mean), fmt("%.8f", s.d.to_truth.max), fmt("%.8f", s.d.from_truth.mean),
          fmt("%.8f", s.d.from_truth.max), s.against_truth, fmt("%.6f", s.against_share()),
          fmt("%.3f", secs));
  };
  for (const Run& r : runs) {
    row(r, "spherical_embedding", r.ours, r.refused, r.total_s());
    if (r.o3d_ran) row(r, "open3d_poisson_d8", r.o3d, false, r.o3d_s);
  }
  q.close();

  // Time per step and how it scales: the exponent b of t ~ n^b between consecutive sizes.
  CsvFile tc(o.out / "timing.csv",
             "mesh,n,analysis,orientation,graph,check,disks,isomap,sphere,hull,insertion,swaps,finish,reconstruction,total,"
             "open3d_poisson");
  std::printf("\ntime per step (s) and scaling exponent b (t ~ n^b) from the previous size:\n");
  std::printf("  %8s %9s %9s %7s %7s %7s %7s %7s %7s %7s %7s %9s %8s %8s\n", "points", "analysis", "orient", "check",
              "disks", "isomap", "sphere", "hull", "insert", "swaps", "other", "recon", "total", "b(total)");
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const Run& r = runs[k];
    const EmbeddingTimes& t = r.report.seconds;
    std::string b = "";
    if (k > 0 && runs[k - 1].total_s() > 0)
      b = fmt("%.2f", std::log(r.total_s() / runs[k - 1].total_s()) /
                          std::log(static_cast<double>(r.n) / static_cast<double>(runs[k - 1].n)));
    std::printf("  %8zu %9.2f %9.2f %7.2f %7.2f %7.2f %7.2f %7.2f %7.2f %7.2f %7.2f %9.2f %8.2f %8s\n", r.n,
                r.analysis_s, r.orientation_s, t.check, t.disks, t.isomap, t.placement, t.hull, t.insertion, t.swaps,
                t.graph + t.finish, t.total(), r.total_s(), b.c_str());
    tc.row(name, r.n, r.analysis_s, r.orientation_s, t.graph, t.check, t.disks, t.isomap, t.placement, t.hull,
           t.insertion, t.swaps, t.finish, t.total(), r.total_s(), r.o3d_ran ? fmt("%.3f", r.o3d_s) : std::string());
  }
  tc.close();

  std::vector<Claim> claims;
  for (const Run& r : runs)
    if (r.n == o.n) claims_for(r, truth, name, claims);
  for (const Run& r : runs)
    if (r.n == kSpeedPoints && truth.genus0)
      claims.push_back({name + ".speed", "200 000 points in under 60 s on this machine, analysis included",
                        fmt("%.1f s with %d thread(s)", r.total_s(), threads_of(o.common)),
                        Claim::verdict(!r.refused && r.total_s() < kSpeedSeconds)});
  const int failed = report_claims(claims, o.out);
  return o.strict && failed > 0 ? kBadInput : kOk;
}

}  // namespace onering::cli
