#pragma once
/// \file local_frame.hpp
/// The principal frame of a neighbourhood, and the sign convention of unoriented normals.
///
/// Section 4, "Initial normals": the singular vectors of the k x 3 matrix Q - d, i.e. the
/// eigenvectors of the scatter matrix sum (q - d)(q - d)^T, smallest variance first.

#include <Eigen/Core>

#include <array>
#include <span>

namespace onering {

/// Axes of a scatter matrix, ascending variance: axes[0] is the plane normal of the offsets.
struct LocalFrame {
  std::array<Eigen::Vector3d, 3> axes{Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()};
  Eigen::Vector3d variances = Eigen::Vector3d::Zero();  ///< eigenvalues of the scatter matrix, ascending
};

/// The frame of `offsets` (each q - d); the identity frame with zero variances for none.
LocalFrame local_frame(std::span<const Eigen::Vector3d> offsets);
/// The frame of the offsets at `members` (indices into `offsets`).
LocalFrame local_frame(std::span<const Eigen::Vector3d> offsets, std::span<const int> members);
/// Only the variances (ascending) of local_frame(offsets); cheaper.
Eigen::Vector3d local_variances(std::span<const Eigen::Vector3d> offsets);

/// The sign rule for normals without a preferred side (docs/decisions.md, "Normal sign"): the
/// largest-magnitude component is positive (ties: the first such component). True when `n`
/// breaks it.
bool needs_canonical_flip(const Eigen::Vector3d& n);
/// `n` or `-n`, whichever follows the rule.
inline Eigen::Vector3d canonical_sign(const Eigen::Vector3d& n) {
  return needs_canonical_flip(n) ? Eigen::Vector3d(-n) : n;
}
/// `x` or `-x`, whichever lies on the side of `ref`: a normal that replaces another keeps its sign.
inline Eigen::Vector3d on_side_of(const Eigen::Vector3d& x, const Eigen::Vector3d& ref) {
  return x.dot(ref) < 0 ? Eigen::Vector3d(-x) : x;
}

}  // namespace onering
