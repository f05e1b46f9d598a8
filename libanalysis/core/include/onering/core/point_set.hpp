#pragma once
/// \file point_set.hpp
/// The input of every analysis: positions, optionally normals, in input order.

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace onering {

/// Storage precision of the coordinates in the source file; writers keep it so that large
/// (georeferenced) coordinates round-trip exactly.
enum class Precision : std::uint8_t { Float32, Float64 };

/// N points, struct-of-arrays. `normals` is empty or has N entries.
struct PointSet {
  std::vector<Eigen::Vector3d> positions;  ///< N positions
  std::vector<Eigen::Vector3d> normals;    ///< empty, or N normals (as read; not necessarily unit)
  Precision precision = Precision::Float64;

  [[nodiscard]] std::size_t size() const { return positions.size(); }
  [[nodiscard]] bool has_normals() const { return !normals.empty(); }
};

/// Exact duplicates merged: the analysis runs on `unique`, results are scattered back through
/// `representative`, so the output keeps every input point in input order.
struct DuplicateMerge {
  std::vector<Eigen::Vector3d> unique;        ///< M <= N distinct positions
  std::vector<std::uint32_t> representative;  ///< N entries: input point -> index into `unique`
  std::vector<std::uint32_t> first_input;     ///< M entries: unique point -> its first input index
  [[nodiscard]] std::size_t duplicates() const { return representative.size() - unique.size(); }
};

/// Groups points with bitwise-equal coordinates (+0.0 and -0.0 count as equal).
/// O(N log N); the unique points keep the order of their first occurrence.
/// \pre every coordinate is finite.
DuplicateMerge merge_exact_duplicates(std::span<const Eigen::Vector3d> positions);

}  // namespace onering
