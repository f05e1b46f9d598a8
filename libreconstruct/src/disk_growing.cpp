// Two disks grown from the ends of a graph diameter, and the band where they meet
// (disk_growing.hpp, docs/reconstruction.md "Spherical embedding").

#include "onering/reconstruct/disk_growing.hpp"

#include "onering/core/error.hpp"

#include <algorithm>
#include <limits>
#include <queue>
#include <utility>

namespace onering {

void graph_distances(const NeighbourhoodGraph& g, std::span<const Eigen::Vector3d> pos,
                     std::span<const std::uint32_t> sources, std::vector<double>& dist) {
  ONERING_ASSERT(pos.size() == g.size());
  dist.assign(g.size(), std::numeric_limits<double>::infinity());
  // (distance, point); equal distances pop by lower index, so the result is unique.
  using Entry = std::pair<double, std::uint32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
  for (const std::uint32_t s : sources) {
    ONERING_ASSERT(s < g.size());
    dist[s] = 0;
    heap.push({0.0, s});
  }
  while (!heap.empty()) {
    const auto [d, v] = heap.top();
    heap.pop();
    if (d > dist[v]) continue;  // stale entry
    for (const std::uint32_t w : g.neighbours(v)) {
      const double dw = d + (pos[w] - pos[v]).norm();
      if (dw < dist[w]) {
        dist[w] = dw;
        heap.push({dw, w});
      }
    }
  }
}

namespace {

// The reached point farthest from the sources (lowest index among equals).
std::uint32_t farthest(const std::vector<double>& dist) {
  std::uint32_t best = 0;
  double best_d = -1;
  for (std::size_t i = 0; i < dist.size(); ++i)
    if (dist[i] != std::numeric_limits<double>::infinity() && dist[i] > best_d) {
      best_d = dist[i];
      best = static_cast<std::uint32_t>(i);
    }
  return best;
}

}  // namespace

Hemispheres grow_disks(const NeighbourhoodGraph& g, std::span<const Eigen::Vector3d> pos, std::uint32_t start) {
  ONERING_ASSERT(start < g.size() && pos.size() == g.size());
  Hemispheres h;
  // Double sweep: the farthest point from the start is one end of a (near-)diameter, and the
  // farthest point from that end is the other. Exact on trees, within a factor 2 in general,
  // and close in practice on surfaces; widely separated is all the construction needs.
  std::vector<double> from_start, from_north, from_south;
  const std::uint32_t s0[] = {start};
  graph_distances(g, pos, s0, from_start);
  h.north_seed = farthest(from_start);
  const std::uint32_t s1[] = {h.north_seed};
  graph_distances(g, pos, s1, from_north);
  h.south_seed = farthest(from_north);
  h.diameter = from_north[h.south_seed];
  const std::uint32_t s2[] = {h.south_seed};
  graph_distances(g, pos, s2, from_south);

  // Growing both disks at the same geodesic speed: a point belongs to the disk that reaches it
  // first, the north disk on ties. Both disks are connected: every point on a shortest path
  // from a seed to one of its disk's points is nearer to that seed too.
  const std::size_t n = g.size();
  h.disk.assign(n, Disk::None);
  h.band.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    if (from_north[i] == std::numeric_limits<double>::infinity()) continue;
    h.disk[i] = from_north[i] <= from_south[i] ? Disk::North : Disk::South;
    ++(h.disk[i] == Disk::North ? h.north : h.south);
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (h.disk[i] == Disk::None) continue;
    for (const std::uint32_t j : g.neighbours(i))
      if (h.disk[j] != h.disk[i]) {
        h.band[i] = 1;
        ++h.band_size;
        break;
      }
  }
  return h;
}

}  // namespace onering
