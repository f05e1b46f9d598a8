// onering bench mesh MESH: the paper's real-data comparison (section 7.2). Makes the referee's
// variants of one triangle mesh (evaluation/mesh_cases), runs ours and the fitting baselines with
// table 1's protocol, and writes table 1 (table1.csv), figure 8 (by_class.csv) and the claims it
// checks (claims.csv). Claims are stated as the paper states them; one that does not hold is
// printed as FAIL with its figures (and --strict then exits 1). Figure 10 is cmd_bench_noise.cpp.

#include "bench_report.hpp"
#include "bench_scoring.hpp"
#include "cmd_common.hpp"
#include "commands.hpp"
#include "progress.hpp"

#include "onering/core/error.hpp"
#include "onering/core/knn_index.hpp"
#include "onering/evaluation/estimators.hpp"
#include "onering/evaluation/mesh_cases.hpp"
#include "onering/evaluation/normal_metrics.hpp"
#include "onering/evaluation/reference_surface.hpp"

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
  write_vectors(dir / (name + ".xyz"), c.points.positions);
  write_vectors(dir / (name + ".normals"), c.truth);
  std::ofstream idx(dir / (name + ".eval_idx"));
  for (const std::uint32_t i : c.eval_indices) idx << i << '\n';
  idx.close();
  if (!idx) throw InputError((dir / name).string() + ".eval_idx: cannot write file");
}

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
    c.status = Claim::verdict(om.rms_deg < sm.rms_deg);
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
    c.status = Claim::verdict(ok);
    claims.push_back(c);
  }

  // "As in the test cases, all approaches do well when the local neighbourhood is flat. It is
  // when the surface curves that our approach is better."
  const auto split_ours =
      evaluation::normal_metrics_flat_split(ours->result.normals, v.c.truth, ours->result.shape, v.c.eval_indices);
  const auto split_svd =
      evaluation::normal_metrics_flat_split(svd->result.normals, v.c.truth, ours->result.shape, v.c.eval_indices);
  {
    Claim c;
    c.id = "curved-gain/" + vn;
    c.text =
        "it is when the surface curves that our approach is better: ours' gain in mean |dot| over SVD is larger "
        "on points we label not flat than on flat ones (" +
        vn + ")";
    const double gain_flat = split_ours[0].mean_absdot - split_svd[0].mean_absdot;
    const double gain_curved = split_ours[1].mean_absdot - split_svd[1].mean_absdot;
    c.figures = fmt("not flat (%zu points): %+.4f (ours %.4f, SVD+1 %.4f); flat (%zu): %+.4f (ours %.4f, SVD+1 %.4f)",
                    split_ours[1].n, gain_curved, split_ours[1].mean_absdot, split_svd[1].mean_absdot, split_ours[0].n,
                    gain_flat, split_ours[0].mean_absdot, split_svd[0].mean_absdot);
    if (split_ours[0].n < kMinClassPoints || split_ours[1].n < kMinClassPoints) {
      c.status = Claim::Status::Skip;
      c.figures += fmt("; fewer than %zu points in a group", kMinClassPoints);
    } else {
      c.status = Claim::verdict(gain_curved > gain_flat);
    }
    claims.push_back(c);
  }
  if (v.variant == MeshVariant::Vertices || v.variant == MeshVariant::Uniform) {
    Claim c;
    c.id = "flat-all-good/" + vn;
    c.text =
        "all approaches do well when the local neighbourhood is flat: every method's mean |dot| on points we "
        "label flat is at least 0.98 (" +
        vn + ")";
    bool ok = split_ours[0].n >= kMinClassPoints;
    double worst = 1;
    std::string worst_name;
    for (const Scored& s : v.runs) {
      const auto sp =
          evaluation::normal_metrics_flat_split(s.result.normals, v.c.truth, ours->result.shape, v.c.eval_indices);
      if (sp[0].mean_absdot < worst) {
        worst = sp[0].mean_absdot;
        worst_name = s.estimator->label;
      }
    }
    c.figures = fmt("%zu flat points; lowest: %s %.4f", split_ours[0].n, worst_name.c_str(), worst);
    c.status = Claim::verdict(worst >= 0.98, ok);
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
    f.status = Claim::verdict(all, compared > 0);
    if (compared == 0) f.figures = "no non-flat class has enough points";
    claims.push_back(f);
  }
}

}  // namespace

int run_bench_mesh(const BenchMeshOptions& o) {
  const ReferenceSurface mesh = read_reference_surface(o.mesh);
  const std::vector<MeshVariant> variants = evaluation::parse_variants(o.variants);
  const std::vector<Estimator> estimators = evaluation::table1_estimators(o.params, !o.no_features);
  make_output_dir(o.out);
  const std::string mesh_name = o.mesh.stem().string();
  std::printf(
      "onering bench mesh: %s: %zu vertices, %zu triangles (%zu degenerate dropped), bounding-box diagonal "
      "%.6g; N = %zu, scored subset <= %zu, %d thread(s)\n",
      o.mesh.string().c_str(), mesh.vertex_count(), mesh.face_count(), mesh.degenerate_faces_dropped,
      mesh.bounding_box_diagonal(), o.n, o.eval_n, threads_of(o.common));
  std::printf("methods: ours (k = %d, features %s)", o.params.k, features_name(o.params.features).c_str());
  for (const Estimator& e : estimators)
    if (e.kind == Estimator::Kind::Baseline || e.name != "ours") std::printf(", %s", e.label.c_str());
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
          const auto by =
              evaluation::normal_metrics_by_class(s.result.normals, v.c.truth, labels.result.shape, v.c.eval_indices);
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
    const auto by0 =
        evaluation::normal_metrics_by_class(ours->result.normals, v.c.truth, ours->result.shape, v.c.eval_indices);
    for (int k = 0; k < kShapeClassCount; ++k) {
      counts[static_cast<std::size_t>(k)] = by0[static_cast<std::size_t>(k)].n;
      if (counts[static_cast<std::size_t>(k)] > 0)
        std::printf(" %14s", fmt("%s %zu", std::string(shape_name(static_cast<ShapeClass>(k))).c_str(),
                                 counts[static_cast<std::size_t>(k)])
                                 .c_str());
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

}  // namespace onering::cli
