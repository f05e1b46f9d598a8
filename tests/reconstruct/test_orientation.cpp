// Outward orientation over the one-ring graph, scored against outward truth: a bundled CAD model
// (uniform and contour samples), several components, a cavity, a thin plate, a thin tail, and the
// flags.

#include "onering/analysis/analyze.hpp"
#include "onering/core/error.hpp"
#include "onering/evaluation/mesh_cases.hpp"
#include "onering/evaluation/orientation_metrics.hpp"
#include "onering/evaluation/reference_surface.hpp"
#include "onering/reconstruct/neighbourhood_graph.hpp"
#include "onering/reconstruct/orientation.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <random>

namespace onering {
namespace {

struct Oriented {
  evaluation::OrientationScore score;
  OrientationResult result;
};

// Analyses `points`, orients them and scores against `truth` (outward unit normals).
Oriented orient_and_score(const PointSet& points, const std::vector<Eigen::Vector3d>& truth, int threads = 0) {
  RunControl rc;
  rc.threads = threads;
  const PointAnalysis a = analyze(points, {}, rc);
  Oriented o;
  o.result = orient_normals(points, a, {}, rc);
  const NeighbourhoodGraph g = neighbourhood_graph(a);
  o.score = evaluation::score_orientation(o.result.normals, truth, o.result.confident, g.offsets, g.targets);
  return o;
}

// A case of the bundled mesh with its truth turned outward (the faces' winding may be either).
evaluation::MeshCase outward_case(const std::string& mesh, evaluation::MeshVariant v, std::size_t n,
                                  std::uint64_t seed = 3) {
  const ReferenceSurface m = evaluation::normalised_mesh(read_reference_surface(std::filesystem::path(ONERING_DATA_DIR) / mesh));
  evaluation::MeshCaseParams p;
  p.n = n;
  p.seed = seed;
  evaluation::MeshCase c = evaluation::make_mesh_case(m, v, p);
  if (evaluation::signed_volume(m) < 0)
    for (Eigen::Vector3d& t : c.truth) t = -t;
  return c;
}

// Uniform points on a sphere, with the radial truth (times `side`: -1 for a cavity's wall).
void add_sphere(PointSet& ps, std::vector<Eigen::Vector3d>& truth, std::size_t n, double r,
                const Eigen::Vector3d& centre, double side, std::uint64_t seed) {
  for (const Eigen::Vector3d& p : test::sphere_points(n, r, seed)) {
    ps.positions.push_back(centre + p);
    truth.push_back(side * p.normalized());
  }
}

// The strays of an orientation: the distinct points of components under min_component (their
// distinct points counted as the orientation counts them), each with its nearest distinct point
// of a large component, by brute force.
struct Stray {
  std::size_t point = 0, nearest = 0;
  double distance = 0;
};
std::vector<Stray> strays_of(const PointSet& ps, const PointAnalysis& a, const Components& comp,
                             std::size_t min_component) {
  std::vector<std::size_t> size(comp.count, 0);
  for (std::size_t i = 0; i < comp.label.size(); ++i) size[comp.label[i]] += a.is_distinct(i);
  const auto& pos = ps.positions;
  std::vector<Stray> out;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (size[comp.label[i]] >= min_component || !a.is_distinct(i)) continue;
    Stray s{i, 0, std::numeric_limits<double>::infinity()};
    for (std::size_t j = 0; j < ps.size(); ++j)
      if (size[comp.label[j]] >= min_component && a.is_distinct(j) && (pos[j] - pos[i]).norm() < s.distance)
        s.distance = (pos[j] - pos[i]).norm(), s.nearest = j;
    out.push_back(s);
  }
  return out;
}

TEST(Orientation, FandiskUniformAndContourSamplesPointOutward) {
  for (const auto v : {evaluation::MeshVariant::Uniform, evaluation::MeshVariant::Contour}) {
    const evaluation::MeshCase c = outward_case("fandisk.off", v, 20000);
    const Oriented o = orient_and_score(c.points, c.truth);
    const double want = v == evaluation::MeshVariant::Uniform ? 0.995 : 0.98;
    EXPECT_GE(o.score.outward_share(), want) << evaluation::variant_name(v) << ": " << o.score.inward << " inward, "
                                            << o.score.unoriented << " unoriented of " << o.score.points;
    EXPECT_LT(o.score.largest_wrong_share(), 0.005) << evaluation::variant_name(v);
  }
}

TEST(Orientation, SeparateSpheresAreEachOutward) {
  PointSet ps;
  std::vector<Eigen::Vector3d> truth;
  add_sphere(ps, truth, 4000, 1.0, {0, 0, 0}, 1, 1);
  add_sphere(ps, truth, 3000, 0.5, {3, 0, 0}, 1, 2);
  const Oriented o = orient_and_score(ps, truth);
  EXPECT_EQ(o.result.components, 2u);
  EXPECT_EQ(o.score.outward, ps.size());
}

TEST(Orientation, ACavityWallPointsIntoTheCavity) {
  // A hollow ball: the outer sphere's outside is outward; the inner sphere bounds the cavity, so
  // its outward (away from the solid) is towards the centre.
  PointSet ps;
  std::vector<Eigen::Vector3d> truth;
  add_sphere(ps, truth, 5000, 1.0, {0, 0, 0}, 1, 3);
  add_sphere(ps, truth, 2500, 0.5, {0, 0, 0}, -1, 4);
  const Oriented o = orient_and_score(ps, truth);
  EXPECT_EQ(o.result.components, 2u);
  EXPECT_EQ(o.score.outward, ps.size());
}

TEST(Orientation, AThinPlateKeepsItsTwoSidesApart) {
  // A 1 x 1 x 0.04 box sampled uniformly by area: the two large faces are 0.04 apart, about 2.5
  // point spacings; kNN-based orientation bridges such sheets, the one-ring graph must not.
  const std::array<double, 3> size{1.0, 1.0, 0.04};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  const double area_xy = size[0] * size[1], area_xz = size[0] * size[2], area_yz = size[1] * size[2];
  const double total = 2 * (area_xy + area_xz + area_yz);
  PointSet ps;
  std::vector<Eigen::Vector3d> truth;
  for (int i = 0; i < 16000; ++i) {
    double pick = u(rng) * total;
    Eigen::Vector3d p(u(rng) * size[0], u(rng) * size[1], u(rng) * size[2]);
    Eigen::Vector3d n;
    int axis = 2;
    if ((pick -= 2 * area_xy) < 0) axis = 2;
    else if ((pick -= 2 * area_xz) < 0) axis = 1;
    else axis = 0;
    const bool high = u(rng) < 0.5;
    p[axis] = high ? size[static_cast<std::size_t>(axis)] : 0.0;
    n = Eigen::Vector3d::Zero();
    n[axis] = high ? 1 : -1;
    ps.positions.push_back(p);
    truth.push_back(n);
  }
  const Oriented o = orient_and_score(ps, truth);
  EXPECT_GE(o.score.outward_share(), 0.99) << o.score.inward << " inward, " << o.score.unoriented << " unoriented";
  EXPECT_LT(o.score.largest_wrong_share(), 0.005);
}

// A ball of radius 0.5 with a tail along +x: a tube of radius `tail_radius` from the ball out to
// x = 1, closed by a half sphere. Uniform by area, with the outward truth.
void ball_with_tail(PointSet& ps, std::vector<Eigen::Vector3d>& truth, std::size_t n, double tail_radius,
                    std::uint64_t seed) {
  const double R = 0.5, r = tail_radius, x0 = std::sqrt(R * R - r * r), x1 = 1.0;
  const double a_ball = 4 * std::numbers::pi * R * R, a_tube = 2 * std::numbers::pi * r * (x1 - x0),
               a_cap = 2 * std::numbers::pi * r * r;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> g(0, 1);
  while (ps.positions.size() < n) {
    const double pick = u(rng) * (a_ball + a_tube + a_cap);
    Eigen::Vector3d p, t;
    if (pick < a_ball) {
      t = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
      p = R * t;
      if (p.x() > 0 && p.y() * p.y() + p.z() * p.z() < r * r) continue;  // under the tail
    } else if (pick < a_ball + a_tube) {
      const double phi = 2 * std::numbers::pi * u(rng);
      t = Eigen::Vector3d(0, std::cos(phi), std::sin(phi));
      p = Eigen::Vector3d(x0 + u(rng) * (x1 - x0), 0, 0) + r * t;
    } else {
      t = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
      if (t.x() < 0) t.x() = -t.x();
      p = Eigen::Vector3d(x1, 0, 0) + r * t;
    }
    ps.positions.push_back(p);
    truth.push_back(t);
  }
}

TEST(Orientation, AThinTailIsNotTurnedOver) {
  // A tail about one point spacing across (radius 0.011-0.012 at a spacing of 0.0126): its
  // one-rings reach round it and its votes can agree with a side turned over. Measured without
  // the visibility step (docs/reconstruction.md, "Visibility"): 219 of 219, 57 of 255 and 268 of
  // 268 tail points inward in the first three cases, 0 of 226 in the last; with it, 0, 2, 0, 0.
  struct Case {
    double radius;
    std::uint64_t seed;
  };
  std::size_t turned_without = 0;
  for (const Case c : {Case{0.011, 2}, Case{0.011, 3}, Case{0.012, 3}, Case{0.012, 1}}) {
    PointSet ps;
    std::vector<Eigen::Vector3d> truth;
    ball_with_tail(ps, truth, 20000, c.radius, c.seed);
    const PointAnalysis a = analyze(ps, {}, {});
    const NeighbourhoodGraph g = neighbourhood_graph(a);
    OrientationParams without;
    without.visibility_weight = 0;
    auto tail_wrong = [&](const OrientationResult& r) {
      std::size_t tail = 0, wrong = 0;
      for (std::size_t i = 0; i < ps.size(); ++i)
        if (ps.positions[i].x() > 0.52) {
          ++tail;
          wrong += !(r.normals[i].dot(truth[i]) > 0 && r.confident[i]);
        }
      return static_cast<double>(wrong) / static_cast<double>(tail);
    };
    const OrientationResult with = orient_normals(ps, a, {}, {});
    const auto score = evaluation::score_orientation(with.normals, truth, with.confident, g.offsets, g.targets);
    EXPECT_LE(tail_wrong(with), 0.02) << "radius " << c.radius << ", seed " << c.seed;
    EXPECT_GE(score.outward_share(), 0.999) << "radius " << c.radius << ", seed " << c.seed;
    EXPECT_LT(score.largest_wrong_share(), 0.005) << "radius " << c.radius << ", seed " << c.seed;
    turned_without += tail_wrong(orient_normals(ps, a, without, {})) > 0.2;
  }
  // The cases must still be ones the votes alone get wrong, or they no longer test the step.
  EXPECT_GE(turned_without, 2u);
}

TEST(Orientation, PointsGivenTwiceAreOrientedAsPointsGivenOnce) {
  // A thin tail (where the visibility lines decide) with every point given twice. The copies are
  // not vertices of the graph; a line that meets one must count as meeting its first, whichever
  // of the two the kd-tree returns, so the result is the one for the points given once.
  PointSet once;
  std::vector<Eigen::Vector3d> truth;
  ball_with_tail(once, truth, 20000, 0.011, 2);
  PointSet twice = once;
  for (std::size_t i = 0; i < once.size(); ++i) twice.positions.push_back(once.positions[i]);
  const PointAnalysis a1 = analyze(once, {}, {}), a2 = analyze(twice, {}, {});
  for (std::size_t i = 0; i < once.size(); ++i) ASSERT_EQ(a1.normals[i], a2.normals[i]) << "the analysis differs at " << i;
  const OrientationResult r1 = orient_normals(once, a1, {}, {}), r2 = orient_normals(twice, a2, {}, {});
  ASSERT_GT(r1.visibility_turned, 0u);  // the lines decide here
  EXPECT_EQ(r2.visibility_turned, r1.visibility_turned);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < once.size(); ++i)
    differ += r1.normals[i] != r2.normals[i] || r1.confident[i] != r2.confident[i] ||
              r2.normals[i + once.size()] != r2.normals[i];
  EXPECT_EQ(differ, 0u);
}

TEST(Orientation, OnCleanSamplesLongEdgesAcrossAThinPartVoteLess) {
  // The bundled ellipsoid squeezed to a tenth of its width: a blade 0.04 thick (its length 1),
  // about two point spacings at 20 000 points, so that rings join its two sides and the long
  // edges across it vote wrong (docs/reconstruction.md, "Long edges"). Measured, inward + flagged
  // with edge_length_power 0 / the default: uniform 30 / 5, contour slices 21 / 13.
  const ReferenceSurface round = read_reference_surface(std::filesystem::path(ONERING_DATA_DIR) / "ellipsoid.off");
  std::vector<Eigen::Vector3d> squeezed = round.positions;
  for (Eigen::Vector3d& q : squeezed) q.x() *= 0.1;
  const ReferenceSurface blade = evaluation::normalised_mesh(with_positions(round, squeezed));
  ASSERT_GT(evaluation::signed_volume(blade), 0) << "the faces wind outward";
  OrientationParams off;
  off.edge_length_power = 0;
  for (const evaluation::MeshVariant v :
       {evaluation::MeshVariant::Uniform, evaluation::MeshVariant::Contour, evaluation::MeshVariant::NoiseLow}) {
    evaluation::MeshCaseParams cp;
    cp.n = 20000;
    const evaluation::MeshCase c = evaluation::make_mesh_case(blade, v, cp);
    const PointAnalysis a = analyze(c.points, {}, {});
    const NeighbourhoodGraph g = neighbourhood_graph(a);
    const OrientationResult with = orient_normals(c.points, a, {}, {}), without = orient_normals(c.points, a, off, {});
    const auto wrong = [&](const OrientationResult& r) {
      const auto score = evaluation::score_orientation(r.normals, c.truth, r.confident, g.offsets, g.targets);
      return score.inward + score.unoriented;
    };
    const std::string name(evaluation::variant_name(v));
    if (v == evaluation::MeshVariant::NoiseLow) {
      // Under noise the weighting has faded out: the same orientation, bit for bit.
      EXPECT_EQ(with.normals, without.normals) << name;
      continue;
    }
    if (v == evaluation::MeshVariant::Uniform) {
      EXPECT_GE(wrong(without), 10u) << name << ": the blade must show the problem";
      EXPECT_LE(2 * wrong(with), wrong(without)) << name << ": " << wrong(with) << " against " << wrong(without);
    }
    EXPECT_LT(wrong(with), wrong(without)) << name;
  }
}

TEST(Orientation, UnderNoiseTheConvexityVoteCountsOnlyWhatIsBeyondTheNoise) {
  // Fandisk's 20 000 uniform points, moved by Gaussian noise of 0.4 and 1.5 point spacings (the
  // referee's noise_low and noise_med at 100 000 points). On a noisy plane the offsets of an
  // edge's ends along their normals are one height difference with opposite signs, so the
  // convexity vote said "opposite" for every agreeing pair and outvoted the normals
  // (docs/reconstruction.md, "Convexity under noise"). Measured, inward or flagged with the
  // whole offsets / with the default: 137 / 27 at 0.4 spacings, 5 361 / 67 at 1.5.
  const evaluation::MeshCase clean = outward_case("fandisk.off", evaluation::MeshVariant::Uniform, 20000);
  const double spacing = std::sqrt(0.496 / 20000.0) * 1.41;  // normalised fandisk's area 0.496
  for (const double sigma : {0.4, 1.5}) {
    evaluation::MeshCase c = clean;
    std::mt19937_64 rng(11);
    std::normal_distribution<double> noise(0.0, sigma * spacing);
    for (Eigen::Vector3d& q : c.points.positions) q += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    const PointAnalysis a = analyze(c.points, {}, {});
    const NeighbourhoodGraph g = neighbourhood_graph(a);
    auto wrong = [&](const OrientationParams& op) {
      const OrientationResult r = orient_normals(c.points, a, op, {});
      const auto score = evaluation::score_orientation(r.normals, c.truth, r.confident, g.offsets, g.targets);
      return score.inward + score.unoriented;
    };
    OrientationParams whole;
    whole.convexity_noise_clearance = 0;
    const std::size_t with = wrong({}), without = wrong(whole);
    EXPECT_LE(static_cast<double>(with), 0.5 * static_cast<double>(without))
        << sigma << ": " << with << " against " << without;
    EXPECT_LE(with, c.points.size() / 200) << sigma << ": " << with;
  }
}

TEST(Orientation, AcrossAGapTheVisibilityLinesDoNotReadTheOtherPart) {
  // Two noisy balls (noise 0.6 point spacings) facing each other across a gap of 6 spacings, each
  // far thicker than the visibility lines reach. A line out of a facing cap meets the other ball;
  // without the geodesic test it read the outside as the inside, and the cut turned the caps
  // over, as on knot1 where its tube passes close by itself (docs/reconstruction.md, "Visibility
  // across a gap"). Measured: 528, 608 and 506 points inward without the test, 0 with it.
  const double spacing = std::sqrt(4 * std::numbers::pi * 0.25 / 10000.0);
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    PointSet ps;
    std::vector<Eigen::Vector3d> truth;
    add_sphere(ps, truth, 10000, 0.5, {0, 0, 0}, 1, 10 * seed);
    add_sphere(ps, truth, 10000, 0.5, {1.0 + 6 * spacing, 0, 0}, 1, 10 * seed + 1);
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0.0, 0.6 * spacing);
    for (Eigen::Vector3d& q : ps.positions) q += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    const PointAnalysis a = analyze(ps, {}, {});
    const NeighbourhoodGraph g = neighbourhood_graph(a);
    auto wrong = [&](const OrientationParams& op) {
      const OrientationResult r = orient_normals(ps, a, op, {});
      const auto score = evaluation::score_orientation(r.normals, truth, r.confident, g.offsets, g.targets);
      return score.inward + score.unoriented;
    };
    OrientationParams without;
    without.visibility_geodesic_ratio = 0;
    const std::size_t with = wrong({}), before = wrong(without);
    EXPECT_LE(with, ps.size() / 1000) << "seed " << seed << ": " << with << " wrong, " << before << " without the test";
    // The case must still be one that the lines misread without the test.
    EXPECT_GE(before, ps.size() / 100) << "seed " << seed;
  }
}

TEST(Orientation, TwoClosedPartsJoinedAcrossAGapAreEachTurnedOutward) {
  // Two noisy balls (noise 0.6 point spacings) 2 and 4 spacings apart: a few noisy rings take in
  // points of the other ball, the two are one component, and where the facing walls' normals
  // agree one ball turns inward. Its volume cancels the other's, and the outward test flagged
  // every point; or the visibility lines out of a facing cap met the other ball, joined over the
  // bridge, and turned the cap over (docs/reconstruction.md, "Parts joined across a gap"). The
  // winding of the soup tells each ball's side apart, and vetoes such lines. Measured: 33 and 0
  // of the 20 000 points wrong, against all 20 000 flagged without the winding.
  const double spacing = std::sqrt(4 * std::numbers::pi * 0.25 / 10000.0);
  std::size_t split = 0;
  for (const double gap : {2.0, 4.0}) {
    PointSet ps;
    std::vector<Eigen::Vector3d> truth;
    add_sphere(ps, truth, 10000, 0.5, {0, 0, 0}, 1, 10);
    add_sphere(ps, truth, 10000, 0.5, {1.0 + gap * spacing, 0, 0}, 1, 11);
    std::mt19937_64 rng(1);
    std::normal_distribution<double> noise(0.0, 0.6 * spacing);
    for (Eigen::Vector3d& q : ps.positions) q += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    const PointAnalysis a = analyze(ps, {}, {});
    const NeighbourhoodGraph g = neighbourhood_graph(a);
    auto wrong = [&](const OrientationParams& op, std::size_t* turned = nullptr) {
      const OrientationResult r = orient_normals(ps, a, op, {});
      if (turned) *turned += r.inward_parts_turned;
      const auto score = evaluation::score_orientation(r.normals, truth, r.confident, g.offsets, g.targets);
      return score.inward + score.unoriented;
    };
    OrientationParams without;
    without.inward_part_weight = 0;
    without.visibility_winding_veto = false;
    const std::size_t with = wrong({}, &split), before = wrong(without);
    EXPECT_LE(with, ps.size() / 200) << "gap " << gap << ": " << with << " wrong, " << before << " without the winding";
    // The case must still be one that goes wrong without the winding.
    EXPECT_GE(before, ps.size() / 20) << "gap " << gap;
  }
  EXPECT_GT(split, 0u);  // at least one case was one component with a ball turned inward
}

TEST(Orientation, ASinglePointAgainstTheWindingAroundItIsTurnedOver) {
  // Fandisk's uniform samples as `bench orient` draws them (seed 0). One point beside a sharp
  // crease has a normal 63 degrees off the truth, nearly perpendicular to both faces' mean, and
  // its neighbours on the two faces vote for opposite signs; the convexity vote signed it wrong
  // (docs/reconstruction.md, "Single points against the winding"). The fan soup around it winds
  // more on its true inner side.
  const evaluation::MeshCase c = outward_case("fandisk.off", evaluation::MeshVariant::Uniform, 20000, 0);
  const PointAnalysis a = analyze(c.points, {}, {});
  const NeighbourhoodGraph g = neighbourhood_graph(a);
  auto wrong = [&](const OrientationParams& op, std::size_t* turned) {
    const OrientationResult r = orient_normals(c.points, a, op, {});
    *turned = r.winding_turned;
    const auto score = evaluation::score_orientation(r.normals, c.truth, r.confident, g.offsets, g.targets);
    return score.inward + score.unoriented;
  };
  OrientationParams without;
  without.winding_check = false;
  std::size_t turned = 0, turned_without = 0;
  const std::size_t with = wrong({}, &turned), before = wrong(without, &turned_without);
  EXPECT_EQ(turned_without, 0u);
  EXPECT_GE(before, 1u);  // the case still has its wrong point without the check
  EXPECT_LT(with, before) << turned << " turned";
  EXPECT_EQ(with, 0u);
}

TEST(OrientationParams, EveryFieldReadsBackWhatItsTableSays) {
  // Each field set from its own listed value leaves the table unchanged, and setting one field
  // to another value changes that field's entry alone.
  const std::vector<ParamInfo> defaults = describe_orientation_params(OrientationParams{});
  ASSERT_GE(defaults.size(), 20u);
  OrientationParams p;
  for (const ParamInfo& f : defaults) set_orientation_param(p, f.name, f.value);
  const std::vector<ParamInfo> again = describe_orientation_params(p);
  for (std::size_t i = 0; i < defaults.size(); ++i) EXPECT_EQ(again[i].value, defaults[i].value) << defaults[i].name;
  set_orientation_param(p, "visibility_geodesic_ratio", "1.5");
  EXPECT_EQ(p.visibility_geodesic_ratio, 1.5);
  set_orientation_param(p, "refine_sweeps", "3");
  EXPECT_EQ(p.refine_sweeps, 3);
  EXPECT_NO_THROW(p.validate());
  EXPECT_THROW(set_orientation_param(p, "no_such_field", "1"), ParameterError);
  EXPECT_THROW(set_orientation_param(p, "winding_weight", "half"), ParameterError);
  EXPECT_THROW(set_orientation_param(p, "min_component", "-1"), ParameterError);
  for (const auto& [name, value] : std::vector<std::pair<std::string, std::string>>{
           {"visibility_step", "0"}, {"confidence_floor", "2"}, {"convexity_weight", "-1"}, {"min_agreement", "1.5"}}) {
    OrientationParams q;
    set_orientation_param(q, name, value);
    EXPECT_THROW(q.validate(), ParameterError) << name << " = " << value;
  }
}

TEST(Orientation, SameResultForAnyThreadCount) {
  PointSet ps;
  std::vector<Eigen::Vector3d> truth;
  add_sphere(ps, truth, 3000, 1.0, {0, 0, 0}, 1, 5);
  const Oriented one = orient_and_score(ps, truth, 1), two = orient_and_score(ps, truth, 2);
  EXPECT_EQ(one.result.normals, two.result.normals);
  EXPECT_EQ(one.result.confident, two.result.confident);
}

TEST(Orientation, StrayPointsFollowTheirNearestLargeComponentOrAreFlagged) {
  // Contour slices leave some points without a valid one-ring that no other ring takes in: they
  // are components of their own, oriented by their nearest points of the large components, and
  // flagged unless that neighbour's normal agrees with theirs.
  evaluation::MeshCase c = outward_case("fandisk.off", evaluation::MeshVariant::Contour, 8000);
  c.points.positions.push_back(c.points.positions[10]);  // an exact copy of point 10
  const PointAnalysis a = analyze(c.points);
  const OrientationParams params;
  const OrientationResult r = orient_normals(c.points, a, params);
  const NeighbourhoodGraph g = neighbourhood_graph(a);
  const Components comp = connected_components(g, a);
  std::size_t stray = 0, flagged = 0;
  for (const Stray& st : strays_of(c.points, a, comp, params.min_component)) {
    ++stray;
    if (!r.confident[st.point]) {
      ++flagged;
      continue;
    }
    EXPECT_GE(r.normals[st.point].dot(r.normals[st.nearest]), params.stray_agreement) << st.point;
  }
  EXPECT_GT(stray, 0u);
  EXPECT_EQ(r.small_components + r.components, comp.count);
  EXPECT_LE(r.unoriented, c.points.size() / 50);  // flags stay rare: they count as wrong
  EXPECT_EQ(r.normals.back(), r.normals[10]);
  EXPECT_EQ(r.confident.back(), r.confident[10]);
  for (const Eigen::Vector3d& n : r.normals) EXPECT_NEAR(n.norm(), 1.0, 1e-9);
}

TEST(Orientation, AStrayBesideARinglessPointOfALargeComponentIsNotFlagged) {
  // Along a straight stretch of a contour slice a point's neighbours are collinear and it has no
  // ring; some such points still lie in other points' rings and so in a large component. A stray
  // next to one, as near as that point's nearest graph neighbour and with an agreeing normal, is
  // oriented with confidence: the ringless point's graph edges give the scale.
  const evaluation::MeshCase c = outward_case("fandisk.off", evaluation::MeshVariant::Contour, 8000);
  const PointAnalysis a = analyze(c.points);
  const OrientationParams params;
  const OrientationResult r = orient_normals(c.points, a, params);
  const NeighbourhoodGraph g = neighbourhood_graph(a);
  const Components comp = connected_components(g, a);
  const auto& pos = c.points.positions;
  std::size_t cases = 0;
  for (const Stray& st : strays_of(c.points, a, comp, params.min_component)) {
    const std::size_t w = st.nearest;
    if (!a.rings.ring(w).empty() || r.normals[st.point].dot(r.normals[w]) < params.stray_agreement) continue;
    double edge = std::numeric_limits<double>::infinity();
    for (std::size_t e = g.offsets[w]; e < g.offsets[w + 1]; ++e) edge = std::min(edge, (pos[g.targets[e]] - pos[w]).norm());
    if (st.distance > edge) continue;
    ++cases;
    EXPECT_TRUE(r.confident[st.point]) << "stray " << st.point << " beside ringless " << w;
  }
  EXPECT_GT(cases, 0u);
}

TEST(Orientation, AChainOfStraysAlongASliceIsOrientedWithConfidence) {
  // Along a straight stretch of a contour slice no point has a ring, and a run of strays can lie
  // farther from the nearest large component than the reach. Each is oriented by that component
  // and, where their normals agree, confident by the chain of its neighbours: few strays whose
  // nearest large-component point agrees with them stay flagged.
  const evaluation::MeshCase c = outward_case("fandisk.off", evaluation::MeshVariant::Contour, 20000);
  const PointAnalysis a = analyze(c.points);
  const OrientationParams params;
  const OrientationResult r = orient_normals(c.points, a, params);
  const Components comp = connected_components(neighbourhood_graph(a), a);
  std::size_t agreeing = 0, flagged = 0;
  for (const Stray& st : strays_of(c.points, a, comp, params.min_component)) {
    if (r.normals[st.point].dot(r.normals[st.nearest]) < params.stray_agreement) continue;
    ++agreeing;
    flagged += !r.confident[st.point];
  }
  EXPECT_GT(agreeing, 100u);
  EXPECT_LE(flagged, agreeing / 10) << agreeing << " strays agree with their nearest large-component point";
}

TEST(Orientation, ApplyingItReversesTheRingsOfFlippedPoints) {
  PointSet ps;
  std::vector<Eigen::Vector3d> truth;
  add_sphere(ps, truth, 2000, 1.0, {0, 0, 0}, 1, 8);
  PointAnalysis a = analyze(ps);
  const PointAnalysis before = a;
  const OrientationResult r = orient_normals(ps, a);
  apply_orientation(a, r);
  std::size_t flipped = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a.normals[i], r.normals[i]);
    const auto x = before.rings.ring(i), y = a.rings.ring(i);
    ASSERT_EQ(x.size(), y.size());
    const bool flip = before.normals[i].dot(a.normals[i]) < 0;
    flipped += flip;
    for (std::size_t k = 0; k < x.size(); ++k) EXPECT_EQ(y[k], flip ? x[x.size() - 1 - k] : x[k]);
  }
  EXPECT_GT(flipped, 0u);  // the analysis' sign convention is not outward everywhere on a sphere
}

}  // namespace
}  // namespace onering
