#pragma once
/// \file surface_distance.hpp
/// How far apart two surfaces are, measured the way reconstructions are scored (Berger et al.
/// 2013): points sampled uniformly by area on each surface, and each sample's exact distance to
/// the other surface (closest point on its triangles, through a bounding-volume hierarchy).
/// Measured both ways, since at its own vertices a reconstruction through the input points looks
/// perfect.

#include "onering/core/mesh.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

namespace onering::evaluation {

/// Exact closest-point queries against a fixed triangle soup (degenerate triangles are points
/// or segments and are handled as such).
class TriangleDistance {
 public:
  explicit TriangleDistance(const TriangleSoup& soup);
  ~TriangleDistance();
  TriangleDistance(TriangleDistance&&) noexcept;
  TriangleDistance& operator=(TriangleDistance&&) noexcept;
  /// Distance from q to the nearest triangle; infinity for a soup without faces.
  [[nodiscard]] double distance(const Eigen::Vector3d& q) const;
  /// The nearest point on the soup and the index of its triangle.
  [[nodiscard]] Eigen::Vector3d closest(const Eigen::Vector3d& q, std::size_t* face = nullptr) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// n points uniform by area on the soup's triangles (seeded), with the triangle of each.
std::vector<Eigen::Vector3d> area_samples(const TriangleSoup& soup, std::size_t n, std::uint64_t seed,
                                          std::vector<std::uint32_t>* face_of = nullptr);

/// Distances of one surface's area samples to the other surface.
struct OneWayDistance {
  double mean = 0, rms = 0, max = 0;
  std::size_t samples = 0;
};

struct TwoWayDistance {
  OneWayDistance to_truth;    ///< samples of the output, distances to the truth
  OneWayDistance from_truth;  ///< samples of the truth, distances to the output
};

/// Both directions with `samples` area samples each, in absolute units (divide by a diagonal
/// for fractions). Parallel over samples; the result does not depend on the thread count.
TwoWayDistance two_way_distance(const TriangleSoup& output, const TriangleSoup& truth, std::size_t samples = 200000,
                                std::uint64_t seed = 1);

/// Length of the diagonal of the soup's vertices' bounding box.
double bounding_box_diagonal(std::span<const Eigen::Vector3d> points);

}  // namespace onering::evaluation
