#include "onering/analysis/local_frame.hpp"

#include <Eigen/Eigenvalues>

namespace onering {

namespace {
LocalFrame solve(const Eigen::Matrix3d& scatter) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
  LocalFrame f;
  f.variances = eig.eigenvalues();
  for (int c = 0; c < 3; ++c) f.axes[static_cast<std::size_t>(c)] = eig.eigenvectors().col(c);
  return f;
}
}  // namespace

LocalFrame local_frame(std::span<const Eigen::Vector3d> offsets) {
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& o : offsets) scatter += o * o.transpose();
  return solve(scatter);
}

LocalFrame local_frame(std::span<const Eigen::Vector3d> offsets, std::span<const int> members) {
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const int j : members) {
    const Eigen::Vector3d& o = offsets[static_cast<std::size_t>(j)];
    scatter += o * o.transpose();
  }
  return solve(scatter);
}

Eigen::Vector3d local_variances(std::span<const Eigen::Vector3d> offsets) {
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const Eigen::Vector3d& o : offsets) scatter += o * o.transpose();
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(scatter, Eigen::EigenvaluesOnly).eigenvalues();
}

bool needs_canonical_flip(const Eigen::Vector3d& n) {
  int best = 0;
  for (int c = 1; c < 3; ++c)
    if (std::abs(n[c]) > std::abs(n[best])) best = c;
  return n[best] < 0;
}

}  // namespace onering
