// What the spherical embedding can take: one component, closed, genus 0 (embedding_input.hpp).

#include "onering/reconstruct/embedding_input.hpp"

#include "onering/core/error.hpp"
#include "onering/reconstruct/disk_growing.hpp"

#include <Eigen/Geometry>


#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>
#include <string>

namespace onering {

namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

struct UnionFind {
  std::vector<std::uint32_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t root(std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void join(std::uint32_t a, std::uint32_t b) {
    a = root(a), b = root(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

// Handles: independent cycles of the graph of level-set band components (see the header).
void count_handles(const NeighbourhoodGraph& g, std::span<const Eigen::Vector3d> pos, const EmbeddingInputParams& p,
                   EmbeddingInput& r) {
  const std::size_t n = g.size();
  std::vector<double> dist;
  const std::uint32_t src[] = {r.start};
  graph_distances(g, pos, src, dist);
  double length = 0;
  std::size_t edges = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (r.embedded[i])
      for (const std::uint32_t j : g.neighbours(i)) length += (pos[i] - pos[j]).norm(), ++edges;
  const double width = p.level_width * (edges ? length / static_cast<double>(edges) : 1.0);
  std::vector<std::uint32_t> level(n, kNone);
  for (std::size_t i = 0; i < n; ++i)
    if (r.embedded[i]) level[i] = static_cast<std::uint32_t>(dist[i] / width);
  UnionFind uf(n);
  for (std::size_t i = 0; i < n; ++i)
    if (r.embedded[i])
      for (const std::uint32_t j : g.neighbours(i))
        if (level[j] == level[i]) uf.join(static_cast<std::uint32_t>(i), j);
  // Nodes: the band components; their sizes; arcs between components of different bands.
  std::vector<std::uint32_t> node(n, kNone), size, node_level;
  for (std::size_t i = 0; i < n; ++i) {
    if (!r.embedded[i]) continue;
    const std::uint32_t root = uf.root(static_cast<std::uint32_t>(i));
    if (node[root] == kNone) {
      node[root] = static_cast<std::uint32_t>(size.size());
      size.push_back(0);
      node_level.push_back(level[root]);
    }
    node[i] = node[root];
    ++size[node[i]];
  }
  std::vector<std::pair<std::uint32_t, std::uint32_t>> arcs;
  for (std::size_t i = 0; i < n; ++i)
    if (r.embedded[i])
      for (const std::uint32_t j : g.neighbours(i))
        if (node[i] < node[j]) arcs.emplace_back(node[i], node[j]);
  std::sort(arcs.begin(), arcs.end());
  arcs.erase(std::unique(arcs.begin(), arcs.end()), arcs.end());
  const std::size_t nodes = size.size();
  r.level_cycles = arcs.size() + 1 - nodes;  // connected: E - V + 1
  if (r.level_cycles == 0) return;
  // A spanning tree by breadth-first search from the start's node; every other arc closes one
  // cycle. A cycle counts as a handle when it holds min_handle_points points on each side
  // between its lowest and its highest band: a handle is two branches side by side. The bands at
  // the two turning points are not counted, because an edge that skips a band closes a cycle of
  // three bands (levels L, L+1, L+2 each touching the other two) with nothing beside the middle
  // band: at 1M points on a sphere two such cycles had 4 000-5 000 points in a turning band and
  // were counted as handles when the turning bands were summed in.
  std::vector<std::uint32_t> off(nodes + 1, 0), adj(2 * arcs.size());
  for (const auto& [u, v] : arcs) ++off[u + 1], ++off[v + 1];
  for (std::size_t k = 0; k < nodes; ++k) off[k + 1] += off[k];
  std::vector<std::uint32_t> fill(off.begin(), off.end() - 1);
  for (const auto& [u, v] : arcs) adj[fill[u]++] = v, adj[fill[v]++] = u;
  std::vector<std::uint32_t> parent(nodes, kNone), depth(nodes, 0), queue{node[r.start]};
  parent[node[r.start]] = node[r.start];
  for (std::size_t q = 0; q < queue.size(); ++q)
    for (std::uint32_t k = off[queue[q]]; k < off[queue[q] + 1]; ++k)
      if (parent[adj[k]] == kNone) {
        parent[adj[k]] = queue[q];
        depth[adj[k]] = depth[queue[q]] + 1;
        queue.push_back(adj[k]);
      }
  std::vector<std::uint32_t> path_u, path_v;
  for (const auto& [u0, v0] : arcs) {
    if (parent[u0] == v0 || parent[v0] == u0) continue;  // a tree arc
    // The cycle: the two tree branches from the arc's ends up to their common ancestor.
    path_u.clear();
    path_v.clear();
    std::uint32_t u = u0, v = v0;
    while (u != v) {
      if (depth[u] >= depth[v]) {
        path_u.push_back(u);
        u = parent[u];
      } else {
        path_v.push_back(v);
        v = parent[v];
      }
    }
    // Walk the cycle (ancestor, path_u up to u0, then v0 down path_v) and cut it at its lowest
    // and its highest band; the points strictly between them on each side are its branches.
    path_u.push_back(u);
    std::reverse(path_u.begin(), path_u.end());
    path_u.insert(path_u.end(), path_v.begin(), path_v.end());
    const std::vector<std::uint32_t>& cyc = path_u;
    const std::size_t m = cyc.size();
    std::size_t lo = 0, hi = 0;
    for (std::size_t k = 1; k < m; ++k) {
      if (node_level[cyc[k]] < node_level[cyc[lo]]) lo = k;
      if (node_level[cyc[k]] > node_level[cyc[hi]]) hi = k;
    }
    std::size_t side_a = 0, side_b = 0;
    for (std::size_t k = (lo + 1) % m; k != hi; k = (k + 1) % m) side_a += size[cyc[k]];
    for (std::size_t k = (hi + 1) % m; k != lo; k = (k + 1) % m) side_b += size[cyc[k]];
    if (std::min(side_a, side_b) >= p.min_handle_points) ++r.handles;
  }
}

}  // namespace

double ring_gap(std::span<const Eigen::Vector3d> pos, const PointAnalysis& a, std::size_t i) {
  const auto ring = a.rings.ring(i);
  if (ring.size() < 2) return 2 * std::numbers::pi;
  double gap = 0;
  for (std::size_t k = 0; k < ring.size(); ++k) {
    const Eigen::Vector3d u = pos[ring[k]] - pos[i], v = pos[ring[(k + 1) % ring.size()]] - pos[i];
    gap = std::max(gap, std::atan2(u.cross(v).norm(), u.dot(v)));
  }
  return gap;
}

EmbeddingInput check_embedding_input(const NeighbourhoodGraph& g, std::span<const Eigen::Vector3d> pos,
                                     const PointAnalysis& a, const EmbeddingInputParams& p) {
  const std::size_t n = g.size();
  ONERING_ASSERT(pos.size() == n && a.size() == n);
  EmbeddingInput r;
  r.embedded.assign(n, 0);
  // Components.
  const Components comp = connected_components(g, a);
  r.components = comp.count;
  std::vector<std::size_t> members(comp.count, 0);
  for (std::size_t i = 0; i < n; ++i)
    if (a.is_distinct(i)) ++members[comp.label[i]];
  std::size_t main = 0;
  for (std::size_t c = 0; c < comp.count; ++c) {
    if (members[c] > members[main]) main = c;
    r.sizeable_components += members[c] >= p.min_component;
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!a.is_distinct(i)) continue;
    if (comp.count > 0 && comp.label[i] == main) {
      if (r.main_points == 0) r.start = static_cast<std::uint32_t>(i);
      r.embedded[i] = 1;
      ++r.main_points;
    } else {
      ++r.stray_points;
    }
  }
  if (r.main_points < 4) {
    r.problem = InputProblem::TooFewPoints;
    r.reason = "fewer than 4 connected points: nothing to embed";
    return r;
  }
  if (r.sizeable_components > 1) {
    r.problem = InputProblem::SeveralComponents;
    r.reason = "the points form " + std::to_string(r.sizeable_components) +
               " separate surfaces (one closed surface is needed); run 'onering repair' to join or wrap them";
    return r;
  }
  // Boundaries: one-ring gaps, connected into runs through the graph.
  const double min_gap = p.boundary_gap_deg * std::numbers::pi / 180;
  std::vector<std::uint8_t> boundary(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    if (r.embedded[i] && a.rings.ring(i).size() >= 3 && ring_gap(pos, a, i) > min_gap) {
      boundary[i] = 1;
      ++r.boundary_points;
    }
  // A rim is found in pieces (not every rim point's ring shows its gap as clearly): boundary
  // points two graph steps apart belong to one run.
  UnionFind runs(n);
  for (std::size_t i = 0; i < n; ++i)
    if (boundary[i])
      for (const std::uint32_t j : g.neighbours(i)) {
        if (boundary[j]) runs.join(static_cast<std::uint32_t>(i), j);
        for (const std::uint32_t k : g.neighbours(j))
          if (boundary[k]) runs.join(static_cast<std::uint32_t>(i), k);
      }
  std::vector<std::size_t> run_size(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    if (boundary[i]) r.longest_boundary_run = std::max(r.longest_boundary_run, ++run_size[runs.root(static_cast<std::uint32_t>(i))]);
  if (r.longest_boundary_run >= p.min_boundary_run) {
    r.problem = InputProblem::Open;
    r.reason = "the surface is open: a boundary of " + std::to_string(r.longest_boundary_run) +
               " points (a closed surface is needed); run 'onering repair' to close it";
    return r;
  }
  count_handles(g, pos, p, r);
  if (r.handles > 0) {
    r.problem = InputProblem::Handles;
    r.reason = "the surface has " + std::to_string(r.handles) + (r.handles == 1 ? " handle" : " handles") +
               " (genus > 0; the spherical embedding needs genus 0); run 'onering repair' for a watertight mesh of it";
    return r;
  }
  return r;
}

}  // namespace onering
