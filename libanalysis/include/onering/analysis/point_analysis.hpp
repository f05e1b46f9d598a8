#pragma once
/// \file point_analysis.hpp
/// Per-point results of the analysis (paper section 3, items 1-5), struct-of-arrays.

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

namespace onering {

/// The local shape of section 3 item 3. Edge, Corner and Boundary only appear when the
/// corresponding feature models are switched on (AnalysisParams::features).
/// The numeric values are written to files (PLY property `shape`); do not reorder.
enum class ShapeClass : std::uint8_t { Flat = 0, Ridge = 1, Bowl = 2, Saddle = 3, Edge = 4, Corner = 5, Boundary = 6 };
inline constexpr int kShapeClassCount = 7;

/// True for the smooth shapes of section 5 (flat, ridge, bowl, saddle); false for the sharp
/// features and the boundary of section 6.
constexpr bool is_smooth(ShapeClass s) { return s <= ShapeClass::Saddle; }

/// "flat", "ridge", "bowl", "saddle", "edge", "corner", "boundary".
std::string_view shape_name(ShapeClass s);
/// The fixed display colour of each class (README lists them), sRGB 0-255.
std::array<std::uint8_t, 3> shape_colour(ShapeClass s);

/// How the analysis of one point ended. Anything but Ok comes with confidence 0.
enum class PointStatus : std::uint8_t {
  Ok = 0,
  NoValidRing = 1,  ///< no (one-ring, normal) pair passed validation; fallback: SVD normal, empty ring
  Degenerate = 2,   ///< fewer than 3 distinct, non-collinear neighbours; fallback: SVD normal or (0,0,1)
};
std::string_view status_name(PointStatus s);

/// Ordered one-rings of all points in CSR form: ring of point i is
/// indices[offsets[i] .. offsets[i+1]), counter-clockwise seen from the tip of the point's normal.
/// Indices refer to input points. Memory O(N * ring size).
struct OneRings {
  std::vector<std::uint32_t> offsets{0};  ///< N+1 entries
  std::vector<std::uint32_t> indices;

  [[nodiscard]] std::size_t size() const { return offsets.size() - 1; }
  [[nodiscard]] std::span<const std::uint32_t> ring(std::size_t i) const {
    return {indices.data() + offsets[i], offsets[i + 1] - offsets[i]};
  }
};

/// Results for N points, in input order.
struct PointAnalysis {
  std::vector<Eigen::Vector3d> normals;  ///< N unit normals (never NaN)
  OneRings rings;                        ///< N one-rings
  std::vector<ShapeClass> shape;         ///< N shape classes
  std::vector<double> feature_size;      ///< N feature sizes: the angle alpha of section 5, radians
  std::vector<double> noise_score;       ///< N noise scores e_s (section 5), >= 0
  std::vector<double> ring_score;        ///< N one-ring scores e_p (eq. 5), >= 0
  std::vector<double> confidence;        ///< N confidences in [0, 1] (docs/decisions.md, "Confidence")
  std::vector<PointStatus> status;       ///< N statuses
  std::vector<std::uint8_t> k_used;      ///< N neighbourhood sizes finally used (section 6.1 may change k)

  /// N entries: the input index of the first input point at the same position (i itself for a
  /// point that is not an exact copy of an earlier one). Copies share that point's results, and
  /// consumers that need distinct points (soups, meshes) use the points with first_of[i] == i.
  std::vector<std::uint32_t> first_of;
  std::size_t duplicates_merged = 0;  ///< input points that were exact copies of an earlier point

  [[nodiscard]] std::size_t size() const { return normals.size(); }
  /// True when input point i is the first at its position.
  [[nodiscard]] bool is_distinct(std::size_t i) const { return first_of.empty() || first_of[i] == i; }
  /// Resizes every array to n points (rings left empty, every point its own first_of).
  void resize(std::size_t n);
};

}  // namespace onering
