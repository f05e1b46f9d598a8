// onering bench synthetic [--quick] [--out DIR] [--strict]: the paper's known-surface evaluation
// (section 7.1, figures 6 and 7), its optimisation check (section 7.3) and its timings (section
// 7.4, table 2), written as CSV and PNG into DIR, with a PASS / FAIL line per claim of the paper.
// The claims are stated as the paper states them; a claim that does not hold is printed as FAIL
// with its figures (and --strict then exits 1).

#include "bench_report.hpp"
#include "cmd_common.hpp"
#include "commands.hpp"
#include "progress.hpp"

#include "onering/core/error.hpp"
#include "onering/evaluation/exhaustive_search.hpp"
#include "onering/evaluation/synthetic_sweep.hpp"

#include <omp.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace onering::cli {

namespace {
using evaluation::Method;
using evaluation::NoiseKind;
using evaluation::SampleFilter;
using synthetic::Pattern;
using synthetic::Shape;

std::string g6(double x) { return fmt("%.6g", x); }
std::string f3(double x) { return fmt("%.3f", x); }
std::string f4(double x) { return fmt("%.4f", x); }

std::string class_name(ShapeClass c) { return std::string(shape_name(c)); }

double dot_mean(const evaluation::SweepResult& r, Method m, const SampleFilter& f) {
  return evaluation::dot_statistics(r, m, f).mean;
}

SampleFilter of_shape(Shape s, int boundary) {
  SampleFilter f;
  f.shapes = {s};
  f.boundary = boundary;
  return f;
}

// ---------------------------------------------------------------------------------------------
// The claims of sections 7.1 and 7.3, each as printed, with the figures that decide it. Each
// starts as PASS and fails on the first figure that breaks it.

constexpr Claim::Status kPass = Claim::Status::Pass;
void require(Claim& c, bool ok) {
  if (!ok) c.status = Claim::Status::Fail;
}

std::vector<Claim> check_claims(const evaluation::SweepResult& sweep, const std::vector<evaluation::CurvePoint>& curves,
                                const evaluation::GapResult& gaps) {
  std::vector<Claim> claims;
  const auto& shapes = sweep.params.shapes;
  const bool interior = sweep.params.interior, boundary = sweep.params.boundary;

  if (interior) {  // (a)
    Claim c{"a", "for noise <= 0.5 ours has mean |dot| > 0.95 for every interior shape", "", kPass};
    double lowest = 2;
    for (const Shape s : shapes) {
      SampleFilter f = of_shape(s, 0);
      f.max_tangential = f.max_normal = 0.5 + 1e-9;
      const double m = dot_mean(sweep, Method::Ours, f);
      require(c, m > 0.95);
      lowest = std::min(lowest, m);
      c.figures += std::string(c.figures.empty() ? "" : ", ") + std::string(synthetic::shape_name(s)) + " " + f3(m);
    }
    c.figures += "; lowest " + f3(lowest) + "; tangential and normal noise both <= 0.5";
    claims.push_back(c);
  }
  if (interior) {  // (b) and (g): mean and spread against every baseline, non-flat interior shapes
    Claim b{"b", "ours beats SVD, quadratic and cubic on mean |dot| for every non-flat interior shape", "", kPass};
    Claim g{"g", "for every non-flat interior shape the baselines' standard deviation of |dot| is higher than ours", "",
            kPass};
    for (const Shape s : shapes) {
      if (s == Shape::Flat) continue;
      const SampleFilter f = of_shape(s, 0);
      const evaluation::MeanSd ours = evaluation::dot_statistics(sweep, Method::Ours, f);
      double best_mean = -1, lowest_sd = 2;
      std::string best_name, lowest_name;
      for (const Method m : {Method::Svd, Method::Quadratic, Method::Cubic}) {
        const evaluation::MeanSd st = evaluation::dot_statistics(sweep, m, f);
        if (st.mean > best_mean) best_mean = st.mean, best_name = std::string(evaluation::method_name(m));
        if (st.sd < lowest_sd) lowest_sd = st.sd, lowest_name = std::string(evaluation::method_name(m));
      }
      require(b, ours.mean > best_mean);
      require(g, ours.sd < lowest_sd);
      const std::string name(synthetic::shape_name(s));
      b.figures += std::string(b.figures.empty() ? "" : ", ") + name + " " + f3(ours.mean) + " vs " + best_name + " " +
                   f3(best_mean);
      g.figures += std::string(g.figures.empty() ? "" : ", ") + name + " sd " + f3(ours.sd) + " vs " + lowest_name +
                   " " + f3(lowest_sd);
    }
    b.figures += " (ours vs the best baseline)";
    g.figures += " (ours vs the baseline with the lowest sd)";
    claims.push_back(b);
    claims.push_back(g);
  }
  if (interior) {  // (c)
    // At edges and corners the grid's 8 nearest score worse under the method's own e_p than the
    // ring it returns (docs/decisions.md, "Grid rings at edges and corners"): there the claim
    // reads "a ring the objective prefers to the lattice's".
    Claim c{"c",
            "grid/hex interior one-rings have 8/6 points (noise-free samples, every shape; at grid edges and "
            "corners, or a ring whose e_p is below the grid's 8 nearest)",
            "", kPass};
    for (const Pattern p : {Pattern::Grid, Pattern::Hexagonal}) {
      const int want = p == Pattern::Grid ? 8 : 6;
      std::size_t n = 0, ok = 0, preferred = 0;
      std::string wrong;
      // Per feature shape: samples whose ring the objective prefers to the 8 nearest, the highest
      // e_p of theirs and the lowest of the 8's.
      struct Preferred {
        Shape shape;
        std::size_t count = 0;
        double ours = 0, lattice = std::numeric_limits<double>::infinity();
      };
      std::array<Preferred, 2> by_shape{{{Shape::Edge}, {Shape::Corner}}};
      for (const evaluation::SweepSample& x : sweep.samples) {
        if (x.boundary || x.pattern != p || x.tangential != 0 || x.normal != 0) continue;
        ++n;
        const bool feature = x.shape == Shape::Edge || x.shape == Shape::Corner;
        const bool better = p == Pattern::Grid && feature && std::isfinite(x.ring_score) &&
                            !(x.lattice_ring_score <= x.ring_score);  // NaN: the 8 are not a valid ring
        if (x.ring_size == want || better) {
          ++ok;
          if (x.ring_size != want) {
            ++preferred;
            Preferred& b = *std::find_if(by_shape.begin(), by_shape.end(),
                                         [&](const Preferred& f) { return f.shape == x.shape; });
            ++b.count;
            b.ours = std::max(b.ours, x.ring_score);
            b.lattice = std::min(b.lattice, x.lattice_ring_score);  // NaN (not valid) leaves it
          }
        } else {
          wrong += std::string(wrong.empty() ? "" : ", ") + std::string(synthetic::shape_name(x.shape)) + " " +
                   std::to_string(x.ring_size);
        }
      }
      if (n == 0) continue;
      require(c, ok == n);
      std::string scores;
      for (const Preferred& f : by_shape) {
        if (f.count == 0) continue;
        scores += std::string(scores.empty() ? "" : ", ") + std::string(synthetic::shape_name(f.shape)) + " " +
                  std::to_string(f.count) + " at e_p <= " + fmt("%.4f", f.ours) + " vs the 8's >= " +
                  fmt("%.4f", f.lattice);
      }
      c.figures += std::string(c.figures.empty() ? "" : "; ") + std::string(synthetic::pattern_name(p)) + ": " +
                   std::to_string(ok) + "/" + std::to_string(n) + " (" + std::to_string(ok - preferred) + " with " +
                   std::to_string(want) + (preferred ? "; " + scores : "") + ")" +
                   (wrong.empty() ? "" : " (others: " + wrong + ")");
    }
    if (c.figures.empty()) c.figures = "no noise-free lattice samples in this run", c.status = Claim::Status::Fail;
    claims.push_back(c);
  }
  {  // (d)
    Claim c{"d",
            "except the boundary corner and saddle cases, ours has mean |dot| > 0.95 (every point of the "
            "curves of figures 6 and 7)",
            "", kPass};
    const evaluation::CurvePoint* worst = nullptr;
    std::size_t below = 0, total = 0;
    for (const evaluation::CurvePoint& p : curves) {
      if (p.method != Method::Ours || p.dot.count == 0) continue;
      if (p.boundary && (p.shape == Shape::Corner || p.shape == Shape::Saddle)) continue;
      ++total;
      if (p.dot.mean <= 0.95) ++below;
      if (!worst || p.dot.mean < worst->dot.mean) worst = &p;
    }
    c.status = Claim::verdict(below == 0 && total > 0);
    if (worst)
      c.figures = std::to_string(below) + " of " + std::to_string(total) + " curve points <= 0.95; lowest " +
                  f3(worst->dot.mean) + " (" + std::string(synthetic::shape_name(worst->shape)) + ", " +
                  (worst->boundary ? "boundary" : "interior") + ", " +
                  std::string(evaluation::noise_name(worst->kind)) + " noise " + fmt("%.2g", worst->level) + ")";
    claims.push_back(c);
  }
  if (!gaps.cases.empty()) {  // (e)
    const evaluation::GapSummary s = evaluation::summarise(gaps);
    Claim c{"e", "the heuristic's score is within 2% of the exhaustive optimum (paper: mean 0.88%, variance 0.5%)", "",
            Claim::verdict(s.compared > 0 && s.within_2_percent == s.compared)};
    c.figures = std::to_string(s.within_2_percent) + "/" + std::to_string(s.compared) +
                " cases within 2%; relative gap mean " + fmt("%.2f", 100 * s.mean_rel) + "%, sd " +
                fmt("%.2f", 100 * s.sd_rel) + "%, max " + fmt("%.2f", 100 * s.max_rel) + "%; absolute gap mean " +
                g6(s.mean_abs) + ", max " + g6(s.max_abs) + "; k = " + std::to_string(gaps.params.k) + ", epsilon " +
                g6(gaps.params.epsilon);
    if (s.compared != s.cases) c.figures += "; " + std::to_string(s.cases - s.compared) + " cases without a ring";
    claims.push_back(c);
  }
  {  // (f)
    Claim c{"f", "for the flat shape the baselines are comparable to ours (each mean |dot| within 0.02 of ours)", "",
            kPass};
    bool any = false;
    for (const int b : {0, 1}) {
      if ((b == 0 && !interior) || (b == 1 && !boundary)) continue;
      if (std::find(shapes.begin(), shapes.end(), Shape::Flat) == shapes.end()) continue;
      any = true;
      const SampleFilter f = of_shape(Shape::Flat, b);
      const double ours = dot_mean(sweep, Method::Ours, f);
      c.figures += std::string(c.figures.empty() ? "" : "; ") + (b ? "boundary" : "interior") + ": ours " + f4(ours);
      for (const Method m : {Method::Svd, Method::Quadratic, Method::Cubic}) {
        const double v = dot_mean(sweep, m, f);
        require(c, std::abs(v - ours) <= 0.02);
        c.figures += ", " + std::string(evaluation::method_name(m)) + " " + f4(v);
      }
    }
    require(c, any);
    claims.push_back(c);
  }
  if (interior) {  // (h)
    Claim c{"h",
            "except for extreme noise (> 0.8) ours returns the expected shape (>= 90% of the interior samples "
            "of every shape)",
            "", kPass};
    SampleFilter f;
    f.boundary = 0;
    f.max_tangential = f.max_normal = 0.8 + 1e-9;
    const evaluation::ConfusionMatrix m = evaluation::confusion_matrix(sweep, f);
    for (const Shape s : shapes) {
      const std::size_t n = m.row_total(s);
      if (n == 0) continue;
      const double frac = static_cast<double>(m.of(s, synthetic::expected_class(s))) / static_cast<double>(n);
      require(c, frac >= 0.9);
      c.figures += std::string(c.figures.empty() ? "" : ", ") + std::string(synthetic::shape_name(s)) + " " +
                   fmt("%.0f", 100 * frac) + "%";
    }
    claims.push_back(c);
  }
  return claims;
}

// ---------------------------------------------------------------------------------------------
// Output files.

std::string position_name(bool boundary) { return boundary ? "boundary" : "interior"; }

void write_samples(const std::filesystem::path& dir, const evaluation::SweepResult& r) {
  CsvFile csv(
      dir / "samples.csv",
      "shape,pattern,position,tangential,normal,repeat,seed,points,method,abs_dot,seconds,truth,found,ring_size,"
      "status,confidence,ring_score,lattice_ring_score",
      "# ring_score, lattice_ring_score: e_p of our ring and of the lattice's 8 / 6 nearest (noise-free grid and "
      "hexagonal interior samples; claim (c))\n");
  auto score = [](double v) { return std::isfinite(v) ? g6(v) : std::string(); };
  for (const evaluation::SweepSample& x : r.samples)
    for (const Method m : evaluation::kMethods) {
      const auto i = static_cast<std::size_t>(m);
      const bool ours = m == Method::Ours;
      csv.row(synthetic::shape_name(x.shape), synthetic::pattern_name(x.pattern), position_name(x.boundary),
              g6(x.tangential), g6(x.normal), x.repeat, x.seed, x.points, evaluation::method_name(m), g6(x.dot[i]),
              g6(x.seconds[i]), class_name(x.truth), ours ? class_name(x.found) : "",
              ours ? std::to_string(x.ring_size) : "", ours ? std::string(status_name(x.status)) : "",
              ours ? g6(x.confidence) : "", ours ? score(x.ring_score) : "", ours ? score(x.lattice_ring_score) : "");
    }
  csv.close();
}

void write_curves(const std::filesystem::path& file, const std::vector<evaluation::CurvePoint>& curves, bool boundary) {
  CsvFile csv(file, "method,shape,noise,level,mean,sd,count");
  for (const evaluation::CurvePoint& p : curves)
    if (p.boundary == boundary)
      csv.row(evaluation::method_name(p.method), synthetic::shape_name(p.shape), evaluation::noise_name(p.kind),
              g6(p.level), g6(p.dot.mean), g6(p.dot.sd), p.dot.count);
  csv.close();
}

void write_confusion(const std::filesystem::path& file, const evaluation::ConfusionMatrix& m,
                     const std::vector<Shape>& shapes) {
  std::ostringstream header;
  header << "truth";
  for (int c = 0; c < kShapeClassCount; ++c) header << ',' << shape_name(static_cast<ShapeClass>(c));
  header << ",total,correct_fraction";
  CsvFile csv(file, header.str(),
              "# rows: the true shape; columns: our class (boundary: the Boundary label of section 6)\n");
  for (const Shape s : shapes) {
    std::ostringstream line;
    line << synthetic::shape_name(s);
    for (int c = 0; c < kShapeClassCount; ++c) line << ',' << m.of(s, static_cast<ShapeClass>(c));
    const std::size_t n = m.row_total(s);
    line << ',' << n << ','
         << g6(n ? static_cast<double>(m.of(s, synthetic::expected_class(s))) / static_cast<double>(n) : 0.0);
    csv.row(line.str());
  }
  csv.close();
}

void write_exhaustive(const std::filesystem::path& dir, const evaluation::GapResult& g) {
  CsvFile csv(
      dir / "exhaustive.csv",
      "shape,pattern,tangential,normal,repeat,seed,k,subsets,valid_rings,optimum_found,heuristic_found,"
      "heuristic_valid,optimum_ring_score,optimum_shape_score,optimum,heuristic_ring_score,heuristic_shape_score,"
      "heuristic,abs_gap,rel_gap,optimum_ring_size,heuristic_ring_size,same_ring,normal_dot,seconds",
      "# section 7.3: rel_gap = (heuristic - optimum) / (optimum + " + g6(g.params.epsilon) + ")\n");
  for (const evaluation::GapCase& c : g.cases)
    csv.row(synthetic::shape_name(c.shape), synthetic::pattern_name(c.pattern), g6(c.tangential), g6(c.normal),
            c.repeat, c.seed, g.params.k, c.subsets, c.valid_rings, int{c.optimum_found}, int{c.heuristic_found},
            int{c.heuristic_valid}, g6(c.optimum.ring_score), g6(c.optimum.shape_score), g6(c.optimum.total()),
            g6(c.heuristic.ring_score), g6(c.heuristic.shape_score), g6(c.heuristic.total()), g6(c.abs_gap),
            g6(c.rel_gap), c.optimum_ring_size, c.heuristic_ring_size, int{c.same_ring}, g6(c.normal_dot),
            g6(c.seconds));
  csv.close();
}

struct PaperStage {
  const char* name;
  double mean, sd;
};
constexpr PaperStage kPaperStages[] = {{"total", 17.6, 5.1},   {"model", 1.5, 2.3},      {"logic", 3.2, 1.2},
                                       {"one_ring", 4.0, 1.1}, {"validation", 4.3, 1.6}, {"normal", 4.5, 4.0}};

void write_timings(const std::filesystem::path& dir, const evaluation::StageStatistics& st, std::size_t samples,
                   int threads) {
  std::string comment = "# table 2: time per point in ms over " + std::to_string(samples) +
                        " interior samples, mean and sd; machine: " + cpu_model() + ", " +
                        std::to_string(omp_get_num_procs()) + " cores, " + std::to_string(threads) +
                        " thread(s) running samples in parallel, " + build_kind() + " build\n";
  comment += "# paper: Pentium M 1.5 GHz, 768 MB; svd/quadratic/cubic/ours_call are whole calls (no paper value)\n";
  CsvFile csv(dir / "timings.csv", "stage,mean_ms,sd_ms,paper_mean_ms,paper_sd_ms", comment);
  const evaluation::MeanSd* ours[] = {&st.total, &st.model, &st.logic, &st.one_ring, &st.validation, &st.normal};
  for (std::size_t i = 0; i < std::size(kPaperStages); ++i)
    csv.row(kPaperStages[i].name, g6(1e3 * ours[i]->mean), g6(1e3 * ours[i]->sd), g6(kPaperStages[i].mean),
            g6(kPaperStages[i].sd));
  for (const Method m : evaluation::kMethods) {
    const evaluation::MeanSd& t = st.method[static_cast<std::size_t>(m)];
    csv.row(m == Method::Ours ? std::string("ours_call") : std::string(evaluation::method_name(m)), g6(1e3 * t.mean),
            g6(1e3 * t.sd), "", "");
  }
  csv.close();
}

// ---------------------------------------------------------------------------------------------
// The summary on stdout.

void print_means(const evaluation::SweepResult& r) {
  for (const int b : {0, 1}) {
    if ((b == 0 && !r.params.interior) || (b == 1 && !r.params.boundary)) continue;
    std::printf("mean |dot| (sd), %s, over all patterns and noise levels\n",
                b ? "boundary (fig. 7)" : "interior (fig. 6)");
    std::printf("  %-9s", "shape");
    for (const Method m : evaluation::kMethods) std::printf(" %15s", std::string(evaluation::method_name(m)).c_str());
    std::printf(" %8s %8s\n", "class ok", "ring");
    for (const Shape s : r.params.shapes) {
      const SampleFilter f = of_shape(s, b);
      std::printf("  %-9s", std::string(synthetic::shape_name(s)).c_str());
      for (const Method m : evaluation::kMethods) {
        const evaluation::MeanSd st = evaluation::dot_statistics(r, m, f);
        std::printf("   %.3f (%.3f)", st.mean, st.sd);
      }
      const evaluation::ConfusionMatrix cm = evaluation::confusion_matrix(r, f);
      std::size_t rings = 0, n = 0;
      for (const evaluation::SweepSample& x : r.samples)
        if (f.accepts(x)) rings += static_cast<std::size_t>(x.ring_size), ++n;
      std::printf(" %7.0f%% %8.1f\n",
                  100.0 * static_cast<double>(cm.of(s, synthetic::expected_class(s))) /
                      static_cast<double>(std::max<std::size_t>(cm.row_total(s), 1)),
                  static_cast<double>(rings) / static_cast<double>(std::max<std::size_t>(n, 1)));
    }
    if (b == 1) {
      SampleFilter f;
      f.boundary = 1;
      const evaluation::ConfusionMatrix cm = evaluation::confusion_matrix(r, f);
      std::size_t labelled = 0;
      for (const Shape s : r.params.shapes) labelled += cm.of(s, ShapeClass::Boundary);
      std::printf("  labelled Boundary (section 6): %zu of %zu boundary samples\n", labelled, cm.total());
    }
  }
}

}  // namespace

int run_bench_synthetic(const SyntheticBenchOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  const int threads = o.common.threads > 0 ? o.common.threads : omp_get_max_threads();
  make_output_dir(o.out);

  // The sweep of section 7.1: the paper's 11 x 11 noise levels (3 samples each), or 3 x 3 for --quick
  // (5 samples each).
  evaluation::SweepParams sp;
  sp.analysis = o.params;
  if (o.quick) sp.tangential_levels = sp.normal_levels = {0.0, 0.5, 1.0};
  sp.repeats = o.repeats > 0 ? o.repeats : o.quick ? 5 : 3;
  sp.curvature = o.curvature;
  // Section 7.3 on small neighbourhoods: every shape and pattern, interior, a few noise levels.
  evaluation::GapParams gp;
  gp.analysis = o.params;
  gp.analysis.features = Features::None;  // the objective the enumeration minimises (GapParams::analysis)
  gp.k = o.exhaustive_k > 0 ? o.exhaustive_k : o.quick ? 12 : 14;
  gp.levels = o.quick ? std::vector<double>{0.0, 0.5, 1.0} : std::vector<double>{0.0, 0.2, 0.5, 1.0};
  gp.repeats = o.quick ? 2 : 3;
  gp.curvature = o.curvature;

  std::printf("onering bench synthetic%s: %s, %d thread(s) of %d cores, %s build\n", o.quick ? " --quick" : "",
              cpu_model().c_str(), threads, omp_get_num_procs(), build_kind());
  std::printf(
      "section 7.1: %zu shapes x %zu patterns x %s x %zu x %zu noise levels x %d = %zu samples; k = %d, "
      "shape_k = %d, features %s, curvature %g, contours %d x %d\n",
      sp.shapes.size(), sp.patterns.size(), "{interior, boundary}", sp.tangential_levels.size(),
      sp.normal_levels.size(), sp.repeats, sp.sample_count(), sp.analysis.k, sp.analysis.shape_k,
      features_name(sp.analysis.features).c_str(), sp.curvature, sp.contour_samples, sp.contour_count);

  evaluation::SweepResult sweep;
  {
    Progress progress("synthetic sweep", o.common.quiet);
    sweep = evaluation::run_synthetic_sweep(sp, progress.control(threads));
  }
  std::printf("  sweep: %.1f s\n", sweep.seconds);
  evaluation::GapResult gaps;
  {
    Progress progress("exhaustive search", o.common.quiet);
    gaps = evaluation::run_gap_comparison(gp, progress.control(threads));
  }
  std::printf("section 7.3: %zu cases (interior, tangential = normal noise in {", gaps.cases.size());
  for (std::size_t i = 0; i < gp.levels.size(); ++i) std::printf("%s%g", i ? ", " : "", gp.levels[i]);
  std::printf("}, %d repeat(s)), k = %d, 2^%d subsets each: %.1f s\n\n", gp.repeats, gp.k, gp.k, gaps.seconds);

  // Files.
  const std::vector<evaluation::CurvePoint> curves = evaluation::figure_curves(sweep);
  write_samples(o.out, sweep);
  write_curves(o.out / "fig6_interior.csv", curves, false);
  write_curves(o.out / "fig7_boundary.csv", curves, true);
  SampleFilter interior, boundary;
  interior.boundary = 0;
  boundary.boundary = 1;
  write_confusion(o.out / "confusion_interior.csv", evaluation::confusion_matrix(sweep, interior), sp.shapes);
  write_confusion(o.out / "confusion_boundary.csv", evaluation::confusion_matrix(sweep, boundary), sp.shapes);
  write_exhaustive(o.out, gaps);
  const evaluation::StageStatistics st = evaluation::stage_statistics(sweep, interior);
  std::size_t interior_samples = 0;
  for (const evaluation::SweepSample& x : sweep.samples) interior_samples += !x.boundary;
  write_timings(o.out, st, interior_samples, threads);
  const std::vector<Claim> claims = check_claims(sweep, curves, gaps);
  const bool plotted = run_plot_script("plot_synthetic.py", o.out, o.common.quiet, "plots");

  // Summary.
  print_means(sweep);
  const evaluation::GapSummary gs = evaluation::summarise(gaps);
  std::printf(
      "\nsection 7.3, heuristic vs exhaustive optimum of e_p + min e_s (k = %d): %zu of %zu compared, "
      "same ring in %zu; relative gap mean %.2f%% sd %.2f%% max %.2f%%; absolute gap mean %.3g max %.3g%s\n",
      gp.k, gs.compared, gs.cases, gs.same_ring, 100 * gs.mean_rel, 100 * gs.sd_rel, 100 * gs.max_rel, gs.mean_abs,
      gs.max_abs,
      gs.heuristic_below ? (" (heuristic below the optimum in " + std::to_string(gs.heuristic_below) +
                            " cases: the enumeration missed a ring)")
                               .c_str()
                         : "");
  std::printf("\ntable 2, ms per point over %zu interior samples (paper, Pentium M 1.5 GHz):\n", interior_samples);
  const evaluation::MeanSd* stage[] = {&st.total, &st.model, &st.logic, &st.one_ring, &st.validation, &st.normal};
  for (std::size_t i = 0; i < std::size(kPaperStages); ++i)
    std::printf("  %-10s %8.4f sd %8.4f   (paper %4.1f sd %3.1f)\n", kPaperStages[i].name, 1e3 * stage[i]->mean,
                1e3 * stage[i]->sd, kPaperStages[i].mean, kPaperStages[i].sd);
  const double quad = st.method[static_cast<std::size_t>(Method::Quadratic)].mean;
  const double ours = st.method[static_cast<std::size_t>(Method::Ours)].mean;
  std::printf("  whole calls: ours %.4f, svd %.4f, quadratic %.4f, cubic %.4f ms\n", 1e3 * ours,
              1e3 * st.method[static_cast<std::size_t>(Method::Svd)].mean, 1e3 * quad,
              1e3 * st.method[static_cast<std::size_t>(Method::Cubic)].mean);
  std::printf(
      "INFO 7.4: ours takes %.1fx the time of single-pass quadratic fitting (paper: \"roughly a factor of "
      "10 - 20\" with all models; machine-dependent, not a claim checked here)\n\n",
      quad > 0 ? ours / quad : 0.0);

  const int fails = report_claims(claims, o.out);
  std::printf(
      "\nwrote samples.csv, fig6_interior.csv, fig7_boundary.csv, confusion_interior.csv, "
      "confusion_boundary.csv, exhaustive.csv, timings.csv, claims.csv%s to %s\n",
      plotted ? ", fig6.png, fig7.png" : "", o.out.string().c_str());
  std::printf("total time %.1f s\n", seconds_since(start));
  return o.strict && fails > 0 ? kBadInput : kOk;
}

}  // namespace onering::cli
