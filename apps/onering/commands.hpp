#pragma once
// The subcommands' options as plain structs (filled by main.cpp, the only file that sees CLI11)
// and their entry points (one cmd_<name>.cpp each). Each returns the process exit code.

#include "onering/analysis/params.hpp"
#include "onering/evaluation/baselines.hpp"
#include "onering/evaluation/synthetic_sweep.hpp"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace onering::cli {

/// Documented exit codes (README "Exit codes").
enum ExitCode : int { kOk = 0, kBadInput = 1, kUsage = 2, kInternal = 3 };

/// Options every command that does work takes.
struct CommonOptions {
  int threads = 0;     ///< 0 = all cores
  bool quiet = false;  ///< no progress, no summary
};

/// What every command that analyses a point file first takes (analyze, normals, orient, smooth,
/// soup, repair, reconstruct): the file and the analysis' options. main.cpp registers them once.
struct AnalysisInput {
  CommonOptions common;
  std::filesystem::path input;
  AnalysisParams params;
  bool drop_invalid = false;
};

struct AnalyzeOptions {
  AnalysisInput in;
  std::filesystem::path output, rings;
  bool ascii = false;
  bool orient = false;  ///< consistently outward normals (onering orient)
};

struct NormalsOptions {
  AnalysisInput in;  ///< in.params for --method onering; in.params.k also for the baselines
  std::filesystem::path output;
  std::string method = "onering";
  int reweight = 0;
  bool ascii = false;
  bool timing = false;  ///< print the referee's TIMING line
  bool orient = false;
};

/// onering orient (cmd_orient.cpp): the analysis, then outward normals over the one-ring graph.
struct OrientOptions {
  AnalysisInput in;
  std::filesystem::path output, rings;
  bool ascii = false;
};

struct InfoOptions {
  std::filesystem::path input;
};

struct BenchOptions {
  CommonOptions common;
  std::string what;  ///< "knn", "baselines", "analyze", "all"
  std::vector<std::size_t> sizes{100000, 1000000};
  std::string surface = "torus";  ///< "torus" or "cube" (sharp edges and corners)
  AnalysisParams params;
  int repeats = 1;
};

int run_analyze(const AnalyzeOptions& o);
int run_orient(const OrientOptions& o);
int run_normals(const NormalsOptions& o);
int run_info(const InfoOptions& o);
int run_bench(const BenchOptions& o);
// -- further commands' entry points are declared below this line --

/// onering bench mesh MESH (cmd_bench_mesh.cpp): section 7.2's table 1 and figure 8 on one mesh's variants.
struct BenchMeshOptions {
  CommonOptions common;
  std::filesystem::path mesh, out = "bench-mesh";
  std::size_t n = 100000;        ///< points per sampled variant
  std::size_t eval_n = 5000;     ///< scored subset (PCPNet, the referee)
  std::string variants = "all";  ///< "all" or a comma list (evaluation::parse_variants)
  std::uint64_t seed = 0;        ///< seed of the cases
  bool strict = false, no_features = false;
  bool write_cases = false;  ///< also write each case as MESH_VARIANT.xyz / .normals / .eval_idx
  AnalysisParams params;     ///< ours (--set applies to it)
};
int run_bench_mesh(const BenchMeshOptions& o);

/// onering bench noise MESH (cmd_bench_mesh.cpp): figure 10, Gaussian noise on the mesh's vertices in steps.
struct BenchNoiseOptions {
  CommonOptions common;
  std::filesystem::path mesh, out = "bench-noise";
  int steps = 6;        ///< noisy steps after the clean one
  double step = 0.002;  ///< sigma per step as a fraction of the mean edge length (paper: 0.2 %)
  std::uint64_t seed = 0;
  bool strict = false, no_plot = false;
  AnalysisParams params;
};
int run_bench_noise(const BenchNoiseOptions& o);

/// onering generate (cmd_generate.cpp): one synthetic sample of section 7.1 as PLY.
struct GenerateOptions {
  std::string shape, pattern;  ///< synthetic::shape_name / pattern_name
  std::filesystem::path output;
  double curvature = 1.0, tangential_noise = 0, normal_noise = 0, spacing = 1.0;
  bool boundary = false, ascii = false;
  int neighbours = 24;
  std::uint64_t seed = 1;
};
int run_generate(const GenerateOptions& o);

/// onering bench synthetic (cmd_bench_synthetic.cpp): sections 7.1, 7.3 and 7.4 on the synthetic suite.
struct SyntheticBenchOptions {
  CommonOptions common;
  std::filesystem::path out = "bench-synthetic";
  bool quick = false, strict = false;
  int repeats = 0;         ///< samples per configuration; 0 = the run's default (quick 5, full 3)
  int exhaustive_k = 0;    ///< |Q| of the exhaustive search (section 7.3); 0 = quick 12, full 14
  double curvature = 1.0;  ///< synthetic::PatchParams::curvature of every sample
  AnalysisParams params = evaluation::sweep_analysis_params();  ///< ours (--set applies to it)
};
int run_bench_synthetic(const SyntheticBenchOptions& o);

}  // namespace onering::cli
