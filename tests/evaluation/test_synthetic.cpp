// The synthetic test shapes (paper section 7.1), checked against independent answers: lattice
// distances counted by hand, the shapes' implicit equations, finite-difference normals, brute-force
// nearest neighbours and the stated noise bounds.
#include "onering/core/error.hpp"
#include "onering/evaluation/synthetic.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <string>

namespace onering::synthetic {
namespace {

constexpr double kPi = std::numbers::pi;

std::string describe(const PatchParams& p) {
  return std::string(shape_name(p.shape)) + " / " + std::string(pattern_name(p.pattern)) +
         (p.boundary ? " / boundary" : " / interior") + ", c = " + std::to_string(p.curvature) +
         ", seed = " + std::to_string(p.seed);
}

PatchParams params(Shape s, Pattern pat, bool boundary = false, double c = 1.0, std::uint64_t seed = 1) {
  PatchParams p;
  p.shape = s;
  p.pattern = pat;
  p.boundary = boundary;
  p.curvature = c;
  p.seed = seed;
  return p;
}

// Counts of squared distances from d in the parameter plane, in units of h^2, rounded to 1e-6.
std::map<long long, int> squared_distance_counts(const Patch& patch, double h = 1.0) {
  std::map<long long, int> counts;
  for (const std::uint32_t i : patch.neighbour_indices)
    ++counts[std::llround((patch.uv[i] - patch.uv[patch.centre_index]).squaredNorm() / (h * h) * 1e6)];
  return counts;
}

long long sq(double d2) { return std::llround(d2 * 1e6); }

bool contains(const std::vector<Eigen::Vector2d>& set, const Eigen::Vector2d& x) {
  return std::any_of(set.begin(), set.end(), [&](const Eigen::Vector2d& y) { return (x - y).norm() < 1e-9; });
}

// The unit normal f_u x f_v of the map f = surface_point by central differences (the map keeps the
// orientation of the (u, v) plane, so this is +z at the origin and continuous).
Eigen::Vector3d finite_difference_normal(Shape s, double c, double L, const Eigen::Vector2d& uv) {
  const double e = 1e-5 * L;
  const auto f = [&](double du, double dv) { return surface_point(s, c, L, uv + Eigen::Vector2d(du, dv)).position; };
  const Eigen::Vector3d fu = (f(e, 0) - f(-e, 0)) / (2 * e), fv = (f(0, e) - f(0, -e)) / (2 * e);
  return fu.cross(fv).normalized();
}

// Whether a central-difference stencil of size `e` at uv could straddle two faces.
bool near_crease(Shape s, const Eigen::Vector2d& uv, double e) {
  if (s == Shape::Edge) return std::abs(uv.x()) < e;
  if (s != Shape::Corner) return false;
  if (uv.norm() < 10 * e) return true;
  for (const double a : {kPi / 6, 5 * kPi / 6, 3 * kPi / 2})  // the edge rays
    if (std::abs(std::cos(a) * uv.y() - std::sin(a) * uv.x()) < e) return true;
  return false;
}

// Residual of the shape's implicit equation at a patch point made without normal noise; for the
// edge and corner, the distance to the plane of the face the sample was assigned to.
double surface_residual(Shape s, double c, double L, const Eigen::Vector3d& x, const Eigen::Vector3d& normal) {
  const double kappa = c / (1.5 * L);  // R = 1.5 L / c
  switch (s) {
    case Shape::Flat:
      return std::abs(x.z());
    case Shape::Cylinder: {
      const double R = 1 / kappa;
      return std::abs(std::hypot(x.x(), x.z() + R) - R);
    }
    case Shape::Sphere: {
      const double R = 1 / kappa;
      return std::abs((x - Eigen::Vector3d(0, 0, -R)).norm() - R);
    }
    case Shape::Saddle:
      return std::abs(x.z() - 0.5 * kappa * (x.x() * x.x() - x.y() * x.y()));
    case Shape::Edge:
    case Shape::Corner:
      return std::abs(normal.dot(x));  // every face passes through the origin
  }
  return 1e300;
}

// ---------------------------------------------------------------------------------------------

TEST(Synthetic, NamesRoundTrip) {
  const char* shapes[] = {"flat", "cylinder", "sphere", "saddle", "edge", "corner"};
  const char* patterns[] = {"grid", "hex", "contours", "even", "random"};
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(shape_name(kShapes[i]), shapes[i]);
    EXPECT_EQ(parse_shape(shapes[i]), kShapes[i]);
  }
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(pattern_name(kPatterns[i]), patterns[i]);
    EXPECT_EQ(parse_pattern(patterns[i]), kPatterns[i]);
  }
  EXPECT_FALSE(parse_shape("Flat"));
  EXPECT_FALSE(parse_shape(""));
  EXPECT_FALSE(parse_pattern("hexagonal"));
  EXPECT_FALSE(parse_pattern("grid "));
}

TEST(Synthetic, ExpectedClasses) {
  EXPECT_EQ(expected_class(Shape::Flat), ShapeClass::Flat);
  EXPECT_EQ(expected_class(Shape::Cylinder), ShapeClass::Ridge);
  EXPECT_EQ(expected_class(Shape::Sphere), ShapeClass::Bowl);
  EXPECT_EQ(expected_class(Shape::Saddle), ShapeClass::Saddle);
  EXPECT_EQ(expected_class(Shape::Edge), ShapeClass::Edge);
  EXPECT_EQ(expected_class(Shape::Corner), ShapeClass::Corner);
  for (const Shape s : kShapes) EXPECT_EQ(make_patch(params(s, Pattern::Grid)).label, expected_class(s));
}

TEST(Synthetic, GridInteriorIsTheFiveByFiveGrid) {
  for (const double h : {1.0, 0.25}) {
    for (const Shape s : kShapes) {
      PatchParams p = params(s, Pattern::Grid);
      p.spacing = h;
      const Patch patch = make_patch(p);
      SCOPED_TRACE(describe(p));
      ASSERT_EQ(patch.points.size(), 25u);
      ASSERT_EQ(patch.neighbours.size(), 24u);
      EXPECT_DOUBLE_EQ(patch.half_width, 2 * h);
      // 4 at h, 4 at sqrt2 h, 4 at 2h, 8 at sqrt5 h, 4 at sqrt8 h: the 5 x 5 grid.
      const std::map<long long, int> want{{sq(1), 4}, {sq(2), 4}, {sq(4), 4}, {sq(5), 8}, {sq(8), 4}};
      EXPECT_EQ(squared_distance_counts(patch, h), want);
      EXPECT_EQ(patch.uv[patch.centre_index], Eigen::Vector2d::Zero());
      for (const auto& w : patch.uv) {
        EXPECT_LE(w.cwiseAbs().maxCoeff(), 2 * h + 1e-12);
        EXPECT_NEAR(w.x() / h, std::round(w.x() / h), 1e-12);
        EXPECT_NEAR(w.y() / h, std::round(w.y() / h), 1e-12);
      }
      if (s == Shape::Flat) {  // in 3-D too
        std::map<long long, int> got;
        for (const auto& q : patch.neighbours) ++got[std::llround((q - patch.d).squaredNorm() / (h * h) * 1e6)];
        EXPECT_EQ(got, want);
      }
    }
  }
}

TEST(Synthetic, HexInteriorHasSixNearestAtSpacingAndSixfoldSymmetry) {
  for (const Shape s : kShapes) {
    const Patch patch = make_patch(params(s, Pattern::Hexagonal));
    SCOPED_TRACE(shape_name(s));
    ASSERT_EQ(patch.points.size(), 25u);
    // Triangular lattice shells: 6 at h, 6 at sqrt3 h, 6 at 2h; then 6 of the 12 at sqrt7 h.
    const std::map<long long, int> want{{sq(1), 6}, {sq(3), 6}, {sq(4), 6}, {sq(7), 6}};
    EXPECT_EQ(squared_distance_counts(patch), want);
    // The partly used sqrt7 shell is one whole orbit: the sample is invariant under 60-degree turns.
    const Eigen::Rotation2Dd turn(kPi / 3);
    for (const auto& w : patch.uv) EXPECT_TRUE(contains(patch.uv, turn * w)) << w.transpose();
    if (s == Shape::Flat) {
      for (int j = 0; j < 6; ++j) EXPECT_NEAR((patch.neighbours[j] - patch.d).norm(), 1.0, 1e-12);
      EXPECT_GT((patch.neighbours[6] - patch.d).norm(), 1.7);
    }
  }
}

TEST(Synthetic, GridAndHexBoundaryAreOneSidedAndMirrorSymmetric) {
  for (const Shape s : kShapes) {
    const Patch grid = make_patch(params(s, Pattern::Grid, true));
    const Patch hex = make_patch(params(s, Pattern::Hexagonal, true));
    SCOPED_TRACE(shape_name(s));
    EXPECT_TRUE(grid.on_boundary);
    ASSERT_EQ(grid.points.size(), 25u);
    ASSERT_EQ(hex.points.size(), 25u);
    // The grid: the same 5 x 5 block with d in the middle of its bottom row.
    for (const auto& w : grid.uv) {
      EXPECT_LE(std::abs(w.x()), 2 + 1e-12);
      EXPECT_GE(w.y(), -1e-12);
      EXPECT_LE(w.y(), 4 + 1e-12);
    }
    // The hex half-plane v >= 0: whole shells up to sqrt12 h (4 + 3 + 4 + 6 + 4 + 3 = 24).
    const std::map<long long, int> hex_want{{sq(1), 4}, {sq(3), 3}, {sq(4), 4}, {sq(7), 6}, {sq(9), 4}, {sq(12), 3}};
    EXPECT_EQ(squared_distance_counts(hex), hex_want);
    for (const Patch* patch : {&grid, &hex}) {
      for (const auto& w : patch->uv) {
        EXPECT_GE(w.y(), -1e-12);
        EXPECT_TRUE(contains(patch->uv, Eigen::Vector2d(-w.x(), w.y()))) << w.transpose();
      }
    }
  }
}

TEST(Synthetic, BoundaryNeighboursLieOnOneSide) {
  for (const Pattern pat : kPatterns) {
    for (const Shape s : kShapes) {
      for (const std::uint64_t seed : {1u, 2u, 3u}) {
        const PatchParams p = params(s, pat, true, 1.0, seed);
        const Patch patch = make_patch(p);
        SCOPED_TRACE(describe(p));
        EXPECT_EQ(patch.uv[patch.centre_index], Eigen::Vector2d::Zero());
        for (const std::uint32_t i : patch.neighbour_indices) EXPECT_GE(patch.uv[i].y(), -1e-12);
        if (s == Shape::Flat) {
          for (const auto& q : patch.neighbours) EXPECT_GE(q.y() - patch.d.y(), -1e-12);
        }
        if (s == Shape::Edge) {  // both faces in view
          EXPECT_TRUE(std::any_of(patch.uv.begin(), patch.uv.end(), [](const auto& w) { return w.x() < -0.5; }));
          EXPECT_TRUE(std::any_of(patch.uv.begin(), patch.uv.end(), [](const auto& w) { return w.x() > 0.5; }));
        }
        if (s == Shape::Corner && pat != Pattern::Random && pat != Pattern::EvenRandom) {  // all three faces
          std::vector<Eigen::Vector3d> faces;
          for (std::size_t i = 0; i < patch.points.size(); ++i) {
            if (patch.labels[i] != ShapeClass::Flat) continue;
            const auto& n = patch.normals[i];
            if (std::none_of(faces.begin(), faces.end(), [&](const auto& f) { return (f - n).norm() < 1e-9; }))
              faces.push_back(n);
          }
          EXPECT_EQ(faces.size(), 3u);
        }
      }
    }
  }
}

TEST(Synthetic, ContourPatternIsTenByThree) {
  for (const bool boundary : {false, true}) {
    const Patch patch = make_patch(params(Shape::Flat, Pattern::Contours, boundary));
    SCOPED_TRACE(boundary ? "boundary" : "interior");
    ASSERT_EQ(patch.points.size(), 30u);
    ASSERT_EQ(patch.neighbours.size(), 24u);
    EXPECT_DOUBLE_EQ(patch.half_width, 4.5);
    // Lines: interior along u at v = -4, 0, 4; boundary along v at u = -4, 0, 4.
    std::map<long long, std::vector<double>> lines;
    for (const auto& w : patch.uv) {
      const double across = boundary ? w.x() : w.y(), along = boundary ? w.y() : w.x();
      lines[std::llround(across)].push_back(along);
      EXPECT_NEAR(across, std::round(across), 1e-12);
    }
    ASSERT_EQ(lines.size(), 3u);
    EXPECT_EQ(lines.begin()->first, -4);
    EXPECT_EQ(lines.rbegin()->first, 4);
    for (auto& [across, along] : lines) {
      ASSERT_EQ(along.size(), 10u);
      std::sort(along.begin(), along.end());
      for (std::size_t j = 1; j < along.size(); ++j) EXPECT_NEAR(along[j] - along[j - 1], 1.0, 1e-12);
    }
    // d on the middle line: at its centre (4 samples on one side, 5 on the other) or at its end.
    const auto& middle = lines[0];
    EXPECT_TRUE(contains(patch.uv, Eigen::Vector2d::Zero()));
    const auto below = std::count_if(middle.begin(), middle.end(), [](double a) { return a < -1e-9; });
    if (boundary) {
      EXPECT_EQ(below, 0);
    } else {
      EXPECT_TRUE(below == 4 || below == 5) << below;
    }
    // Every sample of the middle line within 5h of d is among d's 24 nearest.
    int middle_in_q = 0;
    for (const std::uint32_t i : patch.neighbour_indices) {
      const Eigen::Vector2d w = patch.uv[i];
      if (std::abs(boundary ? w.x() : w.y()) < 1e-12 && w.norm() < 5 + 1e-9) ++middle_in_q;
    }
    EXPECT_EQ(middle_in_q, boundary ? 5 : 9);
  }
}

TEST(Synthetic, NeighboursAreTheNearestSamplesNearestFirst) {
  for (const Pattern pat : kPatterns) {
    for (const Shape s : kShapes) {
      PatchParams p = params(s, pat, pat == Pattern::Hexagonal, 0.8, 7);
      p.tangential_noise = 0.6;
      p.normal_noise = 0.4;
      const Patch patch = make_patch(p);
      SCOPED_TRACE(describe(p));
      ASSERT_EQ(patch.neighbours.size(), 24u);
      ASSERT_EQ(patch.neighbour_indices.size(), 24u);
      EXPECT_EQ(patch.d, patch.points[patch.centre_index]);
      EXPECT_EQ(patch.normal, patch.normals[patch.centre_index]);
      std::set<std::uint32_t> in_q(patch.neighbour_indices.begin(), patch.neighbour_indices.end());
      EXPECT_EQ(in_q.size(), 24u);
      EXPECT_FALSE(in_q.count(static_cast<std::uint32_t>(patch.centre_index)));
      double farthest = 0;
      for (std::size_t j = 0; j < 24; ++j) {
        const std::uint32_t i = patch.neighbour_indices[j];
        EXPECT_EQ(patch.neighbours[j], patch.points[i]);
        const double dist = (patch.points[i] - patch.d).norm();
        EXPECT_GE(dist, farthest);
        farthest = dist;
      }
      for (std::size_t i = 0; i < patch.points.size(); ++i) {  // brute force: nobody left out is nearer
        if (i == patch.centre_index || in_q.count(static_cast<std::uint32_t>(i))) continue;
        EXPECT_GE((patch.points[i] - patch.d).norm(), farthest);
      }
    }
  }
}

TEST(Synthetic, TruthNormalsAreUnitAndMatchFiniteDifferences) {
  for (const Pattern pat : kPatterns) {
    for (const Shape s : kShapes) {
      for (const double c : {0.0, 0.4, 1.0}) {
        for (const bool boundary : {false, true}) {
          PatchParams p = params(s, pat, boundary, c, 3);
          p.tangential_noise = 0.7;  // samples anywhere on the surface, not only at lattice sites
          const Patch patch = make_patch(p);
          SCOPED_TRACE(describe(p));
          const double L = patch.half_width;
          for (std::size_t i = 0; i < patch.points.size(); ++i) {
            const auto& n = patch.normals[i];
            EXPECT_NEAR(n.norm(), 1.0, 1e-12);
            const Eigen::Vector2d& w = patch.uv[i];
            if (patch.labels[i] == ShapeClass::Edge || patch.labels[i] == ShapeClass::Corner) continue;
            if (near_crease(s, w, 1e-4 * L)) continue;  // keep the difference stencil on one face
            EXPECT_LT((finite_difference_normal(s, c, L, w) - n).norm(), 1e-9) << "sample " << i;
          }
          // At d, with normals on both (all) sides: the average of the faces.
          if (s == Shape::Edge) {
            const double e = 1e-3 * L;
            const Eigen::Vector3d avg =
                (finite_difference_normal(s, c, L, {-e, 0.5 * L}) + finite_difference_normal(s, c, L, {e, 0.5 * L}))
                    .normalized();
            EXPECT_LT((avg - patch.normal).norm(), 1e-9);
            EXPECT_EQ(patch.labels[patch.centre_index], ShapeClass::Edge);
          }
          if (s == Shape::Corner) {
            Eigen::Vector3d sum = Eigen::Vector3d::Zero();
            for (const double a : {kPi / 2, 7 * kPi / 6, 11 * kPi / 6})
              sum += finite_difference_normal(s, c, L, 0.5 * L * Eigen::Vector2d(std::cos(a), std::sin(a)));
            EXPECT_LT((sum.normalized() - patch.normal).norm(), 1e-9);
            EXPECT_EQ(patch.labels[patch.centre_index], ShapeClass::Corner);
          }
          EXPECT_LT((patch.normal - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
        }
      }
    }
  }
}

TEST(Synthetic, NoiseFreePointsLieOnTheSurface) {
  for (const Pattern pat : kPatterns) {
    for (const Shape s : kShapes) {
      for (const double c : {0.25, 1.0}) {
        for (const bool boundary : {false, true}) {
          PatchParams p = params(s, pat, boundary, c, 11);
          p.tangential_noise = 1.0;  // sliding along the surface keeps the points on it
          const Patch patch = make_patch(p);
          SCOPED_TRACE(describe(p));
          const double L = patch.half_width;
          for (std::size_t i = 0; i < patch.points.size(); ++i) {
            EXPECT_LT(surface_residual(s, c, L, patch.points[i], patch.normals[i]), 1e-12 * L) << "sample " << i;
            // Oriented like d's normal, except where the sphere turns past its equator.
            const double R = 1.5 * L / c;
            const bool past_equator = (s == Shape::Sphere && patch.uv[i].norm() > kPi / 2 * R) ||
                                      (s == Shape::Cylinder && std::abs(patch.uv[i].x()) > kPi / 2 * R);
            EXPECT_EQ(patch.normals[i].dot(patch.normal) > 0, !past_equator) << "sample " << i;
          }
          // The edge's two faces and the corner's three are c * 90 degrees apart.
          if (s == Shape::Edge || s == Shape::Corner) {
            std::vector<Eigen::Vector3d> faces;
            for (std::size_t i = 0; i < patch.points.size(); ++i) {
              const auto& n = patch.normals[i];
              if (patch.labels[i] == ShapeClass::Flat &&
                  std::none_of(faces.begin(), faces.end(), [&](const auto& f) { return (f - n).norm() < 1e-9; }))
                faces.push_back(n);
            }
            ASSERT_GE(faces.size(), 2u);
            for (std::size_t a = 0; a < faces.size(); ++a)
              for (std::size_t b = a + 1; b < faces.size(); ++b)
                EXPECT_NEAR(std::acos(faces[a].dot(faces[b])), c * kPi / 2, 1e-9);
            // Samples on an edge ray lie in both neighbouring faces.
            for (std::size_t i = 0; i < patch.points.size(); ++i) {
              if (patch.labels[i] != ShapeClass::Edge) continue;
              const auto on = std::count_if(faces.begin(), faces.end(),
                                            [&](const auto& f) { return std::abs(f.dot(patch.points[i])) < 1e-12; });
              EXPECT_EQ(on, 2) << "sample " << i;
            }
          }
        }
      }
    }
  }
}

TEST(Synthetic, SmoothShapesHaveTheirLabelsAndFeaturesAreFound) {
  const Patch sphere = make_patch(params(Shape::Sphere, Pattern::Grid));
  for (const ShapeClass l : sphere.labels) EXPECT_EQ(l, ShapeClass::Bowl);
  const Patch saddle = make_patch(params(Shape::Saddle, Pattern::Hexagonal));
  for (const ShapeClass l : saddle.labels) EXPECT_EQ(l, ShapeClass::Saddle);
  const Patch cylinder = make_patch(params(Shape::Cylinder, Pattern::Contours));
  for (const ShapeClass l : cylinder.labels) EXPECT_EQ(l, ShapeClass::Ridge);
  // Edge on the grid: the middle column u = 0 is the edge line.
  const Patch edge = make_patch(params(Shape::Edge, Pattern::Grid));
  for (std::size_t i = 0; i < edge.points.size(); ++i)
    EXPECT_EQ(edge.labels[i], std::abs(edge.uv[i].x()) < 1e-12 ? ShapeClass::Edge : ShapeClass::Flat);
  // Corner on the grid: the apex, and the ray at 270 degrees (u = 0, v < 0); the rays at 30 and
  // 150 degrees miss every grid point.
  const Patch corner = make_patch(params(Shape::Corner, Pattern::Grid));
  for (std::size_t i = 0; i < corner.points.size(); ++i) {
    const auto& w = corner.uv[i];
    const ShapeClass want = w.norm() < 1e-12                         ? ShapeClass::Corner
                            : (std::abs(w.x()) < 1e-12 && w.y() < 0) ? ShapeClass::Edge
                                                                     : ShapeClass::Flat;
    EXPECT_EQ(corner.labels[i], want) << w.transpose();
  }
  // Corner on the hex lattice: all three rays run through lattice points (sqrt3 h and 2 sqrt3 h).
  const Patch hex_corner = make_patch(params(Shape::Corner, Pattern::Hexagonal));
  EXPECT_EQ(std::count(hex_corner.labels.begin(), hex_corner.labels.end(), ShapeClass::Edge), 3);
  EXPECT_EQ(std::count(hex_corner.labels.begin(), hex_corner.labels.end(), ShapeClass::Corner), 1);
}

TEST(Synthetic, CurvatureZeroIsFlatForEveryShape) {
  for (const Shape s : kShapes) {
    const Patch patch = make_patch(params(s, Pattern::Random, false, 0.0, 5));
    const Patch flat = make_patch(params(Shape::Flat, Pattern::Random, false, 0.0, 5));
    SCOPED_TRACE(shape_name(s));
    for (std::size_t i = 0; i < patch.points.size(); ++i) {
      EXPECT_LT((patch.points[i] - flat.points[i]).norm(), 1e-12);
      EXPECT_LT((patch.normals[i] - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
    }
  }
}

TEST(Synthetic, CylinderKeepsArcLengthAndSphereRadiusIsOneAndAHalfLOverC) {
  for (const double c : {0.3, 1.0, 1.9}) {
    const Patch cyl = make_patch(params(Shape::Cylinder, Pattern::Grid, false, c));
    const double R = 1.5 * cyl.half_width / c;
    for (std::size_t i = 0; i < cyl.points.size(); ++i) {
      const auto& x = cyl.points[i];
      EXPECT_NEAR(R * std::atan2(x.x(), x.z() + R), cyl.uv[i].x(), 1e-12);  // arc length from the top line
      EXPECT_NEAR(x.y(), cyl.uv[i].y(), 1e-12);
    }
    const Patch sph = make_patch(params(Shape::Sphere, Pattern::Hexagonal, true, c));
    const double Rs = 1.5 * sph.half_width / c;
    const Eigen::Vector3d centre(0, 0, -Rs);
    for (std::size_t i = 0; i < sph.points.size(); ++i) {
      EXPECT_NEAR((sph.points[i] - centre).norm(), Rs, 1e-12);
      EXPECT_LT(((sph.points[i] - centre).normalized() - sph.normals[i]).norm(), 1e-12);  // outward
      // geodesic distance from the pole = parameter distance from d
      const Eigen::Vector3d& n = sph.normals[i];
      EXPECT_NEAR(Rs * std::atan2(std::hypot(n.x(), n.y()), n.z()), sph.uv[i].norm(), 1e-12);
    }
  }
}

TEST(Synthetic, NormalNoiseStaysWithinATenthOfTheWidth) {
  double largest = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    for (const Pattern pat : kPatterns) {
      for (const Shape s : kShapes) {
        PatchParams p = params(s, pat, seed % 2 == 0, 0.9, seed);
        p.normal_noise = 1.0;
        const Patch noisy = make_patch(p);
        p.normal_noise = 0.0;
        const Patch clean = make_patch(p);
        SCOPED_TRACE(describe(p));
        ASSERT_EQ(noisy.points.size(), clean.points.size());
        const double bound = 2 * noisy.half_width / 10;
        for (std::size_t i = 0; i < noisy.points.size(); ++i) {
          const Eigen::Vector3d move = noisy.points[i] - clean.points[i];
          EXPECT_LE(move.norm(), bound * (1 + 1e-12));
          EXPECT_LT(move.cross(clean.normals[i]).norm(), 1e-12 * noisy.half_width);  // along the normal
          EXPECT_EQ(noisy.normals[i], clean.normals[i]);
          largest = std::max(largest, move.norm() / bound);
        }
      }
    }
  }
  EXPECT_GT(largest, 0.99);  // the whole range is used
}

TEST(Synthetic, TangentialNoiseStaysWithinHalfTheSpacing) {
  double largest = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    for (const Pattern pat : kPatterns) {
      for (const Shape s : kShapes) {
        for (const double h : {1.0, 0.5}) {
          PatchParams p = params(s, pat, seed % 2 == 1, 0.9, seed);
          p.spacing = h;
          p.tangential_noise = 1.0;
          const Patch noisy = make_patch(p);
          p.tangential_noise = 0.0;
          const Patch clean = make_patch(p);
          SCOPED_TRACE(describe(p));
          ASSERT_EQ(noisy.points.size(), clean.points.size());
          EXPECT_EQ(noisy.d, clean.d);  // d stays on its feature
          for (std::size_t i = 0; i < noisy.points.size(); ++i) {
            const double slide = (noisy.uv[i] - clean.uv[i]).norm();
            EXPECT_LE(slide, h / 2 * (1 + 1e-12));
            largest = std::max(largest, slide / (h / 2));
            // In 3-D too, except for the saddle's stretching graph map.
            if (s != Shape::Saddle) {
              EXPECT_LE((noisy.points[i] - clean.points[i]).norm(), h / 2 * (1 + 1e-9));
            }
          }
        }
      }
    }
  }
  EXPECT_GT(largest, 0.99);

  PatchParams p = params(Shape::Corner, Pattern::Grid);
  p.tangential_noise = 1.0;
  p.tangential_noise_at_d = true;
  const Patch moved = make_patch(p);
  EXPECT_GT(moved.uv[moved.centre_index].norm(), 0.0);
  EXPECT_LE(moved.uv[moved.centre_index].norm(), 0.5);
  EXPECT_EQ(moved.label, ShapeClass::Corner);
}

TEST(Synthetic, NoiseLevelsScaleTheSameDisplacements) {
  PatchParams p = params(Shape::Saddle, Pattern::EvenRandom, false, 1.0, 9);
  p.tangential_noise = 0.2;
  const Patch a = make_patch(p);
  p.tangential_noise = 0.4;
  p.normal_noise = 0.3;
  const Patch b = make_patch(p);
  p.tangential_noise = 0;
  p.normal_noise = 0;
  const Patch clean = make_patch(p);
  for (std::size_t i = 0; i < a.uv.size(); ++i)
    EXPECT_LT(((b.uv[i] - clean.uv[i]) - 2 * (a.uv[i] - clean.uv[i])).norm(), 1e-12);
}

TEST(Synthetic, SameSeedSamePatchDifferentSeedDifferentPattern) {
  for (const Pattern pat : kPatterns) {
    for (const Shape s : kShapes) {
      PatchParams p = params(s, pat, false, 1.0, 42);
      p.tangential_noise = 0.5;
      p.normal_noise = 0.5;
      const Patch a = make_patch(p), b = make_patch(p);
      SCOPED_TRACE(describe(p));
      EXPECT_EQ(a.points, b.points);
      EXPECT_EQ(a.normals, b.normals);
      EXPECT_EQ(a.neighbour_indices, b.neighbour_indices);
      p.seed = 43;
      const Patch other = make_patch(p);
      EXPECT_NE(a.points, other.points);
      if (pat == Pattern::Random || pat == Pattern::EvenRandom) {  // the pattern itself changes
        p.tangential_noise = 0;
        p.normal_noise = 0;
        const Patch x = make_patch(p);
        p.seed = 42;
        const Patch y = make_patch(p);
        EXPECT_NE(x.uv, y.uv);
      }
    }
  }
}

TEST(Synthetic, RandomPatternsFillTheirRegionAndEvenOnesKeepTheirDistance) {
  double closest_random = 1e300;
  for (std::uint64_t seed = 1; seed <= 30; ++seed) {
    for (const bool boundary : {false, true}) {
      for (const Pattern pat : {Pattern::Random, Pattern::EvenRandom}) {
        const Patch patch = make_patch(params(Shape::Flat, pat, boundary, 1.0, seed));
        ASSERT_EQ(patch.points.size(), 25u);
        EXPECT_EQ(patch.uv[patch.centre_index], Eigen::Vector2d::Zero());
        // Area 25 h^2: the disk of radius sqrt(25 / pi) or the half-disk of radius sqrt(50 / pi).
        const double radius = std::sqrt((boundary ? 50.0 : 25.0) / kPi);
        double closest = 1e300;
        for (std::size_t i = 0; i < patch.uv.size(); ++i) {
          EXPECT_LE(patch.uv[i].norm(), radius);
          if (boundary) {
            EXPECT_GE(patch.uv[i].y(), 0.0);
          }
          for (std::size_t j = 0; j < i; ++j) closest = std::min(closest, (patch.uv[i] - patch.uv[j]).norm());
        }
        if (pat == Pattern::EvenRandom) {
          EXPECT_GE(closest, 0.8);
        } else {
          closest_random = std::min(closest_random, closest);
        }
      }
    }
  }
  EXPECT_LT(closest_random, 0.5);  // plain random samples do clump
}

TEST(Synthetic, CurvatureOneCurvesTheBowlModelBeyondItsThreshold) {
  // The bowl model of section 5: y = a x^2 + b fitted to the neighbours (x: distance in the tangent
  // plane, y: depth below it), alpha = atan(a max |q - d|). Flat below pi/16, curved above pi/8;
  // c = 1 is meant to give 25-30 degrees.
  const auto alpha = [](const Patch& patch) {
    Eigen::Matrix2d A = Eigen::Matrix2d::Zero();
    Eigen::Vector2d r = Eigen::Vector2d::Zero();
    double far = 0;
    for (const auto& q : patch.neighbours) {
      const Eigen::Vector3d e = q - patch.d;
      const double y = -e.dot(patch.normal), x = (e + y * patch.normal).norm();
      const Eigen::Vector2d row(x * x, 1);
      A += row * row.transpose();
      r += row * y;
      far = std::max(far, e.norm());
    }
    return std::atan(A.ldlt().solve(r)(0) * far);
  };
  for (const Pattern pat : kPatterns) {
    const double a1 = alpha(make_patch(params(Shape::Sphere, pat, false, 1.0)));
    const double a0 = alpha(make_patch(params(Shape::Sphere, pat, false, 0.1)));
    SCOPED_TRACE(pattern_name(pat));
    EXPECT_GT(a1, 24 * kPi / 180);
    EXPECT_LT(a1, 31 * kPi / 180);
    EXPECT_LT(a0, kPi / 16);
  }
}

TEST(Synthetic, RejectsBadParameters) {
  const auto rejects = [](PatchParams p) { EXPECT_THROW(make_patch(p), ParameterError) << describe(p); };
  PatchParams p;
  p.tangential_noise = -0.1;
  rejects(p);
  p = {};
  p.normal_noise = std::nan("");
  rejects(p);
  p = {};
  p.spacing = 0;
  rejects(p);
  p = {};
  p.neighbours = 0;
  rejects(p);
  p = params(Shape::Edge, Pattern::Grid, false, 2.0);
  rejects(p);
  p = params(Shape::Corner, Pattern::Grid, false, 1.34);
  rejects(p);
  p = params(Shape::Sphere, Pattern::Grid, false, -1);
  rejects(p);
  p = params(Shape::Sphere, Pattern::Grid, true, 2.2);  // geodesic reach sqrt20 h / (1.5 * 2h / 2.2) > pi
  rejects(p);
  p = params(Shape::Cylinder, Pattern::Contours, false, 1.0);
  p.neighbours = 30;  // only 29 others
  rejects(p);
  p = params(Shape::Flat, Pattern::EvenRandom);
  p.min_distance = 1.0;
  rejects(p);
  EXPECT_NO_THROW(make_patch(params(Shape::Corner, Pattern::Grid, true, 1.3)));
  EXPECT_NO_THROW(make_patch(params(Shape::Sphere, Pattern::Grid, true, 2.0)));
}

}  // namespace
}  // namespace onering::synthetic
