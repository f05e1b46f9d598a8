// Bounded reachability over the neighbourhood graph (graph_reach.hpp).

#include "graph_reach.hpp"

#include <algorithm>
#include <limits>

namespace onering::detail {

namespace {
constexpr double kUnreached = std::numeric_limits<double>::infinity();
// A min-heap on the first member; ties by point, so that the order does not depend on the heap's
// history (it never changes the answer, only the work). A function object, not a function: the
// heap's calls through a function pointer were not inlined, and cost a third of the searches.
struct Later {
  bool operator()(const std::pair<double, std::uint32_t>& x, const std::pair<double, std::uint32_t>& y) const {
    return x > y;
  }
};
constexpr Later later{};

// The search's order: the path so far plus this many times the straight distance left (weighted
// A*). It heads for the goal and reaches it after a fraction of the points plain A* takes (on the
// elephant's contour slices 65 000 against 325 000 for 3 697 searches, with the greedy walk
// first), and the answer stays exact (within(), below). Not a parameter: it changes no result.
constexpr double kGoalWeight = 3.0;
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

bool GraphReach::greedy_within(std::uint32_t from, std::uint32_t to, double limit) const {
  const Eigen::Vector3d& goal = pos_[to];
  std::uint32_t v = from;
  double length = 0, left = (goal - pos_[v]).norm();
  while (length + left <= limit) {
    std::uint32_t next = v;
    double next_left = left, step = 0;
    for (std::size_t e = graph_.offsets[v]; e < graph_.offsets[v + 1]; ++e) {
      const std::uint32_t w = graph_.targets[e];
      if (w == to) return length + lengths_[e] <= limit;
      const double l = (goal - pos_[w]).norm();
      if (l < next_left) {
        next = w;
        next_left = l;
        step = lengths_[e];
      }
    }
    if (next == v) return false;  // no neighbour is nearer the goal: only a search goes round
    v = next;
    length += step;
    left = next_left;
  }
  return false;
}

// Exact whatever the order of the search: the straight distance h is a lower bound of any path's
// rest, so on a path of length L <= limit every point u has g(u) + h(u) <= L, and the pruning
// (g + h > limit) never cuts it. A point reached shorter later is pushed again (a label-correcting
// search), so each point of that path ends at most at its length along it, or the goal is met
// first.
bool GraphReach::within(std::uint32_t from, std::uint32_t to, double limit) {
  const Eigen::Vector3d& goal = pos_[to];
  if (from == to) return true;
  if ((goal - pos_[from]).norm() > limit) return false;
  // Most lines that meet a thin part's far wall are joined to it by a walk straight round the
  // rim (64% on the elephant's contour slices): a path within the limit answers at once.
  if (greedy_within(from, to, limit)) return true;
  bool found = false;
  heap_.clear();
  dist_[from] = 0;
  touched_.push_back(from);
  heap_.push_back({kGoalWeight * (goal - pos_[from]).norm(), from});
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), later);
    const auto [f, v] = heap_.back();
    heap_.pop_back();
    const double dv = dist_[v];
    if (f > dv + kGoalWeight * (goal - pos_[v]).norm()) continue;  // stale: v was reached shorter since
    for (std::size_t e = graph_.offsets[v]; e < graph_.offsets[v + 1]; ++e) {
      const std::uint32_t w = graph_.targets[e];
      const double dw = dv + lengths_[e];
      if (dw >= dist_[w]) continue;
      const double hw = (goal - pos_[w]).norm();
      if (dw + hw > limit) continue;
      const double fw = dw + kGoalWeight * hw;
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
