// Normals across contour slices (params slice_*): a point whose neighbourhood is one slice's
// curve has the slicing plane's normal from the search; where the slices on both sides are near
// and agree, the strip between them gives the surface's.

#include "onering/analysis/analyze.hpp"
#include "onering/core/error.hpp"
#include "onering/evaluation/mesh_cases.hpp"
#include "onering/evaluation/reference_surface.hpp"

#include "contour_cases.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>

namespace onering {
namespace {

using test::contour_case;
using test::rms_deg;

AnalysisParams without_slice_normals() {
  AnalysisParams p;
  p.slice_search_k = 0;
  return p;
}

TEST(SliceNormal, ASlicedSphereGetsTheNormalsOfTheStripsBetweenItsSlices) {
  // Slices 16 spacings apart: at mid-latitudes the neighbours of a point are its own circle.
  const evaluation::MeshCase c = contour_case("sphere.off", 12000, 16);
  AnalysisReport report;
  const PointAnalysis with = analyze(c.points, AnalysisParams{}, {}, &report);
  const PointAnalysis without = analyze(c.points, without_slice_normals());
  const double e_with = rms_deg(with, c.truth), e_without = rms_deg(without, c.truth);
  // Measured: 25.75 -> 6.34 degrees, 2 828 of the 11 970 points.
  EXPECT_GT(report.slice_normals, c.points.size() / 20);
  EXPECT_LT(e_with, 0.4 * e_without) << "RMS with " << e_with << ", without " << e_without;
  std::size_t changed = 0;
  for (std::size_t i = 0; i < with.size(); ++i) {
    if (with.normals[i] == without.normals[i]) continue;
    ++changed;
    // Same ring and shape: only the normal is the strip's, and it is the surface's.
    EXPECT_EQ(with.shape[i], without.shape[i]) << "point " << i;
    EXPECT_LT(test::unoriented_angle_deg(with.normals[i], c.truth[i]), 15.0) << "point " << i;
  }
  EXPECT_EQ(changed, report.slice_normals);
  EXPECT_EQ(with.rings.indices, without.rings.indices);
}

TEST(SliceNormal, ObliqueSlicesStoredInSinglePrecisionStillCount) {
  // Slicing planes that are not axis-aligned, with coordinates rounded to float (a PLY of
  // floats): a slice is then coplanar only to about 1e-5 of the spacing, not exactly.
  const evaluation::MeshCase c = contour_case("sphere.off", 12000, 16);
  const Eigen::Matrix3d r = (Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized())).toRotationMatrix();
  PointSet rotated;
  std::vector<Eigen::Vector3d> truth;
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    rotated.positions.push_back((r * c.points.positions[i]).cast<float>().cast<double>());
    truth.push_back(r * c.truth[i]);
  }
  AnalysisReport report;
  const PointAnalysis with = analyze(rotated, AnalysisParams{}, {}, &report);
  const double e_with = rms_deg(with, truth), e_without = rms_deg(analyze(rotated, without_slice_normals()), truth);
  EXPECT_GT(report.slice_normals, c.points.size() / 20);
  EXPECT_LT(e_with, 0.5 * e_without) << "RMS with " << e_with << ", without " << e_without;
}

TEST(SliceNormal, UniformSamplesAndFlatGridsAreLeftAlone) {
  // A uniform sample is never coplanar to 1e-4 of its spacing. A flat grid is, and here two
  // slanted planes above and below it give every point a side on each, but its neighbours fill
  // the plane: the line test keeps the grid's normal, which is the surface's. Without that test
  // (slice_line_spread = 1) the grid's points take strips to the slanted planes.
  PointSet sphere;
  sphere.positions = test::sphere_points(4000, 1.0, 11);
  AnalysisReport sphere_report;
  const PointAnalysis s = analyze(sphere, AnalysisParams{}, {}, &sphere_report);
  EXPECT_EQ(sphere_report.slice_normals, 0u);
  EXPECT_EQ(s.normals, analyze(sphere, without_slice_normals()).normals);

  PointSet grid;
  for (int x = 0; x < 40; ++x)
    for (int y = 0; y < 40; ++y) {
      grid.positions.emplace_back(0.01 * x, 0.01 * y, 0.0);
      grid.positions.emplace_back(0.01 * x, 0.01 * y, 0.05 + 0.1 * 0.01 * x);   // above, slanted
      grid.positions.emplace_back(0.01 * x, 0.01 * y, -0.05 - 0.1 * 0.01 * x);  // below, slanted
    }
  AnalysisReport with_test, without_test;
  const PointAnalysis g = analyze(grid, AnalysisParams{}, {}, &with_test);
  EXPECT_EQ(with_test.slice_normals, 0u);
  EXPECT_EQ(g.normals, analyze(grid, without_slice_normals()).normals);
  AnalysisParams no_line_test;
  no_line_test.slice_line_spread = 1;
  (void)analyze(grid, no_line_test, {}, &without_test);
  EXPECT_GT(without_test.slice_normals, 100u);
}

TEST(SliceNormal, SameNormalsOnOneAndTwoThreads) {
  const evaluation::MeshCase c = contour_case("sphere.off", 6000, 16);
  RunControl one, two;
  one.threads = 1;
  two.threads = 2;
  AnalysisReport report;
  const PointAnalysis a = analyze(c.points, AnalysisParams{}, one, &report);
  const PointAnalysis b = analyze(c.points, AnalysisParams{}, two);
  EXPECT_GT(report.slice_normals, 0u);
  EXPECT_EQ(a.normals, b.normals);
}

TEST(SliceNormal, ParametersAreCheckedAndSettable) {
  AnalysisParams p;
  set_param(p, "slice_search_k", "50");
  set_param(p, "slice_side_agreement", "0.9");
  set_param(p, "slice_line_k", "8");
  EXPECT_EQ(p.slice_search_k, 50);
  EXPECT_DOUBLE_EQ(p.slice_side_agreement, 0.9);
  EXPECT_EQ(p.slice_line_k, 8);
  EXPECT_NO_THROW(p.validate());
  p.slice_search_k = 1;
  EXPECT_THROW(p.validate(), ParameterError);
  p.slice_search_k = 0;
  EXPECT_NO_THROW(p.validate());
  p.slice_line_spread = 2;
  EXPECT_THROW(p.validate(), ParameterError);
  p.slice_line_spread = 0.05;
  p.slice_plane_tolerance = -1;
  EXPECT_THROW(p.validate(), ParameterError);
  p.slice_plane_tolerance = 1e-6;
  p.slice_lift = std::nan("");
  EXPECT_THROW(p.validate(), ParameterError);
  p.slice_lift = 0.5;
  p.slice_max_along = 1.5;
  EXPECT_THROW(p.validate(), ParameterError);
}

}  // namespace
}  // namespace onering
