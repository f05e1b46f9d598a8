#include "onering/core/point_set.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <random>

namespace onering {
namespace {

TEST(MergeExactDuplicates, GroupsBitwiseEqualPositionsAndKeepsFirstOccurrenceOrder) {
  std::vector<Eigen::Vector3d> p = {{1, 2, 3}, {0, 0, 0}, {1, 2, 3}, {-0.0, 0, 0}, {5, 5, 5}, {1, 2, 3.0000001}};
  const DuplicateMerge m = merge_exact_duplicates(p);
  ASSERT_EQ(m.unique.size(), 4u);
  EXPECT_EQ(m.duplicates(), 2u);
  EXPECT_EQ(m.first_input, (std::vector<std::uint32_t>{0, 1, 4, 5}));
  EXPECT_EQ(m.representative, (std::vector<std::uint32_t>{0, 1, 0, 1, 2, 3}));
  for (std::size_t i = 0; i < p.size(); ++i) EXPECT_EQ(m.unique[m.representative[i]], p[i] + Eigen::Vector3d::Zero());
}

TEST(MergeExactDuplicates, MatchesQuadraticReferenceOnRandomCloudWithCopies) {
  std::mt19937_64 rng(7);
  auto p = test::random_cloud(500, 3);
  std::uniform_int_distribution<std::size_t> pick(0, 499);
  for (int c = 0; c < 200; ++c) p.push_back(p[pick(rng)]);
  std::shuffle(p.begin(), p.end(), rng);
  const DuplicateMerge m = merge_exact_duplicates(p);
  // Reference: the first index with an equal position.
  std::size_t distinct = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    std::size_t first = i;
    for (std::size_t j = 0; j < i; ++j)
      if (p[j] == p[i]) {
        first = j;
        break;
      }
    if (first == i) ++distinct;
    EXPECT_EQ(m.first_input[m.representative[i]], first) << "point " << i;
  }
  EXPECT_EQ(m.unique.size(), distinct);
}

}  // namespace
}  // namespace onering
