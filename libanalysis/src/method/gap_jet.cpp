// Rings across a gap: a jet over a larger neighbourhood where the one-ring kept a gap (gap_jet.hpp).

#include "gap_jet.hpp"

#include "local_fit.hpp"

#include "onering/analysis/local_frame.hpp"
#include "onering/core/parallel_for.hpp"

#include <cmath>
#include <cstddef>
#include <memory>

namespace onering::method {

std::vector<std::uint32_t> fit_gap_jets(const KnnIndex& index, std::span<const Eigen::Vector3d> points,
                                        std::span<const std::uint32_t> gapped, std::span<Eigen::Vector3d> normals,
                                        const AnalysisParams& p, const RunControl& control) {
  std::vector<std::uint32_t> changed;
  if (p.gap_jet_k <= 0 || gapped.empty()) return changed;
  const auto k = static_cast<std::size_t>(p.gap_jet_k);
  std::vector<std::unique_ptr<JetBuffers>> buf(static_cast<std::size_t>(thread_count(control)));
  for (auto& b : buf) b = std::make_unique<JetBuffers>(k);
  std::vector<std::uint8_t> take(gapped.size(), 0);
  std::vector<Eigen::Vector3d> jet_normal(gapped.size());
  parallel_for(gapped.size(), control, [&](std::size_t s, int t) {
    JetBuffers& b = *buf[static_cast<std::size_t>(t)];
    const std::uint32_t i = gapped[s];
    const std::size_t found = gather_nearest(index, points, i, k, b);
    if (found < k) return;  // a cloud smaller than the jet: keep the search's normal
    const double radius = std::sqrt(b.d2[found - 1]);
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (std::size_t j = 1; j <= found; ++j) centroid += b.pts[j];
    centroid /= static_cast<double>(found);
    if (!(radius > 0) || !((centroid - b.pts[0]).norm() <= p.gap_jet_max_offset * radius)) return;
    const JetFit f = fit_jet(b.pts, false, true);
    if (!f.ok || !(f.residual <= p.gap_jet_max_residual * radius)) return;
    if (!(f.conditioning >= p.gap_jet_min_conditioning)) return;
    jet_normal[s] = on_side_of(f.normal, normals[i]);
    take[s] = 1;
  });
  for (std::size_t s = 0; s < gapped.size(); ++s)
    if (take[s]) {
      normals[gapped[s]] = jet_normal[s];
      changed.push_back(gapped[s]);
    }
  return changed;
}

}  // namespace onering::method
