#include "onering/evaluation/orientation_metrics.hpp"

#include "onering/core/error.hpp"
#include "onering/core/winding_number.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace onering::evaluation {

double signed_volume(const ReferenceSurface& s) {
  double v = 0;
  for (const auto& f : s.faces) v += s.positions[f[0]].dot(s.positions[f[1]].cross(s.positions[f[2]]));
  return v / 6.0;
}

InsideSolid::InsideSolid(const ReferenceSurface& surface)
    : surface_(surface),
      // Along the outward normal, whichever way the faces wind.
      offset_((signed_volume(surface) >= 0 ? 0.01 : -0.01) * surface.mean_edge_length()) {}

bool InsideSolid::operator()(const Eigen::Vector3d& on_face, std::size_t face) const {
  ONERING_ASSERT(face < surface_.face_count());
  const Eigen::Vector3d q = on_face + offset_ * surface_.face_normals[face];
  const auto& x = surface_.positions;
  double w = 0;
  for (const auto& t : surface_.faces) w += triangle_winding(q, x[t[0]], x[t[1]], x[t[2]]);
  return std::abs(w) > 0.5;
}

OrientationScore score_orientation(std::span<const Eigen::Vector3d> normals, std::span<const Eigen::Vector3d> truth,
                                   std::span<const std::uint8_t> confident, std::span<const std::uint32_t> offsets,
                                   std::span<const std::uint32_t> targets) {
  ONERING_ASSERT(normals.size() == truth.size());
  ONERING_ASSERT(confident.empty() || confident.size() == normals.size());
  const std::size_t n = normals.size();
  OrientationScore s;
  s.points = n;
  std::vector<char> wrong(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const bool sure = confident.empty() || confident[i] != 0;
    const bool out = normals[i].dot(truth[i]) > 0;
    if (!sure) ++s.unoriented;
    else if (out) ++s.outward;
    else ++s.inward;
    wrong[i] = !(sure && out);
  }
  if (offsets.size() == n + 1) {
    std::vector<char> seen(n, 0);
    std::vector<std::uint32_t> stack;
    for (std::size_t i = 0; i < n; ++i) {
      if (!wrong[i] || seen[i]) continue;
      std::size_t size = 0;
      stack.assign(1, static_cast<std::uint32_t>(i));
      seen[i] = 1;
      while (!stack.empty()) {
        const std::uint32_t v = stack.back();
        stack.pop_back();
        ++size;
        for (std::uint32_t e = offsets[v]; e < offsets[v + 1]; ++e) {
          const std::uint32_t w = targets[e];
          if (wrong[w] && !seen[w]) {
            seen[w] = 1;
            stack.push_back(w);
          }
        }
      }
      s.largest_wrong_region = std::max(s.largest_wrong_region, size);
    }
  }
  return s;
}

}  // namespace onering::evaluation
