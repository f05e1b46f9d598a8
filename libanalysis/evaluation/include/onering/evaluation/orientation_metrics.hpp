#pragma once
/// \file orientation_metrics.hpp
/// Scoring oriented normals against outward ground truth (`onering bench orient`, the tests of
/// the orientation): the share of points whose normal points outward, every unoriented point
/// counted as wrong, and the largest connected set of wrong points (a flipped region).

#include "onering/evaluation/reference_surface.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace onering::evaluation {

/// Signed volume enclosed by the surface's faces (positive when they wind counter-clockwise
/// seen from outside).
double signed_volume(const ReferenceSurface& surface);

/// Whether a point of a closed surface lies inside the solid it bounds. Where two parts of a mesh
/// overlap (cow.off's tail passes through the surface of its body), the generalised winding
/// number just outside the surface is about 1 instead of 0 on the buried part: a point sampled
/// there is inside the object, and no point cloud shows an outward side for it. Near a sharp
/// concave crease the offset along one face's normal can cross the other face and read inside.
class InsideSolid {
 public:
  explicit InsideSolid(const ReferenceSurface& surface);  ///< keeps a reference: `surface` must outlive it
  explicit InsideSolid(ReferenceSurface&&) = delete;
  /// Whether the winding number at `on_face` (a point of face `face`), moved off it along the
  /// face's outward normal by 1% of the mean edge length, is above 0.5 in magnitude (faces that
  /// wind inward are allowed). O(F). \pre face < surface.face_count().
  [[nodiscard]] bool operator()(const Eigen::Vector3d& on_face, std::size_t face) const;

 private:
  const ReferenceSurface& surface_;
  double offset_ = 0;
};

struct OrientationScore {
  std::size_t points = 0;
  std::size_t outward = 0;     ///< confident and within 90 degrees of the outward truth
  std::size_t inward = 0;      ///< confident and pointing inward
  std::size_t unoriented = 0;  ///< not confident: counted as wrong whatever their sign
  std::size_t largest_wrong_region = 0;  ///< points of the largest connected set of wrong points
  [[nodiscard]] double outward_share() const { return points ? static_cast<double>(outward) / static_cast<double>(points) : 0; }
  [[nodiscard]] double largest_wrong_share() const {
    return points ? static_cast<double>(largest_wrong_region) / static_cast<double>(points) : 0;
  }
};

/// Scores N normals against N outward unit truth normals. `confident` is empty (all confident)
/// or N flags. Regions are connected through the graph given in CSR form (offsets N + 1,
/// targets), e.g. the symmetrised one-ring graph; empty offsets: no region is computed.
OrientationScore score_orientation(std::span<const Eigen::Vector3d> normals, std::span<const Eigen::Vector3d> truth,
                                   std::span<const std::uint8_t> confident = {},
                                   std::span<const std::uint32_t> offsets = {},
                                   std::span<const std::uint32_t> targets = {});

}  // namespace onering::evaluation
