#pragma once
/// \file knn_index.hpp
/// k-nearest-neighbour queries over a fixed point set (a nanoflann kd-tree behind a pimpl).
/// Queries are const and thread-safe; one index serves every neighbourhood size, so the
/// adaptive neighbourhoods of section 6.1 do not rebuild it.

#include "onering/core/run_control.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

namespace onering {

class KnnIndex {
 public:
  /// Builds the tree. The span must outlive the index. \pre points are finite.
  explicit KnnIndex(std::span<const Eigen::Vector3d> points);
  ~KnnIndex();
  KnnIndex(KnnIndex&&) noexcept;
  KnnIndex& operator=(KnnIndex&&) noexcept;
  KnnIndex(const KnnIndex&) = delete;
  KnnIndex& operator=(const KnnIndex&) = delete;

  [[nodiscard]] std::size_t size() const;

  /// The k nearest points to point `i`, excluding `i` itself, nearest first.
  /// `idx` and `dist2` (squared distances) must hold k entries. Returns min(k, size() - 1).
  std::size_t neighbours_of(std::uint32_t i, std::size_t k, std::uint32_t* idx, double* dist2) const;

  /// The k nearest points to an arbitrary position, nearest first. Returns min(k, size()).
  std::size_t nearest(const Eigen::Vector3d& q, std::size_t k, std::uint32_t* idx, double* dist2) const;

  /// Whether some point lies nearer to q than squared distance r2 (strictly, as nanoflann
  /// compares). The search stops at the first such point and never looks further out than r2,
  /// which makes it cheap where q is far from all points.
  [[nodiscard]] bool any_within(const Eigen::Vector3d& q, double r2) const;

  /// The nearest point to q nearer than squared distance r2 (strictly), into `idx`; false, and
  /// `idx` untouched, when there is none. As cheap as any_within where q is far from all points.
  [[nodiscard]] bool nearest_within(const Eigen::Vector3d& q, double r2, std::uint32_t& idx) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The k nearest neighbours of every point, excluding the point itself, as an N by k table.
struct KnnTable {
  std::size_t k = 0;
  std::vector<std::uint32_t> indices;  ///< N*k, row i = neighbours of point i, nearest first
  std::vector<double> dist2;           ///< N*k squared distances

  [[nodiscard]] std::size_t size() const { return k == 0 ? 0 : indices.size() / k; }
  [[nodiscard]] std::span<const std::uint32_t> row(std::size_t i) const { return {indices.data() + i * k, k}; }
};

/// All k-neighbourhoods in parallel (OpenMP). \pre k < index.size().
KnnTable compute_knn(const KnnIndex& index, std::size_t k, const RunControl& control = {});

}  // namespace onering
