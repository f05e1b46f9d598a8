// Step 6 of the orientation: single points turned over against their surroundings (a normal
// 55-65 degrees off beside a crease, which the convexity vote signs wrong). A point whose normal
// disagrees with its neighbours' and points into the soup around it, as the winding reads it
// winding_offset spacings to either side (outward, the inner side winds more), is turned over.
// The offsets reach past the point's own fan, so the surroundings decide.

#include "state.hpp"

#include "onering/core/parallel_for.hpp"

#include <cmath>

namespace onering::detail {

void turn_single_points(OrientState& s) {
  s.wound.assign(s.n, 0);
  const OrientationParams& p = s.p;
  if (!p.winding_check) return;
  const NeighbourhoodGraph& g = s.g;
  const Components& comp = s.comp;
  std::vector<std::uint32_t> odd;
  for (const std::uint32_t v : s.seeds) {
    const std::size_t c = comp.label[v];
    if (!s.large[c] || s.ambiguous[c]) continue;
    double dots = 0;
    for (std::size_t e = g.offsets[v]; e < g.offsets[v + 1]; ++e) dots += s.normal(v).dot(s.normal(g.targets[e]));
    const double edges = static_cast<double>(g.offsets[v + 1] - g.offsets[v]);
    if (dots < p.winding_check_dot * edges) odd.push_back(v);
  }
  if (odd.empty()) return;
  // The soups again, under the signs the visibility step left.
  const auto trees = s.winding_trees_for(odd, true);
  std::vector<double> jump(odd.size(), 0.0);
  parallel_for(odd.size(), part_of(s.control, 0.98, 0.99), [&](std::size_t k, int) {
    const std::uint32_t v = odd[k];
    if (!(s.spacing[v] > 0)) return;
    const WindingTree& tree = *trees[comp.label[v]];
    const Eigen::Vector3d off = p.winding_offset * s.spacing[v] * s.normal(v);
    jump[k] = tree.at(s.pos[v] - off) - tree.at(s.pos[v] + off);
  });
  for (std::size_t k = 0; k < odd.size(); ++k) {
    // Most of the fans' layers between the two sides, one way or the other: where the offsets
    // cross a thin part or reach into another, fewer layers lie between them.
    if (std::abs(jump[k]) < p.winding_check_jump) continue;
    s.wound[odd[k]] = 1;
    if (jump[k] < 0) {
      s.sign[odd[k]] = static_cast<std::int8_t>(-s.sign[odd[k]]);
      ++s.r.winding_turned;
    }
  }
}

}  // namespace onering::detail
