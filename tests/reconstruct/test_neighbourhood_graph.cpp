// The symmetrised one-ring graph, against one-rings written by hand.

#include "onering/reconstruct/neighbourhood_graph.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

namespace onering {
namespace {

using test::with_rings;

TEST(NeighbourhoodGraph, SymmetrisesAndMarksMutualEdges) {
  // 0's ring holds 1 and 2; 1's ring holds 0; 2's ring is empty; 3 is isolated.
  const PointAnalysis a = with_rings({{1, 2}, {0}, {}, {}});
  const NeighbourhoodGraph g = neighbourhood_graph(a);
  ASSERT_EQ(g.size(), 4u);
  EXPECT_EQ(std::vector<std::uint32_t>(g.neighbours(0).begin(), g.neighbours(0).end()),
            (std::vector<std::uint32_t>{1, 2}));
  EXPECT_EQ(g.degree(1), 1u);
  EXPECT_EQ(g.degree(2), 1u);  // one-sided: 2 never named 0, the edge is kept
  EXPECT_EQ(g.degree(3), 0u);
  EXPECT_EQ(g.edge_count(), 2u);
  EXPECT_EQ(g.mutual[g.offsets[0]], 1u);      // 0-1 in both rings
  EXPECT_EQ(g.mutual[g.offsets[0] + 1], 0u);  // 0-2 in one
  const Components c = connected_components(g, a);
  EXPECT_EQ(c.count, 2u);
  EXPECT_EQ(c.label[0], c.label[2]);
  EXPECT_NE(c.label[0], c.label[3]);
}

TEST(NeighbourhoodGraph, CopiesHaveNoEdgesAndShareTheirFirstsComponent) {
  PointAnalysis a = with_rings({{1}, {0}, {1}});
  a.first_of = {0, 1, 0};  // point 2 is a copy of point 0 (its ring is 0's, as analyze() gives it)
  a.duplicates_merged = 1;
  const NeighbourhoodGraph g = neighbourhood_graph(a);
  EXPECT_EQ(g.degree(2), 0u);
  EXPECT_EQ(g.degree(1), 1u);
  const Components c = connected_components(g, a);
  EXPECT_EQ(c.count, 1u);
  EXPECT_EQ(c.label[2], c.label[0]);
}

}  // namespace
}  // namespace onering
