#include "onering/reconstruct/neighbourhood_graph.hpp"

#include <algorithm>

namespace onering {

NeighbourhoodGraph neighbourhood_graph(const PointAnalysis& a) {
  const std::size_t n = a.size();
  // Every ring entry i -> j as a directed arc, then both directions, bucketed by their first end
  // (a counting sort: one global sort of all arcs took most of the orientation's graph time),
  // each bucket sorted and merged.
  struct Arc {
    std::uint32_t to;
    std::uint8_t forward;  // 1: the bucket's point's ring holds `to`; 0: the reverse of such an entry
  };
  auto for_each_entry = [&](auto visit) {
    for (std::size_t i = 0; i < n; ++i) {
      if (!a.is_distinct(i)) continue;
      for (const std::uint32_t j : a.rings.ring(i)) {
        const std::uint32_t jj = a.first_of.empty() ? j : a.first_of[j];
        if (jj != i) visit(static_cast<std::uint32_t>(i), jj);
      }
    }
  };
  std::vector<std::size_t> start(n + 1, 0);
  for_each_entry([&](std::uint32_t i, std::uint32_t j) { ++start[i + 1], ++start[j + 1]; });
  for (std::size_t i = 0; i < n; ++i) start[i + 1] += start[i];
  std::vector<Arc> arcs(start[n]);
  std::vector<std::size_t> fill(start.begin(), start.end() - 1);
  for_each_entry([&](std::uint32_t i, std::uint32_t j) {
    arcs[fill[i]++] = {j, 1};
    arcs[fill[j]++] = {i, 0};
  });
  NeighbourhoodGraph g;
  g.offsets.assign(n + 1, 0);
  g.targets.reserve(arcs.size());
  g.mutual.reserve(arcs.size());
  for (std::size_t i = 0; i < n; ++i) {
    const auto begin = arcs.begin() + static_cast<std::ptrdiff_t>(start[i]);
    const auto end = arcs.begin() + static_cast<std::ptrdiff_t>(start[i + 1]);
    std::sort(begin, end,
              [](const Arc& x, const Arc& y) { return x.to != y.to ? x.to < y.to : x.forward < y.forward; });
    for (auto k = begin; k != end;) {
      auto e = k;
      bool fwd = false, back = false;
      while (e != end && e->to == k->to) {
        (e->forward ? fwd : back) = true;
        ++e;
      }
      g.targets.push_back(k->to);
      g.mutual.push_back(fwd && back ? 1 : 0);
      k = e;
    }
    g.offsets[i + 1] = static_cast<std::uint32_t>(g.targets.size());
  }
  return g;
}

double mean_edge_length(const NeighbourhoodGraph& g, std::span<const Eigen::Vector3d> x) {
  double sum = 0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < g.size(); ++i)
    for (const std::uint32_t j : g.neighbours(i))
      if (j > i) {
        sum += (x[j] - x[i]).norm();
        ++count;
      }
  return count ? sum / static_cast<double>(count) : 0.0;
}

Components connected_components(const NeighbourhoodGraph& g, const PointAnalysis& a) {
  const std::size_t n = g.size();
  constexpr std::uint32_t kNone = 0xffffffffu;
  Components c;
  c.label.assign(n, kNone);
  std::vector<std::uint32_t> stack;
  for (std::size_t s = 0; s < n; ++s) {
    if (c.label[s] != kNone || !a.is_distinct(s)) continue;
    const auto id = static_cast<std::uint32_t>(c.count++);
    c.label[s] = id;
    stack.assign(1, static_cast<std::uint32_t>(s));
    while (!stack.empty()) {
      const std::uint32_t v = stack.back();
      stack.pop_back();
      for (const std::uint32_t w : g.neighbours(v))
        if (c.label[w] == kNone) {
          c.label[w] = id;
          stack.push_back(w);
        }
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    if (!a.is_distinct(i)) c.label[i] = c.label[a.first_of[i]];
  return c;
}

}  // namespace onering
