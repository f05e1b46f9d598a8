// The minimum cut of the orientation's visibility step, against every labelling of small random
// graphs (the price it returns is the least of them, its labelling has that price, and its sink
// side lies inside every cheapest labelling's) and against a reference flow on larger ones.

#include "min_cut.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

namespace onering {
namespace {

struct Graph {
  std::size_t n = 0;
  struct Edge {
    std::uint32_t u, v;
    double c;
  };
  std::vector<Edge> edges;
  std::vector<double> source, sink;  // price of the sink side, of the source side

  [[nodiscard]] double price(std::uint32_t sink_mask) const {
    double p = 0;
    for (std::uint32_t v = 0; v < n; ++v) p += (sink_mask >> v & 1) ? source[v] : sink[v];
    for (const Edge& e : edges)
      if ((sink_mask >> e.u & 1) != (sink_mask >> e.v & 1)) p += e.c;
    return p;
  }
};

Graph random_graph(std::mt19937_64& rng, std::size_t n) {
  std::uniform_real_distribution<double> u(0, 1);
  Graph g;
  g.n = n;
  g.source.assign(n, 0);
  g.sink.assign(n, 0);
  for (std::uint32_t a = 0; a < n; ++a)
    for (std::uint32_t b = a + 1; b < n; ++b)
      if (u(rng) < 0.4) g.edges.push_back({a, b, u(rng) < 0.2 ? 0.0 : u(rng)});
  for (std::uint32_t v = 0; v < n; ++v) {
    const double r = u(rng);
    if (r < 0.3)
      g.source[v] = u(rng);
    else if (r < 0.6)
      g.sink[v] = u(rng);
    else if (r < 0.7)
      g.source[v] = g.sink[v] = u(rng);  // both: the cheaper side wins
  }
  return g;
}

TEST(MinCut, FindsTheCheapestLabellingOfRandomGraphs) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 600; ++trial) {
    const Graph g = random_graph(rng, 2 + static_cast<std::size_t>(trial % 11));
    detail::MinCut cut(g.n);
    for (const auto& e : g.edges) cut.add_edge(e.u, e.v, e.c);
    for (std::uint32_t v = 0; v < g.n; ++v) {
      cut.add_source(v, g.source[v]);
      cut.add_sink(v, g.sink[v]);
    }
    const double flow = cut.solve();
    std::uint32_t ours = 0;
    for (std::uint32_t v = 0; v < g.n; ++v) ours |= static_cast<std::uint32_t>(cut.sink_side(v)) << v;
    double best = std::numeric_limits<double>::infinity();
    for (std::uint32_t m = 0; m < (1u << g.n); ++m) best = std::min(best, g.price(m));
    ASSERT_NEAR(flow, best, 1e-9) << "trial " << trial;
    ASSERT_NEAR(g.price(ours), best, 1e-9) << "trial " << trial;
    for (std::uint32_t m = 0; m < (1u << g.n); ++m) {
      if (g.price(m) <= best + 1e-9) {
        ASSERT_EQ(ours & ~m, 0u) << "trial " << trial << ": the sink side is not the smallest";
      }
    }
  }
}

// Edmonds-Karp on a dense matrix, the reference for graphs too large to enumerate.
double reference_max_flow(const Graph& g) {
  const std::size_t n = g.n + 2, s = g.n, t = g.n + 1;
  std::vector<double> c(n * n, 0.0);
  for (const auto& e : g.edges) {
    c[e.u * n + e.v] += e.c;
    c[e.v * n + e.u] += e.c;
  }
  for (std::size_t v = 0; v < g.n; ++v) {
    c[s * n + v] += g.source[v];
    c[v * n + t] += g.sink[v];
  }
  double flow = 0;
  std::vector<std::size_t> prev(n);
  while (true) {
    std::fill(prev.begin(), prev.end(), n);
    prev[s] = s;
    std::vector<std::size_t> q{s};
    for (std::size_t k = 0; k < q.size() && prev[t] == n; ++k)
      for (std::size_t w = 0; w < n; ++w)
        if (prev[w] == n && c[q[k] * n + w] > 1e-12) {
          prev[w] = q[k];
          q.push_back(w);
        }
    if (prev[t] == n) return flow;
    double f = std::numeric_limits<double>::infinity();
    for (std::size_t w = t; w != s; w = prev[w]) f = std::min(f, c[prev[w] * n + w]);
    for (std::size_t w = t; w != s; w = prev[w]) {
      c[prev[w] * n + w] -= f;
      c[w * n + prev[w]] += f;
    }
    flow += f;
  }
}

TEST(MinCut, MatchesAReferenceFlowOnNeighbourhoodGraphs) {
  // Points in a square joined to their neighbours within a radius, as a surface's one-rings
  // are, with readings pulling either way: the flow and the price of the labelling both equal
  // the reference's flow.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 40; ++trial) {
    Graph g;
    g.n = 150;
    std::vector<std::array<double, 2>> p(g.n);
    for (auto& x : p) x = {u(rng), u(rng)};
    for (std::uint32_t a = 0; a < g.n; ++a)
      for (std::uint32_t b = a + 1; b < g.n; ++b)
        if (std::hypot(p[a][0] - p[b][0], p[a][1] - p[b][1]) < 0.15) g.edges.push_back({a, b, u(rng)});
    g.source.assign(g.n, 0);
    g.sink.assign(g.n, 0);
    for (std::uint32_t v = 0; v < g.n; ++v) {
      const double r = u(rng);
      (r < 0.35 ? g.source[v] : r < 0.7 ? g.sink[v] : g.source[v]) = r < 0.7 ? 0.5 * u(rng) : 0.0;
    }
    detail::MinCut cut(g.n);
    for (const auto& e : g.edges) cut.add_edge(e.u, e.v, e.c);
    for (std::uint32_t v = 0; v < g.n; ++v) {
      cut.add_source(v, g.source[v]);
      cut.add_sink(v, g.sink[v]);
    }
    const double flow = cut.solve(), want = reference_max_flow(g);
    ASSERT_NEAR(flow, want, 1e-9) << "trial " << trial;
    double price = 0;
    for (std::uint32_t v = 0; v < g.n; ++v) price += cut.sink_side(v) ? g.source[v] : g.sink[v];
    for (const auto& e : g.edges) price += cut.sink_side(e.u) != cut.sink_side(e.v) ? e.c : 0.0;
    ASSERT_NEAR(price, want, 1e-9) << "trial " << trial;
  }
}

TEST(MinCut, ARegionFlipsOnlyWhenItsReadingsOutweighItsBorder) {
  // A chain 0 - 1 - 2 - 3 - 4: node 0 is held on the source side, nodes 3 and 4 are pulled to
  // the sink side at 0.3 each; the edges cost 1 except 2 - 3.
  for (const double weak : {0.5, 0.7}) {
    detail::MinCut cut(5);
    cut.add_edge(0, 1, 1);
    cut.add_edge(1, 2, 1);
    cut.add_edge(2, 3, weak);
    cut.add_edge(3, 4, 1);
    cut.add_source(0, 10);
    cut.add_sink(3, 0.3);
    cut.add_sink(4, 0.3);
    const double flow = cut.solve();
    const bool flips = weak < 0.6;
    EXPECT_NEAR(flow, flips ? weak : 0.6, 1e-12);
    for (std::uint32_t v = 0; v < 3; ++v) EXPECT_FALSE(cut.sink_side(v)) << v;
    EXPECT_EQ(cut.sink_side(3), flips);
    EXPECT_EQ(cut.sink_side(4), flips);
  }
}

TEST(MinCut, NodesNothingPullsStayOnTheSourceSide) {
  detail::MinCut cut(4);
  cut.add_edge(0, 1, 1);
  cut.add_edge(2, 3, 1);
  cut.add_sink(3, 0.5);
  cut.solve();
  EXPECT_FALSE(cut.sink_side(0));
  EXPECT_FALSE(cut.sink_side(1));
  EXPECT_TRUE(cut.sink_side(2));
  EXPECT_TRUE(cut.sink_side(3));
}

}  // namespace
}  // namespace onering
