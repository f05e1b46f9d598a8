// The winding tree (winding_tree.hpp): the groups' centroids split at the middle of their box's
// longest side, down to leaves of a few triangles; each node keeps the dipole of its triangles and
// their first moment, a leaf's summed from its triangles, an inner node's from its children's.

#include "onering/core/winding_tree.hpp"

#include "onering/core/error.hpp"
#include "onering/core/winding_number.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace onering {

namespace {
constexpr std::uint32_t leaf_size = 16;  // triangles, unless one group holds more
constexpr int max_depth = 60;            // the query's stack holds two entries per level
}  // namespace

WindingTree::WindingTree(std::span<const Eigen::Vector3d> vertices, std::span<const Triangle> triangles,
                         std::span<const std::uint32_t> groups, double accuracy)
    : vertices_(vertices), accuracy2_(accuracy * accuracy) {
  ONERING_ASSERT(accuracy > 1);
  ONERING_ASSERT(groups.empty() || (groups.front() == 0 && groups.back() == triangles.size()));
  const std::size_t count = groups.empty() ? triangles.size() : groups.size() - 1;
  auto first = [&](std::size_t g) -> std::uint32_t {
    return groups.empty() ? static_cast<std::uint32_t>(g) : groups[g];
  };
  auto last = [&](std::size_t g) -> std::uint32_t {
    return groups.empty() ? static_cast<std::uint32_t>(g + 1) : groups[g + 1];
  };
  // The nodes own ranges of the groups' records, split in place (each record carries its group's
  // triangles, so that the splits move small contiguous records).
  std::vector<Group> records(count);
  for (std::size_t g = 0; g < count; ++g) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (std::uint32_t t = first(g); t < last(g); ++t) {
      const Triangle& x = triangles[t];
      ONERING_ASSERT(x[0] < vertices.size() && x[1] < vertices.size() && x[2] < vertices.size());
      c += (vertices[x[0]] + vertices[x[1]] + vertices[x[2]]) / 3.0;
    }
    const std::uint32_t size = last(g) - first(g);
    records[g] = {size > 0 ? Eigen::Vector3d(c / size) : c, first(g), size};
  }
  // Empty groups add nothing.
  records.erase(std::remove_if(records.begin(), records.end(), [](const Group& r) { return r.size == 0; }),
                records.end());
  if (records.empty()) return;
  nodes_.reserve(2 * records.size() + 2);
  build(triangles, records, 0, static_cast<std::uint32_t>(records.size()), 0);
  // The triangles in the records' final order; each node's range of records becomes its range
  // of triangles.
  std::vector<std::uint32_t> start(records.size() + 1, 0);
  triangles_.reserve(triangles.size());
  for (std::size_t k = 0; k < records.size(); ++k) {
    start[k] = static_cast<std::uint32_t>(triangles_.size());
    for (std::uint32_t t = records[k].first; t < records[k].first + records[k].size; ++t)
      triangles_.push_back(triangles[t]);
  }
  start[records.size()] = static_cast<std::uint32_t>(triangles_.size());
  for (Node& node : nodes_) {
    node.begin = start[node.begin];
    node.end = start[node.end];
  }
}

std::uint32_t WindingTree::build(std::span<const Triangle> triangles, std::vector<Group>& records, std::uint32_t begin,
                                 std::uint32_t end, int depth) {
  const auto id = static_cast<std::uint32_t>(nodes_.size());
  nodes_.emplace_back();
  Node node;
  node.begin = begin;
  node.end = end;
  node.centre.setZero();
  node.area.setZero();
  node.moment.setZero();
  std::uint32_t size = 0;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = Eigen::Vector3d::Constant(-INFINITY);
  for (std::uint32_t k = begin; k < end; ++k) {
    size += records[k].size;
    lo = lo.cwiseMin(records[k].centre);
    hi = hi.cwiseMax(records[k].centre);
  }
  if (size > leaf_size && end - begin > 1 && depth < max_depth) {
    int axis = 0;
    (hi - lo).maxCoeff(&axis);
    // The middle of the box: one pass, where a median would take several; a split that leaves
    // one side empty (coincident centroids) falls back to halving the range.
    const double cut = 0.5 * (lo[axis] + hi[axis]);
    auto mid = static_cast<std::uint32_t>(std::partition(records.begin() + begin, records.begin() + end,
                                                         [&](const Group& r) { return r.centre[axis] < cut; }) -
                                          records.begin());
    if (mid == begin || mid == end) mid = begin + (end - begin) / 2;
    node.left = build(triangles, records, begin, mid, depth + 1);
    node.right = build(triangles, records, mid, end, depth + 1);
    // The centre is the children's centres weighted by their triangles; the moment moves to it
    // (the sum of (e_child + c_child - c) A^T); the radius is bounded by the children's balls.
    const Node& l = nodes_[node.left];
    const Node& r = nodes_[node.right];
    node.centre = (l.triangles * l.centre + r.triangles * r.centre) / static_cast<double>(l.triangles + r.triangles);
    node.area = l.area + r.area;
    node.moment = l.moment + (l.centre - node.centre) * l.area.transpose() + r.moment +
                  (r.centre - node.centre) * r.area.transpose();
    const double rl = (l.centre - node.centre).norm() + std::sqrt(l.radius2);
    const double rr = (r.centre - node.centre).norm() + std::sqrt(r.radius2);
    node.radius2 = std::max(rl, rr) * std::max(rl, rr);
  } else {
    for (std::uint32_t k = begin; k < end; ++k) node.centre += records[k].size * records[k].centre;
    node.centre /= static_cast<double>(size);
    for (std::uint32_t k = begin; k < end; ++k)
      for (std::uint32_t t = records[k].first; t < records[k].first + records[k].size; ++t) {
        const Triangle& x = triangles[t];
        const Eigen::Vector3d& a = vertices_[x[0]];
        const Eigen::Vector3d area = 0.5 * (vertices_[x[1]] - a).cross(vertices_[x[2]] - a);
        const Eigen::Vector3d centroid = (a + vertices_[x[1]] + vertices_[x[2]]) / 3.0;
        node.area += area;
        node.moment += (centroid - node.centre) * area.transpose();
        for (const std::uint32_t v : x)
          node.radius2 = std::max(node.radius2, (vertices_[v] - node.centre).squaredNorm());
      }
  }
  node.triangles = size;
  nodes_[id] = node;
  return id;
}

double WindingTree::at(const Eigen::Vector3d& q) const {
  if (nodes_.empty()) return 0;
  double w = 0;
  std::array<std::uint32_t, 2 * max_depth + 2> stack{};
  std::size_t top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    const Eigen::Vector3d d = node.centre - q;
    const double d2 = d.squaredNorm();
    if (d2 > accuracy2_ * node.radius2) {
      // A small flat patch of area vector A at d winds A . g(d), g(d) = d / (4 pi |d|^3). To
      // second order about the centre, each triangle's A_t . g(d + e_t) adds A_t^T J e_t, J the
      // Jacobian of g, (I / |d|^3 - 3 d d^T / |d|^5) / 4 pi, which sums to trace(J M) with
      // M = sum e_t A_t^T.
      const double r = std::sqrt(d2), r3 = d2 * r;
      const double second = node.moment.trace() / r3 - 3 * d.dot(node.moment * d) / (r3 * d2);
      w += (node.area.dot(d) / r3 + second) / (4 * std::numbers::pi);
    } else if (node.left == 0) {
      for (std::uint32_t t = node.begin; t < node.end; ++t) {
        const Triangle& x = triangles_[t];
        w += triangle_winding(q, vertices_[x[0]], vertices_[x[1]], vertices_[x[2]]);
      }
    } else {
      stack[top++] = node.left;
      stack[top++] = node.right;
    }
  }
  return w;
}

}  // namespace onering
