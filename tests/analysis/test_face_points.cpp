// The points a feature plane needs (edge_face_min_points, corner_face_min_points; docs/decisions.md,
// "Points per face"): three points fit a plane exactly, so a face of d and two others (or three,
// one degree of freedom) wins eq. 10 whatever the surface does. Under noise such faces made false corners at the
// boundary of an edge (a row of samples through d) and false edges on smooth contour patches
// (the samples of d's own contour line).

#include "onering/analysis/analyze.hpp"
#include "onering/evaluation/synthetic.hpp"
#include "onering/evaluation/synthetic_sweep.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace onering {
namespace {

struct Tally {
  double mean = 0;
  int below = 0;  // samples with |dot| at or below 0.9
  int labelled_corner = 0;
  int labelled_edge = 0;
  int total = 0;
};

// As bench synthetic samples them (curvature 1; its analysis parameters: k = shape_k = 24, every
// feature model).
Tally sweep(synthetic::Shape shape, synthetic::Pattern pattern, bool boundary, const AnalysisParams& p,
            std::uint64_t seeds = 6) {
  Tally t;
  for (const double noise : {0.8, 0.9, 1.0})
    for (const double tangential : {0.0, 0.3, 0.6})
      for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
        const std::uint64_t s = seed * 7907 + static_cast<std::uint64_t>(noise * 100 + tangential * 10);
        const synthetic::Patch patch =
            synthetic::make_patch(synthetic::sample_params(shape, pattern, 1.0, tangential, noise, 24, s, boundary));
        const PointResult r = analyze_neighbourhood(patch.d, patch.neighbours, p, s);
        const double dot = std::abs(r.normal.dot(patch.normal));
        t.mean += dot;
        t.below += dot <= 0.9;
        t.labelled_corner += r.shape == ShapeClass::Corner;
        t.labelled_edge += r.shape == ShapeClass::Edge;
        ++t.total;
      }
  t.mean /= t.total;
  return t;
}

TEST(FacePoints, TheBoundaryRowOfANoisyEdgeIsNoThirdFace) {
  const AnalysisParams p = evaluation::sweep_analysis_params();
  AnalysisParams before = p;  // the limit until stop 26: d and two more points
  before.edge_face_min_points = before.corner_face_min_points = 2;
  for (const synthetic::Pattern pat : {synthetic::Pattern::Grid, synthetic::Pattern::Hexagonal}) {
    const Tally now = sweep(synthetic::Shape::Edge, pat, true, p);
    const Tally old = sweep(synthetic::Shape::Edge, pat, true, before);
    std::printf("%s boundary edge: mean |dot| %.4f (before %.4f), %d (%d) at or below 0.9, %d (%d) corners of %d\n",
                std::string(synthetic::pattern_name(pat)).c_str(), now.mean, old.mean, now.below, old.below,
                now.labelled_corner, old.labelled_corner, now.total);
    // Measured: grid 0.930 (before 0.866), 12 (26) at or below 0.9, 13 (35) corners of 54;
    // hex 0.957 (0.909), 10 (20), 13 (26).
    EXPECT_GT(old.labelled_corner, now.labelled_corner + 5);  // the false corners were there
    EXPECT_LE(2 * now.below, old.below + 2);
    EXPECT_GT(now.mean, old.mean + 0.02);
    EXPECT_GT(now.mean, 0.9);
  }
}

TEST(FacePoints, AContourSliceThroughDIsNoEdgeFace) {
  const AnalysisParams p = evaluation::sweep_analysis_params();
  AnalysisParams before = p;
  before.edge_face_min_points = before.corner_face_min_points = 2;
  for (const synthetic::Shape shape : {synthetic::Shape::Flat, synthetic::Shape::Cylinder}) {
    const Tally now = sweep(shape, synthetic::Pattern::Contours, false, p, 24);
    const Tally old = sweep(shape, synthetic::Pattern::Contours, false, before, 24);
    std::printf("%s contours: mean |dot| %.4f (before %.4f), %d (%d) at or below 0.9, %d (%d) edges of %d\n",
                std::string(synthetic::shape_name(shape)).c_str(), now.mean, old.mean, now.below, old.below,
                now.labelled_edge, old.labelled_edge, now.total);
    // Measured: flat 0.9971 (before 0.9914), 1 (6) at or below 0.9, 1 (10) edges of 216;
    // cylinder 0.9955 (0.9887), 2 (7), 5 (12).
    EXPECT_GE(old.below, 4);  // the false edges were there
    EXPECT_LE(2 * now.below, old.below);
    EXPECT_LE(2 * now.labelled_edge, old.labelled_edge);
    EXPECT_GT(now.mean, old.mean);
    EXPECT_GT(now.mean, 0.98);
  }
}

TEST(FacePoints, ACubeCornerWithFourPointsPerFaceIsStillACorner) {
  // Four points of Q on each face besides d, the fewest a corner's face may hold by default: still
  // a corner with the average normal. With the minimum at five it is none (corner_face_min_points).
  std::vector<Eigen::Vector3d> q;
  auto face = [&](int points, auto map) {
    const double uv[4][2] = {{0.1, 0.1}, {0.2, 0.05}, {0.05, 0.2}, {0.2, 0.2}};
    for (int k = 0; k < points; ++k) q.push_back(map(-uv[k][0], -uv[k][1]));
  };
  face(4, [](double a, double b) { return Eigen::Vector3d(a, b, 0); });
  face(4, [](double a, double b) { return Eigen::Vector3d(0, a, b); });
  face(4, [](double a, double b) { return Eigen::Vector3d(b, 0, a); });
  AnalysisParams p;
  p.k = p.shape_k = static_cast<int>(q.size());
  p.features = Features::All;
  const PointResult r = analyze_neighbourhood(Eigen::Vector3d::Zero(), q, p, 1);
  EXPECT_EQ(r.shape, ShapeClass::Corner);
  EXPECT_GT(std::abs(r.normal.dot(Eigen::Vector3d(1, 1, 1).normalized())), 0.99);
  p.corner_face_min_points = 5;
  EXPECT_NE(analyze_neighbourhood(Eigen::Vector3d::Zero(), q, p, 1).shape, ShapeClass::Corner);
}

}  // namespace
}  // namespace onering
