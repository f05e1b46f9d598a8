// Steps 2-3 of the orientation. Propagation: from the most confident point, the point with the
// largest support from oriented neighbours is oriented next, by the weighted vote of all its
// oriented neighbours (not of one tree edge, as in an MST), so one weak edge cannot flip a
// region. Refinement: points whose neighbours' weighted vote is against them flip, until none does.

#include "state.hpp"

#include "onering/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <queue>
#include <utility>

namespace onering::detail {

void propagate_signs(OrientState& s) {
  const PointAnalysis& a = s.a;
  const NeighbourhoodGraph& g = s.g;
  const std::size_t n = s.n;
  // Component by component, most confident seed first.
  s.sign.assign(n, 0);  // 0: not yet oriented
  std::vector<double> support(n, 0.0);
  s.seeds.clear();
  for (std::size_t i = 0; i < n; ++i)
    if (a.is_distinct(i)) s.seeds.push_back(static_cast<std::uint32_t>(i));
  std::stable_sort(s.seeds.begin(), s.seeds.end(),
                   [&](std::uint32_t x, std::uint32_t y) { return a.confidence[x] > a.confidence[y]; });
  using Entry = std::pair<double, std::uint32_t>;  // (support, point); ties: lower index first
  auto later = [](const Entry& x, const Entry& y) {
    return x.first < y.first || (x.first == y.first && x.second > y.second);
  };
  std::priority_queue<Entry, std::vector<Entry>, decltype(later)> heap(later);
  std::size_t done = 0;
  auto orient_from = [&](std::uint32_t seed) {
    s.sign[seed] = 1;
    heap.push({0.0, seed});
    while (!heap.empty()) {
      const auto [sup, v] = heap.top();
      heap.pop();
      if (sup != support[v] && v != seed) continue;  // stale entry
      if (v != seed) {
        if (s.sign[v] != 0) continue;
        double sum = 0;
        for (std::size_t e = g.offsets[v]; e < g.offsets[v + 1]; ++e)
          if (s.sign[g.targets[e]] != 0) sum += s.vote[e] * s.sign[g.targets[e]];
        s.sign[v] = sum < 0 ? -1 : 1;
      }
      ++done;
      if (s.control.progress && done % 65536 == 0 &&
          !s.control.progress(0.5 * static_cast<double>(done) / static_cast<double>(n)))
        throw Cancelled();
      for (std::size_t e = g.offsets[v]; e < g.offsets[v + 1]; ++e) {
        const std::uint32_t w = g.targets[e];
        if (s.sign[w] != 0) continue;
        support[w] += std::abs(s.vote[e]);
        heap.push({support[w], w});
      }
    }
  };
  for (const std::uint32_t seed : s.seeds)
    if (s.sign[seed] == 0) orient_from(seed);

  // Local refinement.
  for (int sweep = 0; sweep < s.p.refine_sweeps; ++sweep) {
    std::size_t flips = 0;
    for (const std::uint32_t v : s.seeds) {
      double sum = 0;
      for (std::size_t e = g.offsets[v]; e < g.offsets[v + 1]; ++e) sum += s.vote[e] * s.sign[g.targets[e]];
      if (sum * s.sign[v] < 0) {
        s.sign[v] = static_cast<std::int8_t>(-s.sign[v]);
        ++flips;
      }
    }
    if (flips == 0) break;
  }
}

}  // namespace onering::detail
