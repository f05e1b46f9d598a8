// The reconstruction of section 8.1 end to end, scored against independent answers: analytic
// sphere and ellipsoid (exact distances and normals), a noisy sphere, the bundled fandisk
// sampled as xyz only (issue 11's acceptance), exact duplicates and input order, refusals,
// thread independence.

#include "onering/reconstruct/spherical_embedding.hpp"

#include "onering/core/error.hpp"
#include "onering/evaluation/mesh_cases.hpp"
#include "onering/evaluation/orientation_metrics.hpp"
#include "onering/evaluation/reference_surface.hpp"
#include "onering/evaluation/surface_distance.hpp"

#include "embedding_cases.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <filesystem>

#ifndef ONERING_DATA_DIR
#error "ONERING_DATA_DIR must name the project's data/ folder"
#endif

namespace onering {
namespace {

SphericalEmbedding reconstruct(const PointSet& ps, int threads = 0) {
  RunControl rc;
  rc.threads = threads;
  return spherical_embedding(ps, test::oriented_analysis(ps, threads), {}, rc);
}

void expect_closed_genus0(const EmbeddingReport& r, std::size_t distinct) {
  EXPECT_EQ(r.boundary_edges, 0u);
  EXPECT_EQ(r.non_manifold_edges, 0u);
  EXPECT_EQ(r.non_manifold_vertices, 0u);
  EXPECT_EQ(r.unreferenced_vertices, 0u);
  EXPECT_EQ(r.euler, 2);
  EXPECT_EQ(r.vertices, distinct);
  EXPECT_EQ(r.faces, 2 * distinct - 4);
  EXPECT_GT(r.volume, 0);
}

void expect_vertices_are_the_points(const Mesh& m, const PointSet& ps) {
  ASSERT_EQ(m.n_vertices(), ps.size());
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const auto p = m.point(m.vertex_handle(static_cast<int>(i)));
    ASSERT_EQ(Eigen::Vector3d(p[0], p[1], p[2]), ps.positions[i]) << i;
  }
}

TEST(SphericalEmbedding, AnalyticSphere) {
  const test::Ellipsoid sphere;
  PointSet ps;
  ps.positions = sphere.sample(20000, 31);
  const SphericalEmbedding s = reconstruct(ps);
  expect_closed_genus0(s.report, ps.size());
  expect_vertices_are_the_points(s.mesh, ps);
  const test::AnalyticScore sc = test::score_against(s.mesh, sphere, 100000, 5);
  EXPECT_LT(sc.mean_to_truth, 0.0005);
  EXPECT_LT(sc.mean_from_truth, 0.0005);
  EXPECT_EQ(sc.faces_against, 0u);
  // Outward vertex normals; the sphere parameterisation is on the unit sphere.
  for (const auto v : s.mesh.vertices()) {
    const auto n = s.mesh.normal(v);
    const auto p = s.mesh.point(v);
    EXPECT_GT(n | p, 0);
  }
  for (const Eigen::Vector3d& x : s.sphere) EXPECT_NEAR(x.norm(), 1.0, 1e-9);
}

TEST(SphericalEmbedding, AnalyticEllipsoid) {
  test::Ellipsoid e;
  e.radii = {1.0, 0.6, 0.35};
  PointSet ps;
  ps.positions = e.sample(20000, 32);
  const SphericalEmbedding s = reconstruct(ps);
  expect_closed_genus0(s.report, ps.size());
  const test::AnalyticScore sc = test::score_against(s.mesh, e, 100000, 6);
  EXPECT_LT(sc.mean_to_truth, 0.0005);
  EXPECT_LT(sc.mean_from_truth, 0.0005);
  EXPECT_EQ(sc.faces_against, 0u);
}

TEST(SphericalEmbedding, NoisySphere) {
  // sigma = 0.2% of the diameter per coordinate; the noise alone is 0.16% of it on average.
  const test::Ellipsoid sphere;
  PointSet ps;
  ps.positions = sphere.sample(10000, 33);
  const std::vector<Eigen::Vector3d> z = evaluation::gaussian_vectors(ps.size(), 9);
  for (std::size_t i = 0; i < ps.size(); ++i) ps.positions[i] += 0.002 * 2.0 * z[i];
  const SphericalEmbedding s = reconstruct(ps);
  expect_closed_genus0(s.report, ps.size());
  const test::AnalyticScore sc = test::score_against(s.mesh, sphere, 100000, 7);
  EXPECT_LT(static_cast<double>(sc.faces_against), 0.01 * static_cast<double>(s.report.faces));
  EXPECT_LT(sc.mean_to_truth, 0.003);
}

TEST(SphericalEmbedding, BundledFandiskAsXyzOnly) {
  // Issue 11's protocol for real genus-0 models: 20 000 points uniform by area, no normals.
  const ReferenceSurface mesh =
      evaluation::normalised_mesh(read_reference_surface(std::filesystem::path(ONERING_DATA_DIR) / "fandisk.off"));
  evaluation::MeshCaseParams cp;
  cp.n = 20000;
  cp.seed = 1;
  const evaluation::MeshCase c = evaluation::make_mesh_case(mesh, evaluation::MeshVariant::Uniform, cp);
  const SphericalEmbedding s = reconstruct(c.points);
  expect_closed_genus0(s.report, c.points.size());
  TriangleSoup truth;
  truth.positions = mesh.positions;
  truth.faces = mesh.faces;
  const TriangleSoup out = soup_from_mesh(s.mesh);
  const evaluation::TwoWayDistance d = evaluation::two_way_distance(out, truth, 100000, 3);
  EXPECT_LT(d.to_truth.mean, 0.001);  // diagonal 1
  EXPECT_LT(d.to_truth.max, 0.02);
  EXPECT_LT(d.from_truth.mean, 0.001);
  const bool outward = evaluation::signed_volume(mesh) >= 0;
  const evaluation::TriangleDistance td(truth);
  std::size_t against = 0;
  for (const auto& f : out.faces) {
    const Eigen::Vector3d a = out.positions[f[0]], b = out.positions[f[1]], cc = out.positions[f[2]];
    std::size_t face = 0;
    (void)td.closest((a + b + cc) / 3, &face);
    against += (b - a).cross(cc - a).dot(mesh.face_normals[face]) * (outward ? 1 : -1) < 0;
  }
  EXPECT_LT(static_cast<double>(against), 0.01 * static_cast<double>(out.faces.size()));
}

TEST(SphericalEmbedding, DuplicatesOnceInInputOrder) {
  // 4000 distinct points; after every 40th, an exact copy of an earlier one.
  const std::vector<Eigen::Vector3d> base = test::sphere_points(4000, 1.0, 34);
  const std::size_t distinct = base.size();
  PointSet ps;
  for (std::size_t i = 0; i < distinct; ++i) {
    ps.positions.push_back(base[i]);
    if (i % 40 == 39) ps.positions.push_back(base[i / 2]);
  }
  const PointAnalysis a = test::oriented_analysis(ps);
  const SphericalEmbedding s = spherical_embedding(ps, a);
  std::vector<Eigen::Vector3d> firsts;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (a.is_distinct(i)) firsts.push_back(ps.positions[i]);
  ASSERT_EQ(firsts.size(), distinct);
  expect_closed_genus0(s.report, distinct);
  for (std::size_t v = 0; v < distinct; ++v) {
    const auto p = s.mesh.point(s.mesh.vertex_handle(static_cast<int>(v)));
    EXPECT_EQ(Eigen::Vector3d(p[0], p[1], p[2]), firsts[v]);
  }
  ASSERT_EQ(s.sphere.size(), ps.size());
  for (std::size_t i = 0; i < ps.size(); ++i) EXPECT_EQ(s.sphere[i], s.sphere[a.first_of[i]]);
}

TEST(SphericalEmbedding, StrayPointsBecomeVerticesToo) {
  // Three points cut out of the one-ring graph (their rings emptied, and they are left out of
  // every other ring): they are inserted into the finished mesh.
  PointSet ps;
  ps.positions = test::sphere_points(3000, 1.0, 35);
  PointAnalysis a = test::oriented_analysis(ps);
  const std::vector<std::uint32_t> cut = {10, 500, 2999};
  OneRings rings;
  rings.offsets.assign(1, 0);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (std::find(cut.begin(), cut.end(), i) == cut.end())
      for (const std::uint32_t j : a.rings.ring(i))
        if (std::find(cut.begin(), cut.end(), j) == cut.end()) rings.indices.push_back(j);
    rings.offsets.push_back(static_cast<std::uint32_t>(rings.indices.size()));
  }
  a.rings = rings;
  const SphericalEmbedding s = spherical_embedding(ps, a);
  EXPECT_EQ(s.report.stray_points, 3u);
  expect_closed_genus0(s.report, ps.size());
  for (const std::uint32_t i : cut) EXPECT_NEAR(s.sphere[i].norm(), 1.0, 1e-9);
}

TEST(SphericalEmbedding, RefusesATorusWithOneLinePointingToRepair) {
  PointSet ps;
  ps.positions = test::torus_points(6000, 1.0, 0.4, 37);
  try {
    (void)reconstruct(ps);
    FAIL() << "a torus was reconstructed";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos);
    EXPECT_NE(what.find("cannot reconstruct"), std::string::npos) << what;
    EXPECT_NE(what.find("onering repair"), std::string::npos) << what;
  }
}

TEST(SphericalEmbedding, SameMeshOnOneAndTwoThreads) {
  test::Ellipsoid e;
  e.radii = {1.0, 0.8, 0.5};
  PointSet ps;
  ps.positions = e.sample(4000, 36);
  const SphericalEmbedding one = reconstruct(ps, 1), two = reconstruct(ps, 2);
  const TriangleSoup a = soup_from_mesh(one.mesh), b = soup_from_mesh(two.mesh);
  EXPECT_EQ(a.faces, b.faces);
  EXPECT_EQ(one.sphere, two.sphere);
}

}  // namespace
}  // namespace onering
