#include "onering/core/error.hpp"
#include "onering/evaluation/baselines.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>

namespace onering {
namespace {

constexpr BaselineMethod kMethods[] = {BaselineMethod::Svd, BaselineMethod::Quadratic, BaselineMethod::Cubic};

std::string label(BaselineMethod m, int rounds) {
  return std::string(method_name(m)) + ", " + std::to_string(rounds) + " re-weighting round(s)";
}

BaselineParams params_for(BaselineMethod m, int rounds, std::size_t k = 25) {
  BaselineParams p;
  p.method = m;
  p.k = k;
  p.reweight_rounds = rounds;
  return p;
}

struct AngleStats {
  double mean = 0, rms = 0, max = 0;
};

// Angle (degrees, unoriented) of each normal to the radial direction of the unit sphere.
AngleStats sphere_errors(const std::vector<Eigen::Vector3d>& p, const std::vector<Eigen::Vector3d>& n) {
  AngleStats s;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double a = test::unoriented_angle_deg(n[i], p[i]);
    s.mean += a;
    s.rms += a * a;
    s.max = std::max(s.max, a);
  }
  s.mean /= static_cast<double>(p.size());
  s.rms = std::sqrt(s.rms / static_cast<double>(p.size()));
  return s;
}

void expect_finite_unit(const Eigen::Vector3d& n, const std::string& what) {
  EXPECT_TRUE(n.allFinite()) << what;
  EXPECT_NEAR(n.norm(), 1.0, 1e-12) << what;
}

std::vector<Eigen::Vector3d> gather(const std::vector<Eigen::Vector3d>& p, const KnnTable& knn, std::size_t i,
                                    std::size_t k) {
  std::vector<Eigen::Vector3d> q;
  for (const std::uint32_t j : knn.row(i).first(k)) q.push_back(p[j]);
  return q;
}

TEST(BaselineMethod, NamesRoundTripAndUnknownNamesAreRejected) {
  for (const BaselineMethod m : kMethods) EXPECT_EQ(parse_baseline_method(method_name(m)), m);
  EXPECT_EQ(method_name(BaselineMethod::Svd), "svd");
  EXPECT_EQ(method_name(BaselineMethod::Quadratic), "quadratic");
  EXPECT_EQ(method_name(BaselineMethod::Cubic), "cubic");
  EXPECT_FALSE(parse_baseline_method("SVD").has_value());
  EXPECT_FALSE(parse_baseline_method("").has_value());
  EXPECT_FALSE(parse_baseline_method("quad").has_value());
}

TEST(Baselines, RecoverTiltedPlaneNormalAtEveryPoint) {
  const Eigen::Vector3d normal = Eigen::Vector3d(1, 2, 3).normalized();
  const auto p = test::plane_points(2000, Eigen::Vector3d(3.5, -2.0, 7.25), normal, 1.0, 31);
  const KnnIndex index(p);
  const KnnTable knn = compute_knn(index, 25);
  for (const BaselineMethod m : kMethods)
    for (const int rounds : {0, 1}) {
      const auto n = baseline_normals(p, knn, params_for(m, rounds));
      ASSERT_EQ(n.size(), p.size());
      double worst = 0;
      double min_dot = 1;
      for (const auto& v : n) {
        worst = std::max(worst, 1.0 - std::abs(v.dot(normal)));
        min_dot = std::min(min_dot, v.dot(normal));
      }
      EXPECT_LT(worst, 1e-6) << label(m, rounds);
      EXPECT_GT(min_dot, 0.0) << label(m, rounds) << ": the sign rule gives +normal, all of whose components are > 0";
    }
}

TEST(Baselines, UnderOneDegreeRmsOnDenselySampledSphere) {
  const auto p = test::sphere_points(20000, 1.0, 42);
  const KnnIndex index(p);
  const KnnTable knn = compute_knn(index, 25);
  for (const BaselineMethod m : kMethods)
    for (const int rounds : {0, 1}) {
      const AngleStats s = sphere_errors(p, baseline_normals(p, knn, params_for(m, rounds)));
      EXPECT_LT(s.rms, 1.0) << label(m, rounds) << ": mean " << s.mean << " max " << s.max;
      // The height fields model the curvature, so they are under 1 degree at every point;
      // the plane fit is not (its normal leans towards the neighbourhood's centroid).
      if (m != BaselineMethod::Svd) {
        EXPECT_LT(s.max, 1.0) << label(m, rounds);
      }
    }
}

TEST(Baselines, HeightFieldsBeatSvdOnSparselySampledSphere) {
  // 500 points, k = 25: each neighbourhood covers about 25 degrees of arc.
  const auto p = test::sphere_points(500, 1.0, 8);
  const KnnIndex index(p);
  const KnnTable knn = compute_knn(index, 25);
  for (const int rounds : {0, 1}) {
    const double svd = sphere_errors(p, baseline_normals(p, knn, params_for(BaselineMethod::Svd, rounds))).mean;
    const double quad = sphere_errors(p, baseline_normals(p, knn, params_for(BaselineMethod::Quadratic, rounds))).mean;
    const double cubic = sphere_errors(p, baseline_normals(p, knn, params_for(BaselineMethod::Cubic, rounds))).mean;
    EXPECT_LT(quad, 0.5 * svd) << rounds << " round(s): quadratic " << quad << " svd " << svd;
    EXPECT_LT(cubic, 0.5 * svd) << rounds << " round(s): cubic " << cubic << " svd " << svd;
  }
}

TEST(Baselines, IdenticalForOneAndTwoThreads) {
  // A noisy sphere: varied neighbourhoods and re-weighting weights.
  auto p = test::sphere_points(6000, 1.0, 5);
  std::mt19937_64 rng(6);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (auto& q : p) q += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
  const KnnIndex index(p);
  const KnnTable knn = compute_knn(index, 25);
  RunControl one;
  one.threads = 1;
  RunControl two;
  two.threads = 2;
  for (const BaselineMethod m : kMethods) {
    const auto a = baseline_normals(p, knn, params_for(m, 1), one);
    const auto b = baseline_normals(p, knn, params_for(m, 1), two);
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(Eigen::Vector3d)), 0) << method_name(m);
  }
}

TEST(Baselines, ReweightingRoundsUseThePreviousRoundsNormals) {
  // Reference built from fit_normal and the documented weight formula. A random cloud in a cube has
  // widely varying normals, so the weights spread over (0, 1].
  const auto p = test::random_cloud(1500, 12);
  const KnnIndex index(p);
  const std::size_t k = 20;
  const KnnTable knn = compute_knn(index, 25);  // wider than k: only the first k columns count
  for (const BaselineMethod m : kMethods) {
    BaselineParams params = params_for(m, 2, k);
    params.reweight_sigma = 0.5;
    std::vector<Eigen::Vector3d> ref(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) ref[i] = fit_normal(m, p[i], gather(p, knn, i, k));
    double min_w = 1, max_w = 0;
    for (int round = 1; round <= params.reweight_rounds; ++round) {
      std::vector<Eigen::Vector3d> next(p.size());
      for (std::size_t i = 0; i < p.size(); ++i) {
        std::vector<double> w;
        for (const std::uint32_t j : knn.row(i).first(k)) {
          const double t = (1.0 - std::abs(ref[i].dot(ref[j]))) / params.reweight_sigma;
          w.push_back(std::exp(-t * t));
          min_w = std::min(min_w, w.back());
          max_w = std::max(max_w, w.back());
        }
        next[i] = fit_normal(m, p[i], gather(p, knn, i, k), w);
      }
      ref = next;
    }
    ASSERT_LT(min_w, 0.1);  // the weights matter
    ASSERT_GT(max_w, 0.9);
    const auto n = baseline_normals(p, knn, params);
    ASSERT_EQ(n.size(), p.size());
    for (std::size_t i = 0; i < p.size(); ++i)
      ASSERT_LT((n[i] - ref[i]).norm(), 1e-12) << method_name(m) << " point " << i;
    // and re-weighting changed the answer
    const auto unweighted = baseline_normals(p, knn, params_for(m, 0, k));
    std::size_t changed = 0;
    for (std::size_t i = 0; i < p.size(); ++i) changed += (unweighted[i] - n[i]).norm() > 1e-3 ? 1 : 0;
    EXPECT_GT(changed, p.size() / 10) << method_name(m);
  }
}

TEST(Baselines, ReportsProgressUpToOneAndHonoursCancel) {
  const auto p = test::sphere_points(3000, 1.0, 3);
  const KnnIndex index(p);
  const KnnTable knn = compute_knn(index, 25);
  std::vector<double> seen;
  RunControl control;
  control.progress = [&](double f) {
    seen.push_back(f);
    return true;
  };
  (void)baseline_normals(p, knn, params_for(BaselineMethod::Quadratic, 2), control);
  ASSERT_FALSE(seen.empty());
  EXPECT_DOUBLE_EQ(seen.back(), 1.0);
  for (std::size_t i = 0; i < seen.size(); ++i) {
    EXPECT_GE(seen[i], 0.0);
    EXPECT_LE(seen[i], 1.0);
    if (i > 0) {
      EXPECT_GE(seen[i], seen[i - 1]);
    }
  }
  RunControl cancel;
  cancel.progress = [](double) { return false; };
  EXPECT_THROW((void)baseline_normals(p, knn, params_for(BaselineMethod::Svd, 1), cancel), Cancelled);
}

TEST(Baselines, RejectsBadParameters) {
  const auto p = test::random_cloud(200, 4);
  const KnnIndex index(p);
  const KnnTable knn = compute_knn(index, 12);
  EXPECT_NO_THROW((void)baseline_normals(p, knn, params_for(BaselineMethod::Svd, 0, 2)));
  EXPECT_NO_THROW((void)baseline_normals(p, knn, params_for(BaselineMethod::Quadratic, 0, 5)));
  EXPECT_NO_THROW((void)baseline_normals(p, knn, params_for(BaselineMethod::Cubic, 0, 9)));
  // k below what the method's fit needs
  EXPECT_THROW((void)baseline_normals(p, knn, params_for(BaselineMethod::Svd, 0, 1)), ParameterError);
  EXPECT_THROW((void)baseline_normals(p, knn, params_for(BaselineMethod::Quadratic, 0, 4)), ParameterError);
  EXPECT_THROW((void)baseline_normals(p, knn, params_for(BaselineMethod::Cubic, 0, 8)), ParameterError);
  // k beyond the table
  EXPECT_THROW((void)baseline_normals(p, knn, params_for(BaselineMethod::Svd, 0, 13)), ParameterError);
  // re-weighting parameters
  EXPECT_THROW((void)baseline_normals(p, knn, params_for(BaselineMethod::Svd, -1, 10)), ParameterError);
  for (const double sigma :
       {0.0, -0.1, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    BaselineParams bad = params_for(BaselineMethod::Svd, 1, 10);
    bad.reweight_sigma = sigma;
    EXPECT_THROW((void)baseline_normals(p, knn, bad), ParameterError) << "sigma " << sigma;
  }
  // table and points disagree
  const std::vector<Eigen::Vector3d> fewer(p.begin(), p.end() - 1);
  EXPECT_THROW((void)baseline_normals(fewer, knn, params_for(BaselineMethod::Svd, 0, 10)), ParameterError);
  KnnTable broken = knn;
  broken.indices[37] = static_cast<std::uint32_t>(p.size());
  EXPECT_THROW((void)baseline_normals(p, broken, params_for(BaselineMethod::Svd, 0, 10)), ParameterError);
  try {
    (void)baseline_normals(p, knn, params_for(BaselineMethod::Cubic, 0, 8));
    ADD_FAILURE() << "k = 8 accepted for cubic";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("cubic"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("k >= 9"), std::string::npos) << e.what();
  }
  // an empty cloud is not an error
  EXPECT_TRUE(baseline_normals({}, KnnTable{}, params_for(BaselineMethod::Svd, 1)).empty());
}

TEST(FitNormal, DegenerateNeighbourhoodsGiveFiniteUnitVectors) {
  const Eigen::Vector3d d(0.3, -1.2, 2.0);
  const std::vector<Eigen::Vector3d> identical(12, d);
  std::vector<Eigen::Vector3d> collinear;
  for (int j = 1; j <= 12; ++j) collinear.push_back(d + 0.1 * j * Eigen::Vector3d(1, 2, -0.5));
  const std::vector<Eigen::Vector3d> one = {d + Eigen::Vector3d(0.1, 0.2, 0.3)};
  const std::vector<Eigen::Vector3d> none;
  // a flat cross: the plane is defined, but the monomial xy vanishes on both arms
  std::vector<Eigen::Vector3d> cross;
  for (int j = -3; j <= 3; ++j)
    if (j != 0) {
      cross.push_back(d + 0.2 * j * Eigen::Vector3d(1, 0, 0));
      cross.push_back(d + 0.1 * j * Eigen::Vector3d(0, 1, 0));
    }
  for (const BaselineMethod m : kMethods) {
    const std::string name(method_name(m));
    // no plane through the points: the documented (0, 0, 1)
    EXPECT_EQ(fit_normal(m, d, identical), Eigen::Vector3d::UnitZ()) << name;
    EXPECT_EQ(fit_normal(m, d, collinear), Eigen::Vector3d::UnitZ()) << name;
    EXPECT_EQ(fit_normal(m, d, one), Eigen::Vector3d::UnitZ()) << name;
    EXPECT_EQ(fit_normal(m, d, none), Eigen::Vector3d::UnitZ()) << name;
    EXPECT_EQ(fit_normal(m, d, cross, std::vector<double>(cross.size(), 0.0)), Eigen::Vector3d::UnitZ()) << name;
    // the cross lies in z = d.z
    const Eigen::Vector3d n = fit_normal(m, d, cross);
    expect_finite_unit(n, name + " cross");
    EXPECT_LT((n - Eigen::Vector3d::UnitZ()).norm(), 1e-12) << name << " cross " << n.transpose();
    // nearly collinear: a zig-zag 2e-4 wide still defines its plane, spanned by the line and z
    std::vector<Eigen::Vector3d> strip = collinear;
    for (std::size_t j = 0; j < strip.size(); ++j) strip[j].z() += (j % 2 == 0 ? 1e-4 : -1e-4);
    const Eigen::Vector3d s = fit_normal(m, d, strip);
    expect_finite_unit(s, name + " strip");
    const Eigen::Vector3d strip_normal = Eigen::Vector3d(2, -1, 0).normalized();  // (1, 2, -0.5) x z
    EXPECT_LT(1.0 - std::abs(s.dot(strip_normal)), 1e-6) << name << " strip " << s.transpose();
  }
}

TEST(FitNormal, HeightFieldsFallBackToSvdWithTooFewPoints) {
  // An asymmetric patch of the unit sphere: the fits differ from SVD once they are determined.
  const auto sphere = test::sphere_points(4000, 1.0, 21);
  const KnnIndex index(sphere);
  std::uint32_t idx[12];
  double d2[12];
  index.neighbours_of(0, 12, idx, d2);
  const Eigen::Vector3d d = sphere[0];
  std::vector<Eigen::Vector3d> q;
  for (const std::uint32_t j : idx) q.push_back(sphere[j]);

  const auto first = [&](std::size_t count) { return std::span<const Eigen::Vector3d>(q.data(), count); };
  const auto svd = [&](std::size_t count) { return fit_normal(BaselineMethod::Svd, d, first(count)); };
  // quadratic: 6 coefficients, so 5 neighbours at least
  EXPECT_EQ(fit_normal(BaselineMethod::Quadratic, d, first(4)), svd(4));
  EXPECT_GT((fit_normal(BaselineMethod::Quadratic, d, first(8)) - svd(8)).norm(), 1e-6);
  // cubic: 10 coefficients, so 9 neighbours at least
  EXPECT_EQ(fit_normal(BaselineMethod::Cubic, d, first(8)), svd(8));
  EXPECT_GT((fit_normal(BaselineMethod::Cubic, d, first(12)) - svd(12)).norm(), 1e-6);
  // and determined fits are closer to the radial direction than SVD
  EXPECT_LT(test::unoriented_angle_deg(fit_normal(BaselineMethod::Quadratic, d, q), d),
            test::unoriented_angle_deg(svd(q.size()), d));
}

TEST(FitNormal, ZeroWeightsRemoveOutliersAndUnitWeightsEqualNoWeights) {
  const Eigen::Vector3d normal = Eigen::Vector3d(-2, 1, 0.5).normalized();
  auto q = test::plane_points(30, Eigen::Vector3d(1, 1, 1), normal, 0.2, 17);
  const Eigen::Vector3d d = q.back();
  q.pop_back();
  std::vector<double> w(q.size(), 1.0);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (int o = 0; o < 5; ++o) {
    q.push_back(d + Eigen::Vector3d(u(rng), u(rng), u(rng)) + 0.5 * normal);
    w.push_back(0.0);
  }
  for (const BaselineMethod m : kMethods) {
    const std::string name(method_name(m));
    const Eigen::Vector3d clean = fit_normal(m, d, q, w);
    EXPECT_LT(1.0 - std::abs(clean.dot(normal)), 1e-12) << name;
    const Eigen::Vector3d dirty = fit_normal(m, d, q);
    EXPECT_GT(test::unoriented_angle_deg(dirty, normal), 1.0) << name;
    EXPECT_EQ(fit_normal(m, d, q, std::vector<double>(q.size(), 1.0)), dirty) << name;
  }
}

TEST(FitNormal, LargestComponentIsPositive) {
  for (const Eigen::Vector3d& raw : {Eigen::Vector3d(-1, -2, -3), Eigen::Vector3d(0.2, -0.9, 0.3),
                                     Eigen::Vector3d(-0.95, 0.2, 0.1), Eigen::Vector3d(0.1, 0.3, -0.8)}) {
    const Eigen::Vector3d normal = raw.normalized();
    const auto q = test::plane_points(20, Eigen::Vector3d(-1, 0.5, 2), normal, 0.3, 9);
    Eigen::Index big = 0;
    normal.cwiseAbs().maxCoeff(&big);
    const Eigen::Vector3d expected = normal[big] > 0 ? normal : Eigen::Vector3d(-normal);
    for (const BaselineMethod m : kMethods) {
      const Eigen::Vector3d n = fit_normal(m, q[0], std::span(q).subspan(1));
      EXPECT_LT((n - expected).norm(), 1e-9) << method_name(m) << " for " << raw.transpose();
    }
  }
}

TEST(FitNormal, RejectsMismatchedOrInvalidWeights) {
  const auto q = test::plane_points(10, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 1), 1.0, 2);
  const std::span<const Eigen::Vector3d> nb(q.data() + 1, 9);
  EXPECT_THROW((void)fit_normal(BaselineMethod::Svd, q[0], nb, std::vector<double>(8, 1.0)), ParameterError);
  std::vector<double> w(9, 1.0);
  w[3] = -0.5;
  EXPECT_THROW((void)fit_normal(BaselineMethod::Svd, q[0], nb, w), ParameterError);
  w[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW((void)fit_normal(BaselineMethod::Quadratic, q[0], nb, w), ParameterError);
}

}  // namespace
}  // namespace onering
