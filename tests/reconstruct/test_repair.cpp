// Volumetric repair (CGAL alpha wrapping) of the one-ring soup: a torus, a genus-2 solid and two
// spheres, 20k points each, give closed 2-manifolds of the true Euler characteristic, without
// self-intersection, within the distances of the truth.

#include "onering/analysis/analyze.hpp"
#include "onering/core/error.hpp"
#include "onering/evaluation/mesh_cases.hpp"
#include "onering/evaluation/solids.hpp"
#include "onering/evaluation/surface_distance.hpp"
#include "onering/reconstruct/neighbourhood_graph.hpp"
#include "onering/reconstruct/orientation.hpp"
#include "onering/reconstruct/triangle_soup.hpp"
#include "onering/repair/repair.hpp"

#include <gtest/gtest.h>

#include <ostream>

namespace onering {
namespace {

struct Case {
  const char* name;
  long euler;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class Repair : public ::testing::TestWithParam<Case> {};

TEST_P(Repair, ClosedManifoldOfTheTrueGenusCloseToTheTruth) {
  const Case c = GetParam();
  const ReferenceSurface truth = evaluation::normalised_mesh(make_reference_surface(evaluation::named_solid(c.name)));
  evaluation::MeshCaseParams cp;
  cp.n = 20000;
  cp.seed = 21;
  const PointSet points = evaluation::make_mesh_case(truth, evaluation::MeshVariant::Uniform, cp).points;
  PointAnalysis a = analyze(points);
  apply_orientation(a, orient_normals(points, a));
  const OneRingSoup s = one_ring_soup(points, a);
  RepairReport r;
  const Mesh wrap = repair_soup(s.soup, mean_edge_length(neighbourhood_graph(a), points.positions), {}, &r);
  EXPECT_EQ(r.euler, c.euler);
  EXPECT_FALSE(r.leaked);
  EXPECT_TRUE(r.outward);
  for (const auto e : wrap.edges()) ASSERT_FALSE(wrap.is_boundary(e));  // closed
  for (const auto v : wrap.vertices()) ASSERT_TRUE(wrap.is_manifold(v));
  EXPECT_FALSE(has_self_intersections(wrap));
  // The report's counts are the mesh's own (issue 14: a report never claims more than the mesh).
  EXPECT_EQ(r.vertices, wrap.n_vertices());
  EXPECT_EQ(r.faces, wrap.n_faces());
  EXPECT_EQ(r.euler, static_cast<long>(wrap.n_vertices()) - static_cast<long>(wrap.n_edges()) +
                         static_cast<long>(wrap.n_faces()));
  EXPECT_TRUE(r.watertight());
  TriangleSoup t;
  t.positions = truth.positions;
  t.faces = truth.faces;
  const evaluation::TwoWayDistance d = evaluation::two_way_distance(soup_from_mesh(wrap), t, 50000, 3);
  const double diag = truth.bounding_box_diagonal();
  EXPECT_LT(d.to_truth.mean, 0.001 * diag);    // measured 0.016-0.046%
  EXPECT_LT(d.from_truth.max, 0.02 * diag);    // measured 0.03-1.25%
}

INSTANTIATE_TEST_SUITE_P(Solids, Repair,
                         ::testing::Values(Case{"torus", 0}, Case{"genus2", -2}, Case{"two-spheres", 4}),
                         [](const auto& tp) {
                           std::string n = tp.param.name;
                           for (char& ch : n)
                             if (ch == '-') ch = '_';
                           return n;
                         });

TEST(RepairInput, RefusesAnEmptySoupOrSpacing) {
  TriangleSoup s;
  EXPECT_THROW(repair_soup(s, 1.0), InputError);
  s = evaluation::sphere_mesh({0, 0, 0}, 1, 1);
  EXPECT_THROW(repair_soup(s, 0.0), InputError);
}

}  // namespace
}  // namespace onering
