#include "onering/core/point_set.hpp"

#include "onering/core/error.hpp"

#include <algorithm>
#include <numeric>

namespace onering {

namespace {
// -0.0 and +0.0 are the same position; adding 0.0 maps -0.0 to +0.0 and leaves every other value.
Eigen::Vector3d canonical(const Eigen::Vector3d& p) { return p + Eigen::Vector3d::Zero(); }

bool less_xyz(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  if (a.x() != b.x()) return a.x() < b.x();
  if (a.y() != b.y()) return a.y() < b.y();
  return a.z() < b.z();
}
}  // namespace

DuplicateMerge merge_exact_duplicates(std::span<const Eigen::Vector3d> positions) {
  const std::size_t n = positions.size();
  ONERING_ASSERT(n < (std::size_t{1} << 32));
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  // Stable sort: within a group of equal positions the first input index comes first.
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return less_xyz(canonical(positions[a]), canonical(positions[b]));
  });

  // first occurrence (input index) of each group, for every input point
  std::vector<std::uint32_t> group_first(n);
  for (std::size_t s = 0; s < n; ++s) {
    const std::uint32_t i = order[s];
    const bool starts_group = s == 0 || less_xyz(canonical(positions[order[s - 1]]), canonical(positions[i]));
    group_first[i] = starts_group ? i : group_first[order[s - 1]];
  }

  DuplicateMerge merge;
  merge.representative.assign(n, 0);
  std::vector<std::uint32_t> unique_of_input(n, UINT32_MAX);
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t f = group_first[i];
    if (f == i) {
      unique_of_input[i] = static_cast<std::uint32_t>(merge.unique.size());
      merge.unique.push_back(canonical(positions[i]));
      merge.first_input.push_back(i);
    }
    merge.representative[i] = unique_of_input[f];
  }
  return merge;
}

}  // namespace onering
