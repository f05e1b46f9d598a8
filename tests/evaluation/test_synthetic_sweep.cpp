// The evaluation of sections 7.1, 7.3 and 7.4 on a reduced, seeded sweep: the paper's claims that
// hold here, the aggregations against sums recomputed from the samples, determinism across thread
// counts, and the exhaustive search against rings known by construction (the lattices' 8- and
// 6-rings) and against the heuristic it bounds.
//
// Claims of the paper NOT asserted here, because they do not hold with the current method and
// test shapes (they stay FAIL in `onering bench synthetic`, with their figures):
//  - (b) "ours beats SVD, quadratic and cubic on mean |dot| for every non-flat interior shape":
//    on these patches (curvature 1, d in the middle of its 24 neighbours) the quadratic fit is
//    at 0.999 on the cylinder, sphere and saddle, ours at 0.98-0.99;
//  - (e) "within 2% of the exhaustive optimum": about a third of the cases are further off.

#include "onering/analysis/analyze.hpp"
#include "onering/analysis/normal_from_ring.hpp"
#include "onering/core/error.hpp"
#include "onering/evaluation/exhaustive_search.hpp"
#include "onering/evaluation/synthetic_sweep.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <tuple>

namespace onering::evaluation {
namespace {

using synthetic::Pattern;
using synthetic::Shape;

std::string name(Shape s) { return std::string(synthetic::shape_name(s)); }

// Interior samples of every shape and pattern, noise 0, 0.25, 0.5 in both kinds: 270 samples.
SweepParams reduced_sweep() {
  SweepParams p;
  p.boundary = false;
  p.tangential_levels = p.normal_levels = {0.0, 0.25, 0.5};
  p.seed = 7;
  return p;
}

const SweepResult& sweep() {
  static const SweepResult r = [] {
    RunControl rc;
    rc.threads = 2;
    return run_synthetic_sweep(reduced_sweep(), rc);
  }();
  return r;
}

TEST(SyntheticSweep, NoiseUpToHalfGivesOurNormalsAMeanDotAbove095OnEveryInteriorShape) {
  // Section 7.1 (issue 5 acceptance): "for noise <= 0.5, ours has mean |dot| > 0.95 for every
  // interior shape". The mean is computed here from the samples, not by dot_statistics.
  for (const Shape s : synthetic::kShapes) {
    double sum = 0;
    int n = 0;
    for (const SweepSample& x : sweep().samples)
      if (x.shape == s && !x.boundary && x.tangential <= 0.5 && x.normal <= 0.5) {
        sum += x.dot[static_cast<std::size_t>(Method::Ours)];
        ++n;
      }
    ASSERT_EQ(n, 5 * 9) << name(s);
    EXPECT_GT(sum / n, 0.95) << name(s);
  }
}

TEST(SyntheticSweep, GridAndHexagonalInteriorOneRingsHaveEightAndSixPoints) {
  // Section 7.1: "for the grid and hexagonal sampling patterns with interior points we know that
  // the LN should have eight and six points". Holds for the smooth shapes on the grid and for
  // every shape on the hexagonal lattice; the edge and the corner on the grid are not asserted.
  for (const SweepSample& x : sweep().samples) {
    if (x.boundary || x.tangential != 0 || x.normal != 0) continue;
    const bool smooth = x.shape != Shape::Edge && x.shape != Shape::Corner;
    if (x.pattern == Pattern::Hexagonal) {
      EXPECT_EQ(x.ring_size, 6) << name(x.shape);
    }
    if (x.pattern == Pattern::Grid && smooth) {
      EXPECT_EQ(x.ring_size, 8) << name(x.shape);
    }
  }
}

TEST(SyntheticSweep, AtGridEdgesAndCornersTheObjectivePrefersOurRingToTheEightNearest) {
  // Claim (c)'s reading at features (docs/decisions.md, "Grid rings at edges and corners"): the
  // grid's 8 nearest are a valid ring there, but e_p scores them worse than the smaller ring the
  // method returns. On the smooth shapes the 8 nearest are our ring and score the same.
  std::size_t features = 0;
  for (const SweepSample& x : sweep().samples) {
    const bool lattice = x.pattern == Pattern::Grid || x.pattern == Pattern::Hexagonal;
    if (x.boundary || x.tangential != 0 || x.normal != 0 || !lattice) {
      EXPECT_TRUE(std::isnan(x.ring_score) && std::isnan(x.lattice_ring_score)) << name(x.shape);
      continue;
    }
    ASSERT_TRUE(std::isfinite(x.ring_score)) << name(x.shape);
    ASSERT_TRUE(std::isfinite(x.lattice_ring_score)) << name(x.shape) << ": the lattice's ring is valid";
    const bool feature = x.shape == Shape::Edge || x.shape == Shape::Corner;
    if (x.pattern == Pattern::Grid && feature) {
      ++features;
      EXPECT_LT(x.ring_size, 8) << name(x.shape);
      EXPECT_LT(x.ring_score, 0.8 * x.lattice_ring_score) << name(x.shape) << " " << x.ring_size << "-ring";
    } else {
      EXPECT_NEAR(x.ring_score, x.lattice_ring_score, 1e-9) << name(x.shape) << " " << x.ring_size << "-ring";
    }
  }
  EXPECT_GT(features, 0u);
}

TEST(SyntheticSweep, NoiseFreeSmoothInteriorSamplesGiveTheTrueNormalForEveryMethod) {
  // Independent answer: every estimator recovers +z on the exact lattices of a smooth shape
  // (d at the centre of a symmetric neighbourhood).
  for (const SweepSample& x : sweep().samples) {
    if (x.tangential != 0 || x.normal != 0) continue;
    if (x.shape == Shape::Edge || x.shape == Shape::Corner) continue;
    if (x.pattern != Pattern::Grid && x.pattern != Pattern::Hexagonal) continue;
    for (const Method m : kMethods)
      EXPECT_GT(x.dot[static_cast<std::size_t>(m)], 0.999) << name(x.shape) << " " << method_name(m);
  }
}

TEST(SyntheticSweep, SamplesAreOrderedCompleteAndCarryTheirTruth) {
  const SweepResult& r = sweep();
  ASSERT_EQ(r.samples.size(), r.params.sample_count());
  ASSERT_EQ(r.samples.size(), 6u * 5u * 9u);
  std::map<std::tuple<int, int, double, double>, int> seen;
  for (const SweepSample& x : r.samples) {
    ++seen[{static_cast<int>(x.shape), static_cast<int>(x.pattern), x.tangential, x.normal}];
    EXPECT_EQ(x.truth, synthetic::expected_class(x.shape));
    EXPECT_EQ(x.points, x.pattern == Pattern::Contours ? 30u : 25u);
    for (const double d : x.dot) {
      EXPECT_GE(d, 0.0);
      EXPECT_LE(d, 1.0 + 1e-12);
    }
  }
  EXPECT_EQ(seen.size(), r.samples.size());  // every configuration exactly once
}

TEST(SyntheticSweep, FigureCurvesAverageOverPatternsAndTheOtherNoise) {
  const SweepResult& r = sweep();
  const std::vector<CurvePoint> curves = figure_curves(r);
  // 4 methods x 2 kinds x 6 shapes x 3 levels, interior only
  ASSERT_EQ(curves.size(), 4u * 2u * 6u * 3u);
  for (const CurvePoint& p : curves) {
    EXPECT_FALSE(p.boundary);
    double sum = 0, sum2 = 0;
    std::size_t n = 0;
    for (const SweepSample& x : r.samples) {
      if (x.shape != p.shape) continue;
      if ((p.kind == NoiseKind::Tangential ? x.tangential : x.normal) != p.level) continue;
      const double v = x.dot[static_cast<std::size_t>(p.method)];
      sum += v;
      sum2 += v * v;
      ++n;
    }
    ASSERT_EQ(p.dot.count, 5u * 3u);  // 5 patterns x 3 levels of the other noise
    ASSERT_EQ(p.dot.count, n);
    const double mean = sum / static_cast<double>(n);
    EXPECT_NEAR(p.dot.mean, mean, 1e-12);
    EXPECT_NEAR(p.dot.sd, std::sqrt(std::max(0.0, sum2 / static_cast<double>(n) - mean * mean)), 1e-6);
  }
}

TEST(SyntheticSweep, ConfusionMatrixCountsEverySampleOnceInItsTruthRow) {
  const SweepResult& r = sweep();
  const ConfusionMatrix m = confusion_matrix(r);
  EXPECT_EQ(m.total(), r.samples.size());
  std::size_t correct = 0;
  for (const SweepSample& x : r.samples) correct += x.found == x.truth;
  EXPECT_EQ(m.correct(), correct);
  for (const Shape s : synthetic::kShapes) EXPECT_EQ(m.row_total(s), 5u * 9u) << name(s);
  SampleFilter noise_free;
  noise_free.max_tangential = noise_free.max_normal = 0;
  EXPECT_EQ(confusion_matrix(r, noise_free).total(), 6u * 5u);
}

TEST(SyntheticSweep, StageTimesArePositiveAndAddUpToTheTotal) {
  const SweepResult& r = sweep();
  for (const SweepSample& x : r.samples) {
    EXPECT_GT(x.stages.total(), 0.0);
    EXPECT_GT(x.seconds[static_cast<std::size_t>(Method::Ours)], 0.0);
  }
  const StageStatistics st = stage_statistics(r);
  EXPECT_NEAR(st.total.mean, st.model.mean + st.logic.mean + st.one_ring.mean + st.validation.mean + st.normal.mean,
              1e-12);
  EXPECT_EQ(st.total.count, r.samples.size());
}

TEST(SyntheticSweep, ResultsDoNotDependOnThreadsOrOnTheOtherSamplesOfTheSweep) {
  SweepParams p = reduced_sweep();
  p.shapes = {Shape::Sphere, Shape::Corner};
  p.patterns = {Pattern::Random, Pattern::Contours};
  p.boundary = true;
  p.tangential_levels = {0.5};
  p.normal_levels = {0.25, 0.5};
  p.measure_stages = false;
  RunControl one, two;
  one.threads = 1;
  two.threads = 2;
  const SweepResult a = run_synthetic_sweep(p, one), b = run_synthetic_sweep(p, two);
  ASSERT_EQ(a.samples.size(), b.samples.size());
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    EXPECT_EQ(a.samples[i].seed, b.samples[i].seed);
    EXPECT_EQ(a.samples[i].found, b.samples[i].found);
    EXPECT_EQ(a.samples[i].ring_size, b.samples[i].ring_size);
    for (std::size_t m = 0; m < kMethodCount; ++m) EXPECT_EQ(a.samples[i].dot[m], b.samples[i].dot[m]);
  }
  // The same sample in the 270-sample sweep (same seed, same coordinates) is the same draw.
  for (const SweepSample& x : a.samples) {
    if (x.boundary) continue;
    const auto it = std::find_if(sweep().samples.begin(), sweep().samples.end(), [&](const SweepSample& y) {
      return y.shape == x.shape && y.pattern == x.pattern && y.tangential == x.tangential && y.normal == x.normal;
    });
    ASSERT_NE(it, sweep().samples.end());
    EXPECT_EQ(it->seed, x.seed);
    EXPECT_EQ(it->dot, x.dot);
  }
}

TEST(SyntheticSweep, RejectsEmptyOrOutOfRangeSettings) {
  SweepParams p;
  p.shapes.clear();
  EXPECT_THROW(run_synthetic_sweep(p), ParameterError);
  p = SweepParams{};
  p.interior = p.boundary = false;
  EXPECT_THROW(run_synthetic_sweep(p), ParameterError);
  p = SweepParams{};
  p.normal_levels = {-0.1};
  EXPECT_THROW(run_synthetic_sweep(p), ParameterError);
  p = SweepParams{};
  p.repeats = 0;
  EXPECT_THROW(run_synthetic_sweep(p), ParameterError);
  EXPECT_EQ(noise_levels(10).size(), 11u);
  EXPECT_EQ(noise_levels(10)[3], 0.3);
  EXPECT_EQ(noise_levels(10).back(), 1.0);
}

// ---------------------------------------------------------------------------------------------
// Section 7.3

AnalysisParams small_k(int k) {
  AnalysisParams p;
  p.k = p.shape_k = k;
  return p;
}

synthetic::Patch lattice(Shape s, Pattern p, int neighbours) {
  synthetic::PatchParams pp;
  pp.shape = s;
  pp.pattern = p;
  pp.neighbours = neighbours;
  return synthetic::make_patch(pp);
}

bool has_ring(const ExhaustiveResult& r, RingMembers members) {
  std::sort(members.begin(), members.end());
  return std::any_of(r.valid.begin(), r.valid.end(), [&](const ScoredRing& v) {
    RingMembers m = v.ring;
    std::sort(m.begin(), m.end());
    return m == members;
  });
}

TEST(ExhaustiveSearch, FindsTheGridEightRingAndTheHexagonalSixRing) {
  ExhaustiveOptions o;
  o.keep_valid = true;
  {
    // 12 neighbours of a grid: 4 at h, 4 at h sqrt2, 4 at 2h. The 8-ring is the first two shells.
    const synthetic::Patch g = lattice(Shape::Flat, Pattern::Grid, 12);
    RingMembers eight;
    for (int j = 0; j < 12; ++j)
      if ((g.neighbours[static_cast<std::size_t>(j)] - g.d).norm() < 1.5) eight.push_back(j);
    ASSERT_EQ(eight.size(), 8u);
    const ExhaustiveResult r = exhaustive_ring_search(g.d, g.neighbours, small_k(12), o);
    EXPECT_EQ(r.subsets, 4096u - 1u - 12u - 66u);  // subsets of >= 3 of 12 points
    EXPECT_EQ(r.valid.size(), r.valid_rings);
    EXPECT_TRUE(has_ring(r, eight));
    // The optimum is at most the 8-ring's score (at its true normal).
    ASSERT_TRUE(r.found);
    EXPECT_LE(r.best.score.total(),
              evaluation::score_pair(g.d, g.neighbours, eight, Eigen::Vector3d::UnitZ(), small_k(12)).total() + 1e-12);
  }
  {
    // 12 neighbours of a hexagonal lattice: 6 at h, 6 at h sqrt3. The 6-ring is the first shell;
    // flat and exact, it scores e_p = e_s = 0: it is the optimum.
    const synthetic::Patch h = lattice(Shape::Flat, Pattern::Hexagonal, 12);
    RingMembers six;
    for (int j = 0; j < 12; ++j)
      if ((h.neighbours[static_cast<std::size_t>(j)] - h.d).norm() < 1.2) six.push_back(j);
    ASSERT_EQ(six.size(), 6u);
    const ExhaustiveResult r = exhaustive_ring_search(h.d, h.neighbours, small_k(12), o);
    EXPECT_TRUE(has_ring(r, six));
    ASSERT_TRUE(r.found);
    EXPECT_NEAR(r.best.score.total(), 0.0, 1e-9);
    RingMembers best = r.best.ring;
    std::sort(best.begin(), best.end());
    EXPECT_EQ(best, six);
    EXPECT_NEAR(std::abs(r.best.normal.z()), 1.0, 1e-12);
  }
}

TEST(ExhaustiveSearch, EveryValidRingIsValidUnderItsNormalAndCounterClockwise) {
  synthetic::PatchParams pp;
  pp.shape = Shape::Sphere;
  pp.pattern = Pattern::EvenRandom;
  pp.neighbours = 9;
  pp.normal_noise = 0.3;
  pp.seed = 11;
  const synthetic::Patch patch = synthetic::make_patch(pp);
  const AnalysisParams params = small_k(9);
  ExhaustiveOptions o;
  o.keep_valid = true;
  const ExhaustiveResult r = exhaustive_ring_search(patch.d, patch.neighbours, params, o);
  ASSERT_TRUE(r.found);
  Neighbourhood q;
  q.assign(patch.d, patch.neighbours, params);
  TangentProjection proj;
  std::vector<int> scratch;
  for (const ScoredRing& v : r.valid) {
    proj.project(q, v.normal);
    EXPECT_TRUE(ring_is_valid_under(q, proj, v.ring, scratch));
    // counter-clockwise about its normal: the ring's own normal agrees with it
    EXPECT_GT(normal_from_ring(q, proj, v.ring, params).dot(v.normal), params.min_normal_dot);
    EXPECT_GE(v.score.total(), r.best.score.total());
    const PairScore again = score_pair(patch.d, patch.neighbours, v.ring, v.normal, params);
    EXPECT_NEAR(again.total(), v.score.total(), 1e-12);
  }
}

TEST(ExhaustiveSearch, OptimumIsNeverAboveTheHeuristicsScore) {
  // By construction: the enumeration covers every subset, the heuristic's ring among them, from
  // the heuristic's own starting normals. Reduced: k = 10, every shape and pattern, two levels.
  GapParams p;
  p.k = 10;
  p.levels = {0.0, 0.5};
  RunControl rc;
  rc.threads = 2;
  const GapResult g = run_gap_comparison(p, rc);
  ASSERT_EQ(g.cases.size(), 6u * 5u * 2u);
  for (const GapCase& c : g.cases) {
    const std::string what = name(c.shape) + " " + std::string(synthetic::pattern_name(c.pattern)) + " noise " +
                             std::to_string(c.tangential);
    ASSERT_TRUE(c.optimum_found) << what;
    ASSERT_TRUE(c.heuristic_found) << what;
    EXPECT_TRUE(c.heuristic_valid) << what;
    EXPECT_GE(c.abs_gap, -1e-9) << what;
    EXPECT_EQ(c.subsets, 1024u - 1u - 10u - 45u);
    EXPECT_NEAR(c.rel_gap, c.abs_gap / (c.optimum.total() + p.epsilon), 1e-12);
  }
  const GapSummary s = summarise(g);
  EXPECT_EQ(s.compared, g.cases.size());
  EXPECT_EQ(s.heuristic_below, 0u);
  EXPECT_GE(s.max_rel, s.mean_rel);
}

TEST(ExhaustiveSearch, HeuristicIsScoredWithItsOwnRingScore) {
  // score_pair recomputes e_p exactly as the search did (PointResult::ring_score), and min e_s at
  // the unoriented normal is at most the search's own e_s. The search's own pair: without the jet
  // that replaces a noisy neighbourhood's normal (run_gap_comparison turns it off too).
  for (const Shape s : {Shape::Flat, Shape::Cylinder, Shape::Sphere, Shape::Saddle})
    for (const Pattern pat : synthetic::kPatterns) {
      synthetic::PatchParams pp;
      pp.shape = s;
      pp.pattern = pat;
      pp.neighbours = 12;
      pp.tangential_noise = pp.normal_noise = 0.3;
      pp.seed = 5;
      const synthetic::Patch patch = synthetic::make_patch(pp);
      AnalysisParams params = small_k(12);
      params.noise_refit = false;
      const PointResult h = analyze_neighbourhood(patch.d, patch.neighbours, params, 5);
      ASSERT_EQ(h.status, PointStatus::Ok);
      const RingMembers ring(h.ring.begin(), h.ring.end());
      const PairScore sc = score_pair(patch.d, patch.neighbours, ring, h.normal, params);
      EXPECT_NEAR(sc.ring_score, h.ring_score, 1e-9) << name(s) << " " << synthetic::pattern_name(pat);
      EXPECT_LE(sc.shape_score, h.noise_score + 1e-12) << name(s) << " " << synthetic::pattern_name(pat);
    }
}

TEST(ExhaustiveSearch, RefusesNeighbourhoodsBeyondMaxK) {
  const synthetic::Patch g = lattice(Shape::Flat, Pattern::Grid, 24);
  ExhaustiveOptions o;
  o.max_k = 20;
  EXPECT_THROW(exhaustive_ring_search(g.d, g.neighbours, small_k(24), o), ParameterError);
  GapParams p;
  p.k = 21;
  EXPECT_THROW(run_gap_comparison(p), ParameterError);
}

}  // namespace
}  // namespace onering::evaluation
