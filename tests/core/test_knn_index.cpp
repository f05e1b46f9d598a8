#include "onering/core/error.hpp"
#include "onering/core/knn_index.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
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

TEST(KnnIndex, AnyWithinAndNearestWithinAgreeWithBruteForceAtRandomPositionsAndRadii) {
  const auto p = test::random_cloud(2000, 9);
  const KnnIndex index(p);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.5, 1.5), r(0.0, 0.3);
  std::size_t hits = 0, misses = 0;
  for (int c = 0; c < 2000; ++c) {
    const Eigen::Vector3d q(u(rng), u(rng), u(rng));
    const double r2 = std::pow(r(rng), 2);
    double nearest = std::numeric_limits<double>::infinity();
    for (const auto& x : p) nearest = std::min(nearest, (x - q).squaredNorm());
    ASSERT_EQ(index.any_within(q, r2), nearest < r2) << "query " << c;
    std::uint32_t j = 12345;
    ASSERT_EQ(index.nearest_within(q, r2, j), nearest < r2) << "query " << c;
    if (nearest < r2) ASSERT_DOUBLE_EQ((p[j] - q).squaredNorm(), nearest) << "query " << c << ": not the nearest";
    else ASSERT_EQ(j, 12345u) << "query " << c << ": the index is untouched when nothing is found";
    (nearest < r2 ? hits : misses) += 1;
  }
  EXPECT_GT(hits, 100u);  // both answers are exercised
  EXPECT_GT(misses, 100u);
  EXPECT_TRUE(index.any_within(p[5], 1e-30));  // a point of the cloud is nearer than any radius
  EXPECT_FALSE(index.any_within(p[5], 0.0));
  EXPECT_FALSE(KnnIndex(std::vector<Eigen::Vector3d>{}).any_within(p[5], 1.0));
  std::uint32_t j = 0;
  EXPECT_TRUE(index.nearest_within(p[5], 1e-30, j));
  EXPECT_EQ(j, 5u);
  EXPECT_FALSE(index.nearest_within(p[5], 0.0, j));
  EXPECT_FALSE(KnnIndex(std::vector<Eigen::Vector3d>{}).nearest_within(p[5], 1.0, j));
}

// Queries of 200 neighbours and more go through a heap instead of nanoflann's sorted insertion
// (knn_index.cpp): the same brute-force check there, on a lattice full of equal distances (where
// a result set that let a no-nearer point displace the farthest would return wrong distances)
// and on a random cloud with duplicates.
TEST(KnnIndex, LargeQueriesEqualBruteForceOnALatticeAndWithDuplicates) {
  std::vector<Eigen::Vector3d> lattice;
  for (int x = 0; x < 16; ++x)
    for (int y = 0; y < 16; ++y)
      for (int z = 0; z < 8; ++z) lattice.emplace_back(x, y, z);
  auto cloud = test::random_cloud(3000, 7);
  for (std::size_t c = 0; c < 200; ++c) cloud.push_back(cloud[c * 13]);
  for (const auto* p : {&lattice, &cloud}) {
    const KnnIndex index(*p);
    for (const std::size_t k : {199u, 200u, 333u, 900u}) {
      std::vector<std::uint32_t> idx(k);
      std::vector<double> d2(k);
      for (std::size_t i = 0; i < p->size(); i += 97) {
        ASSERT_EQ(index.neighbours_of(static_cast<std::uint32_t>(i), k, idx.data(), d2.data()), k);
        const auto ref = brute_force_dist2(*p, i);
        std::vector<std::uint32_t> seen(idx);
        std::sort(seen.begin(), seen.end());
        EXPECT_EQ(std::adjacent_find(seen.begin(), seen.end()), seen.end()) << "point " << i << ": a neighbour twice";
        for (std::size_t j = 0; j < k; ++j) {
          EXPECT_NE(idx[j], i) << "point " << i << " is its own neighbour";
          ASSERT_EQ(d2[j], ref[j]) << "point " << i << " rank " << j << " of k = " << k;
          EXPECT_EQ(d2[j], ((*p)[idx[j]] - (*p)[i]).squaredNorm());
        }
      }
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
