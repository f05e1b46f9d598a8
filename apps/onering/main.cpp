// onering: the command-line tool. This file holds the subcommand table and the options (the only
// translation unit that includes CLI11); the work of each subcommand is in cmd_<name>.cpp.
// Exit codes: 0 ok, 1 bad input, 2 usage (including CLI11's own parse errors), 3 internal error,
// 130 / 143 interrupted by SIGINT / SIGTERM.

#include "commands.hpp"
#include "progress.hpp"

#include "onering/core/error.hpp"
#include "onering/core/run_control.hpp"

#include <CLI/CLI.hpp>

#include <csignal>
#include <cstdio>
#include <exception>
#include <string>

#ifndef ONERING_VERSION
#define ONERING_VERSION "unknown"
#endif

namespace {
using namespace onering;
using namespace onering::cli;

void add_common(CLI::App* app, CommonOptions& c) {
  app->add_option("--threads", c.threads, "Threads (default: all cores); results do not depend on it")
      ->check(CLI::NonNegativeNumber);
  app->add_flag("-q,--quiet", c.quiet, "No progress (stderr, on a terminal) and no summary (stdout)");
}

// --k, --shape-k, --seed and the generic --set name=value for every other parameter.
void add_analysis_params(CLI::App* app, AnalysisParams& p, std::vector<std::string>& sets) {
  app->add_option("-k,--k", p.k, "Neighbours of each point for the one-ring (paper: 25)")->check(CLI::Range(3, 255));
  app->add_option("--shape-k", p.shape_k, "Neighbours for the shape models (default: 25, section 8.2)")
      ->check(CLI::Range(3, 255));
  app->add_option("--seed", p.seed, "Seed of the per-point importance sampling");
  app->add_option_function<std::string>(
         "--features",
         [&p](const std::string& v) {
           try {
             p.features = parse_features(v);
           } catch (const ParameterError& e) {
             throw CLI::ValidationError("--features", e.what());  // reported as a usage error (exit 2)
           }
         },
         "Sharp-feature models (section 6): none (default), edges, corners, boundaries (comma list) or all")
      ->type_name("LIST");
  app->add_option("--set", sets,
                  "Any analysis parameter, NAME=VALUE (repeatable); 'onering params' lists them with defaults");
}

// --orient-set name=value, on the commands that orient.
void add_orientation_params(CLI::App* app, std::vector<std::string>& sets) {
  app->add_option("--orient-set", sets,
                  "Any orientation parameter, NAME=VALUE (repeatable); 'onering params' lists them with defaults");
}

// Each NAME=VALUE of `option`'s list through `set`, then the struct's own checks.
template <class P, class Set>
void apply_name_values(P& p, const std::vector<std::string>& sets, const char* option, Set set) {
  for (const std::string& s : sets) {
    const auto eq = s.find('=');
    if (eq == std::string::npos) throw ParameterError(std::string(option) + " expects NAME=VALUE, got '" + s + "'");
    set(p, s.substr(0, eq), s.substr(eq + 1));
  }
  p.validate();
}

void apply_orient_sets(OrientationParams& p, const std::vector<std::string>& sets) {
  apply_name_values(p, sets, "--orient-set", set_orientation_param);
}

void apply_sets(AnalysisParams& p, const std::vector<std::string>& sets) {
  apply_name_values(p, sets, "--set", set_param);
}

// The input of a command that analyses a point file first, and the analysis' options. The --set
// list is applied after parsing (finish_input), so that it comes after -k and --features.
struct InputRegistration {
  AnalysisInput* in;
  std::vector<std::string> sets;
  std::vector<std::string> orient_sets;  ///< only on the commands that orient
};
void add_analysis_input(CLI::App* app, InputRegistration& r) {
  app->add_option("input", r.in->input, "Point file: .ply .xyz .xyzn .pts .pwn .txt .csv .off .obj")->required();
  app->add_flag("--drop-invalid", r.in->drop_invalid, "Drop points with NaN/Inf coordinates instead of failing");
  add_analysis_params(app, r.in->params, r.sets);
  add_common(app, r.in->common);
}
void finish_input(InputRegistration& r) {
  apply_sets(r.in->params, r.sets);
  apply_orient_sets(r.in->orientation, r.orient_sets);
}

// The options of the speed benchmarks, on `bench` itself and on each of its speed subcommands.
void add_speed_options(CLI::App* c, BenchOptions& bench, std::vector<std::string>& sets) {
  c->add_option("--points", bench.sizes, "Point counts (default: 100000 1000000)")->expected(1, -1);
  c->add_option("--repeats", bench.repeats, "Runs per measurement; the fastest is reported")->check(CLI::Range(1, 20));
  c->add_option("--surface", bench.surface, "Sampled surface: torus (default) or cube (sharp edges, corners)")
      ->check(CLI::IsMember({"torus", "cube"}));
  add_analysis_params(c, bench.params, sets);
  add_common(c, bench.common);
}

int run_params(bool markdown) {
  const AnalysisParams defaults;
  if (markdown) {
    // A '|' inside a description (|q - d|) would end its table cell.
    auto cell = [](const std::string& t) {
      std::string out;
      for (const char c : t) {
        if (c == '|') out += '\\';
        out += c;
      }
      return out;
    };
    auto table = [&](const std::vector<ParamInfo>& rows) {
      std::printf("| name | default | paper | meaning |\n|---|---|---|---|\n");
      for (const ParamInfo& i : rows)
        std::printf("| `%s` | `%s` | %s | %s |\n", i.name.c_str(), i.value.c_str(), i.section.c_str(),
                    cell(i.description).c_str());
    };
    table(describe_params(defaults));
    std::printf("\n## Orientation\n\nThe fields of `onering::OrientationParams` "
                "(`libreconstruct/include/onering/reconstruct/orientation.hpp`), set with `--orient-set NAME=VALUE` "
                "on the commands that orient (orient, soup, repair, reconstruct, analyze and normals with --orient, "
                "bench orient); docs/reconstruction.md measures each.\n\n");
    table(describe_orientation_params(OrientationParams{}));
    return kOk;
  }
  auto table = [](const std::vector<ParamInfo>& rows) {
    std::printf("%-26s %-22s %-7s %s\n", "name", "default", "section", "meaning");
    for (const ParamInfo& i : rows)
      std::printf("%-26s %-22s %-7s %s\n", i.name.c_str(), i.value.c_str(), i.section.c_str(), i.description.c_str());
  };
  table(describe_params(defaults));
  std::printf("\norientation (--orient-set NAME=VALUE, on the commands that orient):\n");
  table(describe_orientation_params(OrientationParams{}));
  return kOk;
}
}  // namespace

int run_command(int argc, char** argv);

// SIGINT / SIGTERM: the work stops at its next progress report, nothing is written, and the exit
// code is 128 + the signal (130, 143) with one line on stderr (docs/robustness.md).
int main(int argc, char** argv) {
  install_interrupt_handling();
  const int code = run_command(argc, argv);
  if (const int sig = interrupt_signal()) {
    if (code == kOk)  // the signal came while the outputs were being written: they are complete
      std::fprintf(stderr, "onering: interrupted by %s after the outputs were written\n",
                   sig == SIGINT ? "SIGINT" : "SIGTERM");
    return 128 + sig;
  }
  return code;
}

int run_command(int argc, char** argv) {
  CLI::App app{
      "onering: normals, one-rings, shape classes and confidence for point clouds\n"
      "(Grimm & Smart, \"Shape Classification and Normal Estimation for Non-uniformly Sampled, Noisy "
      "Point Data\")",
      "onering"};
  app.set_version_flag("--version", std::string("onering ") + ONERING_VERSION);
  app.require_subcommand(1, 1);
  app.footer(
      "Exit codes: 0 ok, 1 bad input, 2 usage, 3 internal error, 130/143 interrupted (SIGINT/SIGTERM).\n"
      "Run 'onering COMMAND --help' for a command's options.");

  AnalyzeOptions analyze;
  InputRegistration analyze_in{&analyze.in, {}, {}};
  CLI::App* a = app.add_subcommand("analyze",
                                   "Full analysis: normal, one-ring, shape class, feature size, scores, "
                                   "confidence per point, written as PLY");
  a->add_option("-o,--output", analyze.output, "Output PLY (x y z, nx ny nz, colour by class, scalar properties)")
      ->required();
  a->add_option("--rings", analyze.rings, "Also write the one-rings (PLY with an 'onering' element)");
  a->add_flag("--orient", analyze.orient, "Orient the normals consistently outward (as 'onering orient')");
  a->add_flag("--ascii", analyze.ascii, "ASCII PLY instead of binary");
  add_analysis_input(a, analyze_in);
  add_orientation_params(a, analyze_in.orient_sets);

  OrientOptions orient;
  InputRegistration orient_in{&orient.in, {}, {}};
  CLI::App* o = app.add_subcommand("orient",
                                   "The analysis with consistently outward normals, propagated over the one-ring "
                                   "graph; points that could not be oriented with confidence are flagged");
  o->add_option("-o,--output", orient.output, "Output PLY: the analysis PLY with oriented nx ny nz and 'oriented' "
                                              "(1, or 0 for the flagged points)")
      ->required();
  o->add_option("--rings", orient.rings, "Also write the one-rings, counter-clockwise about the oriented normals");
  o->add_flag("--ascii", orient.ascii, "ASCII PLY instead of binary");
  add_analysis_input(o, orient_in);
  add_orientation_params(o, orient_in.orient_sets);

  SmoothOptions smooth;
  InputRegistration smooth_in{&smooth.in, {}, {}};
  CLI::App* sm = app.add_subcommand("smooth", "One-ring filtering (section 8.1): each point moves towards the mean of "
                                              "its one-ring, repeated; writes the analysis of the smoothed points");
  sm->add_option("-o,--output", smooth.output, "Output PLY, as analyze writes it (same points, same order)")->required();
  sm->add_option("--iterations", smooth.filter.iterations, "Iterations (default 20, the paper's figure 10)")
      ->check(CLI::Range(0, 100000));
  sm->add_option("--weight", smooth.filter.weight, "Weight of the one-ring mean per step (default 0.2: the paper's 80/20)")
      ->check(CLI::Range(1e-9, 1.0));
  sm->add_option("--reanalyse-every", smooth.filter.reanalyse_every,
                 "Recompute the one-rings on the moved points every N iterations (default 2; 0: never)")
      ->check(CLI::NonNegativeNumber);
  sm->add_option_function<std::string>(
        "--motion",
        [&smooth](const std::string& v) {
          smooth.filter.motion = v == "normal" ? FilterMotion::AlongNormal : FilterMotion::Free;
        },
        "free (default, as the paper's) or normal (only along the point's normal)")
      ->check(CLI::IsMember({"normal", "free"}));
  sm->add_option("--shrink-compensation", smooth.filter.shrink_compensation,
                 "0..1: take back the part of each step a point's one-ring shares (default 0.75; 0: the paper's filter)")
      ->check(CLI::Range(0.0, 1.0));
  sm->add_flag("!--move-features", smooth.filter.keep_features,
               "Also move points analysed as boundary, edge or corner (kept in place by default; needs --features)");
  sm->add_flag("--ascii", smooth.ascii, "ASCII PLY instead of binary");
  add_analysis_input(sm, smooth_in);

#ifdef ONERING_WITH_CGAL
  RepairOptions repair;
  InputRegistration repair_in{&repair.in, {}, {}};
  CLI::App* rp = app.add_subcommand("repair", "A watertight mesh of any genus: the oriented one-ring soup wrapped by "
                                              "CGAL's 3D alpha wrapping (section 8.1's volumetric repair)");
  rp->add_option("-o,--output", repair.output, "Output mesh: .ply .off .obj .stl (closed, 2-manifold, outward normals)")
      ->required();
  rp->add_option("--alpha", repair.params.alpha_spacings, "Alpha in units of the one-rings' point spacing (default 1)")
      ->check(CLI::PositiveNumber);
  rp->add_option("--min-alpha", repair.params.min_alpha_diagonal,
                 "... but at least this fraction of the bounding-box diagonal (default 0.005; 0: no floor)")
      ->check(CLI::NonNegativeNumber);
  rp->add_option("--offset", repair.params.offset_fraction, "Offset as a fraction of alpha (default 1/30)")
      ->check(CLI::PositiveNumber);
  rp->add_option("--report", repair.report, "Also write the report as JSON");
  rp->add_flag("--ascii", repair.ascii, "ASCII PLY instead of binary");
  add_analysis_input(rp, repair_in);
  add_orientation_params(rp, repair_in.orient_sets);
#else
  // Without CGAL there is no repair: not listed, and a clear usage error when called.
  CLI::App* rp = app.add_subcommand("repair", "")->group("")->allow_extras()->prefix_command();
#endif

  SoupOptions soup;
  InputRegistration soup_in{&soup.in, {}, {}};
  CLI::App* sp = app.add_subcommand("soup", "The one-ring triangle soup: every one-ring a fan of triangles, merged, "
                                            "oriented by the outward normals, over the distinct input points");
  sp->add_option("-o,--output", soup.output, "Output mesh: .ply .off .obj .stl (vertices = distinct input points in "
                                             "input order, with their outward normals)")
      ->required();
  sp->add_option("--min-confidence", soup.soup.min_confidence,
                 "Leave out points below this confidence (default 0: every point)")
      ->check(CLI::Range(0.0, 1.0));
  sp->add_flag("--ascii", soup.ascii, "ASCII PLY instead of binary");
  add_analysis_input(sp, soup_in);
  add_orientation_params(sp, soup_in.orient_sets);

  ReconstructOptions recon;
  InputRegistration recon_in{&recon.in, {}, {}};
  CLI::App* rc = app.add_subcommand("reconstruct",
                                    "Watertight genus-0 mesh through the points by spherical embedding (section "
                                    "8.1): the analysis, outward orientation, sphere, convex hull, edge swaps");
  rc->add_option("-o,--output", recon.output, "Output mesh: .ply .off .obj .stl (outward vertex normals; "
                                              "vertices = the distinct input points in input order)")
      ->required();
  rc->add_option("--sphere", recon.sphere, "Also write each input point's position on the unit sphere (PLY)");
  rc->add_option("--report", recon.report, "Also write the report as JSON");
  rc->add_flag("--ascii", recon.ascii, "ASCII PLY instead of binary");
  add_analysis_input(rc, recon_in);
  add_orientation_params(rc, recon_in.orient_sets);

  NormalsOptions normals;
  InputRegistration normals_in{&normals.in, {}, {}};
  CLI::App* n = app.add_subcommand("normals", "Normals only, by the paper's method or a fitting baseline");
  n->add_option("-o,--output", normals.output, "Output PLY (x y z nx ny nz)")->required();
  n->add_option("-m,--method", normals.method, "onering (default), svd, quadratic or cubic")
      ->check(CLI::IsMember({"onering", "svd", "quadratic", "cubic"}));
  n->add_option("--reweight", normals.reweight, "Baselines: rounds of normal-based re-weighting (paper: 1)")
      ->check(CLI::Range(0, 10));
  n->add_flag("--orient", normals.orient, "Orient the normals consistently outward (--method onering)");
  n->add_flag("--ascii", normals.ascii, "ASCII PLY instead of binary");
  n->add_flag("--timing", normals.timing,
              "Print 'TIMING load_s=.. compute_s=.. write_s=..' on stdout (the referee's peer contract)");
  add_analysis_input(n, normals_in);
  add_orientation_params(n, normals_in.orient_sets);

  InfoOptions info;
  CLI::App* i = app.add_subcommand("info", "Describe a point file or a one-rings file");
  i->add_option("input", info.input, "Point or rings file")->required();

  CLI::App* p = app.add_subcommand("params", "List every analysis and orientation parameter with its default and paper section");
  bool params_markdown = false;
  p->add_flag("--markdown", params_markdown, "As a Markdown table (docs/parameters.md is made with it)");

  GenerateOptions gen;
  CLI::App* g = app.add_subcommand("generate",
                                   "Write a synthetic test sample of section 7.1 (shape x sampling "
                                   "pattern, with noise) as PLY with its true normals and classes");
  g->add_option("shape", gen.shape, "flat, cylinder, sphere, saddle, edge or corner")
      ->required()
      ->check(CLI::IsMember({"flat", "cylinder", "sphere", "saddle", "edge", "corner"}));
  g->add_option("pattern", gen.pattern, "grid, hex, contours, even (random but evenly spread) or random")
      ->required()
      ->check(CLI::IsMember({"grid", "hex", "contours", "even", "random"}));
  g->add_option("-o,--output", gen.output, "Output PLY (x y z, nx ny nz = truth, shape = true class, is_centre)")
      ->required();
  g->add_option("--curvature", gen.curvature,
                "Dimensionless curvature (1: clearly curved; edge, corner: c x 90 degrees)")
      ->check(CLI::NonNegativeNumber);
  g->add_option("--tangential-noise", gen.tangential_noise, "0..1: samples slide by up to this x spacing / 2")
      ->check(CLI::NonNegativeNumber);
  g->add_option("--normal-noise", gen.normal_noise, "0..1: samples move along the normal by up to this x width / 10")
      ->check(CLI::NonNegativeNumber);
  g->add_flag("--boundary", gen.boundary, "The analysed point d on the side of the sample instead of its middle");
  g->add_option("--neighbours", gen.neighbours, "|Q|, the neighbours of d (paper: 24, a 5 x 5 grid)")
      ->check(CLI::Range(1, 100000));
  g->add_option("--spacing", gen.spacing, "Average sample spacing")->check(CLI::PositiveNumber);
  g->add_option("--seed", gen.seed, "Seed of the pattern and the noise");
  g->add_flag("--ascii", gen.ascii, "ASCII PLY instead of binary");

  // bench: one sub-subcommand per benchmark; `onering bench` alone runs knn, baselines, analyze.
  BenchOptions bench;
  std::vector<std::string> bench_sets;
  CLI::App* b = app.add_subcommand("bench", "Benchmarks and the paper's evaluation (section 7)");
  b->require_subcommand(0, 1);
  add_speed_options(b, bench, bench_sets);
  CLI::App* b_knn = b->add_subcommand("knn", "kd-tree build and k-nearest-neighbour queries, points/second");
  CLI::App* b_base = b->add_subcommand("baselines", "SVD, quadratic and cubic fits, points/second");
  CLI::App* b_analyze =
      b->add_subcommand("analyze", "The full analysis: points/second, time per stage (table 2), memory");
  for (CLI::App* c : {b_knn, b_base, b_analyze}) add_speed_options(c, bench, bench_sets);
  // -- further bench subcommands are registered below this line, one block each --
  BenchReconstructOptions recon_bench;  // bench reconstruct: section 8.1 (cmd_bench_reconstruct.cpp)
  std::vector<std::string> recon_sets;
  CLI::App* b_recon = b->add_subcommand("reconstruct",
                                        "Section 8.1 on a triangle mesh: points sampled from it reconstructed by "
                                        "spherical embedding, topology, two-way distances, faces against the true "
                                        "normal, time per step at several sizes, CSV + PASS/FAIL");
  b_recon->add_option("mesh", recon_bench.mesh, "Triangle mesh: .off .ply .obj")->required();
  b_recon->add_option("--n", recon_bench.n, "Points of the scored run (default 20000)")->check(CLI::Range(100, 100000000));
  b_recon->add_option("--points", recon_bench.sizes, "Point counts of the timing runs (default 10000 50000 200000)")
      ->expected(0, -1);
  b_recon->add_option("--noise", recon_bench.noise, "Gaussian noise sigma per coordinate, fraction of the diagonal")
      ->check(CLI::NonNegativeNumber);
  b_recon->add_option("--samples", recon_bench.samples, "Area samples per direction of the distances (default 200000)")
      ->check(CLI::Range(1000, 100000000));
  b_recon->add_option("--out", recon_bench.out, "Output folder (default: bench-reconstruct)");
  b_recon->add_option("--case-seed", recon_bench.seed, "Seed of the sampled points (default 0)");
  b_recon->add_flag("--strict", recon_bench.strict, "Exit 1 when a claim of the issue fails");
  b_recon->add_flag("--no-open3d", recon_bench.no_open3d, "Do not time Open3D's Poisson reconstruction");
  add_analysis_params(b_recon, recon_bench.params, recon_sets);
  add_common(b_recon, recon_bench.common);
  BenchMeshOptions mesh_bench;  // bench mesh: section 7.2, table 1 and figure 8 (cmd_bench_mesh.cpp)
  std::vector<std::string> mesh_sets;
  CLI::App* b_mesh = b->add_subcommand("mesh",
                                       "Section 7.2 on a triangle mesh: table 1 and figure 8 for its variants "
                                       "(vertices, uniform, noise, stripes, gradient, contour), CSV + PASS/FAIL");
  b_mesh->add_option("mesh", mesh_bench.mesh, "Triangle mesh: .off .ply .obj")->required();
  b_mesh->add_option("--n", mesh_bench.n, "Points per sampled variant (default 100000)")
      ->check(CLI::Range(100, 100000000));
  b_mesh->add_option("--eval-n", mesh_bench.eval_n, "Scored subset per variant, 0 = all (default 5000)");
  b_mesh->add_option("--variants", mesh_bench.variants,
                     "all, or a comma list of vertices, uniform, noise_low, "
                     "noise_med, noise_high, stripes, gradient, contour");
  b_mesh->add_option("--out", mesh_bench.out, "Output folder (default: bench-mesh)");
  b_mesh->add_option("--case-seed", mesh_bench.seed, "Seed of the sampled variants (default 0)");
  b_mesh->add_flag("--strict", mesh_bench.strict, "Exit 1 when a claim of the paper fails");
  b_mesh->add_flag("--no-features", mesh_bench.no_features, "Skip the extra run of ours with features = all");
  b_mesh->add_flag("--write-cases", mesh_bench.write_cases,
                   "Also write each case in the referee's layout "
                   "(MESH_VARIANT.xyz, .normals, .eval_idx) into the folder");
  add_analysis_params(b_mesh, mesh_bench.params, mesh_sets);
  add_common(b_mesh, mesh_bench.common);
  BenchOrientOptions orient_bench;  // bench orient: outward share against the peers (cmd_bench_orient.cpp)
  std::vector<std::string> orient_sets;
  CLI::App* b_orient = b->add_subcommand("orient", "Outward share of the orientation on a mesh's variants, beside "
                                                   "CGAL's mst_orient_normals and Open3D's (when ../shared/peers is there)");
  b_orient->add_option("mesh", orient_bench.mesh, "Triangle mesh: .off .ply .obj")->required();
  b_orient->add_option("--n", orient_bench.n, "Points per sampled variant (default 20000)")
      ->check(CLI::Range(100, 100000000));
  b_orient->add_option("--variants", orient_bench.variants,
                       "Comma list (default: uniform,contour,gradient,noise_low; see bench mesh)");
  b_orient->add_option("--out", orient_bench.out, "Output folder (default: bench-orient)");
  b_orient->add_option("--case-seed", orient_bench.seed, "Seed of the sampled variants (default 0)");
  b_orient->add_option("--peers", orient_bench.peers, "The referee's folder (default: ../shared/peers of the source tree)");
  b_orient->add_option("--peers-build", orient_bench.peers_build, "Where the referee's cgal_normals was built "
                                                                  "(default: PEERS/build)");
  b_orient->add_option("--peer-k", orient_bench.peer_k, "k of the peers (default 18)")->check(CLI::Range(3, 1000));
  b_orient->add_flag("--strict", orient_bench.strict, "Exit 1 when a claim fails");
  add_analysis_params(b_orient, orient_bench.params, orient_sets);
  std::vector<std::string> orient_bench_orient_sets;
  add_orientation_params(b_orient, orient_bench_orient_sets);
  add_common(b_orient, orient_bench.common);
  BenchSmoothOptions smooth_bench;  // bench smooth: one-ring filtering against the peers (cmd_bench_smooth.cpp)
  std::vector<std::string> smooth_sets;
  CLI::App* b_smooth = b->add_subcommand("smooth", "Denoising: RMS distance to the true surface before and after each "
                                                   "filter on a noisy sphere (and MESH), CSV + PASS/FAIL");
  b_smooth->add_option("mesh", smooth_bench.mesh, "Optional triangle mesh: .off .ply .obj");
  b_smooth->add_option("--n", smooth_bench.n, "Points per surface (default 20000)")->check(CLI::Range(100, 100000000));
  b_smooth->add_option("--noise", smooth_bench.noise, "Noise sigma per coordinate, fraction of the diagonal (0.005)")
      ->check(CLI::NonNegativeNumber);
  b_smooth->add_option("--iterations", smooth_bench.iterations, "Iterations of every filter (default 20)")
      ->check(CLI::Range(1, 10000));
  b_smooth->add_option("--weight", smooth_bench.weight, "Weight of every filter (default 0.2)")->check(CLI::Range(1e-9, 1.0));
  b_smooth->add_option("--out", smooth_bench.out, "Output folder (default: bench-smooth)");
  b_smooth->add_option("--case-seed", smooth_bench.seed, "Seed of the points and the noise (default 0)");
  b_smooth->add_flag("--strict", smooth_bench.strict, "Exit 1 when a claim fails");
  add_analysis_params(b_smooth, smooth_bench.params, smooth_sets);
  add_common(b_smooth, smooth_bench.common);
#ifdef ONERING_WITH_CGAL
  BenchRepairOptions repair_bench;  // bench repair: the alpha wrap of the one-ring soup (cmd_bench_repair.cpp)
  std::vector<std::string> repair_sets;
  CLI::App* b_repair = b->add_subcommand("repair", "Volumetric repair of points sampled from a closed mesh (or the "
                                                   "solids torus, genus2, two-spheres): topology, distances, time, memory");
  b_repair->add_option("mesh", repair_bench.mesh, "Triangle mesh (.off .ply .obj) or torus, genus2, two-spheres")
      ->required();
  b_repair->add_option("--points", repair_bench.sizes, "Point counts (default: 20000 200000)")->expected(1, -1);
  b_repair->add_option("--samples", repair_bench.samples, "Area samples per direction of the distances (200000)");
  b_repair->add_option("--alpha", repair_bench.repair.alpha_spacings, "Alpha in units of the point spacing (default 1)")
      ->check(CLI::PositiveNumber);
  b_repair->add_option("--min-alpha", repair_bench.repair.min_alpha_diagonal,
                       "... but at least this fraction of the bounding-box diagonal (default 0.005)")
      ->check(CLI::NonNegativeNumber);
  b_repair->add_option("--out", repair_bench.out, "Output folder (default: bench-repair)");
  b_repair->add_option("--case-seed", repair_bench.seed, "Seed of the sampled points (default 0)");
  b_repair->add_flag("--strict", repair_bench.strict, "Exit 1 when a claim fails");
  add_analysis_params(b_repair, repair_bench.params, repair_sets);
  add_common(b_repair, repair_bench.common);
#endif
  BenchNoiseOptions noise_bench;  // bench noise: figure 10 (cmd_bench_mesh.cpp)
  std::vector<std::string> noise_sets;
  CLI::App* b_noise = b->add_subcommand("noise",
                                        "Figure 10: Gaussian noise added to a mesh's vertices in steps, "
                                        "normal error split into flat / not flat, model error, CSV + PNG");
  b_noise->add_option("mesh", noise_bench.mesh, "Triangle mesh: .off .ply .obj")->required();
  b_noise->add_option("--steps", noise_bench.steps, "Noisy steps after the clean one (default 6)")
      ->check(CLI::Range(1, 100));
  b_noise->add_option("--step", noise_bench.step, "Sigma per step, fraction of the mean edge length (default 0.002)")
      ->check(CLI::PositiveNumber);
  b_noise->add_option("--out", noise_bench.out, "Output folder (default: bench-noise)");
  b_noise->add_option("--noise-seed", noise_bench.seed, "Seed of the noise (default 0)");
  b_noise->add_flag("--strict", noise_bench.strict, "Exit 1 when a claim of the paper fails");
  b_noise->add_flag("--no-plot", noise_bench.no_plot, "Do not draw noise.png");
  add_analysis_params(b_noise, noise_bench.params, noise_sets);
  add_common(b_noise, noise_bench.common);
  SyntheticBenchOptions synth;
  std::vector<std::string> synth_sets;
  CLI::App* b_synth = b->add_subcommand("synthetic",
                                        "Sections 7.1, 7.3, 7.4 on the synthetic suite: figures 6 and 7, "
                                        "confusion matrices, exhaustive-search gaps, table 2, as CSV + PNG, "
                                        "with a PASS/FAIL line per claim of the paper");
  b_synth->add_flag("--quick", synth.quick, "Noise levels 0, 0.5, 1 only, exhaustive search with k = 12");
  b_synth->add_option("--out", synth.out, "Output folder (default: bench-synthetic)");
  b_synth->add_flag("--strict", synth.strict, "Exit 1 when a claim of the paper fails");
  b_synth
      ->add_option("--repeats", synth.repeats,
                   "Samples per shape, pattern, position and noise pair (default: "
                   "5 quick, 3 full)")
      ->check(CLI::Range(1, 100));
  b_synth
      ->add_option("--exhaustive-k", synth.exhaustive_k,
                   "Neighbours of the exhaustive search, 2^k subsets "
                   "(default: 12 quick, 14 full)")
      ->check(CLI::Range(3, 20));
  b_synth
      ->add_option("--curvature", synth.curvature, "Curvature of the shapes (default 1; edge, corner: c x 90 degrees)")
      ->check(CLI::NonNegativeNumber);
  b_synth->add_option("--set", synth_sets,
                      "Any analysis parameter of ours, NAME=VALUE (repeatable; the sweep starts "
                      "from k = shape_k = 24, features = all)");
  add_common(b_synth, synth.common);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help / version / the error
    return code == 0 ? kOk : kUsage;
  }

  try {
    if (a->parsed()) {
      finish_input(analyze_in);
      return run_analyze(analyze);
    }
    if (o->parsed()) {
      finish_input(orient_in);
      return run_orient(orient);
    }
    if (rp->parsed()) {
#ifdef ONERING_WITH_CGAL
      finish_input(repair_in);
      return run_repair(repair);
#else
      std::fprintf(stderr, "onering: repair: this onering was built without CGAL (-DONERING_WITH_CGAL=OFF)\n");
      return kUsage;
#endif
    }
    if (sm->parsed()) {
      finish_input(smooth_in);
      return run_smooth(smooth);
    }
    if (sp->parsed()) {
      finish_input(soup_in);
      return run_soup(soup);
    }
    if (rc->parsed()) {
      finish_input(recon_in);
      return run_reconstruct(recon);
    }
    if (n->parsed()) {
      finish_input(normals_in);
      return run_normals(normals);
    }
    if (i->parsed()) return run_info(info);
    if (p->parsed()) return run_params(params_markdown);
    if (g->parsed()) return run_generate(gen);
    if (b->parsed()) {
      // -- further bench subcommands are dispatched below this line, one block each --
      if (b_recon->parsed()) {
        apply_sets(recon_bench.params, recon_sets);
        return run_bench_reconstruct(recon_bench);
      }
      if (b_mesh->parsed()) {
        apply_sets(mesh_bench.params, mesh_sets);
        return run_bench_mesh(mesh_bench);
      }
      if (b_orient->parsed()) {
        apply_sets(orient_bench.params, orient_sets);
        apply_orient_sets(orient_bench.orientation, orient_bench_orient_sets);
        return run_bench_orient(orient_bench);
      }
      if (b_smooth->parsed()) {
        apply_sets(smooth_bench.params, smooth_sets);
        return run_bench_smooth(smooth_bench);
      }
#ifdef ONERING_WITH_CGAL
      if (b_repair->parsed()) {
        apply_sets(repair_bench.params, repair_sets);
        return run_bench_repair(repair_bench);
      }
#endif
      if (b_noise->parsed()) {
        apply_sets(noise_bench.params, noise_sets);
        return run_bench_noise(noise_bench);
      }
      if (b_synth->parsed()) {
        apply_sets(synth.params, synth_sets);
        return run_bench_synthetic(synth);
      }
      apply_sets(bench.params, bench_sets);
      bench.what = b_knn->parsed() ? "knn" : b_base->parsed() ? "baselines" : b_analyze->parsed() ? "analyze" : "all";
      return run_bench(bench);
    }
  } catch (const InputError& e) {
    std::fprintf(stderr, "onering: %s\n", e.what());
    return kBadInput;
  } catch (const ParameterError& e) {
    std::fprintf(stderr, "onering: %s\n", e.what());
    return kUsage;
  } catch (const Cancelled&) {
    if (const int sig = interrupt_signal()) {
      std::fprintf(stderr, "onering: interrupted by %s; %s\n", sig == SIGINT ? "SIGINT" : "SIGTERM",
                   outputs_started() ? "the outputs started before it are complete" : "no output was written");
      return 128 + sig;
    }
    std::fprintf(stderr, "onering: cancelled\n");
    return kInternal;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "onering: internal error: %s\n", e.what());
    return kInternal;
  }
  return kUsage;
}
