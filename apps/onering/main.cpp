// onering: the command-line tool. This file holds the subcommand table and the options (the only
// translation unit that includes CLI11); the work of each subcommand is in cmd_<name>.cpp.
// Exit codes: 0 ok, 1 bad input, 2 usage (including CLI11's own parse errors), 3 internal error.

#include "commands.hpp"

#include "onering/core/error.hpp"
#include "onering/core/run_control.hpp"

#include <CLI/CLI.hpp>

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
  app->add_flag("-q,--quiet", c.quiet, "No progress or summary on stderr");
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

void apply_sets(AnalysisParams& p, const std::vector<std::string>& sets) {
  for (const std::string& s : sets) {
    const auto eq = s.find('=');
    if (eq == std::string::npos) throw ParameterError("--set expects NAME=VALUE, got '" + s + "'");
    set_param(p, s.substr(0, eq), s.substr(eq + 1));
  }
  p.validate();
}

// The input of a command that analyses a point file first, and the analysis' options. The --set
// list is applied after parsing (finish_input), so that it comes after -k and --features.
struct InputRegistration {
  AnalysisInput* in;
  std::vector<std::string> sets;
};
void add_analysis_input(CLI::App* app, InputRegistration& r) {
  app->add_option("input", r.in->input, "Point file: .ply .xyz .xyzn .pts .pwn .txt .csv .off .obj")->required();
  app->add_flag("--drop-invalid", r.in->drop_invalid, "Drop points with NaN/Inf coordinates instead of failing");
  add_analysis_params(app, r.in->params, r.sets);
  add_common(app, r.in->common);
}
void finish_input(InputRegistration& r) { apply_sets(r.in->params, r.sets); }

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
    std::printf("| name | default | paper | meaning |\n|---|---|---|---|\n");
    for (const ParamInfo& i : describe_params(defaults))
      std::printf("| `%s` | `%s` | %s | %s |\n", i.name.c_str(), i.value.c_str(), i.section.c_str(),
                  i.description.c_str());
    return kOk;
  }
  std::printf("%-24s %-22s %-7s %s\n", "name", "default", "section", "meaning");
  for (const ParamInfo& i : describe_params(defaults))
    std::printf("%-24s %-22s %-7s %s\n", i.name.c_str(), i.value.c_str(), i.section.c_str(), i.description.c_str());
  return kOk;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "onering: normals, one-rings, shape classes and confidence for point clouds\n"
      "(Grimm & Smart, \"Shape Classification and Normal Estimation for Non-uniformly Sampled, Noisy "
      "Point Data\")",
      "onering"};
  app.set_version_flag("--version", std::string("onering ") + ONERING_VERSION);
  app.require_subcommand(1, 1);
  app.footer(
      "Exit codes: 0 ok, 1 bad input, 2 usage, 3 internal error.\n"
      "Run 'onering COMMAND --help' for a command's options.");

  AnalyzeOptions analyze;
  InputRegistration analyze_in{&analyze.in, {}};
  CLI::App* a = app.add_subcommand("analyze",
                                   "Full analysis: normal, one-ring, shape class, feature size, scores, "
                                   "confidence per point, written as PLY");
  a->add_option("-o,--output", analyze.output, "Output PLY (x y z, nx ny nz, colour by class, scalar properties)")
      ->required();
  a->add_option("--rings", analyze.rings, "Also write the one-rings (PLY with an 'onering' element)");
  a->add_flag("--orient", analyze.orient, "Orient the normals consistently outward (as 'onering orient')");
  a->add_flag("--ascii", analyze.ascii, "ASCII PLY instead of binary");
  add_analysis_input(a, analyze_in);

  OrientOptions orient;
  InputRegistration orient_in{&orient.in, {}};
  CLI::App* o = app.add_subcommand("orient",
                                   "The analysis with consistently outward normals, propagated over the one-ring "
                                   "graph; points that could not be oriented with confidence are flagged");
  o->add_option("-o,--output", orient.output, "Output PLY: the analysis PLY with oriented nx ny nz and 'oriented' "
                                              "(1, or 0 for the flagged points)")
      ->required();
  o->add_option("--rings", orient.rings, "Also write the one-rings, counter-clockwise about the oriented normals");
  o->add_flag("--ascii", orient.ascii, "ASCII PLY instead of binary");
  add_analysis_input(o, orient_in);

  NormalsOptions normals;
  InputRegistration normals_in{&normals.in, {}};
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

  InfoOptions info;
  CLI::App* i = app.add_subcommand("info", "Describe a point file or a one-rings file");
  i->add_option("input", info.input, "Point or rings file")->required();

  CLI::App* p = app.add_subcommand("params", "List every analysis parameter with its default and paper section");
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
    if (n->parsed()) {
      finish_input(normals_in);
      return run_normals(normals);
    }
    if (i->parsed()) return run_info(info);
    if (p->parsed()) return run_params(params_markdown);
    if (g->parsed()) return run_generate(gen);
    if (b->parsed()) {
      // -- further bench subcommands are dispatched below this line, one block each --
      if (b_mesh->parsed()) {
        apply_sets(mesh_bench.params, mesh_sets);
        return run_bench_mesh(mesh_bench);
      }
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
    std::fprintf(stderr, "onering: cancelled\n");
    return kInternal;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "onering: internal error: %s\n", e.what());
    return kInternal;
  }
  return kUsage;
}
