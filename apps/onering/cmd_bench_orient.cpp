// onering bench orient MESH: how often the orientation points outward. For each variant of the
// mesh (uniform, contour, gradient, noise_low at 20k points by default) the analysis runs, then
// the orientation; the normals are scored against the mesh's outward normals (every point it
// flags as unoriented counts as wrong), with the largest connected set of wrong points (a flipped
// region). Where the referee (../shared/peers) is present, CGAL's jet + mst_orient_normals and
// Open3D's estimate_normals + orient_normals_consistent_tangent_plane run on the same points and
// are scored the same way; CGAL's orientation step is timed against ours (jet with and without
// --orient). Writes orient.csv and claims.csv, and each variant's points (MESH_VARIANT.xyz) with
// their true outward normals (MESH_VARIANT.truth, "nx ny nz" per line, in the points' order), so
// that any tool's normals can be scored against the same truth.

#include "analysis_input.hpp"
#include "bench_report.hpp"
#include "bench_scoring.hpp"
#include "cmd_common.hpp"
#include "commands.hpp"
#include "progress.hpp"

#include "onering/analysis/analyze.hpp"
#include "onering/evaluation/mesh_cases.hpp"
#include "onering/evaluation/orientation_metrics.hpp"
#include "onering/evaluation/outer_boundary.hpp"
#include "onering/evaluation/reference_surface.hpp"
#include "onering/reconstruct/neighbourhood_graph.hpp"
#include "onering/reconstruct/orientation.hpp"

#include <algorithm>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#ifndef ONERING_SOURCE_DIR
#define ONERING_SOURCE_DIR "."
#endif

namespace onering::cli {

namespace {

struct PeerRun {
  std::string name;
  bool ran = false;
  std::string why;  // when it did not run
  evaluation::OrientationScore score;
  std::optional<double> orient_seconds;
};

struct Row {
  std::string variant;
  std::size_t points = 0;
  evaluation::OrientationScore ours;
  double analysis_seconds = 0, orient_seconds = 0;
  std::vector<PeerRun> peers;
};

std::string share(const evaluation::OrientationScore& s) { return fmt("%.3f%%", 100 * s.outward_share()); }

// The referee's cgal_normals, or an empty path with the reason in `why`.
std::filesystem::path cgal_binary(const BenchOrientOptions& o, const std::filesystem::path& peers, std::string& why) {
  const std::filesystem::path build = o.peers_build.empty() ? peers / "build" : o.peers_build;
  const std::filesystem::path bin = build / "cgal_normals";
  std::error_code ec;
  if (std::filesystem::is_regular_file(bin, ec)) return bin;
  why = bin.string() + " not built (bash " + (peers / "install.sh").string() + " && cmake -S " + peers.string() +
        " -B " + build.string() + " && cmake --build " + build.string() + ")";
  return {};
}

PeerRun run_peer(const std::string& name, const std::string& command, const std::filesystem::path& out,
                 const std::filesystem::path& log, const evaluation::MeshCase& c, const NeighbourhoodGraph& graph) {
  const std::vector<Eigen::Vector3d>& truth = c.truth;
  PeerRun r;
  r.name = name;
  std::filesystem::remove(out);
  std::filesystem::remove(log);
  const int rc = run_logged(command, log);
  if (rc != 0 || !std::filesystem::exists(out)) {
    r.why = fmt("exit %d (see %s)", rc, log.string().c_str());
    return r;
  }
  const std::vector<Eigen::Vector3d> n = read_vectors(out);
  if (n.size() != truth.size()) {
    r.why = fmt("%zu normals for %zu points", n.size(), truth.size());
    return r;
  }
  r.ran = true;
  r.score = evaluation::score_orientation(n, truth, {}, graph.offsets, graph.targets);
  return r;
}

}  // namespace

int run_bench_orient(const BenchOrientOptions& o) {
  // Points are sampled from, and scored against, the part of the mesh that bounds its solid.
  const ReferenceSurface whole = evaluation::normalised_mesh(read_reference_surface(o.mesh));
  const evaluation::OuterBoundary outer = evaluation::outer_boundary(whole);
  const ReferenceSurface& mesh = outer.surface;
  make_output_dir(o.out);
  const bool outward_faces = evaluation::signed_volume(whole) >= 0;
  const std::filesystem::path peers = o.peers.empty() ? std::filesystem::path(ONERING_SOURCE_DIR) / ".." / "shared" / "peers" : o.peers;
  std::error_code ec;
  const bool have_peers = std::filesystem::is_directory(peers, ec);
  std::string cgal_why, open3d_why;
  const std::filesystem::path cgal = have_peers ? cgal_binary(o, peers, cgal_why) : std::filesystem::path();
  const std::filesystem::path o3d_script = find_script("open3d_orient.py");
  const bool have_open3d = have_peers && run_logged("/usr/bin/python3 -c 'import open3d'", o.out / "open3d-check.log") == 0;
  if (!have_open3d) open3d_why = "python3-open3d not installed";
  const std::string mesh_name = o.mesh.stem().string();
  std::printf("onering bench orient: %s (%zu faces; %s; %s), %zu points per variant, %d thread(s); peers: %s\n",
              o.mesh.string().c_str(), mesh.face_count(), outward_faces ? "faces outward" : "faces inward, truth flipped",
              interior_faces_text(outer).c_str(), o.n, threads_of(o.common),
              have_peers ? peers.string().c_str() : "not found (../shared/peers); ours alone");

  evaluation::MeshCaseParams cp;
  cp.n = o.n;
  cp.seed = o.seed;
  std::vector<Row> rows;
  for (const evaluation::MeshVariant v : evaluation::parse_variants(o.variants)) {
    Row row;
    row.variant = std::string(evaluation::variant_name(v));
    evaluation::MeshCase c = evaluation::make_mesh_case(mesh, v, cp);
    if (!outward_faces)
      for (Eigen::Vector3d& t : c.truth) t = -t;
    row.points = c.points.size();
    AnalysisInput in;
    in.common = o.common;
    in.params = o.params;
    PointAnalysis a;
    {
      Progress progress(row.variant + ": analyze", o.common.quiet);
      const auto t0 = std::chrono::steady_clock::now();
      a = analyze(c.points, o.params, progress.control(o.common.threads));
      row.analysis_seconds = seconds_since(t0);
    }
    RunControl rc;
    rc.threads = o.common.threads;
    const OrientationResult r = orient_normals(c.points, a, o.orientation, rc);
    row.orient_seconds = r.seconds;
    const NeighbourhoodGraph graph = neighbourhood_graph(a);
    row.ours = evaluation::score_orientation(r.normals, c.truth, r.confident, graph.offsets, graph.targets);
    const std::filesystem::path xyz = o.out / (mesh_name + "_" + row.variant + ".xyz");
    write_vectors(xyz, c.points.positions);
    write_vectors(o.out / (mesh_name + "_" + row.variant + ".truth"), c.truth);
    if (have_peers) {
      const std::string k = std::to_string(o.peer_k);
      if (!cgal.empty()) {
        const std::filesystem::path plain = o.out / "cgal_jet.normals", plain_log = o.out / "cgal_jet.log";
        run_logged(shell_quote(cgal.string()) + " jet " + shell_quote(xyz.string()) + " " + shell_quote(plain.string()) +
                       " --k " + k,
                   plain_log);
        PeerRun p = run_peer("cgal_jet_mst", shell_quote(cgal.string()) + " jet " + shell_quote(xyz.string()) + " " +
                                                 shell_quote((o.out / "cgal_mst.normals").string()) + " --k " + k +
                                                 " --orient " + k,
                             o.out / "cgal_mst.normals", o.out / "cgal_mst.log", c, graph);
        const auto with = timing_value(o.out / "cgal_mst.log", "compute_s"), without = timing_value(plain_log, "compute_s");
        if (with && without) p.orient_seconds = *with - *without;
        row.peers.push_back(p);
      } else {
        row.peers.push_back({"cgal_jet_mst", false, cgal_why, {}, {}});
      }
      if (have_open3d) {
        PeerRun p = run_peer("open3d", "/usr/bin/python3 " + shell_quote(o3d_script.string()) + " " +
                                           shell_quote(xyz.string()) + " " +
                                           shell_quote((o.out / "open3d.normals").string()) + " --k " + k,
                             o.out / "open3d.normals", o.out / "open3d.log", c, graph);
        p.orient_seconds = timing_value(o.out / "open3d.log", "orient_s");
        row.peers.push_back(p);
      } else {
        row.peers.push_back({"open3d", false, open3d_why, {}, {}});
      }
    }
    std::printf("  %-10s %6zu points: ours %s outward (%zu inward, %zu unoriented, largest wrong region %.2f%%), "
                "orientation %.3f s after a %.2f s analysis",
                row.variant.c_str(), row.points, share(row.ours).c_str(), row.ours.inward, row.ours.unoriented,
                100 * row.ours.largest_wrong_share(), row.orient_seconds, row.analysis_seconds);
    for (const PeerRun& p : row.peers) {
      if (p.ran)
        std::printf("; %s %s (largest wrong region %.2f%%%s)", p.name.c_str(),
                    share(p.score).c_str(), 100 * p.score.largest_wrong_share(),
                    p.orient_seconds ? fmt(", orientation %.3f s", *p.orient_seconds).c_str() : "");
      else
        std::printf("; %s: %s", p.name.c_str(), p.why.c_str());
    }
    std::printf("\n");
    rows.push_back(std::move(row));
  }

  CsvFile csv(o.out / "orient.csv",
              "mesh,variant,points,method,outward_share,inward,unoriented,largest_wrong_share,"
              "orient_seconds");
  std::vector<Claim> claims;
  for (const Row& r : rows) {
    csv.row(mesh_name, r.variant, r.points, "ours", fmt("%.6f", r.ours.outward_share()), r.ours.inward,
            r.ours.unoriented, fmt("%.6f", r.ours.largest_wrong_share()),
            fmt("%.6f", r.orient_seconds));
    for (const PeerRun& p : r.peers)
      if (p.ran)
        csv.row(mesh_name, r.variant, r.points, p.name, fmt("%.6f", p.score.outward_share()), p.score.inward,
                p.score.unoriented, fmt("%.6f", p.score.largest_wrong_share()),
                p.orient_seconds ? fmt("%.6f", *p.orient_seconds) : std::string());
    const double want = r.variant == "contour" ? 0.98 : r.variant == "uniform" ? 0.995 : 0.0;
    if (want > 0)
      claims.push_back({"outward/" + r.variant, fmt("at least %.1f%% of the points outward on %s samples", 100 * want,
                                                    r.variant.c_str()),
                        share(r.ours), Claim::verdict(r.ours.outward_share() >= want)});
    claims.push_back({"no-flipped-region/" + r.variant,
                      "the largest connected set of wrong points holds under 0.5% of the points",
                      fmt("%.3f%%", 100 * r.ours.largest_wrong_share()),
                      Claim::verdict(r.ours.largest_wrong_share() < 0.005)});
    bool beats = true, compared = false;
    std::string figures = "ours " + share(r.ours);
    for (const PeerRun& p : r.peers) {
      if (!p.ran) continue;
      compared = true;
      beats = beats && r.ours.outward >= p.score.outward;
      figures += ", " + p.name + " " + share(p.score);
    }
    claims.push_back({"at-least-the-peers/" + r.variant, "at least as many points outward as every peer on the same points",
                      figures, Claim::verdict(beats, compared)});
    for (const PeerRun& p : r.peers)
      if (p.name == "cgal_jet_mst" && p.orient_seconds)
        claims.push_back({"faster-than-cgal-mst/" + r.variant,
                          "the orientation step is at least as fast as CGAL's mst_orient_normals step",
                          fmt("ours %.4f s, CGAL %.4f s", r.orient_seconds, *p.orient_seconds),
                          Claim::verdict(r.orient_seconds <= *p.orient_seconds)});
  }
  csv.close();
  const int fails = report_claims(claims, o.out);
  std::printf("wrote %s\n", (o.out / "orient.csv").string().c_str());
  return o.strict && fails > 0 ? kBadInput : kOk;
}

}  // namespace onering::cli
