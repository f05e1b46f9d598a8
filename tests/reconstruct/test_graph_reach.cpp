// The bounded reachability of the visibility step (graph_reach.hpp), against Dijkstra's shortest
// paths on random geometric graphs, and its two-ring against the graph's edges.

#include "graph_reach.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>

#include <algorithm>
#include <cstdint>
#include <functional>
#include <limits>
#include <queue>
#include <random>
#include <vector>

namespace onering {
namespace {

// Points in a unit square (z = 0 or a bump), each joined to its 5 nearest, symmetrised.
struct Case {
  std::vector<Eigen::Vector3d> pos;
  NeighbourhoodGraph graph;
  std::vector<double> lengths;
};

Case random_case(std::size_t n, std::uint64_t seed) {
  Case c;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  for (std::size_t i = 0; i < n; ++i) c.pos.emplace_back(u(rng), u(rng), 0.1 * u(rng));
  std::vector<std::vector<std::uint32_t>> adj(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    std::vector<std::uint32_t> order(n);
    for (std::uint32_t j = 0; j < n; ++j) order[j] = j;
    std::partial_sort(order.begin(), order.begin() + 6, order.end(), [&](std::uint32_t x, std::uint32_t y) {
      return (c.pos[x] - c.pos[i]).squaredNorm() < (c.pos[y] - c.pos[i]).squaredNorm();
    });
    for (int k = 1; k < 6; ++k) {
      adj[i].push_back(order[static_cast<std::size_t>(k)]);
      adj[order[static_cast<std::size_t>(k)]].push_back(i);
    }
  }
  for (std::uint32_t i = 0; i < n; ++i) {
    std::sort(adj[i].begin(), adj[i].end());
    adj[i].erase(std::unique(adj[i].begin(), adj[i].end()), adj[i].end());
    for (const std::uint32_t j : adj[i]) {
      c.graph.targets.push_back(j);
      c.graph.mutual.push_back(1);
      c.lengths.push_back((c.pos[j] - c.pos[i]).norm());
    }
    c.graph.offsets.push_back(static_cast<std::uint32_t>(c.graph.targets.size()));
  }
  return c;
}

std::vector<double> dijkstra(const Case& c, std::uint32_t from) {
  std::vector<double> d(c.pos.size(), std::numeric_limits<double>::infinity());
  using E = std::pair<double, std::uint32_t>;
  std::priority_queue<E, std::vector<E>, std::greater<>> q;
  d[from] = 0;
  q.push({0, from});
  while (!q.empty()) {
    const auto [dv, v] = q.top();
    q.pop();
    if (dv > d[v]) continue;
    for (std::size_t e = c.graph.offsets[v]; e < c.graph.offsets[v + 1]; ++e) {
      const std::uint32_t w = c.graph.targets[e];
      if (dv + c.lengths[e] < d[w]) {
        d[w] = dv + c.lengths[e];
        q.push({d[w], w});
      }
    }
  }
  return d;
}

TEST(GraphReach, AnswersAsTheShortestPathDoes) {
  std::size_t checked = 0, reached = 0, missed = 0;
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    const Case c = random_case(600, seed);
    detail::GraphReach walk(c.graph, c.pos, c.lengths);
    std::mt19937_64 rng(seed + 100);
    std::uniform_int_distribution<std::uint32_t> pick(0, static_cast<std::uint32_t>(c.pos.size() - 1));
    for (int q = 0; q < 40; ++q) {
      const std::uint32_t from = pick(rng);
      const std::vector<double> d = dijkstra(c, from);
      for (int t = 0; t < 25; ++t) {
        const std::uint32_t to = pick(rng);
        // Limits just under and over the shortest path, and a few ratios of the straight distance.
        const double straight = (c.pos[to] - c.pos[from]).norm();
        for (const double limit : {d[to] * (1 - 1e-9), d[to] * (1 + 1e-9), 1.2 * straight, 2.0 * straight, 3.0 * straight}) {
          const bool expected = d[to] <= limit;
          ASSERT_EQ(walk.within(from, to, limit), expected) << "seed " << seed << ", " << from << " -> " << to
                                                             << ", path " << d[to] << ", limit " << limit;
          ++checked;
          reached += expected;
          missed += !expected;
        }
      }
    }
  }
  // Both answers occur often, or the comparison tests little.
  EXPECT_GT(reached, checked / 4);
  EXPECT_GT(missed, checked / 4);
}

TEST(GraphReach, TheTwoRingIsWhatTwoEdgesReach) {
  const Case c = random_case(400, 7);
  detail::GraphReach walk(c.graph, c.pos, c.lengths);
  for (const std::uint32_t from : {0u, 17u, 211u, 399u}) {
    walk.mark_two_ring(from);
    for (std::uint32_t to = 0; to < c.pos.size(); ++to) {
      bool two = to == from;
      for (const std::uint32_t u : c.graph.neighbours(from)) {
        two = two || u == to;
        for (const std::uint32_t w : c.graph.neighbours(u)) two = two || w == to;
      }
      ASSERT_EQ(walk.near(to), two) << from << " -> " << to;
    }
  }
}

}  // namespace
}  // namespace onering
