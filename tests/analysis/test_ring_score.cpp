// Section 4.1: the one-ring score e_p (eqs. 1-5) and its incremental form.

#include "onering/analysis/ring_score.hpp"
#include "ring_scorer.hpp"  // internal: tests reach it through the library's src/

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace onering {
namespace {

constexpr double kPi = std::numbers::pi;

struct Ring2d {
  Neighbourhood nb;
  TangentProjection proj;
  RingMembers ring;
};

// A ring given by planar points (z = 0), projected with normal +z.
Ring2d planar(const std::vector<Eigen::Vector2d>& pts) {
  Ring2d r;
  std::vector<Eigen::Vector3d> q;
  for (const auto& p : pts) q.emplace_back(p.x(), p.y(), 0);
  r.nb.assign(Eigen::Vector3d::Zero(), q, AnalysisParams{});
  r.proj.project(r.nb, Eigen::Vector3d::UnitZ());
  for (std::size_t i = 0; i < pts.size(); ++i) r.ring.push_back(static_cast<int>(i));
  return r;
}

// Eqs. 1-5 written out directly from the paper, with our documented decisions
// (ring-mean or hexagonal reference, no 1/2 in eq. 2, linear convexity term).
double reference_ep(const std::vector<Eigen::Vector2d>& p, const AnalysisParams& params) {
  const std::size_t n = p.size();
  std::vector<double> ang(n), r(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& a = p[i];
    const auto& b = p[(i + 1) % n];
    double d = std::atan2(b.y(), b.x()) - std::atan2(a.y(), a.x());
    while (d <= 0) d += 2 * kPi;
    ang[i] = d;  // wedge (i, i+1)
    r[i] = a.norm();
  }
  const double ref = params.angle_reference == AngleReference::Hexagonal ? kPi / 3 : 2 * kPi / static_cast<double>(n);
  double ea = 0, er = 0, ex = 0, rmax = 0;
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t pi = (i + n - 1) % n, ni = (i + 1) % n;
    ea += std::pow((ang[i] - ref) / ref, 2);
    const double a_prev = ang[pi], a_next = ang[i];
    const double interp = (a_next * r[pi] + a_prev * r[ni]) / (a_prev + a_next);
    er += std::pow((r[i] - interp) / (r[pi] + r[i] + r[ni]), 2);
    const Eigen::Vector2d e1 = p[i] - p[pi], e2 = p[ni] - p[i];
    const double turn = std::atan2(e1.x() * e2.y() - e1.y() * e2.x(), e1.dot(e2));
    if (turn < 0) ex += -turn / kPi;  // (beta - pi) / pi with beta = pi - turn
    c += p[i];
    rmax = std::max(rmax, r[i]);
  }
  const double dn = static_cast<double>(n);
  return ex + ((c / dn).norm() / rmax + ea / dn + er / dn) / 3;
}

TEST(RingScore, RegularHexagonCentredOnDScoresZero) {
  std::vector<Eigen::Vector2d> hex;
  for (int i = 0; i < 6; ++i) hex.emplace_back(std::cos(i * kPi / 3), std::sin(i * kPi / 3));
  const Ring2d r = planar(hex);
  const RingScoreTerms t = ring_score(r.proj, r.ring, AnalysisParams{});
  EXPECT_NEAR(t.angle, 0, 1e-12);
  EXPECT_NEAR(t.radius, 0, 1e-12);  // zero only without the printed 1/2 of eq. 2
  EXPECT_NEAR(t.centre, 0, 1e-12);
  EXPECT_NEAR(t.convexity, 0, 1e-12);
  EXPECT_NEAR(t.total, 0, 1e-12);
}

TEST(RingScore, MatchesTheEquationsOnIrregularRings) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> jitter(-0.4, 0.4), radius(0.5, 1.5);
  for (AngleReference ref : {AngleReference::RingMean, AngleReference::Hexagonal}) {
    AnalysisParams p;
    p.angle_reference = ref;
    for (int trial = 0; trial < 100; ++trial) {
      const int n = 3 + trial % 8;
      std::vector<Eigen::Vector2d> pts;
      for (int i = 0; i < n; ++i) {
        const double a = (i + 0.5 + jitter(rng)) * 2 * kPi / n - kPi;
        const double rr = radius(rng);
        pts.emplace_back(rr * std::cos(a), rr * std::sin(a));
      }
      const Ring2d r = planar(pts);
      EXPECT_NEAR(ring_score(r.proj, r.ring, p).total, reference_ep(pts, p), 1e-6) << "trial " << trial;
    }
  }
}

TEST(RingScore, ReflexVertexIsPenalisedContinuously) {
  // A regular pentagon with the vertex at 72 degrees pulled towards d: its neighbours' chord passes
  // at cos(72 deg) = 0.309 from d, so the vertex is reflex below that radius.
  auto pentagon = [](double s) {
    std::vector<Eigen::Vector2d> pts;
    for (int i = 0; i < 5; ++i) {
      const double r = i == 1 ? s : 1.0;
      pts.emplace_back(r * std::cos(i * 2 * kPi / 5), r * std::sin(i * 2 * kPi / 5));
    }
    return planar(pts);
  };
  auto convexity = [&](double s, ConvexityTerm term) {
    const Ring2d r = pentagon(s);
    AnalysisParams p;
    p.convexity = term;
    return ring_score(r.proj, r.ring, p).convexity;
  };
  EXPECT_EQ(convexity(0.4, ConvexityTerm::Linear), 0.0);     // convex
  EXPECT_GT(convexity(0.2, ConvexityTerm::Linear), 0.05);    // reflex
  EXPECT_LT(convexity(0.305, ConvexityTerm::Linear), 0.01);  // no jump at the transition
  EXPECT_GE(convexity(0.305, ConvexityTerm::Printed), kPi);  // as printed: beta^2 / pi >= pi at once
}

TEST(RingScorer, IncrementalScoresEqualTheDirectOnes) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> jitter(-0.45, 0.45), radius(0.3, 2.0);
  AnalysisParams p;
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 5 + trial % 20;
    std::vector<Eigen::Vector2d> pts;
    for (int i = 0; i < n; ++i) {
      const double a = (i + 0.5 + jitter(rng)) * 2 * kPi / n - kPi;
      const double rr = radius(rng);
      pts.emplace_back(rr * std::cos(a), rr * std::sin(a));
    }
    Ring2d r = planar(pts);
    RingScorer s;
    s.reset(r.proj, r.ring, p);
    std::uniform_int_distribution<int> pick(0, 1000);
    while (r.ring.size() > 3) {
      ASSERT_NEAR(s.total(), ring_score(r.proj, r.ring, p).total, 1e-9);
      for (std::size_t i = 0; i < r.ring.size(); ++i)
        ASSERT_NEAR(s.without(i), ring_score_without(r.proj, r.ring, static_cast<int>(i), p), 1e-9)
            << "trial " << trial << " size " << r.ring.size() << " member " << i;
      const std::size_t at = static_cast<std::size_t>(pick(rng)) % r.ring.size();
      s.remove(at);
      r.ring.erase(r.ring.begin() + static_cast<std::ptrdiff_t>(at));
    }
  }
}

}  // namespace
}  // namespace onering
