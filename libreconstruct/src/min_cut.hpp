#pragma once
// A minimum s-t cut, for the orientation's visibility step (orientation.cpp): each point is a
// node; the sink side is what flips. Boykov and Kolmogorov's augmenting paths on two search trees
// (IEEE PAMI 26(9), 2004), which on graphs like a surface's neighbourhoods reuse their search from
// one path to the next instead of starting over. Internal to libreconstruct.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <vector>

namespace onering::detail {

class MinCut {
 public:
  /// A graph of `nodes` nodes plus a source and a sink.
  explicit MinCut(std::size_t nodes);
  /// An undirected edge of capacity c (the price of cutting it); c <= 0 adds nothing.
  void add_edge(std::uint32_t u, std::uint32_t v, double c);
  /// The price of putting u on the sink side (an edge from the source). Adds up.
  void add_source(std::uint32_t u, double c);
  /// The price of putting u on the source side (an edge to the sink). Adds up.
  void add_sink(std::uint32_t u, double c);
  /// Solves; returns the cut's price (the maximum flow). Deterministic: the result depends only
  /// on the graph and the order of the add_edge calls.
  double solve();
  /// After solve(): whether u is on the sink side of the minimum cut whose sink side is smallest
  /// (the nodes that still reach the sink; a node nothing pulls to either side stays on the source side).
  [[nodiscard]] bool sink_side(std::uint32_t u) const { return tree_[u] == kSinkTree; }

 private:
  static constexpr std::uint8_t kFree = 0, kSourceTree = 1, kSinkTree = 2;
  static constexpr std::size_t kNone = static_cast<std::size_t>(-1), kTerminal = static_cast<std::size_t>(-2);
  struct Arc {
    std::uint32_t to;
    double residual;
  };
  void build();
  [[nodiscard]] bool rooted(std::uint32_t v);
  double augment(std::size_t meet);
  void adopt();
  void activate(std::uint32_t v);

  std::size_t n_;
  std::vector<double> source_, sink_;  // the prices as added
  std::vector<double> terminal_;       // > 0: residual from the source; < 0: minus the residual to the sink
  std::vector<std::uint32_t> from_;    // the arcs as a list until build() makes the CSR
  std::vector<Arc> list_;
  std::vector<std::size_t> offsets_, mate_;
  std::vector<Arc> arcs_;
  std::vector<std::uint8_t> tree_, active_;
  std::vector<std::size_t> parent_;   // arc from the node to its parent, kTerminal at a root, kNone for an orphan
  std::vector<std::uint64_t> stamp_;  // == time_: known to be rooted since the last augmentation
  std::uint64_t time_ = 0;
  std::deque<std::uint32_t> queue_, orphans_;
  std::vector<std::uint32_t> walk_;
};

}  // namespace onering::detail
