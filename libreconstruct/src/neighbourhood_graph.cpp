#include "onering/reconstruct/neighbourhood_graph.hpp"

#include <algorithm>

namespace onering {

NeighbourhoodGraph neighbourhood_graph(const PointAnalysis& a) {
  const std::size_t n = a.size();
  // Every ring entry i -> j as a directed pair, then both directions, sorted and merged.
  struct Arc {
    std::uint32_t from, to;
    std::uint8_t forward;  // 1: from's ring holds to; 0: the reverse of such an entry
  };
  std::vector<Arc> arcs;
  arcs.reserve(2 * a.rings.indices.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (!a.is_distinct(i)) continue;
    for (const std::uint32_t j : a.rings.ring(i)) {
      const std::uint32_t jj = a.first_of.empty() ? j : a.first_of[j];
      if (jj == i) continue;
      arcs.push_back({static_cast<std::uint32_t>(i), jj, 1});
      arcs.push_back({jj, static_cast<std::uint32_t>(i), 0});
    }
  }
  std::sort(arcs.begin(), arcs.end(), [](const Arc& x, const Arc& y) {
    return x.from != y.from ? x.from < y.from : x.to != y.to ? x.to < y.to : x.forward < y.forward;
  });
  NeighbourhoodGraph g;
  g.offsets.assign(n + 1, 0);
  g.targets.reserve(arcs.size());
  g.mutual.reserve(arcs.size());
  for (std::size_t k = 0; k < arcs.size();) {
    std::size_t e = k;
    bool fwd = false, back = false;
    while (e < arcs.size() && arcs[e].from == arcs[k].from && arcs[e].to == arcs[k].to) {
      (arcs[e].forward ? fwd : back) = true;
      ++e;
    }
    g.targets.push_back(arcs[k].to);
    g.mutual.push_back(fwd && back ? 1 : 0);
    ++g.offsets[arcs[k].from + 1];
    k = e;
  }
  for (std::size_t i = 0; i < n; ++i) g.offsets[i + 1] += g.offsets[i];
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
