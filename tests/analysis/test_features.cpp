// Section 6: sharp edges, corners, boundaries, and the adaptive neighbourhoods of section 6.1.

#include "onering/analysis/analyze.hpp"
#include "onering/analysis/feature_models.hpp"
#include "onering/core/knn_index.hpp"
#include "onering/evaluation/baselines.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <random>
#include <span>

namespace onering {
namespace {

constexpr double kPi = std::numbers::pi;

AnalysisParams with_features() {
  AnalysisParams p;
  p.features = Features::All;
  return p;
}

std::vector<Eigen::Vector3d> svd_normals(const PointSet& ps) {
  const KnnIndex index(ps.positions);
  return baseline_normals(ps.positions, compute_knn(index, 25), BaselineParams{});
}

// A convex 90-degree edge along y: face A is z = 0, x <= 0 (normal +z), face B is x = 0, z <= 0
// (normal +x). Face B is sampled `density` times as densely as A (figure 1a). Random sampling
// also puts points on the edge line itself, at A's spacing.
struct EdgeSet {
  PointSet points;
  std::vector<Eigen::Vector3d> truth;  // face normal, or the bisector on the edge line
  std::vector<double> spacings_away;   // distance from the edge line in spacings of the sparser face
};

EdgeSet edge_set(bool random, double density) {
  EdgeSet e;
  const double h = 0.05;
  const Eigen::Vector3d a = Eigen::Vector3d::UnitZ(), b = Eigen::Vector3d::UnitX(), bis = (a + b).normalized();
  auto add = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& n, double away) {
    e.points.positions.push_back(p);
    e.truth.push_back(n);
    e.spacings_away.push_back(away);
  };
  if (!random) {
    const double hb = h / std::sqrt(density);
    for (int i = 0; i <= 20; ++i)
      for (int j = -20; j <= 20; ++j) add({-i * h, j * h, 0}, i == 0 ? bis : a, i);
    for (int i = 1; i * hb <= 1.0; ++i)
      for (int j = -static_cast<int>(1.0 / hb); j * hb <= 1.0; ++j) add({0, j * hb, -i * hb}, b, i * hb / h);
  } else {
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(0, 1);
    const double sa = std::sqrt(2.0 / 1600);  // mean spacing of the sparser face A
    for (int i = 0; i < 1600; ++i) {
      const double x = -u(rng);
      add({x, 2 * u(rng) - 1, 0}, a, -x / sa);
    }
    for (int i = 0; i < static_cast<int>(1600 * density); ++i) {
      const double z = -u(rng);
      add({0, 2 * u(rng) - 1, z}, b, -z / sa);
    }
    for (int j = -28; j <= 28; ++j) add({0, j * sa, 0}, bis, 0);
  }
  return e;
}

// Points away from the patch's own outer border (whose neighbourhoods are one-sided).
bool inner(const Eigen::Vector3d& p) { return std::abs(p.y()) < 0.5 && p.x() > -0.7 && p.z() > -0.7; }

TEST(Features, EdgePointsGetTheBisectorAndFacePointsTheirFacesNormal) {
  for (bool random : {false, true})
    for (double density : {1.0, 4.0}) {
      const EdgeSet e = edge_set(random, density);
      const PointAnalysis a = analyze(e.points, with_features());
      const std::vector<Eigen::Vector3d> svd = svd_normals(e.points);
      int on = 0, on_ok = 0, on_edge_label = 0, off = 0, off_ok = 0;
      double ours_on = 0, svd_on = 0, ours_off = 0, svd_off = 0;
      for (std::size_t i = 0; i < e.points.size(); ++i) {
        if (!inner(e.points.positions[i])) continue;
        const double ours = test::unoriented_angle_deg(a.normals[i], e.truth[i]);
        const double base = test::unoriented_angle_deg(svd[i], e.truth[i]);
        if (e.spacings_away[i] == 0) {
          ++on;
          on_ok += ours < 5;
          on_edge_label += a.shape[i] == ShapeClass::Edge;
          ours_on += ours;
          svd_on += base;
        } else if (e.spacings_away[i] >= 1) {
          ++off;
          off_ok += ours < 5;
          ours_off += ours;
          svd_off += base;
        }
      }
      const char* name = random ? "random" : "grid";
      std::printf(
          "edge %s x%.0f: on the edge %d/%d within 5 deg (%d labelled edge), >= 1 spacing away %d/%d; "
          "mean error ours %.2f / %.2f, SVD %.2f / %.2f\n",
          name, density, on_ok, on, on_edge_label, off_ok, off, ours_on / on, ours_off / off, svd_on / on,
          svd_off / off);
      // measured: grid 19/19 and 18/19 labelled edge, all on-edge normals within 5 degrees, face
      // points 100% and 99.5%; random 28/29 and 29/29 labelled edge, 97-100% on the edge and
      // 99.8-99.9% of the face points within 5 degrees
      const double floor_on = 0.9, floor_off = random ? 0.95 : 0.99;
      EXPECT_GE(on_ok, floor_on * on) << name << " x" << density;
      EXPECT_GE(on_edge_label, floor_on * on) << name << " x" << density;
      EXPECT_GE(off_ok, floor_off * off) << name << " x" << density;
      if (density > 1) {  // figure 1a: the plane fit is pulled towards the denser face
        EXPECT_GT(svd_on, ours_on) << name;
        EXPECT_GT(svd_off, ours_off) << name;
      }
    }
}

// The corner of the cube [-1, 0]^3 at the origin: three faces, each a quarter plane.
PointSet corner_set(bool random, std::uint64_t seed, std::vector<Eigen::Vector3d>& truth) {
  PointSet ps;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 0);
  for (int axis = 0; axis < 3; ++axis) {
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    n[axis] = 1;
    auto add = [&](double s, double t) {
      Eigen::Vector3d p;
      p[axis] = 0;
      p[(axis + 1) % 3] = s;
      p[(axis + 2) % 3] = t;
      ps.positions.push_back(p);
      const bool corner = s == 0 && t == 0, edge = s == 0 || t == 0;
      Eigen::Vector3d m = n;
      if (corner)
        m = Eigen::Vector3d(1, 1, 1);
      else if (edge)
        m = n + Eigen::Vector3d::Unit((s == 0 ? axis + 1 : axis + 2) % 3);
      truth.push_back(m.normalized());
    };
    if (random) {
      for (int i = 0; i < 900; ++i) add(u(rng), u(rng));
      if (axis == 0) add(0, 0);
    } else {
      for (int i = 0; i <= 20; ++i)
        for (int j = 0; j <= 20; ++j) add(-i * 0.05, -j * 0.05);
    }
  }
  return ps;
}

TEST(Features, CubeCornerIsACornerWithTheAverageNormal) {
  const Eigen::Vector3d expect = Eigen::Vector3d(1, 1, 1).normalized();
  {  // grid
    std::vector<Eigen::Vector3d> truth;
    const PointSet ps = corner_set(false, 0, truth);
    const PointAnalysis a = analyze(ps, with_features());
    const std::vector<Eigen::Vector3d> svd = svd_normals(ps);
    for (std::size_t i = 0; i < ps.size(); ++i) {
      if (ps.positions[i].norm() > 1e-12) continue;
      EXPECT_EQ(a.shape[i], ShapeClass::Corner);
      EXPECT_LT(test::unoriented_angle_deg(a.normals[i], expect), 5.0);
      EXPECT_LE(test::unoriented_angle_deg(a.normals[i], expect), test::unoriented_angle_deg(svd[i], expect) + 1e-9);
    }
  }
  // random: 900 points per face and the apex; 20 samplings; the apex analysed with its 50 nearest
  // (section 6.1 may grow k to 50). Measured: 20/20 labelled corner, 19/20 within 5 degrees,
  // the worst 9.1 degrees (a lopsided sample of one face tilts that plane's fit).
  int corner = 0, within = 0;
  double worst = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    std::vector<Eigen::Vector3d> truth;
    const PointSet ps = corner_set(true, seed, truth);
    const std::size_t apex = 900;  // added after the first face
    ASSERT_EQ(ps.positions[apex], Eigen::Vector3d::Zero());
    const KnnIndex index(ps.positions);
    std::vector<std::uint32_t> idx(50);
    std::vector<double> d2(50);
    index.neighbours_of(static_cast<std::uint32_t>(apex), 50, idx.data(), d2.data());
    std::vector<Eigen::Vector3d> q;
    for (std::uint32_t j : idx) q.push_back(ps.positions[j]);
    const PointResult r = analyze_neighbourhood(ps.positions[apex], q, with_features(), seed);
    corner += r.shape == ShapeClass::Corner;
    const double e = test::unoriented_angle_deg(r.normal, expect);
    within += e < 5;
    worst = std::max(worst, e);
  }
  std::printf("random cube corner: %d/20 labelled corner, %d/20 within 5 degrees, worst %.1f\n", corner, within, worst);
  EXPECT_GE(corner, 18);
  EXPECT_GE(within, 16);
  EXPECT_LT(worst, 10.0);
}

TEST(Features, RimsOfOpenSurfacesAreBoundariesAndTheirInteriorsAreNot) {
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(-1, 1);
  // (shape, points, is the point on the rim)
  struct Case {
    const char* name;
    PointSet ps;
    std::vector<char> rim;
  };
  std::vector<Case> cases(3);
  cases[0].name = "disk";
  cases[1].name = "half-plane";
  cases[2].name = "open cylinder";
  for (int i = 0; i < 4000; ++i) {  // disk of radius 1 on a 2-d grid-like jitter
    const double r = std::sqrt((i + 0.5) / 4000.0), t = i * kPi * (3 - std::sqrt(5.0));
    cases[0].ps.positions.emplace_back(r * std::cos(t), r * std::sin(t), 0);
    cases[0].rim.push_back(r > 0.985);
  }
  for (int i = 0; i <= 40; ++i)
    for (int j = -40; j <= 40; ++j) {  // half-plane x <= 0, rim x = 0
      cases[1].ps.positions.emplace_back(-0.025 * i, 0.025 * j, 0);
      cases[1].rim.push_back(i == 0);
    }
  for (int i = 0; i < 80; ++i)
    for (int j = 0; j <= 30; ++j) {  // cylinder radius 0.5, height 1.5, open at both ends
      const double t = 2 * kPi * i / 80;
      cases[2].ps.positions.emplace_back(0.5 * std::cos(t), 0.5 * std::sin(t), 0.05 * j);
      cases[2].rim.push_back(j == 0 || j == 30);
    }
  for (const Case& c : cases) {
    const PointAnalysis a = analyze(c.ps, with_features());
    int rim = 0, rim_ok = 0, interior = 0, interior_ok = 0;
    for (std::size_t i = 0; i < c.ps.size(); ++i) {
      const Eigen::Vector3d& p = c.ps.positions[i];
      // interior: two neighbourhood radii away from the rim and from the cut ends of the half-plane
      const bool far = c.name[0] == 'd'   ? p.head<2>().norm() < 0.8
                       : c.name[0] == 'h' ? p.x() < -0.25 && p.x() > -0.75 && std::abs(p.y()) < 0.7
                                          : p.z() > 0.3 && p.z() < 1.2;
      const bool rim_point = c.rim[i] && (c.name[0] != 'h' || std::abs(p.y()) < 0.7);
      if (rim_point) {
        ++rim;
        rim_ok += a.shape[i] == ShapeClass::Boundary;
      } else if (far) {
        ++interior;
        interior_ok += a.shape[i] != ShapeClass::Boundary;
      }
    }
    std::printf("%s: rim %d/%d boundary, interior %d/%d not boundary\n", c.name, rim_ok, rim, interior_ok, interior);
    EXPECT_GE(rim_ok, 0.95 * rim) << c.name;
    EXPECT_EQ(interior_ok, interior) << c.name;
  }
}

TEST(Features, WithoutFeaturesNoPointIsAnEdgeCornerOrBoundary) {
  std::vector<Eigen::Vector3d> truth;
  const PointSet corner = corner_set(false, 0, truth);
  const EdgeSet edge = edge_set(true, 4);
  for (const PointSet* ps : {&corner, &edge.points}) {
    const PointAnalysis a = analyze(*ps);
    for (ShapeClass s : a.shape)
      EXPECT_TRUE(s == ShapeClass::Flat || s == ShapeClass::Ridge || s == ShapeClass::Bowl || s == ShapeClass::Saddle);
  }
}

TEST(Features, ShrinkingKRecoversTheSheetNextToASecondOneAt30Degrees) {
  // Sheet A: z = 0. Sheet B: a half-sheet tilted 30 degrees, starting two spacings above A.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  PointSet ps;
  const double a = 30 * kPi / 180, gap = 0.05;  // spacing of 6000 points on 2 x 2: 0.026
  for (int i = 0; i < 6000; ++i) ps.positions.emplace_back(u(rng), u(rng), 0);
  for (int i = 0; i < 6000; ++i) {
    const double x = 0.5 * (u(rng) + 1), y = u(rng);
    ps.positions.emplace_back(x * std::cos(a), y, gap + x * std::sin(a));
  }
  const Eigen::Vector3d na = Eigen::Vector3d::UnitZ(), nb(-std::sin(a), 0, std::cos(a));
  const PointAnalysis res = analyze(ps, with_features());
  const KnnIndex index(ps.positions);
  const KnnTable knn = compute_knn(index, 25);
  const std::vector<Eigen::Vector3d> svd = baseline_normals(ps.positions, knn, BaselineParams{});
  double radius = 0;  // mean 25-neighbourhood radius
  for (std::size_t i = 0; i < ps.size(); ++i)
    radius += std::sqrt(knn.dist2[i * 25 + 24]) / static_cast<double>(ps.size());
  int n = 0, ours = 0, base = 0;
  for (std::size_t i = 0; i < 6000; ++i) {
    const Eigen::Vector3d& q = ps.positions[i];
    if (std::abs(q.x()) > 0.8 || std::abs(q.y()) > 0.8) continue;
    const double to_b = q.x() >= 0 ? std::abs((q - Eigen::Vector3d(0, 0, gap)).dot(nb)) : std::hypot(q.x(), gap);
    if (to_b > radius) continue;  // only the points of A closer to B than the neighbourhood radius
    ++n;
    ours += test::unoriented_angle_deg(res.normals[i], na) < 5;
    base += test::unoriented_angle_deg(svd[i], na) < 5;
  }
  std::printf("sheet A near sheet B: %d points, ours within 5 deg %d, SVD k = 25 %d\n", n, ours, base);
  ASSERT_GT(n, 100);
  EXPECT_GE(ours, 0.9 * n);
  EXPECT_LT(base, 0.9 * n);
}

TEST(Features, CubeEdgesAndCornersAreLabelledWhereTheyAre) {
  // Unit cube surface, grid (25 x 25 per face) and random (700 per face) samples. Truth: within
  // half a spacing of an edge line. Floors: grid precision 0.95, recall 0.9 (measured 1.0 and 0.96);
  // random precision 0.85, recall 0.5 (measured 0.95 and 0.68: uniformly random samples rarely
  // put a point's neighbourhood symmetrically across an edge, and those far from symmetric are
  // labelled ridge).
  for (bool random : {false, true}) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0, 1);
    PointSet ps;
    const int n = 24;
    for (int f = 0; f < 6; ++f) {
      const int ax = f / 2;
      auto add = [&](double s, double t) {
        Eigen::Vector3d p;
        p[ax] = f % 2;
        p[(ax + 1) % 3] = s;
        p[(ax + 2) % 3] = t;
        ps.positions.push_back(p);
      };
      if (random)
        for (int i = 0; i < 700; ++i) add(u(rng), u(rng));
      else
        for (int i = 0; i <= n; ++i)
          for (int j = 0; j <= n; ++j) add(static_cast<double>(i) / n, static_cast<double>(j) / n);
    }
    const double spacing = random ? std::sqrt(6.0 / 4200) : 1.0 / n;
    const PointAnalysis a = analyze(ps, with_features());
    int tp = 0, fp = 0, fn = 0, corners = 0, corners_ok = 0, faces = 0, faces_flat = 0;
    for (std::size_t i = 0; i < ps.size(); ++i) {
      std::array<double, 3> d{};
      for (int c = 0; c < 3; ++c) d[static_cast<std::size_t>(c)] = std::min(ps.positions[i][c], 1 - ps.positions[i][c]);
      std::sort(d.begin(), d.end());
      const bool truth = d[1] < 0.5 * spacing;
      const bool label = a.shape[i] == ShapeClass::Edge || a.shape[i] == ShapeClass::Corner;
      tp += truth && label;
      fp += !truth && label;
      fn += truth && !label;
      if (d[2] < 1e-12) {
        ++corners;
        corners_ok += a.shape[i] == ShapeClass::Corner;
      }
      if (d[1] > 3 * spacing) {
        ++faces;
        faces_flat += a.shape[i] == ShapeClass::Flat;
      }
    }
    const double precision = static_cast<double>(tp) / (tp + fp), recall = static_cast<double>(tp) / (tp + fn);
    std::printf(
        "cube (%s): edge+corner precision %.3f recall %.3f (tp %d fp %d fn %d), corners %d/%d, "
        "faces flat %d/%d\n",
        random ? "random" : "grid", precision, recall, tp, fp, fn, corners_ok, corners, faces_flat, faces);
    EXPECT_GE(precision, random ? 0.85 : 0.95);
    EXPECT_GE(recall, random ? 0.5 : 0.9);
    EXPECT_EQ(corners_ok, corners);
    EXPECT_GE(faces_flat, 0.99 * faces);
  }
}

TEST(FeatureModels, FitTwoPlanesOfAnEdgeAndScoreItByEquations9To11) {
  // 24 neighbours on the two faces of a 90-degree edge through d
  std::vector<Eigen::Vector3d> q;
  for (int i = -2; i <= 2; ++i)
    for (int j = -2; j <= 2; ++j)
      if (i != 0 || j != 0)
        q.push_back(i <= 0 ? Eigen::Vector3d(0.1 * i, 0.1 * j, 0) : Eigen::Vector3d(0, 0.1 * j, -0.1 * i));
  Neighbourhood nb;
  const AnalysisParams p;
  nb.assign(Eigen::Vector3d::Zero(), q, p);
  const std::array<Eigen::Vector3d, 2> seeds{Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX()};
  const FeatureFit f = fit_feature(nb, seeds, p);
  ASSERT_TRUE(f.fitted());
  EXPECT_EQ(f.kind, ShapeClass::Edge);
  EXPECT_NEAR(std::abs(f.planes[0].normal.z()), 1.0, 1e-9);
  EXPECT_NEAR(std::abs(f.planes[1].normal.x()), 1.0, 1e-9);
  EXPECT_NEAR(f.dihedral, kPi / 2, 1e-9);
  EXPECT_NEAR((f.normal - Eigen::Vector3d(1, 0, 1).normalized()).norm(), 0.0, 1e-9);  // convex side
  // exact planes through d, 90 degrees apart, no point above the tangent plane: e_s = 0
  EXPECT_NEAR(f.score, 0.0, 1e-9);
  EXPECT_EQ(f.planes_of_d, 3u);  // on both planes: the edge itself
  // a third, spurious seed between the faces has no points of its own: no corner
  const std::array<Eigen::Vector3d, 3> three{Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX(),
                                             Eigen::Vector3d(1, 0, 1).normalized()};
  EXPECT_FALSE(fit_feature(nb, three, p).fitted());
}

TEST(FeatureModels, ARowLyingAcrossBothFacesIsNotAThirdPlane) {
  // d at the end of a noisy 90-degree edge, as on the last row of a grid at the patch boundary:
  // faces z = 0 (x <= 0) and x = 0 (z <= 0), rows y = 0 .. 0.4, each sample moved along its
  // face's normal. The row y = 0 through d stays exactly in the plane y = 0 but within the noise
  // of both faces: it must not become the third plane of a corner.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> noise(-0.03, 0.03);
  std::vector<Eigen::Vector3d> q;
  for (int i = -2; i <= 2; ++i)
    for (int j = 0; j <= 4; ++j) {
      if (i == 0 && j == 0) continue;
      const double e = j == 0 ? (i % 2 ? 0.04 : -0.04) : noise(rng);  // the row: clear of both faces
      q.push_back(i <= 0 ? Eigen::Vector3d(0.1 * i, 0.1 * j, e) : Eigen::Vector3d(e, 0.1 * j, -0.1 * i));
    }
  Neighbourhood nb;
  AnalysisParams p;
  nb.assign(Eigen::Vector3d::Zero(), q, p);
  const std::array<Eigen::Vector3d, 3> seeds{Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX(),
                                             -Eigen::Vector3d::UnitY()};
  EXPECT_TRUE(fit_feature(nb, std::span(seeds).first(2), p).fitted());  // the edge
  EXPECT_FALSE(fit_feature(nb, seeds, p).fitted());
  // The same row is a plane of its own under the eq. 8 distance alone: the test can fail.
  p.feature_own_spread = 0;
  EXPECT_TRUE(fit_feature(nb, seeds, p).fitted());
}

// A 90-degree edge sampled on a 7 x 7 grid per face around d, heights given per face.
Neighbourhood edge_patch(const std::function<double(double, double)>& height, const AnalysisParams& p) {
  std::vector<Eigen::Vector3d> q;
  for (int i = -3; i <= 3; ++i)
    for (int j = -3; j <= 3; ++j) {
      if (i == 0) continue;  // the crease itself: d only
      const double u = 0.1 * std::abs(i), w = 0.1 * j, e = height(u, w);
      q.push_back(i < 0 ? Eigen::Vector3d(-u, w, e) : Eigen::Vector3d(e, w, -u));  // faces z = 0, x = 0
    }
  Neighbourhood nb;
  nb.assign(Eigen::Vector3d::Zero(), q, p);
  return nb;
}

TEST(FeatureModels, NoiseOnThePlanesHasNoTrendAndCurvedFacesHave) {
  // residual_trend_ratio tells noise (the split of the dense ring is then relaxed, and d lies on
  // every plane within its noise) from faces that bend (a misfit that must stay a misfit).
  AnalysisParams p;
  const std::array<Eigen::Vector3d, 2> seeds{Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX()};
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0, 0.02);
  const Neighbourhood noisy = edge_patch([&](double, double) { return noise(rng); }, p);
  const FeatureFit fn = fit_feature(noisy, seeds, p);
  ASSERT_TRUE(fn.fitted());
  EXPECT_LT(residual_trend_ratio(noisy, fn, p), p.feature_trend_ratio);
  EXPECT_TRUE(fn.noisy);
  // Each face bends away (height 0.6 u^2 + 0.3 w^2 - 0.02), no noise: the same RMS residual
  // order, all of it a trend.
  const Neighbourhood bent = edge_patch([](double u, double w) { return 0.6 * u * u + 0.3 * w * w - 0.02; }, p);
  const FeatureFit fb = fit_feature(bent, seeds, p);
  ASSERT_TRUE(fb.fitted());
  EXPECT_GT(fb.plane_residual, p.feature_noise_floor);  // the floor alone would not tell them apart
  EXPECT_GT(residual_trend_ratio(bent, fb, p), 10 * p.feature_trend_ratio);
  EXPECT_FALSE(fb.noisy);
}

TEST(FeatureModels, ANoisyCornerWithASmallFaceIsNoise) {
  // The corner of the cube [-1, 0]^3 with noise, its third face holding 5 points: too few for the
  // quadratic trend test of that face, enough for its RMS to join the equal-noise comparison
  // (docs/decisions.md, "Small faces under noise"). The fit is noise, as on the other faces.
  AnalysisParams p;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0, 1);
  // The small face's points in an order whose first three are not collinear.
  const std::array<std::array<int, 2>, 9> order{{{1, 1}, {2, 2}, {1, 3}, {3, 1}, {2, 3}, {1, 2}, {2, 1}, {3, 2}, {3, 3}}};
  auto corner = [&](int small_face_points, double small_face_noise) {
    std::vector<Eigen::Vector3d> q;
    for (int a = 1; a <= 3; ++a)
      for (int b = 1; b <= 3; ++b) {
        const double u = -0.1 * a, w = -0.1 * b;
        q.emplace_back(u, w, 0.01 * noise(rng));  // face z = 0
        q.emplace_back(0.01 * noise(rng), u, w);  // face x = 0
      }
    for (int k = 0; k < small_face_points; ++k)  // face y = 0
      q.emplace_back(-0.1 * order[static_cast<std::size_t>(k)][0], small_face_noise * noise(rng),
                     -0.1 * order[static_cast<std::size_t>(k)][1]);
    Neighbourhood nb;
    nb.assign(Eigen::Vector3d::Zero(), q, p);
    return nb;
  };
  const std::array<Eigen::Vector3d, 3> seeds{Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX(),
                                             Eigen::Vector3d::UnitY()};
  const Neighbourhood five = corner(5, 0.01);
  const FeatureFit f = fit_feature(five, seeds, p);
  ASSERT_TRUE(f.fitted());
  EXPECT_EQ(f.plane_count, 3);
  EXPECT_LT(residual_trend_ratio(five, f, p), p.feature_trend_ratio);
  EXPECT_TRUE(f.noisy);
  // The small face takes part: five times the others' noise on it is not the same noise.
  const Neighbourhood loud = corner(5, 0.05);
  const FeatureFit l = fit_feature(loud, seeds, p);
  ASSERT_TRUE(l.fitted());
  EXPECT_TRUE(std::isinf(residual_trend_ratio(loud, l, p)));
  EXPECT_FALSE(l.noisy);
  // A face of d and three points has one degree of freedom: no face (corner_face_min_points) ...
  const Neighbourhood three = corner(3, 0.01);
  EXPECT_FALSE(fit_feature(three, seeds, p).fitted());
  // ... and where it is let in, too few points for an RMS or the trend test: a misfit.
  p.corner_face_min_points = 3;
  const FeatureFit g = fit_feature(three, seeds, p);
  ASSERT_TRUE(g.fitted());
  EXPECT_EQ(g.plane_count, 3);
  EXPECT_TRUE(std::isinf(residual_trend_ratio(three, g, p)));
  EXPECT_FALSE(g.noisy);
}

}  // namespace
}  // namespace onering
