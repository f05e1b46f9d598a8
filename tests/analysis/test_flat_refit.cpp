// Uncertain flat points (docs/decisions.md, "Uncertain flat points"): a point labelled flat with
// a low confidence takes the plane of its agreeing neighbours, where that plane is flat, spread
// and close to its normal.

#include "method/flat_refit.hpp"
#include "onering/analysis/analyze.hpp"
#include "onering/core/error.hpp"
#include "onering/core/knn_index.hpp"
#include "onering/evaluation/baselines.hpp"
#include "onering/evaluation/mesh_cases.hpp"
#include "onering/evaluation/reference_surface.hpp"

#include "test_support.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <numbers>
#include <limits>
#include <utility>
#include <vector>

namespace onering {
namespace {

AnalysisParams stage(bool on) {
  AnalysisParams p;
  p.flat_refit = on;
  return p;
}

// The stage's clean path: to the slight-noise stage, fandisk.off's coordinates, rounded to four
// decimals, are noise (median gate 0.0017), and the planes' tests then allow for it.
AnalysisParams clean_path(bool on) {
  AnalysisParams p = stage(on);
  p.low_noise_refit = false;
  return p;
}

// Mean unoriented angle (degrees) to `truth` over the points labelled flat in `classes`.
double mean_flat_error(const std::vector<Eigen::Vector3d>& normals, const std::vector<Eigen::Vector3d>& truth,
                       const std::vector<ShapeClass>& classes) {
  double s = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < normals.size(); ++i)
    if (classes[i] == ShapeClass::Flat) {
      s += test::unoriented_angle_deg(normals[i], truth[i]);
      ++n;
    }
  return n ? s / static_cast<double>(n) : 0.0;
}

// The bundled fandisk's vertices, as `bench noise` takes them at its clean step, with the
// mesh's area-weighted vertex normals as the truth.
struct MeshVertices {
  PointSet points;
  std::vector<Eigen::Vector3d> truth;
};
// `sigma`: Gaussian noise per coordinate, as a fraction of the mean edge length (bench noise).
MeshVertices fandisk_vertices(double sigma = 0, unsigned seed = 1) {
  const ReferenceSurface mesh =
      evaluation::normalised_mesh(read_reference_surface(std::filesystem::path(ONERING_DATA_DIR) / "fandisk.off"));
  MeshVertices v;
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma * mesh.mean_edge_length());
  for (std::size_t i = 0; i < mesh.vertex_count(); ++i)
    if (mesh.has_vertex_normal(i)) {
      Eigen::Vector3d q = mesh.positions[i];
      if (sigma > 0)
        for (int c = 0; c < 3; ++c) q[c] += noise(rng);
      v.points.positions.push_back(q);
      v.truth.push_back(mesh.vertex_normals[i]);
    }
  return v;
}

TEST(FlatRefit, FandiskVerticesFlatPointsBeatTheWeightedSvd) {
  // Long thin triangles beside the creases leave rings several degrees off on points labelled
  // flat, where SVD with one round of normal-based weighting (the paper's baseline) is better.
  // Measured: 0.76 degrees without the stage, 0.38 with it (1 135 planes), SVD+1 0.59.
  const MeshVertices v = fandisk_vertices();
  const PointSet& ps = v.points;
  AnalysisReport on_report;
  const PointAnalysis off = analyze(ps, clean_path(false));
  const PointAnalysis on = analyze(ps, clean_path(true), {}, &on_report);
  EXPECT_GT(on_report.flat_planes, 500u);
  const KnnIndex index(ps.positions);
  BaselineParams bp;
  bp.reweight_rounds = 1;
  const std::vector<Eigen::Vector3d> svd1 = baseline_normals(ps.positions, compute_knn(index, bp.k), bp);
  // Scored on the classes without the stage, the same points for all three.
  const double e_off = mean_flat_error(off.normals, v.truth, off.shape);
  const double e_on = mean_flat_error(on.normals, v.truth, off.shape);
  const double e_svd = mean_flat_error(svd1, v.truth, off.shape);
  EXPECT_GT(e_off, e_svd);  // the problem is there without the stage
  EXPECT_LT(e_on, 0.7 * e_off);
  EXPECT_LT(e_on, e_svd);
  // With the defaults the slight-noise stage takes the rounding of fandisk.off's coordinates for
  // the noise it is, and the two stages together stay below SVD+1 too.
  EXPECT_LT(mean_flat_error(analyze(ps, AnalysisParams{}).normals, v.truth, off.shape), e_svd);
  // Only normals of points labelled flat with a low confidence change, each within the angle
  // test and with its sign, and the report counts them.
  const AnalysisParams p;
  std::size_t changed = 0;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (off.normals[i] != on.normals[i]) {
      ++changed;
      EXPECT_EQ(off.shape[i], ShapeClass::Flat) << i;
      EXPECT_EQ(off.status[i], PointStatus::Ok) << i;
      EXPECT_LT(off.confidence[i], p.flat_refit_max_confidence) << i;
      EXPECT_LT(test::unoriented_angle_deg(off.normals[i], on.normals[i]), p.flat_refit_max_angle_deg) << i;
      EXPECT_GT(off.normals[i].dot(on.normals[i]), 0) << i;  // the sign is kept
    }
  // Some planes are bit for bit the ring's normal (faces along the axes), so at most.
  EXPECT_LE(changed, on_report.flat_planes);
  EXPECT_GT(changed, on_report.flat_planes / 2);
}

TEST(FlatRefit, UnderSlightNoiseThePlanesAllowForItAndTakeOtherSmoothLabelsToo) {
  // fandisk's vertices under noise of 8% of the edge length (bench noise --step 0.02, step 4):
  // the planes' points lie off them by the noise, and the noise labels flat points beside the
  // creases ridge. Measured: 2.00 degrees mean on the clean analysis' flat points with the
  // clean path's tests alone, 1.77 with the noise allowed for, 1.57 with the other smooth labels
  // too; SVD+1 1.59 on the same points.
  const MeshVertices clean = fandisk_vertices();
  const std::vector<ShapeClass> classes = analyze(clean.points, AnalysisParams{}).shape;
  const MeshVertices v = fandisk_vertices(0.08);
  AnalysisParams before;
  before.flat_refit_noise_residual = 0;
  before.flat_refit_smooth_under_noise = false;
  AnalysisParams noise_only = before;
  noise_only.flat_refit_noise_residual = AnalysisParams{}.flat_refit_noise_residual;
  AnalysisReport report;
  const PointAnalysis a = analyze(v.points, before);
  const PointAnalysis b = analyze(v.points, noise_only);
  const PointAnalysis c = analyze(v.points, AnalysisParams{}, {}, &report);
  ASSERT_TRUE(report.low_noise_ran);  // the slight-noise stage found noise, and said how much
  const double e_a = mean_flat_error(a.normals, v.truth, classes);
  const double e_b = mean_flat_error(b.normals, v.truth, classes);
  const double e_c = mean_flat_error(c.normals, v.truth, classes);
  EXPECT_LT(e_b, e_a - 0.05);
  EXPECT_LT(e_c, e_b - 0.05);
  // The points that change between b and c are low-confidence points of the other smooth
  // labels, which keep those labels.
  std::size_t other_labels = 0;
  for (std::size_t i = 0; i < v.points.size(); ++i)
    if (b.normals[i] != c.normals[i]) {
      EXPECT_TRUE(is_smooth(b.shape[i]) && b.shape[i] != ShapeClass::Flat) << i;
      EXPECT_EQ(b.shape[i], c.shape[i]) << i;
      EXPECT_LT(b.confidence[i], AnalysisParams{}.flat_refit_max_confidence) << i;
      ++other_labels;
    }
  EXPECT_GT(other_labels, 50u);
}

TEST(FlatRefit, CleanDetailIgnoresTheNoiseOptions) {
  // A clean height field with bumps four spacings across, gently tilted: its gate values look
  // like slight noise, but the slight-noise stage's ratio test says detail, and the planes'
  // tests and candidates stay the clean path's whatever the noise options say.
  const PointSet ps = test::bumpy_height_field(20000, 11, 0.1);
  AnalysisReport report;
  AnalysisParams q;
  q.flat_refit_noise_residual = 100;  // with noise named, this would take nearly every candidate
  const PointAnalysis a = analyze(ps, AnalysisParams{}, {}, &report);
  ASSERT_GE(report.low_noise_gate_median, AnalysisParams{}.low_noise_gate_min) << "the case must look like slight noise";
  ASSERT_FALSE(report.low_noise_ran);
  std::size_t candidates = 0;  // low-confidence smooth points, which the noise options would reach
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (is_smooth(a.shape[i]) && a.status[i] == PointStatus::Ok && a.confidence[i] < q.flat_refit_max_confidence)
      ++candidates;
  ASSERT_GT(candidates, 100u);
  EXPECT_EQ(a.normals, analyze(ps, q).normals);
}

TEST(FlatRefit, TheResidualTestAllowsForTheNoiseItIsGiven) {
  // A plane whose points lie off it by noise of 5% of the spacing (RMS), every point labelled
  // flat with no confidence and a normal 10 degrees off: on the clean path (noise 0) the
  // residual test refuses the plane, with the noise named it is taken. The noise is in
  // spacings, as the gate's.
  std::vector<Eigen::Vector3d> pts;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  const int side = 40;
  const double h = 0.01;  // a square grid: the six nearest are at h, h, h, h, 1.41 h, 1.41 h
  for (int i = 0; i < side; ++i)
    for (int j = 0; j < side; ++j) pts.emplace_back(h * i, h * j, 0.05 * h * g(rng));
  const std::size_t m = pts.size();
  const KnnIndex index(pts);
  const std::vector<ShapeClass> shape(m, ShapeClass::Flat);
  const std::vector<double> confidence(m, 0.0);
  const std::vector<PointStatus> status(m, PointStatus::Ok);
  const Eigen::Vector3d tilted = Eigen::AngleAxisd(10 * std::numbers::pi / 180, Eigen::Vector3d::UnitX()) *
                                 Eigen::Vector3d::UnitZ();
  auto taken = [&](double noise) {
    std::vector<Eigen::Vector3d> normals(m, tilted);
    return method::refit_uncertain_flat(index, pts, shape, confidence, status, {}, normals, noise, AnalysisParams{}, {})
        .size();
  };
  EXPECT_LT(taken(0.0), m / 10);
  EXPECT_LT(taken(std::numeric_limits<double>::quiet_NaN()), m / 10);  // no figure: the clean path
  EXPECT_GT(taken(0.05), m * 9 / 10);
}

TEST(FlatRefit, SameNormalsOnOneAndTwoThreads) {
  const MeshVertices v = fandisk_vertices();
  RunControl one, two;
  one.threads = 1;
  two.threads = 2;
  AnalysisReport report;
  const PointAnalysis a = analyze(v.points, stage(true), one, &report);
  const PointAnalysis b = analyze(v.points, stage(true), two);
  ASSERT_GT(report.flat_planes, 0u);
  EXPECT_EQ(a.normals, b.normals);
}

TEST(FlatRefit, ContourSlicesGetBetter) {
  // Contour slices of the bundled fandisk, 30 000 points: 11.39 degrees RMS without the stage,
  // 11.36 with it.
  const evaluation::MeshCase c =
      evaluation::make_mesh_case(evaluation::normalised_mesh(read_reference_surface(
                                     std::filesystem::path(ONERING_DATA_DIR) / "fandisk.off")),
                                 evaluation::MeshVariant::Contour, {.n = 30000, .seed = 3});
  const PointAnalysis off = analyze(c.points, stage(false));
  const PointAnalysis on = analyze(c.points, stage(true));
  auto sum_sq = [&](const PointAnalysis& a) {
    double s = 0;
    for (std::size_t i = 0; i < c.points.size(); ++i) s += std::pow(test::unoriented_angle_deg(a.normals[i], c.truth[i]), 2);
    return s;
  };
  EXPECT_NE(on.normals, off.normals);
  EXPECT_LT(sum_sq(on), sum_sq(off));
}

TEST(FlatRefit, ThePointsOfOneSliceAreNotAPlane) {
  // One contour slice's curve, z = x^2 / 2 in the plane y = 0, every point labelled flat with no
  // confidence and a normal 17 degrees from y: the curve lies exactly in the plane y = 0, so a
  // plane through it fits with no residual and passes the angle test, yet says nothing across
  // the slices. Its points spread in one direction only, and the spread test refuses it.
  std::vector<Eigen::Vector3d> pts;
  for (int j = -12; j <= 12; ++j) {
    const double x = 0.01 * j;
    pts.emplace_back(x, 0, 0.5 * x * x);
  }
  const std::size_t m = pts.size();
  const KnnIndex index(pts);
  const std::vector<ShapeClass> shape(m, ShapeClass::Flat);
  const std::vector<double> confidence(m, 0.0);
  const std::vector<PointStatus> status(m, PointStatus::Ok);
  const Eigen::Vector3d n = Eigen::Vector3d(0, 1, 0.3).normalized();
  auto run = [&](double spread) {
    AnalysisParams p;
    p.flat_refit_min_spread = spread;
    std::vector<Eigen::Vector3d> normals(m, n);
    const auto refitted = method::refit_uncertain_flat(index, pts, shape, confidence, status, {}, normals, 0.0, p, {});
    return std::make_pair(refitted.size(), normals[12]);
  };
  const auto [kept, n_kept] = run(AnalysisParams{}.flat_refit_min_spread);
  EXPECT_EQ(kept, 0u);
  EXPECT_EQ(n_kept, n);
  const auto [taken, n_taken] = run(0.0);  // without the test: the slice's own plane
  EXPECT_EQ(taken, m);
  EXPECT_LT(test::unoriented_angle_deg(n_taken, Eigen::Vector3d::UnitY()), 1e-6);
}

TEST(FlatRefit, ParametersAreChecked) {
  for (auto set : {+[](AnalysisParams& p) { p.flat_refit_max_confidence = 1.5; },
                   +[](AnalysisParams& p) { p.flat_refit_k = 2; },
                   +[](AnalysisParams& p) { p.flat_refit_agreement = 0; },
                   +[](AnalysisParams& p) { p.flat_refit_min_weight = 1; },
                   +[](AnalysisParams& p) { p.flat_refit_max_angle_deg = 91; },
                   +[](AnalysisParams& p) { p.flat_refit_min_spread = 1.5; },
                   +[](AnalysisParams& p) { p.flat_refit_max_angle_deg = 0; },
                   +[](AnalysisParams& p) { p.flat_refit_min_spread = -0.1; },
                   +[](AnalysisParams& p) { p.flat_refit_max_residual = -1; },
                   +[](AnalysisParams& p) { p.flat_refit_noise_residual = -1; }}) {
    AnalysisParams p;
    set(p);
    EXPECT_THROW(p.validate(), ParameterError);
  }
}

}  // namespace
}  // namespace onering
