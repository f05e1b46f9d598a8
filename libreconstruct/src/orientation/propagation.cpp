// Steps 2-3 of the orientation. Propagation: from the most confident point, the point with the
// largest support from oriented neighbours is oriented next, by the weighted vote of all its
// oriented neighbours (not of one tree edge, as in an MST), so one weak edge cannot flip a
// region. Refinement: points whose neighbours' weighted vote is against them flip, until none does.

#include "state.hpp"

#include "onering/core/error.hpp"

#include <algorithm>
#include <cmath>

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
  // The frontier: an indexed max-heap of the unoriented points next to oriented ones, by
  // support, ties to the lower index. Each point is in it at most once and moves up as its
  // support grows (a queue of stale entries, one per edge, took twice as long).
  std::vector<std::uint32_t> heap;
  constexpr std::uint32_t kOut = 0xffffffffu;
  std::vector<std::uint32_t> slot(n, kOut);  // where a point is in the heap
  auto before = [&](std::uint32_t x, std::uint32_t y) {
    return support[x] > support[y] || (support[x] == support[y] && x < y);
  };
  auto place = [&](std::size_t k, std::uint32_t v) {
    heap[k] = v;
    slot[v] = static_cast<std::uint32_t>(k);
  };
  auto sift_up = [&](std::size_t k) {
    const std::uint32_t v = heap[k];
    for (; k > 0 && before(v, heap[(k - 1) / 2]); k = (k - 1) / 2) place(k, heap[(k - 1) / 2]);
    place(k, v);
  };
  auto pop = [&] {
    const std::uint32_t top = heap.front(), v = heap.back();
    heap.pop_back();
    slot[top] = kOut;
    if (heap.empty()) return top;
    std::size_t k = 0;
    for (;;) {
      std::size_t c = 2 * k + 1;
      if (c >= heap.size()) break;
      if (c + 1 < heap.size() && before(heap[c + 1], heap[c])) ++c;
      if (!before(heap[c], v)) break;
      place(k, heap[c]);
      k = c;
    }
    place(k, v);
    return top;
  };
  std::size_t done = 0;
  // Orients v (the seed keeps its +1) and raises its unoriented neighbours' support.
  auto visit = [&](std::uint32_t v) {
    if (s.sign[v] == 0) {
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
      if (slot[w] == kOut) {
        heap.push_back(w);
        slot[w] = static_cast<std::uint32_t>(heap.size() - 1);
      }
      sift_up(slot[w]);
    }
  };
  for (const std::uint32_t seed : s.seeds) {
    if (s.sign[seed] != 0) continue;
    s.sign[seed] = 1;
    visit(seed);
    while (!heap.empty()) visit(pop());
  }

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
