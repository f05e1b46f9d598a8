#include "onering/core/error.hpp"
#include "onering/core/knn_index.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <random>

namespace onering {
namespace {

// Brute force: squared distances to every other point, sorted.
std::vector<double> brute_force_dist2(const std::vector<Eigen::Vector3d>& p, std::size_t i) {
  std::vector<double> d;
  for (std::size_t j = 0; j < p.size(); ++j)
    if (j != i) d.push_back((p[j] - p[i]).squaredNorm());
  std::sort(d.begin(), d.end());
  return d;
}

TEST(KnnIndex, NeighboursOfEqualBruteForceOnRandomCloudWithDuplicates) {
  std::mt19937_64 rng(11);
  auto p = test::random_cloud(1500, 5);
  std::uniform_int_distribution<std::size_t> pick(0, 1499);
  for (int c = 0; c < 300; ++c) p.push_back(p[pick(rng)]);  // exact duplicates, some several times
  const KnnIndex index(p);
  const std::size_t k = 25;
  std::vector<std::uint32_t> idx(k);
  std::vector<double> d2(k);
  for (std::size_t i = 0; i < p.size(); i += 7) {
    ASSERT_EQ(index.neighbours_of(static_cast<std::uint32_t>(i), k, idx.data(), d2.data()), k);
    const auto ref = brute_force_dist2(p, i);
    for (std::size_t j = 0; j < k; ++j) {
      EXPECT_NE(idx[j], i) << "point " << i << " is its own neighbour";
      EXPECT_DOUBLE_EQ(d2[j], ref[j]) << "point " << i << " rank " << j;
      EXPECT_DOUBLE_EQ(d2[j], (p[idx[j]] - p[i]).squaredNorm());
    }
  }
}

TEST(KnnIndex, ComputeKnnIsIdenticalForOneAndTwoThreads) {
  const auto p = test::random_cloud(5000, 9);
  const KnnIndex index(p);
  RunControl one;
  one.threads = 1;
  RunControl two;
  two.threads = 2;
  const KnnTable a = compute_knn(index, 25, one);
  const KnnTable b = compute_knn(index, 25, two);
  EXPECT_EQ(a.indices, b.indices);
  EXPECT_EQ(a.dist2, b.dist2);
}

TEST(KnnIndex, SmallCloudReturnsAllOtherPointsAndRejectsTooLargeK) {
  const std::vector<Eigen::Vector3d> p = {{0, 0, 0}, {1, 0, 0}, {0, 2, 0}, {0, 0, 3}};
  const KnnIndex index(p);
  std::uint32_t idx[10];
  double d2[10];
  EXPECT_EQ(index.neighbours_of(0, 10, idx, d2), 3u);
  EXPECT_EQ(idx[0], 1u);
  EXPECT_EQ(idx[1], 2u);
  EXPECT_EQ(idx[2], 3u);
  EXPECT_THROW(compute_knn(index, 4, {}), ParameterError);
}

}  // namespace
}  // namespace onering
