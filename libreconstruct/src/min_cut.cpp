// Boykov-Kolmogorov maximum flow (min_cut.hpp). Node v's parent arc is the arc from v to its
// parent in both trees: in the source tree flow runs along its mate (parent -> v), in the sink
// tree along it (v -> parent). A residual at or below kEps counts as saturated, so that rounding
// cannot keep a path of zero width open.

#include "min_cut.hpp"

#include "onering/core/error.hpp"

#include <algorithm>
#include <limits>
#include <numeric>

namespace onering::detail {

namespace {
constexpr double kEps = 1e-12;
}

MinCut::MinCut(std::size_t nodes) : n_(nodes), source_(nodes, 0.0), sink_(nodes, 0.0) {}

void MinCut::add_edge(std::uint32_t u, std::uint32_t v, double c) {
  ONERING_ASSERT(u < n_ && v < n_);
  if (!(c > 0) || u == v) return;
  from_.push_back(u);
  list_.push_back({v, c});
  from_.push_back(v);
  list_.push_back({u, c});
}

void MinCut::add_source(std::uint32_t u, double c) {
  ONERING_ASSERT(u < n_);
  if (c > 0) source_[u] += c;
}

void MinCut::add_sink(std::uint32_t u, double c) {
  ONERING_ASSERT(u < n_);
  if (c > 0) sink_[u] += c;
}

void MinCut::build() {
  const std::size_t m = list_.size();
  offsets_.assign(n_ + 1, 0);
  for (const std::uint32_t u : from_) ++offsets_[u + 1];
  std::partial_sum(offsets_.begin(), offsets_.end(), offsets_.begin());
  std::vector<std::size_t> fill(offsets_.begin(), offsets_.end() - 1), slot(m);
  arcs_.resize(m);
  for (std::size_t k = 0; k < m; ++k) {
    slot[k] = fill[from_[k]]++;
    arcs_[slot[k]] = list_[k];
  }
  mate_.resize(m);
  for (std::size_t k = 0; k < m; k += 2) {
    mate_[slot[k]] = slot[k + 1];
    mate_[slot[k + 1]] = slot[k];
  }
  std::vector<std::uint32_t>().swap(from_);
  std::vector<Arc>().swap(list_);
}

void MinCut::activate(std::uint32_t v) {
  if (!active_[v]) {
    active_[v] = 1;
    queue_.push_back(v);
  }
}

// Whether v's parents lead to a terminal (not to an orphan); the nodes on the way are stamped,
// so that later walks in the same adoption stop at them.
bool MinCut::rooted(std::uint32_t v) {
  walk_.clear();
  while (true) {
    if (stamp_[v] == time_ || parent_[v] == kTerminal) break;
    if (parent_[v] == kNone) return false;
    walk_.push_back(v);
    v = arcs_[parent_[v]].to;
  }
  for (const std::uint32_t w : walk_) stamp_[w] = time_;
  stamp_[v] = time_;
  return true;
}

// Pushes the bottleneck along the path through `meet` (an arc from the source tree into the sink
// tree) and returns it; arcs it saturates orphan the nodes below them.
double MinCut::augment(std::size_t meet) {
  const std::uint32_t x = arcs_[mate_[meet]].to, y = arcs_[meet].to;
  double f = arcs_[meet].residual;
  std::uint32_t z = x;
  for (; parent_[z] != kTerminal; z = arcs_[parent_[z]].to) f = std::min(f, arcs_[mate_[parent_[z]]].residual);
  f = std::min(f, terminal_[z]);
  for (z = y; parent_[z] != kTerminal; z = arcs_[parent_[z]].to) f = std::min(f, arcs_[parent_[z]].residual);
  f = std::min(f, -terminal_[z]);
  arcs_[meet].residual -= f;
  arcs_[mate_[meet]].residual += f;
  for (z = x;;) {
    const std::size_t e = parent_[z];
    if (e == kTerminal) {
      terminal_[z] -= f;
      if (terminal_[z] <= kEps) {
        terminal_[z] = 0;
        parent_[z] = kNone;
        orphans_.push_back(z);
      }
      break;
    }
    const std::uint32_t up = arcs_[e].to;
    arcs_[mate_[e]].residual -= f;
    arcs_[e].residual += f;
    if (arcs_[mate_[e]].residual <= kEps) {
      parent_[z] = kNone;
      orphans_.push_back(z);
    }
    z = up;
  }
  for (z = y;;) {
    const std::size_t e = parent_[z];
    if (e == kTerminal) {
      terminal_[z] += f;
      if (terminal_[z] >= -kEps) {
        terminal_[z] = 0;
        parent_[z] = kNone;
        orphans_.push_back(z);
      }
      break;
    }
    const std::uint32_t up = arcs_[e].to;
    arcs_[e].residual -= f;
    arcs_[mate_[e]].residual += f;
    if (arcs_[e].residual <= kEps) {
      parent_[z] = kNone;
      orphans_.push_back(z);
    }
    z = up;
  }
  return f;
}

// Orphans find a new parent in their own tree, or leave it (their children become orphans,
// and the neighbours that could grow into them again become active).
void MinCut::adopt() {
  while (!orphans_.empty()) {
    const std::uint32_t z = orphans_.front();
    orphans_.pop_front();
    const std::uint8_t t = tree_[z];
    std::size_t found = kNone;
    for (std::size_t e = offsets_[z]; e < offsets_[z + 1] && found == kNone; ++e) {
      const std::uint32_t w = arcs_[e].to;
      const double into_z = t == kSourceTree ? arcs_[mate_[e]].residual : arcs_[e].residual;
      if (tree_[w] == t && into_z > kEps && rooted(w)) found = e;
    }
    if (found != kNone) {
      parent_[z] = found;
      stamp_[z] = time_;
      continue;
    }
    // An orphan has no terminal to fall back on: a node with a terminal price is a root from the
    // start, and becomes an orphan only when augment() has used that price up.
    ONERING_ASSERT(terminal_[z] == 0);
    for (std::size_t e = offsets_[z]; e < offsets_[z + 1]; ++e) {
      const std::uint32_t w = arcs_[e].to;
      if (tree_[w] != t) continue;
      const double into_z = t == kSourceTree ? arcs_[mate_[e]].residual : arcs_[e].residual;
      if (into_z > kEps) activate(w);
      if (parent_[w] != kTerminal && parent_[w] != kNone && arcs_[parent_[w]].to == z) {
        parent_[w] = kNone;
        orphans_.push_back(w);
      }
    }
    tree_[z] = kFree;
  }
}

double MinCut::solve() {
  build();
  tree_.assign(n_, kFree);
  active_.assign(n_, 0);
  parent_.assign(n_, kNone);
  stamp_.assign(n_, 0);
  time_ = 0;
  queue_.clear();
  orphans_.clear();
  // A node priced to both sides pays the smaller price on either: that much flows straight
  // through it, and only the difference is left to its terminal.
  double flow = 0;
  terminal_.resize(n_);
  for (std::uint32_t v = 0; v < n_; ++v) {
    flow += std::min(source_[v], sink_[v]);
    terminal_[v] = source_[v] - sink_[v];
  }
  for (std::uint32_t v = 0; v < n_; ++v) {
    if (terminal_[v] > 0)
      tree_[v] = kSourceTree;
    else if (terminal_[v] < 0)
      tree_[v] = kSinkTree;
    else
      continue;
    parent_[v] = kTerminal;
    activate(v);
  }
  while (!queue_.empty()) {
    const std::uint32_t u = queue_.front();
    if (tree_[u] == kFree) {
      queue_.pop_front();
      active_[u] = 0;
      continue;
    }
    // Growth: the first arc from u's tree into the other one, adding free nodes on the way.
    std::size_t meet = kNone;
    const bool source = tree_[u] == kSourceTree;
    for (std::size_t e = offsets_[u]; e < offsets_[u + 1]; ++e) {
      const std::uint32_t v = arcs_[e].to;
      if (!((source ? arcs_[e].residual : arcs_[mate_[e]].residual) > kEps)) continue;
      if (tree_[v] == kFree) {
        tree_[v] = tree_[u];
        parent_[v] = mate_[e];
        activate(v);
      } else if (tree_[v] != tree_[u]) {
        meet = source ? e : mate_[e];
        break;
      }
    }
    if (meet == kNone) {
      queue_.pop_front();
      active_[u] = 0;
      continue;
    }
    ++time_;
    flow += augment(meet);
    adopt();
  }
  return flow;
}

}  // namespace onering::detail
