// Rings across a gap (params gap_jet_*): where contour slices are farther apart than the
// retries reach, a point whose one-ring keeps a gap takes the normal of a jet over a larger
// neighbourhood, but only where that jet fits it closely (not across a crease).

#include "onering/analysis/analyze.hpp"
#include "onering/core/error.hpp"
#include "onering/evaluation/mesh_cases.hpp"
#include "onering/evaluation/reference_surface.hpp"

#include "contour_cases.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

namespace onering {
namespace {

using test::contour_case;
using test::rms_deg;

AnalysisParams without_gap_jets() {
  AnalysisParams p;
  p.gap_jet_k = 0;
  return p;
}

TEST(GapJet, WideContourGapsOnASmoothSurfaceGetBetterNormals) {
  const evaluation::MeshCase c = contour_case("ellipsoid.off", 12000, 16);
  AnalysisReport report;
  const PointAnalysis with = analyze(c.points, AnalysisParams{}, {}, &report);
  const PointAnalysis without = analyze(c.points, without_gap_jets());
  const double e_with = rms_deg(with, c.truth), e_without = rms_deg(without, c.truth);
  // Measured: 21.7 -> 11.2 degrees, 1 448 of the 11 993 points.
  EXPECT_GT(report.gap_jets, c.points.size() / 50) << "points whose ring kept a gap";
  EXPECT_LT(e_with, 0.6 * e_without) << "RMS with " << e_with << ", without " << e_without;
  std::size_t changed = 0;
  for (std::size_t i = 0; i < with.size(); ++i) {
    changed += with.normals[i] != without.normals[i];
    // Same side, same ring and shape: only the normal is the jet's.
    EXPECT_GE(with.normals[i].dot(without.normals[i]), 0.0) << "point " << i;
    EXPECT_EQ(with.shape[i], without.shape[i]) << "point " << i;
  }
  EXPECT_EQ(changed, report.gap_jets);
  EXPECT_EQ(with.rings.indices, without.rings.indices);
}

TEST(GapJet, CreasesKeepTheSearchsNormal) {
  // On fandisk's creases a jet across the slices bends over the edge. With the residual test
  // off the error rises; with it, the jets are taken only where they fit.
  const evaluation::MeshCase c = contour_case("fandisk.off", 8000, 8);
  AnalysisParams any;
  any.gap_jet_max_residual = 1e9;
  const double e_default = rms_deg(analyze(c.points), c.truth),
               e_without = rms_deg(analyze(c.points, without_gap_jets()), c.truth),
               e_any = rms_deg(analyze(c.points, any), c.truth);
  // Measured: default 15.78, without 15.78, with the residual test off 17.12 degrees.
  EXPECT_LE(e_default, 1.01 * e_without) << "default " << e_default << ", without " << e_without;
  EXPECT_GT(e_any, e_default + 0.5) << "residual test off " << e_any << ", default " << e_default;
}

TEST(GapJet, AOneSidedNeighbourhoodKeepsTheSearchsNormal) {
  // The rim of an open hemisphere: the rings there have a gap, and so does the neighbourhood of
  // the jet (a half disk, centroid about 0.4 of its radius from the point). Its normal would be an
  // extrapolation; only the offset test stops it, since a sphere fits a quadric closely.
  PointSet ps;
  for (const Eigen::Vector3d& p : test::sphere_points(12000, 1.0, 7))
    if (p.z() >= 0) ps.positions.push_back(p);
  AnalysisParams lenient;
  lenient.gap_jet_max_offset = 10;
  AnalysisReport strict_report, lenient_report;
  (void)analyze(ps, AnalysisParams{}, {}, &strict_report);
  (void)analyze(ps, lenient, {}, &lenient_report);
  // Measured: 7 and 145 (the 7 are inside the cap, where random sampling left a ring a gap).
  EXPECT_GT(lenient_report.gap_jets, 50u);
  EXPECT_LT(10 * strict_report.gap_jets, lenient_report.gap_jets)
      << strict_report.gap_jets << " with the offset test, " << lenient_report.gap_jets << " without";
}

TEST(GapJet, SameNormalsOnOneAndTwoThreads) {
  const evaluation::MeshCase c = contour_case("ellipsoid.off", 6000, 16);
  RunControl one, two;
  one.threads = 1;
  two.threads = 2;
  AnalysisReport report;
  const PointAnalysis a = analyze(c.points, AnalysisParams{}, one, &report);
  const PointAnalysis b = analyze(c.points, AnalysisParams{}, two);
  EXPECT_GT(report.gap_jets, 0u);
  EXPECT_EQ(a.normals, b.normals);
}

TEST(GapJet, OnlyGapsTheRetriesLeaveAreRefitted) {
  // A retry that closes the gap clears the point's flag: without retries every ring with a gap
  // is a candidate, so more points take a jet.
  const evaluation::MeshCase c = contour_case("ellipsoid.off", 6000, 16);
  AnalysisParams no_retries;
  no_retries.adaptive_k = AdaptiveK::Off;
  AnalysisReport with_retries, without;
  (void)analyze(c.points, AnalysisParams{}, {}, &with_retries);
  (void)analyze(c.points, no_retries, {}, &without);
  EXPECT_LT(with_retries.gap_jets, without.gap_jets);  // measured: 1 066 and 4 728
}

TEST(GapJet, ACloudSmallerThanTheJetIsLeftAlone) {
  const evaluation::MeshCase c = contour_case("ellipsoid.off", 6000, 16);
  AnalysisParams huge;
  huge.gap_jet_k = 10000;
  AnalysisReport report;
  const PointAnalysis a = analyze(c.points, huge, {}, &report), b = analyze(c.points, without_gap_jets());
  EXPECT_EQ(report.gap_jets, 0u);
  EXPECT_EQ(a.normals, b.normals);
}

TEST(GapJet, ParametersAreCheckedAndSettable) {
  AnalysisParams p;
  set_param(p, "gap_jet_k", "60");
  set_param(p, "gap_jet_max_residual", "0.01");
  set_param(p, "gap_jet_max_offset", "0.2");
  EXPECT_EQ(p.gap_jet_k, 60);
  EXPECT_DOUBLE_EQ(p.gap_jet_max_residual, 0.01);
  EXPECT_DOUBLE_EQ(p.gap_jet_max_offset, 0.2);
  p.gap_jet_k = 5;  // a jet needs 7 points
  EXPECT_THROW(p.validate(), ParameterError);
  p.gap_jet_k = 0;
  EXPECT_NO_THROW(p.validate());
  p.gap_jet_max_residual = -1;
  EXPECT_THROW(p.validate(), ParameterError);
  p.gap_jet_max_residual = 0.025;
  p.gap_jet_max_offset = -0.1;
  EXPECT_THROW(p.validate(), ParameterError);
  p.gap_jet_max_offset = 0.3;
  p.gap_jet_k = 10001;
  EXPECT_THROW(p.validate(), ParameterError);
  p.gap_jet_k = 100;
  p.gap_jet_min_conditioning = 2;
  EXPECT_THROW(p.validate(), ParameterError);
  p.gap_jet_min_conditioning = 0.001;
  p.gap_jet_max_residual = std::nan("");
  EXPECT_THROW(p.validate(), ParameterError);
}

}  // namespace
}  // namespace onering
