// onering bench noise MESH: the paper's figure 10. Gaussian noise added to the mesh's vertices in
// steps, normals scored against the clean mesh's area-weighted normals, split into the points our
// analysis of the clean mesh labels flat / not flat (noise.csv, model_error.csv, noise.png).
// Claims are stated as the paper states them; one that does not hold is printed as FAIL with its
// figures (and --strict then exits 1).

#include "bench_report.hpp"
#include "bench_scoring.hpp"
#include "cmd_common.hpp"
#include "commands.hpp"

#include "onering/evaluation/mesh_cases.hpp"
#include "onering/evaluation/normal_metrics.hpp"
#include "onering/evaluation/reference_surface.hpp"

#include <array>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

namespace onering::cli {

using evaluation::Estimator;
using evaluation::NormalMetrics;

namespace {

// The paper's figure 10 caption: "Model error as noise increases".
constexpr double kPaperModelError[] = {0.035, 0.042, 0.047, 0.051, 0.055, 0.058};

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
  make_output_dir(o.out);
  // The points: the mesh's vertices; the truth: the clean mesh's area-weighted normals.
  std::vector<Eigen::Vector3d> clean, truth;
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
    if (mesh.has_vertex_normal(v)) {
      clean.push_back(mesh.positions[v]);
      truth.push_back(mesh.vertex_normals[v]);
    }
  const double edge = mesh.mean_edge_length();
  const std::vector<Estimator> estimators = evaluation::table1_estimators(o.params, false);
  std::printf(
      "onering bench noise: %s: %zu points (the mesh's vertices), mean edge length %.6g (diagonal 1); "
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
    r.model_error = {mean_of(ours->result.noise_score, clean_classes, 2),
                     mean_of(ours->result.noise_score, clean_classes, 0),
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
      const std::string common =
          fmt("%s,%d,%.6g,%.6g,%s", mesh_name.c_str(), r.step, r.step * o.step, r.sigma, s.estimator->name.c_str());
      csv.row(common, "all", metrics_csv(all), fmt("%.6f,%.3f", all.mean_error, s.result.seconds));
      csv.row(common, "flat", metrics_csv(sp[0]), fmt("%.6f,%.3f", sp[0].mean_error, s.result.seconds));
      csv.row(common, "not_flat", metrics_csv(sp[1]), fmt("%.6f,%.3f", sp[1].mean_error, s.result.seconds));
      std::printf(" %17s", fmt("%.2f / %.2f", sp[0].mean_deg, sp[1].mean_deg).c_str());
    }
    const bool has_paper = r.step >= 1 && r.step <= 6;
    std::printf(" %12.4f %7s\n", r.model_error[0], has_paper ? fmt("%.3f", kPaperModelError[r.step - 1]).c_str() : "");
  }
  csv.close();
  {
    CsvFile me(o.out / "model_error.csv",
               "mesh,step,sigma_over_edge,model_error_all,model_error_flat,model_error_not_flat,"
               "paper_model_error");
    for (const StepRow& r : rows)
      me.row(mesh_name, r.step, fmt("%.6g", r.step * o.step), fmt("%.6f", r.model_error[0]),
             fmt("%.6f", r.model_error[1]), fmt("%.6f", r.model_error[2]),
             r.step >= 1 && r.step <= 6 ? fmt("%.3f", kPaperModelError[r.step - 1]) : std::string());
    me.close();
  }
  std::printf("wrote %s, %s\n", (o.out / "noise.csv").string().c_str(), (o.out / "model_error.csv").string().c_str());
  if (!o.no_plot && run_plot_script("plot_noise.py", o.out, o.common.quiet, "plot"))
    std::printf("wrote %s\n", (o.out / "noise.png").string().c_str());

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
    c.status = Claim::verdict(ok, !ours.empty() && ours[0][static_cast<std::size_t>(g)].n >= kMinClassPoints);
    claims.push_back(c);
  }
  {
    Claim c;
    c.id = "fig10-advantage-curved";
    c.text =
        "figure 10: ours' advantage over SVD is larger on not-flat than on flat points (mean over the noisy steps)";
    double adv_flat = 0, adv_curved = 0;
    for (std::size_t s = 1; s < ours.size(); ++s) {
      adv_flat += svd[s][0].mean_deg - ours[s][0].mean_deg;
      adv_curved += svd[s][1].mean_deg - ours[s][1].mean_deg;
    }
    const double steps = std::max<double>(1, static_cast<double>(ours.size()) - 1);
    c.figures = fmt("not flat: %.2f deg, flat: %.2f deg", adv_curved / steps, adv_flat / steps);
    const bool groups = !ours.empty() && ours[0][0].n >= kMinClassPoints && ours[0][1].n >= kMinClassPoints;
    c.status = Claim::verdict(adv_curved > adv_flat, ours.size() >= 2 && groups);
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
    c.status = Claim::verdict(ok, rows.size() >= 2);
    claims.push_back(c);
  }
  const int fails = report_claims(claims, o.out);
  return o.strict && fails > 0 ? kBadInput : kOk;
}

}  // namespace onering::cli
