#pragma once
// Whether one point of the neighbourhood graph is reachable from another within a path length,
// for the orientation's visibility step (orientation.cpp): the far wall of a thin part is a short
// walk round its rim, another part across a gap is not. Internal to libreconstruct.

#include "onering/reconstruct/neighbourhood_graph.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

namespace onering::detail {

/// One per thread: its buffers are sized to the graph once and reused by every query, which
/// leaves them as it found them.
class GraphReach {
 public:
  /// `lengths` holds each edge's length in the graph's CSR layout (graph.targets' order).
  GraphReach(const NeighbourhoodGraph& graph, std::span<const Eigen::Vector3d> pos, std::span<const double> lengths);

  /// Marks the points within two edges of `from`; near() then answers for them without a search.
  void mark_two_ring(std::uint32_t from);
  /// Whether `to` lies within two edges of the point last passed to mark_two_ring.
  [[nodiscard]] bool near(std::uint32_t to) const { return stamp_[to] == current_; }

  /// Whether a path over the graph's edges (each as long as the straight segment between its
  /// points) joins `from` and `to` with a length of at most `limit`. A greedy walk towards `to`
  /// first; then a search bounded by the straight distance to `to`, so that only the ellipsoid
  /// with foci `from` and `to` and major axis `limit` is searched.
  [[nodiscard]] bool within(std::uint32_t from, std::uint32_t to, double limit);

 private:
  /// A walk that always steps to the neighbour nearest `to` while that is nearer than where it
  /// stands: a path it finds within `limit` answers within() without a search.
  [[nodiscard]] bool greedy_within(std::uint32_t from, std::uint32_t to, double limit) const;

  const NeighbourhoodGraph& graph_;
  std::span<const Eigen::Vector3d> pos_;
  std::span<const double> lengths_;
  std::vector<double> dist_;  // +inf outside the current search
  std::vector<std::uint32_t> touched_;
  std::vector<std::pair<double, std::uint32_t>> heap_;  // (path length + bound, point)
  std::vector<std::uint32_t> stamp_;
  std::uint32_t current_ = 0;
};

}  // namespace onering::detail
