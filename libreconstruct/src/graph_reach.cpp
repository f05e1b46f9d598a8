// Bounded reachability over the neighbourhood graph (graph_reach.hpp).

#include "graph_reach.hpp"

#include <algorithm>
#include <limits>

namespace onering::detail {

namespace {
constexpr double kUnreached = std::numeric_limits<double>::infinity();
// A min-heap on the first member; ties by point, so that the order does not depend on the heap's
// history (it never changes the answer, only the work).
bool later(const std::pair<double, std::uint32_t>& x, const std::pair<double, std::uint32_t>& y) { return x > y; }
}  // namespace

GraphReach::GraphReach(const NeighbourhoodGraph& graph, std::span<const Eigen::Vector3d> pos,
                       std::span<const double> lengths)
    : graph_(graph), pos_(pos), lengths_(lengths), dist_(graph.size(), kUnreached), stamp_(graph.size(), 0) {}

void GraphReach::mark_two_ring(std::uint32_t from) {
  if (++current_ == 0) {  // wrapped: clear the old stamps once
    std::fill(stamp_.begin(), stamp_.end(), 0);
    current_ = 1;
  }
  stamp_[from] = current_;
  for (const std::uint32_t u : graph_.neighbours(from)) {
    stamp_[u] = current_;
    for (const std::uint32_t w : graph_.neighbours(u)) stamp_[w] = current_;
  }
}

bool GraphReach::within(std::uint32_t from, std::uint32_t to, double limit) {
  const Eigen::Vector3d& goal = pos_[to];
  if (from == to) return true;
  if ((goal - pos_[from]).norm() > limit) return false;
  bool found = false;
  heap_.clear();
  dist_[from] = 0;
  touched_.push_back(from);
  heap_.push_back({(goal - pos_[from]).norm(), from});
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), later);
    const auto [f, v] = heap_.back();
    heap_.pop_back();
    const double dv = dist_[v];
    if (f > dv + (goal - pos_[v]).norm()) continue;  // a stale entry: v was reached shorter since
    for (std::size_t e = graph_.offsets[v]; e < graph_.offsets[v + 1]; ++e) {
      const std::uint32_t w = graph_.targets[e];
      const double dw = dv + lengths_[e];
      if (dw >= dist_[w]) continue;
      const double fw = dw + (goal - pos_[w]).norm();
      if (fw > limit) continue;
      if (w == to) {  // its path is within the limit: the search need not go on
        found = true;
        break;
      }
      if (dist_[w] == kUnreached) touched_.push_back(w);
      dist_[w] = dw;
      heap_.push_back({fw, w});
      std::push_heap(heap_.begin(), heap_.end(), later);
    }
    if (found) break;
  }
  for (const std::uint32_t v : touched_) dist_[v] = kUnreached;
  touched_.clear();
  return found;
}

}  // namespace onering::detail
