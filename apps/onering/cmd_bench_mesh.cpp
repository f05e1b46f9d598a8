// onering bench mesh MESH and onering bench noise MESH: the paper's real-data comparison
// (section 7.2). `mesh` makes the referee's variants of one triangle mesh (evaluation/mesh_cases),
// runs ours and the fitting baselines with table 1's protocol, and writes table 1 (table1.csv),
// figure 8 (by_class.csv) and the claims it checks (claims.csv). `noise` is figure 10: Gaussian
// noise added to the mesh's vertices in steps, normals scored against the clean mesh's
// area-weighted normals, split into points our analysis of the clean mesh labels flat / not flat
// (noise.csv, model_error.csv, noise.png). Claims are stated as the paper states them; one that
// does not hold is printed as FAIL with its figures (and --strict then exits 1).

#include "cmd_common.hpp"
#include "commands.hpp"
#include "progress.hpp"

#include "onering/core/error.hpp"
#include "onering/evaluation/estimators.hpp"
#include "onering/evaluation/mesh_cases.hpp"
#include "onering/evaluation/normal_metrics.hpp"
#include "onering/evaluation/reference_surface.hpp"
#include "onering/core/knn_index.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <string>
#include <vector>


namespace onering::cli {

namespace {

using evaluation::Estimator;
using evaluation::EstimatorResult;
using evaluation::MeshCase;
using evaluation::MeshVariant;
using evaluation::NormalMetrics;

constexpr const char* kPython = "/usr/bin/python3";

std::string fmt(const char* f, ...) __attribute__((format(printf, 1, 2)));
std::string fmt(const char* f, ...) {
  char buf[512];
  va_list ap;
  va_start(ap, f);
  std::vsnprintf(buf, sizeof buf, f, ap);
  va_end(ap);
  return buf;
}

std::string quote(const std::string& s) {
  std::string q = "\"";
  for (const char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string metrics_csv(const NormalMetrics& m) {
  return fmt("%zu,%.6f,%.6f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%zu", m.n, m.mean_absdot, m.sd_absdot,
             m.pct_below_095, m.pct_below_097, m.pct_below_099, m.rms_deg, m.mean_deg, m.pgp5, m.pgp10, m.n_bad);
}
constexpr const char* kMetricsHeader =
    "n_scored,mean_absdot,sd_absdot,pct_lt_0.95,pct_lt_0.97,pct_lt_0.99,rms_deg,mean_deg,pgp5,pgp10,n_bad";

struct Claim {
  std::string id, text, figures;
  enum class Status : std::uint8_t { Pass, Fail, Skip } status = Status::Skip;
};
const char* status_text(Claim::Status s) {
  return s == Claim::Status::Pass ? "PASS" : s == Claim::Status::Fail ? "FAIL" : "SKIP";
}

// Prints the claims and writes claims.csv; returns the number of FAILs.
int report_claims(const std::vector<Claim>& claims, const std::filesystem::path& dir) {
  CsvFile csv(dir / "claims.csv", "id,status,claim,figures");
  int pass = 0, fail = 0, skip = 0;
  std::printf("\nclaims of the paper\n");
  for (const Claim& c : claims) {
    csv.row(c.id, status_text(c.status), quote(c.text), quote(c.figures));
    std::printf("%s %s: %s (%s)\n", status_text(c.status), c.id.c_str(), c.text.c_str(), c.figures.c_str());
    (c.status == Claim::Status::Pass ? pass : c.status == Claim::Status::Fail ? fail : skip) += 1;
  }
  csv.close();
  std::printf("claims: %d PASS, %d FAIL, %d SKIP (%s)\n", pass, fail, skip, (dir / "claims.csv").string().c_str());
  return fail;
}

void make_dir(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) throw InputError(dir.string() + ": cannot create folder: " + ec.message());
}

int threads_of(const CommonOptions& c) { return c.threads > 0 ? c.threads : omp_get_max_threads(); }

// One estimator's run on a case, scored.
struct Scored {
  const Estimator* estimator = nullptr;
  EstimatorResult result;
  NormalMetrics overall;
};

// Runs every estimator on `points` (progress on stderr, one line per estimator).
std::vector<Scored> run_all(const std::vector<Estimator>& estimators, const PointSet& points,
                            const std::string& label, const CommonOptions& common) {
  const int threads = threads_of(common);
  KnnTable knn;
  if (const std::size_t k = evaluation::baselines_k(estimators); k > 0) {
    if (points.size() <= k)
      throw InputError(label + ": " + std::to_string(points.size()) + " points, the baselines need more than k = " +
                       std::to_string(k));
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

// ---------------------------------------------------------------------------------------------
// bench mesh

void print_table_header() {
  std::printf("  %-10s %7s %7s %7s %7s %7s %8s %7s %8s\n", "method", "mean", "sd", "<.95 %", "<.97 %", "<.99 %",
              "RMS deg", "PGP5 %", "time s");
}
void print_table_row(const std::string& label, const NormalMetrics& m, double seconds) {
  std::printf("  %-10s %7.4f %7.4f %7.2f %7.2f %7.2f %8.2f %7.2f %8.2f\n", label.c_str(), m.mean_absdot, m.sd_absdot,
              m.pct_below_095, m.pct_below_097, m.pct_below_099, m.rms_deg, m.pgp5, seconds);
}

struct VariantRun {
  MeshVariant variant;
  MeshCase c;
  std::vector<Scored> runs;
};

// The case in the referee's layout (../shared/peers: NAME.xyz, NAME.normals, NAME.eval_idx), so
// that its peers and eval_normals.py can run on exactly these points.
void write_case(const std::filesystem::path& dir, const std::string& name, const MeshCase& c) {
  std::ofstream xyz(dir / (name + ".xyz")), nrm(dir / (name + ".normals")), idx(dir / (name + ".eval_idx"));
  char buf[128];
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    const Eigen::Vector3d& p = c.points.positions[i];
    const Eigen::Vector3d& t = c.truth[i];
    xyz.write(buf, std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g\n", p.x(), p.y(), p.z()));
    nrm.write(buf, std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g\n", t.x(), t.y(), t.z()));
  }
  for (const std::uint32_t i : c.eval_indices) idx << i << '\n';
  xyz.close();
  nrm.close();
  idx.close();
  if (!xyz || !nrm || !idx) throw InputError((dir / name).string() + ".*: cannot write the case files");
}

constexpr std::size_t kMinClassPoints = 50;  // classes with fewer scored points are not compared

// The claims of section 7.2 that one mesh can check, per variant.
void mesh_claims(const VariantRun& v, std::vector<Claim>& claims) {
  const std::string vn(evaluation::variant_name(v.variant));
  const Scored* ours = find(v.runs, "ours");
  const Scored* svd = find(v.runs, "svd_rw1");
  if (ours == nullptr || svd == nullptr) return;
  const auto& om = ours->overall;
  const auto& sm = svd->overall;

  // The acceptance claim (non-uniform sampling, the paper's figure 1 and section 1).
  if (v.variant == MeshVariant::Contour || v.variant == MeshVariant::Gradient) {
    Claim c;
    c.id = "rms-vs-svd/" + vn;
    c.text = "ours has a lower RMS angle error than SVD on the " + vn + " variant";
    c.figures = fmt("ours %.2f deg, SVD+1 %.2f deg", om.rms_deg, sm.rms_deg);
    c.status = om.rms_deg < sm.rms_deg ? Claim::Status::Pass : Claim::Status::Fail;
    claims.push_back(c);
  }

  // Table 1: "In general, our algorithm is the best": higher mean |dot|, lower sd than every fit.
  {
    Claim c;
    c.id = "table1/" + vn;
    c.text = "table 1: ours has a higher mean |dot| and a lower sd than SVD, quadratic and cubic (" + vn + ")";
    c.figures = fmt("ours %.4f, %.4f", om.mean_absdot, om.sd_absdot);
    bool ok = true;
    for (const Scored& s : v.runs) {
      if (s.estimator->kind != Estimator::Kind::Baseline) continue;
      c.figures += fmt("; %s %.4f, %.4f", s.estimator->label.c_str(), s.overall.mean_absdot, s.overall.sd_absdot);
      ok = ok && om.mean_absdot > s.overall.mean_absdot && om.sd_absdot < s.overall.sd_absdot;
    }
    c.status = ok ? Claim::Status::Pass : Claim::Status::Fail;
    claims.push_back(c);
  }

  // "As in the test cases, all approaches do well when the local neighbourhood is flat. It is
  // when the surface curves that our approach is better."
  const auto split_ours = evaluation::normal_metrics_flat_split(ours->result.normals, v.c.truth, ours->result.shape,
                                                                v.c.eval_indices);
  const auto split_svd = evaluation::normal_metrics_flat_split(svd->result.normals, v.c.truth, ours->result.shape,
                                                               v.c.eval_indices);
  {
    Claim c;
    c.id = "curved-gain/" + vn;
    c.text = "it is when the surface curves that our approach is better: ours' gain in mean |dot| over SVD is larger "
             "on points we label not flat than on flat ones (" + vn + ")";
    const double gain_flat = split_ours[0].mean_absdot - split_svd[0].mean_absdot;
    const double gain_curved = split_ours[1].mean_absdot - split_svd[1].mean_absdot;
    c.figures = fmt("not flat (%zu points): %+.4f (ours %.4f, SVD+1 %.4f); flat (%zu): %+.4f (ours %.4f, SVD+1 %.4f)",
                    split_ours[1].n, gain_curved, split_ours[1].mean_absdot, split_svd[1].mean_absdot, split_ours[0].n,
                    gain_flat, split_ours[0].mean_absdot, split_svd[0].mean_absdot);
    if (split_ours[0].n < kMinClassPoints || split_ours[1].n < kMinClassPoints) {
      c.status = Claim::Status::Skip;
      c.figures += fmt("; fewer than %zu points in a group", kMinClassPoints);
    } else {
      c.status = gain_curved > gain_flat ? Claim::Status::Pass : Claim::Status::Fail;
    }
    claims.push_back(c);
  }
  if (v.variant == MeshVariant::Vertices || v.variant == MeshVariant::Uniform) {
    Claim c;
    c.id = "flat-all-good/" + vn;
    c.text = "all approaches do well when the local neighbourhood is flat: every method's mean |dot| on points we "
             "label flat is at least 0.98 (" + vn + ")";
    bool ok = split_ours[0].n >= kMinClassPoints;
    double worst = 1;
    std::string worst_name;
    for (const Scored& s : v.runs) {
      const auto sp = evaluation::normal_metrics_flat_split(s.result.normals, v.c.truth, ours->result.shape,
                                                            v.c.eval_indices);
      if (sp[0].mean_absdot < worst) {
        worst = sp[0].mean_absdot;
        worst_name = s.estimator->label;
      }
    }
    c.figures = fmt("%zu flat points; lowest: %s %.4f", split_ours[0].n, worst_name.c_str(), worst);
    c.status = !ok ? Claim::Status::Skip : worst >= 0.98 ? Claim::Status::Pass : Claim::Status::Fail;
    claims.push_back(c);

    // Figure 8: better than SVD in every curved class.
    Claim f;
    f.id = "fig8-classes/" + vn;
    f.text = "figure 8: ours has a higher mean |dot| than SVD in every non-flat class (with at least " +
             std::to_string(kMinClassPoints) + " scored points) (" + vn + ")";
    const auto by_ours =
        evaluation::normal_metrics_by_class(ours->result.normals, v.c.truth, ours->result.shape, v.c.eval_indices);
    const auto by_svd =
        evaluation::normal_metrics_by_class(svd->result.normals, v.c.truth, ours->result.shape, v.c.eval_indices);
    bool all = true;
    int compared = 0;
    for (int k = 1; k < kShapeClassCount; ++k) {
      const auto ks = static_cast<std::size_t>(k);
      if (by_ours[ks].n < kMinClassPoints) continue;
      ++compared;
      f.figures += fmt("%s%s (%zu): ours %.4f, SVD+1 %.4f", f.figures.empty() ? "" : "; ",
                       std::string(shape_name(static_cast<ShapeClass>(k))).c_str(), by_ours[ks].n,
                       by_ours[ks].mean_absdot, by_svd[ks].mean_absdot);
      all = all && by_ours[ks].mean_absdot > by_svd[ks].mean_absdot;
    }
    f.status = compared == 0 ? Claim::Status::Skip : all ? Claim::Status::Pass : Claim::Status::Fail;
    if (compared == 0) f.figures = "no non-flat class has enough points";
    claims.push_back(f);
  }
}

}  // namespace

int run_bench_mesh(const BenchMeshOptions& o) {
  const ReferenceSurface mesh = read_reference_surface(o.mesh);
  const std::vector<MeshVariant> variants = evaluation::parse_variants(o.variants);
  const std::vector<Estimator> estimators = evaluation::table1_estimators(o.params, !o.no_features);
  make_dir(o.out);
  const std::string mesh_name = o.mesh.stem().string();
  std::printf("onering bench mesh: %s: %zu vertices, %zu triangles (%zu degenerate dropped), bounding-box diagonal "
              "%.6g; N = %zu, scored subset <= %zu, %d thread(s)\n",
              o.mesh.string().c_str(), mesh.vertex_count(), mesh.face_count(), mesh.degenerate_faces_dropped,
              mesh.bounding_box_diagonal(), o.n, o.eval_n, threads_of(o.common));
  std::printf("methods: ours (k = %d, features %s)", o.params.k, features_name(o.params.features).c_str());
  for (const Estimator& e : estimators)
    if (e.kind == Estimator::Kind::Baseline || e.name != "ours")
      std::printf(", %s", e.label.c_str());
  std::printf("  [SVD+1, quad+1: one round of normal-based re-weighting, table 1's protocol]\n");

  evaluation::MeshCaseParams cp;
  cp.n = o.n;
  cp.seed = o.seed;
  cp.eval_n = o.eval_n;
  std::vector<VariantRun> done;
  for (const MeshVariant v : variants) {
    const std::string vn(evaluation::variant_name(v));
    VariantRun run{v, evaluation::make_mesh_case(mesh, v, cp), {}};
    if (o.write_cases) write_case(o.out, mesh_name + "_" + vn, run.c);
    run.runs = run_all(estimators, run.c.points, vn, o.common);
    for (Scored& s : run.runs)
      s.overall = evaluation::normal_metrics(s.result.normals, run.c.truth, run.c.eval_indices);
    std::printf("\n%s: %zu points, %zu scored", vn.c_str(), run.c.points.size(), run.c.eval_indices.size());
    if (run.c.noise_sigma > 0) std::printf(", noise sigma %.5f of the diagonal", run.c.noise_sigma);
    if (v == MeshVariant::Contour)
      std::printf(", %zu planes %.5f apart, %zu contours, spacing along %.5f", run.c.planes_hit, run.c.plane_spacing,
                  run.c.contours, run.c.along_spacing);
    std::printf("\n");
    print_table_header();
    for (const Scored& s : run.runs) print_table_row(s.estimator->label, s.overall, s.result.seconds);
    std::fflush(stdout);
    done.push_back(std::move(run));
  }

  // table1.csv
  {
    CsvFile csv(o.out / "table1.csv", std::string("mesh,variant,n_points,method,") + kMetricsHeader + ",seconds");
    for (const VariantRun& v : done)
      for (const Scored& s : v.runs)
        csv.row(mesh_name, evaluation::variant_name(v.variant), v.c.points.size(), s.estimator->name,
                metrics_csv(s.overall), fmt("%.3f", s.result.seconds));
    csv.close();
  }
  // by_class.csv: figure 8, every method grouped by our classes (of ours, and of ours with features)
  {
    CsvFile csv(o.out / "by_class.csv", std::string("mesh,variant,classes_from,class,method,") + kMetricsHeader);
    for (const VariantRun& v : done)
      for (const Scored& labels : v.runs) {
        if (labels.estimator->kind != Estimator::Kind::Ours) continue;
        for (const Scored& s : v.runs) {
          const auto by = evaluation::normal_metrics_by_class(s.result.normals, v.c.truth, labels.result.shape,
                                                              v.c.eval_indices);
          for (int k = 0; k < kShapeClassCount; ++k) {
            if (by[static_cast<std::size_t>(k)].n == 0) continue;
            csv.row(mesh_name, evaluation::variant_name(v.variant), labels.estimator->name,
                    shape_name(static_cast<ShapeClass>(k)), s.estimator->name,
                    metrics_csv(by[static_cast<std::size_t>(k)]));
          }
        }
      }
    csv.close();
  }
  // figure 8 on stdout: mean |dot| per class (classes of ours), for the vertices variant or the first one
  for (const VariantRun& v : done) {
    if (v.variant != MeshVariant::Vertices && &v != &done.front()) continue;
    const Scored* ours = find(v.runs, "ours_features");
    if (ours == nullptr) ours = find(v.runs, "ours");
    if (ours == nullptr) continue;
    std::printf("\nfigure 8 (%s): mean |dot| by our class (%s labels; n = scored points)\n",
                std::string(evaluation::variant_name(v.variant)).c_str(), ours->estimator->label.c_str());
    std::printf("  %-10s", "method");
    std::array<std::size_t, kShapeClassCount> counts{};
    const auto by0 = evaluation::normal_metrics_by_class(ours->result.normals, v.c.truth, ours->result.shape,
                                                         v.c.eval_indices);
    for (int k = 0; k < kShapeClassCount; ++k) {
      counts[static_cast<std::size_t>(k)] = by0[static_cast<std::size_t>(k)].n;
      if (counts[static_cast<std::size_t>(k)] > 0)
        std::printf(" %14s", fmt("%s %zu", std::string(shape_name(static_cast<ShapeClass>(k))).c_str(),
                                 counts[static_cast<std::size_t>(k)]).c_str());
    }
    std::printf("\n");
    for (const Scored& s : v.runs) {
      const auto by =
          evaluation::normal_metrics_by_class(s.result.normals, v.c.truth, ours->result.shape, v.c.eval_indices);
      std::printf("  %-10s", s.estimator->label.c_str());
      for (int k = 0; k < kShapeClassCount; ++k)
        if (counts[static_cast<std::size_t>(k)] > 0)
          std::printf(" %14.4f", by[static_cast<std::size_t>(k)].mean_absdot);
      std::printf("\n");
    }
    if (v.variant == MeshVariant::Vertices) break;
  }

  std::vector<Claim> claims;
  for (const VariantRun& v : done) mesh_claims(v, claims);
  const int fails = report_claims(claims, o.out);
  std::printf("wrote %s, %s, %s\n", (o.out / "table1.csv").string().c_str(), (o.out / "by_class.csv").string().c_str(),
              (o.out / "claims.csv").string().c_str());
  return o.strict && fails > 0 ? kBadInput : kOk;
}

// ---------------------------------------------------------------------------------------------
// bench noise

namespace {

// The paper's figure 10 caption: "Model error as noise increases".
constexpr double kPaperModelError[] = {0.035, 0.042, 0.047, 0.051, 0.055, 0.058};

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (const char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

// Draws noise.png with matplotlib when it is there; else says how.
void plot_noise(const std::filesystem::path& dir, bool quiet) {
  const std::filesystem::path script = find_script("plot_noise.py");
  const std::string cmd = std::string(kPython) + " " + shell_quote(script.string()) + " " + shell_quote(dir.string());
  const bool have = std::filesystem::is_regular_file(script) &&
                    std::system((std::string(kPython) + " -c 'import matplotlib' >/dev/null 2>&1").c_str()) == 0;
  if (!have) {
    std::printf("plot: matplotlib (Debian: python3-matplotlib) or %s not found; draw it with:\n  %s\n",
                script.string().c_str(), cmd.c_str());
    return;
  }
  const int rc = std::system((cmd + (quiet ? " >/dev/null 2>&1" : " 1>&2")).c_str());
  if (rc != 0) std::printf("plot: '%s' failed (exit %d)\n", cmd.c_str(), rc);
  else std::printf("wrote %s\n", (dir / "noise.png").string().c_str());
}

// Mean of v over the points of group 0 (flat), 1 (not flat) or 2 (all).
double mean_of(const std::vector<double>& v, const std::vector<ShapeClass>& cls, int group) {
  double s = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const bool flat = cls[i] == ShapeClass::Flat;
    if (group == 0 && !flat) continue;
    if (group == 1 && flat) continue;
    s += v[i];
    ++n;
  }
  return n ? s / static_cast<double>(n) : 0.0;
}

}  // namespace

int run_bench_noise(const BenchNoiseOptions& o) {
  const ReferenceSurface mesh = evaluation::normalised_mesh(read_reference_surface(o.mesh));
  make_dir(o.out);
  // The points: the mesh's vertices; the truth: the clean mesh's area-weighted normals.
  std::vector<Eigen::Vector3d> clean, truth;
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
    if (mesh.has_vertex_normal(v)) {
      clean.push_back(mesh.positions[v]);
      truth.push_back(mesh.vertex_normals[v]);
    }
  const double edge = mesh.mean_edge_length();
  const std::vector<Estimator> estimators = evaluation::table1_estimators(o.params, false);
  std::printf("onering bench noise: %s: %zu points (the mesh's vertices), mean edge length %.6g (diagonal 1); "
              "Gaussian noise sigma = step x %.4g x mean edge length per coordinate, steps 0..%d; %d thread(s)\n",
              o.mesh.string().c_str(), clean.size(), edge, o.step, o.steps, threads_of(o.common));

  // One standard-normal draw per coordinate, scaled per step: step s moves every point by
  // s * sigma_1 * z (docs/decisions.md, "Noise sweep").
  const std::vector<Eigen::Vector3d> z = evaluation::gaussian_vectors(clean.size(), o.seed);

  std::vector<ShapeClass> clean_classes;
  struct StepRow {
    int step;
    double sigma;
    std::vector<Scored> runs;
    std::array<double, 3> model_error{};  // all, flat, not flat
  };
  std::vector<StepRow> rows;
  for (int s = 0; s <= o.steps; ++s) {
    const double sigma = s * o.step * edge;
    PointSet pts;
    pts.positions.resize(clean.size());
    for (std::size_t i = 0; i < clean.size(); ++i) pts.positions[i] = clean[i] + sigma * z[i];
    StepRow r{s, sigma, run_all(estimators, pts, fmt("step %d", s), o.common), {}};
    const Scored* ours = find(r.runs, "ours");
    if (s == 0) clean_classes = ours->result.shape;
    r.model_error = {mean_of(ours->result.noise_score, clean_classes, 2), mean_of(ours->result.noise_score, clean_classes, 0),
                     mean_of(ours->result.noise_score, clean_classes, 1)};
    rows.push_back(std::move(r));
  }
  std::size_t n_flat = 0;
  for (const ShapeClass c : clean_classes) n_flat += c == ShapeClass::Flat;
  const double flat_pct = 100.0 * static_cast<double>(n_flat) / static_cast<double>(clean_classes.size());
  std::printf("\nour analysis of the clean mesh: %.1f%% flat, %.1f%% not flat (paper's gargoyle: 63%% / 37%%)\n",
              flat_pct, 100.0 - flat_pct);

  // noise.csv and the table
  CsvFile csv(o.out / "noise.csv",
          std::string("mesh,step,sigma_over_edge,sigma,method,group,") + kMetricsHeader + ",mean_error,seconds");
  const std::string mesh_name = o.mesh.stem().string();
  std::printf("mean angle error in degrees (flat / not flat by our clean analysis); model error = mean e_s of ours\n");
  std::printf("  %-4s %9s", "step", "sigma/edge");
  for (const Scored& s : rows.front().runs) std::printf(" %17s", s.estimator->label.c_str());
  std::printf(" %12s %7s\n", "model error", "paper");
  std::map<std::string, std::vector<std::array<NormalMetrics, 2>>> split_of;
  for (const StepRow& r : rows) {
    std::printf("  %-4d %9.4f", r.step, r.step * o.step);
    for (const Scored& s : r.runs) {
      const NormalMetrics all = evaluation::normal_metrics(s.result.normals, truth);
      const auto sp = evaluation::normal_metrics_flat_split(s.result.normals, truth, clean_classes);
      split_of[s.estimator->name].push_back(sp);
      const std::string common = fmt("%s,%d,%.6g,%.6g,%s", mesh_name.c_str(), r.step, r.step * o.step, r.sigma,
                                     s.estimator->name.c_str());
      csv.row(common, "all", metrics_csv(all), fmt("%.6f,%.3f", all.mean_error, s.result.seconds));
      csv.row(common, "flat", metrics_csv(sp[0]), fmt("%.6f,%.3f", sp[0].mean_error, s.result.seconds));
      csv.row(common, "not_flat", metrics_csv(sp[1]), fmt("%.6f,%.3f", sp[1].mean_error, s.result.seconds));
      std::printf(" %17s", fmt("%.2f / %.2f", sp[0].mean_deg, sp[1].mean_deg).c_str());
    }
    const bool has_paper = r.step >= 1 && r.step <= 6;
    std::printf(" %12.4f %7s\n", r.model_error[0],
                has_paper ? fmt("%.3f", kPaperModelError[r.step - 1]).c_str() : "");
  }
  csv.close();
  {
    CsvFile me(o.out / "model_error.csv", "mesh,step,sigma_over_edge,model_error_all,model_error_flat,model_error_not_flat,"
                                      "paper_model_error");
    for (const StepRow& r : rows)
      me.row(mesh_name, r.step, fmt("%.6g", r.step * o.step), fmt("%.6f", r.model_error[0]),
             fmt("%.6f", r.model_error[1]), fmt("%.6f", r.model_error[2]),
             r.step >= 1 && r.step <= 6 ? fmt("%.3f", kPaperModelError[r.step - 1]) : std::string());
    me.close();
  }
  std::printf("wrote %s, %s\n", (o.out / "noise.csv").string().c_str(), (o.out / "model_error.csv").string().c_str());
  if (!o.no_plot) plot_noise(o.out, o.common.quiet);

  // Claims: "our approach out-performed both the SVD and the (global) Delaunay approach ...
  // particularly true for non-flat regions"; the model error rises with the noise.
  std::vector<Claim> claims;
  const auto& ours = split_of["ours"];
  const auto& svd = split_of["svd_rw1"];
  for (int g = 1; g >= 0; --g) {
    Claim c;
    const char* group = g == 1 ? "not flat" : "flat";
    c.id = std::string("fig10-vs-svd/") + (g == 1 ? "not-flat" : "flat");
    c.text = std::string("figure 10: ours has a lower average normal error than SVD at every noise step on ") + group +
             " points";
    bool ok = true;
    for (std::size_t s = 0; s < ours.size(); ++s) {
      const double a = ours[s][static_cast<std::size_t>(g)].mean_deg, b = svd[s][static_cast<std::size_t>(g)].mean_deg;
      c.figures += fmt("%s%zu: %.2f vs %.2f", s ? "; " : "step ", s, a, b);
      ok = ok && a < b;
    }
    c.figures += " deg (ours vs SVD+1)";
    c.status = ours.empty() || ours[0][static_cast<std::size_t>(g)].n < kMinClassPoints ? Claim::Status::Skip
               : ok                                                                      ? Claim::Status::Pass
                                                                                         : Claim::Status::Fail;
    claims.push_back(c);
  }
  {
    Claim c;
    c.id = "fig10-advantage-curved";
    c.text = "figure 10: ours' advantage over SVD is larger on not-flat than on flat points (mean over the noisy steps)";
    double adv_flat = 0, adv_curved = 0;
    for (std::size_t s = 1; s < ours.size(); ++s) {
      adv_flat += svd[s][0].mean_deg - ours[s][0].mean_deg;
      adv_curved += svd[s][1].mean_deg - ours[s][1].mean_deg;
    }
    const double steps = std::max<double>(1, static_cast<double>(ours.size()) - 1);
    c.figures = fmt("not flat: %.2f deg, flat: %.2f deg", adv_curved / steps, adv_flat / steps);
    const bool groups = !ours.empty() && ours[0][0].n >= kMinClassPoints && ours[0][1].n >= kMinClassPoints;
    c.status = ours.size() < 2 || !groups ? Claim::Status::Skip
               : adv_curved > adv_flat    ? Claim::Status::Pass
                                          : Claim::Status::Fail;
    claims.push_back(c);
  }
  {
    Claim c;
    c.id = "fig10-model-error-rises";
    c.text = "figure 10: the model error rises with every noise step (paper: 0.035 .. 0.058)";
    bool ok = rows.size() >= 2;
    for (std::size_t s = 0; s < rows.size(); ++s) {
      c.figures += fmt("%s%.4f", s ? ", " : "", rows[s].model_error[0]);
      if (s > 0) ok = ok && rows[s].model_error[0] > rows[s - 1].model_error[0];
    }
    c.status = rows.size() < 2 ? Claim::Status::Skip : ok ? Claim::Status::Pass : Claim::Status::Fail;
    claims.push_back(c);
  }
  const int fails = report_claims(claims, o.out);
  return o.strict && fails > 0 ? kBadInput : kOk;
}

}  // namespace onering::cli
