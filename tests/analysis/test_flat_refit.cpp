// Uncertain flat points (docs/decisions.md, "Uncertain flat points"): a point labelled flat with
// a low confidence takes the plane of its agreeing neighbours, where that plane is flat, spread
// and close to its normal.

#include "onering/analysis/analyze.hpp"
#include "onering/core/error.hpp"
#include "onering/core/knn_index.hpp"
#include "onering/evaluation/baselines.hpp"
#include "onering/evaluation/mesh_cases.hpp"
#include "onering/evaluation/reference_surface.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <vector>

namespace onering {
namespace {

AnalysisParams stage(bool on) {
  AnalysisParams p;
  p.flat_refit = on;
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

TEST(FlatRefit, FandiskVerticesFlatPointsBeatTheWeightedSvd) {
  // The bundled fandisk's vertices, as `bench noise` takes them at its clean step: long thin
  // triangles beside the creases leave rings several degrees off on points labelled flat, where
  // SVD with one round of normal-based weighting (the paper's baseline) is better. The truth:
  // the mesh's area-weighted vertex normals.
  const ReferenceSurface mesh =
      evaluation::normalised_mesh(read_reference_surface(std::filesystem::path(ONERING_DATA_DIR) / "fandisk.off"));
  PointSet ps;
  std::vector<Eigen::Vector3d> truth;
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
    if (mesh.has_vertex_normal(v)) {
      ps.positions.push_back(mesh.positions[v]);
      truth.push_back(mesh.vertex_normals[v]);
    }
  AnalysisReport on_report;
  const PointAnalysis off = analyze(ps, stage(false));
  const PointAnalysis on = analyze(ps, stage(true), {}, &on_report);
  EXPECT_GT(on_report.flat_planes, 500u);
  const KnnIndex index(ps.positions);
  BaselineParams bp;
  bp.reweight_rounds = 1;
  const std::vector<Eigen::Vector3d> svd1 = baseline_normals(ps.positions, compute_knn(index, bp.k), bp);
  // Scored on the classes without the stage, the same points for all three.
  const double e_off = mean_flat_error(off.normals, truth, off.shape);
  const double e_on = mean_flat_error(on.normals, truth, off.shape);
  const double e_svd = mean_flat_error(svd1, truth, off.shape);
  EXPECT_GT(e_off, e_svd);  // the problem is there without the stage
  EXPECT_LT(e_on, 0.7 * e_off);
  EXPECT_LT(e_on, e_svd);
  // Only normals of points labelled flat with a low confidence change.
  const AnalysisParams p;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (off.normals[i] != on.normals[i]) {
      EXPECT_EQ(off.shape[i], ShapeClass::Flat) << i;
      EXPECT_LT(off.confidence[i], p.flat_refit_max_confidence) << i;
      EXPECT_LT(test::unoriented_angle_deg(off.normals[i], on.normals[i]), p.flat_refit_max_angle_deg) << i;
      EXPECT_GT(off.normals[i].dot(on.normals[i]), 0) << i;  // the sign is kept
    }
}

TEST(FlatRefit, ASliceOfPointsIsNotAPlane) {
  // Contour slices of the bundled fandisk: where a point's agreeing neighbours lie on its own
  // slice, their plane is undetermined across the slices, and the spread test keeps it out.
  // Without it these 30 000 points went from 11.39 to 11.51 degrees RMS; with it, to 11.36.
  const evaluation::MeshCase c =
      evaluation::make_mesh_case(evaluation::normalised_mesh(read_reference_surface(
                                     std::filesystem::path(ONERING_DATA_DIR) / "fandisk.off")),
                                 evaluation::MeshVariant::Contour, {.n = 30000, .seed = 3});
  const PointAnalysis off = analyze(c.points, stage(false));
  const PointAnalysis on = analyze(c.points, stage(true));
  double sq_off = 0, sq_on = 0;
  std::size_t changed = 0;
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    sq_off += std::pow(test::unoriented_angle_deg(off.normals[i], c.truth[i]), 2);
    sq_on += std::pow(test::unoriented_angle_deg(on.normals[i], c.truth[i]), 2);
    changed += off.normals[i] != on.normals[i];
  }
  EXPECT_GT(changed, 0u);
  EXPECT_LT(sq_on, sq_off);
}

TEST(FlatRefit, ParametersAreChecked) {
  for (auto set : {+[](AnalysisParams& p) { p.flat_refit_max_confidence = 1.5; },
                   +[](AnalysisParams& p) { p.flat_refit_k = 2; },
                   +[](AnalysisParams& p) { p.flat_refit_agreement = 0; },
                   +[](AnalysisParams& p) { p.flat_refit_max_angle_deg = 0; },
                   +[](AnalysisParams& p) { p.flat_refit_min_spread = -0.1; },
                   +[](AnalysisParams& p) { p.flat_refit_max_residual = -1; }}) {
    AnalysisParams p;
    set(p);
    EXPECT_THROW(p.validate(), ParameterError);
  }
}

}  // namespace
}  // namespace onering
