#pragma once
// The subcommands' options as plain structs (filled by main.cpp, the only file that sees CLI11)
// and their entry points (one cmd_<name>.cpp each). Each returns the process exit code.

#include "onering/analysis/params.hpp"
#include "onering/reconstruct/filtering.hpp"
#include "onering/reconstruct/orientation.hpp"
#include "onering/reconstruct/triangle_soup.hpp"
#ifdef ONERING_WITH_CGAL
#include "onering/repair/repair.hpp"
#endif
#include "onering/evaluation/baselines.hpp"
#include "onering/evaluation/synthetic_sweep.hpp"
#include "onering/reconstruct/spherical_embedding.hpp"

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
  OrientationParams orientation;  ///< for the commands that orient (--orient-set)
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

/// onering smooth (cmd_smooth.cpp): one-ring filtering of the points (section 8.1, figure 10).
struct SmoothOptions {
  AnalysisInput in;
  std::filesystem::path output;
  FilterParams filter;
  bool ascii = false;
};

/// onering soup (cmd_soup.cpp): the oriented one-ring triangle soup as a mesh file.
struct SoupOptions {
  AnalysisInput in;
  std::filesystem::path output;
  SoupParams soup;
  bool ascii = false;
};

#ifdef ONERING_WITH_CGAL
/// onering repair (cmd_repair.cpp; built with CGAL): the oriented one-ring soup wrapped into a
/// watertight mesh of any genus.
struct RepairOptions {
  AnalysisInput in;
  std::filesystem::path output;
  RepairParams params;
  std::filesystem::path report;  ///< optional JSON report
  bool ascii = false;
};
#endif

int run_analyze(const AnalyzeOptions& o);
#ifdef ONERING_WITH_CGAL
int run_repair(const RepairOptions& o);
#endif
int run_smooth(const SmoothOptions& o);
int run_soup(const SoupOptions& o);
int run_orient(const OrientOptions& o);
int run_normals(const NormalsOptions& o);
int run_info(const InfoOptions& o);
int run_bench(const BenchOptions& o);
// -- further commands' entry points are declared below this line --

/// onering reconstruct (cmd_reconstruct.cpp): the analysis, outward orientation, then the
/// watertight genus-0 reconstruction by spherical embedding (section 8.1).
struct ReconstructOptions {
  AnalysisInput in;
  std::filesystem::path output;  ///< .ply .off .obj .stl
  std::filesystem::path sphere;  ///< optional PLY: each input point on the unit sphere
  std::filesystem::path report;  ///< optional JSON report
  bool ascii = false;            ///< PLY outputs in ASCII
  SphericalEmbeddingParams params;
};
int run_reconstruct(const ReconstructOptions& o);

/// onering bench reconstruct MESH (cmd_bench_reconstruct.cpp): the reconstruction of points
/// sampled from a mesh, scored against it (topology, two-way distances, faces against the true
/// normal), and the time per step at several sizes.
struct BenchReconstructOptions {
  CommonOptions common;
  std::filesystem::path mesh, out = "bench-reconstruct";
  std::size_t n = 20000;                                   ///< points of the scored run
  std::vector<std::size_t> sizes{10000, 50000, 200000};  ///< points of the timing runs
  double noise = 0;                ///< Gaussian noise sigma per coordinate, fraction of the diagonal
  std::size_t samples = 200000;    ///< area samples per direction of the distances
  std::uint64_t seed = 0;          ///< seed of the samples
  bool strict = false, no_open3d = false;
  AnalysisParams params;
};
int run_bench_reconstruct(const BenchReconstructOptions& o);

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

/// onering bench orient MESH (cmd_bench_orient.cpp): the outward-correct share of our orientation
/// on the mesh's variants, beside CGAL's mst_orient_normals and Open3D's when the referee is there.
struct BenchOrientOptions {
  CommonOptions common;
  std::filesystem::path mesh, out = "bench-orient";
  std::size_t n = 20000;                             ///< points per sampled variant
  std::string variants = "uniform,contour,gradient,noise_low";
  std::uint64_t seed = 0;                            ///< seed of the cases
  std::filesystem::path peers;                       ///< the referee (../shared/peers); empty: the default
  std::filesystem::path peers_build;                 ///< where cgal_normals was built; empty: PEERS/build
  int peer_k = 18;                                   ///< k of the peers' normals and orientation
  bool strict = false;
  AnalysisParams params;
  OrientationParams orientation;
};
int run_bench_orient(const BenchOrientOptions& o);

/// onering bench smooth [MESH] (cmd_bench_smooth.cpp): denoising by one-ring filtering on a
/// noisy sphere (and mesh), against a kNN Laplacian and CGAL's jet smoothing.
struct BenchSmoothOptions {
  CommonOptions common;
  std::filesystem::path mesh, out = "bench-smooth";
  std::size_t n = 20000;
  double noise = 0.005;  ///< sigma per coordinate, fraction of the bounding-box diagonal
  int iterations = 20;
  double weight = 0.2;
  std::uint64_t seed = 0;
  bool strict = false;
  AnalysisParams params;
};
int run_bench_smooth(const BenchSmoothOptions& o);

#ifdef ONERING_WITH_CGAL
/// onering bench repair MESH (cmd_bench_repair.cpp): points sampled from a closed mesh, analysed,
/// oriented, turned into the one-ring soup and wrapped; topology and two-way distances.
struct BenchRepairOptions {
  CommonOptions common;
  std::filesystem::path mesh, out = "bench-repair";
  std::vector<std::size_t> sizes{20000, 200000};
  std::size_t samples = 200000;  ///< area samples per direction of the distances
  RepairParams repair;
  std::uint64_t seed = 0;
  bool strict = false;
  AnalysisParams params;
};
int run_bench_repair(const BenchRepairOptions& o);
#endif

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
