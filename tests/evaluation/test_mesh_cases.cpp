#include "onering/core/error.hpp"
#include "onering/evaluation/mesh_cases.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace onering::evaluation {
namespace {

// Unit cube [0, 1]^3 as six outward quads, plus a vertex (8, the centre) that no face uses.
ReferenceSurface cube_mesh() {
  const std::vector<Eigen::Vector3d> v = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},      {0, 0, 1},
                                          {1, 0, 1}, {1, 1, 1}, {0, 1, 1}, {0.5, 0.5, 0.5}};
  const std::vector<std::vector<std::uint32_t>> quads = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                                         {2, 3, 7, 6}, {1, 2, 6, 5}, {0, 4, 7, 3}};
  return make_reference_surface(triangulate_polygons(v, quads));
}

// A latitude-longitude sphere of radius 1 (poles as triangle fans), outward.
ReferenceSurface sphere_mesh(int lat = 24, int lon = 48) {
  std::vector<Eigen::Vector3d> v{{0, 0, 1}};
  for (int i = 1; i < lat; ++i)
    for (int j = 0; j < lon; ++j) {
      const double t = std::numbers::pi * i / lat, p = 2 * std::numbers::pi * j / lon;
      v.emplace_back(std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t));
    }
  v.emplace_back(0, 0, -1);
  const auto ring = [&](int i, int j) { return static_cast<std::uint32_t>(1 + (i - 1) * lon + (j % lon)); };
  std::vector<std::vector<std::uint32_t>> f;
  for (int j = 0; j < lon; ++j) f.push_back({0, ring(1, j), ring(1, j + 1)});
  for (int i = 1; i + 1 < lat; ++i)
    for (int j = 0; j < lon; ++j) f.push_back({ring(i, j), ring(i + 1, j), ring(i + 1, j + 1), ring(i, j + 1)});
  const auto south = static_cast<std::uint32_t>(v.size() - 1);
  for (int j = 0; j < lon; ++j) f.push_back({south, ring(lat - 1, j + 1), ring(lat - 1, j)});
  return make_reference_surface(triangulate_polygons(v, f));
}

// The square [0, 1]^2 in the plane z = 0 as a 10 x 10 grid of quads.
ReferenceSurface square_mesh() {
  std::vector<Eigen::Vector3d> v;
  for (int i = 0; i <= 10; ++i)
    for (int j = 0; j <= 10; ++j) v.emplace_back(0.1 * j, 0.1 * i, 0);
  std::vector<std::vector<std::uint32_t>> f;
  for (std::uint32_t i = 0; i < 10; ++i)
    for (std::uint32_t j = 0; j < 10; ++j)
      f.push_back({i * 11 + j, i * 11 + j + 1, (i + 1) * 11 + j + 1, (i + 1) * 11 + j});
  return make_reference_surface(triangulate_polygons(v, f));
}

void expect_unit_truth(const MeshCase& c) {
  ASSERT_EQ(c.truth.size(), c.points.size());
  for (const Eigen::Vector3d& t : c.truth) ASSERT_NEAR(t.norm(), 1.0, 1e-12);
  for (const Eigen::Vector3d& p : c.points.positions) ASSERT_TRUE(p.allFinite());
}

void expect_valid_subset(const MeshCase& c, std::size_t eval_n) {
  const std::size_t expected = eval_n == 0 ? c.points.size() : std::min(eval_n, c.points.size());
  ASSERT_EQ(c.eval_indices.size(), expected);
  for (std::size_t i = 0; i < c.eval_indices.size(); ++i) {
    ASSERT_LT(c.eval_indices[i], c.points.size());
    if (i > 0) {
      ASSERT_LT(c.eval_indices[i - 1], c.eval_indices[i]);
    }
  }
}

TEST(MeshCases, VariantNamesRoundTrip) {
  for (const MeshVariant v : kMeshVariants) EXPECT_EQ(parse_variant(variant_name(v)), v);
  EXPECT_EQ(parse_variants("all").size(), 8u);
  EXPECT_EQ(parse_variants("contour,uniform,contour"),
            (std::vector<MeshVariant>{MeshVariant::Contour, MeshVariant::Uniform}));
  EXPECT_THROW((void)parse_variants("uniform,bogus"), ParameterError);
  EXPECT_THROW((void)parse_variants(""), ParameterError);
}

TEST(MeshCases, NormalisedMeshHasUnitDiagonalAboutTheOrigin) {
  const ReferenceSurface m = normalised_mesh(cube_mesh());
  EXPECT_NEAR(m.bounding_box_diagonal(), 1.0, 1e-15);
  const double h = 0.5 / std::sqrt(3.0);
  EXPECT_LT((m.positions[0] - Eigen::Vector3d(-h, -h, -h)).norm(), 1e-15);
  EXPECT_NEAR(m.face_areas[0], 0.5 / 3.0, 1e-15);
}

TEST(MeshCases, VerticesAreTheReferencedVerticesWithAreaWeightedNormals) {
  const ReferenceSurface mesh = cube_mesh();
  const MeshCase c = make_mesh_case(mesh, MeshVariant::Vertices);
  const ReferenceSurface m = normalised_mesh(mesh);
  ASSERT_EQ(c.points.size(), 8u);  // the unused centre vertex is left out
  expect_unit_truth(c);
  for (std::size_t i = 0; i < 8; ++i) {
    EXPECT_EQ(c.points.positions[i], m.positions[i]);
    EXPECT_EQ(c.truth[i], mesh.vertex_normals[i]);
  }
  expect_valid_subset(c, 5000);
}

TEST(MeshCases, UniformPointsLieOnTheFaceOfTheirNormalInProportionToArea) {
  MeshCaseParams p;
  p.n = 60000;
  const MeshCase c = make_mesh_case(cube_mesh(), MeshVariant::Uniform, p);
  ASSERT_EQ(c.points.size(), p.n);
  expect_unit_truth(c);
  expect_valid_subset(c, p.eval_n);
  const double h = 0.5 / std::sqrt(3.0);  // half side of the normalised cube
  std::array<int, 6> per_face{};
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    const Eigen::Vector3d& t = c.truth[i];
    int axis = 0;
    t.cwiseAbs().maxCoeff(&axis);
    ASSERT_NEAR(std::abs(t[axis]), 1.0, 1e-12);
    const double side = t[axis] > 0 ? 1.0 : -1.0;
    ASSERT_NEAR(c.points.positions[i][axis], side * h, 1e-12) << i;  // on that face
    ASSERT_LE(c.points.positions[i].cwiseAbs().maxCoeff(), h + 1e-12);
    ++per_face[static_cast<std::size_t>(2 * axis + (side > 0))];
  }
  for (const int n : per_face) EXPECT_NEAR(n, 10000, 400);  // 4 sd
}

TEST(MeshCases, NoiseVariantsPerturbTheUniformPointsWithTheirSigma) {
  MeshCaseParams p;
  p.n = 20000;
  const ReferenceSurface mesh = sphere_mesh();
  const MeshCase clean = make_mesh_case(mesh, MeshVariant::Uniform, p);
  for (const MeshVariant v : {MeshVariant::NoiseLow, MeshVariant::NoiseMed, MeshVariant::NoiseHigh}) {
    SCOPED_TRACE(std::string(variant_name(v)));
    const MeshCase c = make_mesh_case(mesh, v, p);
    ASSERT_EQ(c.points.size(), clean.points.size());
    EXPECT_EQ(c.truth, clean.truth);  // the clean points' normals
    EXPECT_DOUBLE_EQ(c.noise_sigma, variant_noise_sigma(v));
    double sum = 0, sum2 = 0;
    for (std::size_t i = 0; i < c.points.size(); ++i)
      for (int d = 0; d < 3; ++d) {
        const double e = c.points.positions[i][d] - clean.points.positions[i][d];
        sum += e;
        sum2 += e * e;
      }
    const double n = 3.0 * static_cast<double>(c.points.size());
    const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
    EXPECT_LT(std::abs(mean), 4 * c.noise_sigma / std::sqrt(n));
    EXPECT_NEAR(sd / c.noise_sigma, 1.0, 0.015);  // 1 / sqrt(2 n) = 0.3 %
  }
  EXPECT_DOUBLE_EQ(variant_noise_sigma(MeshVariant::NoiseLow), 0.00125);
  EXPECT_DOUBLE_EQ(variant_noise_sigma(MeshVariant::NoiseMed), 0.006);
  EXPECT_DOUBLE_EQ(variant_noise_sigma(MeshVariant::NoiseHigh), 0.012);
}

// Position along the density axis, 0..1 over the normalised mesh's bounding box.
double axis_t(const Eigen::Vector3d& p) {
  const double h = 0.5 / std::sqrt(2.0);  // the normalised unit square spans [-h, h] in x
  return (p.x() + h) / (2 * h);
}

TEST(MeshCases, StripesHaveOneTwentiethOfTheDensityInHalfOfEachPeriod) {
  MeshCaseParams p;
  p.n = 40000;
  const MeshCase c = make_mesh_case(square_mesh(), MeshVariant::Stripes, p);
  ASSERT_EQ(c.points.size(), p.n);
  expect_unit_truth(c);
  std::size_t sparse = 0;
  for (const Eigen::Vector3d& q : c.points.positions) {
    const double phase = axis_t(q) * p.stripe_periods;
    sparse += phase - std::floor(phase) < 0.5;
  }
  const double expected = static_cast<double>(p.n) * 0.05 / 1.05;
  EXPECT_NEAR(static_cast<double>(sparse), expected, 4 * std::sqrt(expected));
}

TEST(MeshCases, GradientDensityFallsLinearlyAlongX) {
  MeshCaseParams p;
  p.n = 40000;
  const MeshCase c = make_mesh_case(square_mesh(), MeshVariant::Gradient, p);
  ASSERT_EQ(c.points.size(), p.n);
  expect_unit_truth(c);
  double mean_t = 0;
  for (const Eigen::Vector3d& q : c.points.positions) mean_t += axis_t(q);
  mean_t /= static_cast<double>(c.points.size());
  // density 1 - 0.95 t on [0, 1]: E[t] = (1/2 - 0.95/3) / (1 - 0.95/2)
  EXPECT_NEAR(mean_t, (0.5 - 0.95 / 3) / (1 - 0.95 / 2), 0.005);
  for (const Eigen::Vector3d& t : c.truth) EXPECT_NEAR(std::abs(t.z()), 1.0, 1e-15);
}

TEST(MeshCases, ContourPointsLieOnPlanesEightSpacingsApart) {
  MeshCaseParams p;
  p.n = 4000;
  const MeshCase c = make_mesh_case(cube_mesh(), MeshVariant::Contour, p);
  expect_unit_truth(c);
  expect_valid_subset(c, p.eval_n);
  EXPECT_NEAR(static_cast<double>(c.points.size()) / static_cast<double>(p.n), 1.0, 0.05);
  EXPECT_NEAR(c.plane_spacing, 8 * c.along_spacing, 1e-15);
  EXPECT_EQ(c.contours, c.planes_hit);  // each plane cuts the cube in one closed square
  const double h = 0.5 / std::sqrt(3.0), s = c.along_spacing;
  // the planes: distinct z values, consecutive ones plane_spacing apart
  std::vector<double> z;
  for (const Eigen::Vector3d& q : c.points.positions) z.push_back(q.z());
  std::sort(z.begin(), z.end());
  std::vector<double> planes{z.front()};
  for (const double v : z)
    if (v - planes.back() > 1e-9) planes.push_back(v);
  ASSERT_EQ(planes.size(), c.planes_hit);
  for (std::size_t i = 1; i < planes.size(); ++i) EXPECT_NEAR(planes[i] - planes[i - 1], c.plane_spacing, 1e-12);
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    const Eigen::Vector3d& q = c.points.positions[i];
    const Eigen::Vector3d& t = c.truth[i];
    ASSERT_NEAR(t.z(), 0.0, 1e-15);  // side faces only
    int axis = 0;
    t.cwiseAbs().maxCoeff(&axis);
    ASSERT_NEAR(q[axis], (t[axis] > 0 ? 1 : -1) * h, 1e-12);  // on the crossed face
    // along its contour, the nearest other sample is at most s away
    double nearest = 1e300;
    for (std::size_t j = 0; j < c.points.size(); ++j)
      if (j != i && std::abs(c.points.positions[j].z() - q.z()) < 1e-9)
        nearest = std::min(nearest, (c.points.positions[j] - q).norm());
    ASSERT_LE(nearest, s * (1 + 1e-9)) << i;
  }
  // each closed square of perimeter 8 h holds floor((8 h - offset) / s) + 1 samples
  for (const double plane : planes) {
    const auto n = std::count_if(c.points.positions.begin(), c.points.positions.end(),
                                 [&](const Eigen::Vector3d& q) { return std::abs(q.z() - plane) < 1e-9; });
    const double per = 8 * h / s;
    EXPECT_GE(static_cast<double>(n), std::floor(per) - 1e-9);
    EXPECT_LE(static_cast<double>(n), std::floor(per) + 1);
  }
}

TEST(MeshCases, ContourOnASphereHasAboutNPointsWithTheCrossedTrianglesNormal) {
  MeshCaseParams p;
  p.n = 20000;
  const ReferenceSurface mesh = sphere_mesh();
  const MeshCase c = make_mesh_case(mesh, MeshVariant::Contour, p);
  EXPECT_NEAR(static_cast<double>(c.points.size()) / static_cast<double>(p.n), 1.0, 0.05);
  EXPECT_EQ(c.contours, c.planes_hit);  // one circle per plane on a closed sphere
  expect_unit_truth(c);
  // the truth is the normal of a facet of the 24 x 48 sphere: within its angular size of the radial direction
  for (std::size_t i = 0; i < c.points.size(); ++i)
    ASSERT_GT(c.truth[i].dot(c.points.positions[i].normalized()), std::cos(std::numbers::pi / 24)) << i;
}

TEST(MeshCases, AreDeterministicAndDependOnTheSeed) {
  MeshCaseParams p;
  p.n = 3000;
  const ReferenceSurface mesh = sphere_mesh(12, 24);
  for (const MeshVariant v : kMeshVariants) {
    SCOPED_TRACE(std::string(variant_name(v)));
    const MeshCase a = make_mesh_case(mesh, v, p), b = make_mesh_case(mesh, v, p);
    EXPECT_EQ(a.points.positions, b.points.positions);
    EXPECT_EQ(a.truth, b.truth);
    EXPECT_EQ(a.eval_indices, b.eval_indices);
    if (v == MeshVariant::Vertices) continue;
    MeshCaseParams q = p;
    q.seed = 1;
    EXPECT_NE(make_mesh_case(mesh, v, q).points.positions, a.points.positions);
  }
}

TEST(MeshCases, EvalSubsetIsSortedDistinctAndAtMostEvalN) {
  MeshCaseParams p;
  p.n = 12000;
  p.eval_n = 5000;
  const MeshCase c = make_mesh_case(sphere_mesh(), MeshVariant::Uniform, p);
  expect_valid_subset(c, 5000);
  p.eval_n = 0;
  expect_valid_subset(make_mesh_case(sphere_mesh(), MeshVariant::Uniform, p), 0);
  EXPECT_EQ(seeded_subset(10, 20, 3).size(), 10u);
  EXPECT_EQ(seeded_subset(1000, 10, 3), seeded_subset(1000, 10, 3));
  EXPECT_NE(seeded_subset(1000, 10, 3), seeded_subset(1000, 10, 4));
}

TEST(MeshCases, GaussianVectorsAreStandardNormalAndPrefixStable) {
  const std::vector<Eigen::Vector3d> g = gaussian_vectors(30000, 5);
  double sum = 0, sum2 = 0;
  for (const Eigen::Vector3d& v : g)
    for (int d = 0; d < 3; ++d) {
      sum += v[d];
      sum2 += v[d] * v[d];
    }
  EXPECT_NEAR(sum / 90000, 0.0, 4 / std::sqrt(90000.0));
  EXPECT_NEAR(sum2 / 90000, 1.0, 0.02);
  const std::vector<Eigen::Vector3d> h = gaussian_vectors(100, 5);
  EXPECT_TRUE(std::equal(h.begin(), h.end(), g.begin()));
}

TEST(MeshCases, RejectsParametersOutOfRange) {
  MeshCaseParams p;
  p.n = 0;
  EXPECT_THROW((void)make_mesh_case(cube_mesh(), MeshVariant::Uniform, p), ParameterError);
  p = {};
  p.stripe_density = 0;
  EXPECT_THROW((void)make_mesh_case(cube_mesh(), MeshVariant::Stripes, p), ParameterError);
  p = {};
  p.contour_axis = 3;
  EXPECT_THROW((void)make_mesh_case(cube_mesh(), MeshVariant::Contour, p), ParameterError);
}

}  // namespace
}  // namespace onering::evaluation
