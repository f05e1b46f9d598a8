#include "onering/analysis/point_analysis.hpp"

namespace onering {

std::string_view shape_name(ShapeClass s) {
  switch (s) {
    case ShapeClass::Flat:
      return "flat";
    case ShapeClass::Ridge:
      return "ridge";
    case ShapeClass::Bowl:
      return "bowl";
    case ShapeClass::Saddle:
      return "saddle";
    case ShapeClass::Edge:
      return "edge";
    case ShapeClass::Corner:
      return "corner";
    case ShapeClass::Boundary:
      return "boundary";
  }
  return "unknown";
}

std::array<std::uint8_t, 3> shape_colour(ShapeClass s) {
  // Blue for flat as in the paper's figure 12, warm colours for curved shapes, strong ones for features.
  switch (s) {
    case ShapeClass::Flat:
      return {70, 110, 220};  // blue
    case ShapeClass::Ridge:
      return {60, 180, 75};  // green
    case ShapeClass::Bowl:
      return {240, 200, 40};  // yellow
    case ShapeClass::Saddle:
      return {145, 30, 180};  // purple
    case ShapeClass::Edge:
      return {230, 25, 75};  // red
    case ShapeClass::Corner:
      return {245, 130, 48};  // orange
    case ShapeClass::Boundary:
      return {128, 128, 128};  // grey
  }
  return {0, 0, 0};
}

std::string_view status_name(PointStatus s) {
  switch (s) {
    case PointStatus::Ok:
      return "ok";
    case PointStatus::NoValidRing:
      return "no-valid-ring";
    case PointStatus::Degenerate:
      return "degenerate";
  }
  return "unknown";
}

void PointAnalysis::resize(std::size_t n) {
  normals.assign(n, Eigen::Vector3d::UnitZ());
  rings.offsets.assign(n + 1, 0);
  rings.indices.clear();
  shape.assign(n, ShapeClass::Flat);
  feature_size.assign(n, 0.0);
  noise_score.assign(n, 0.0);
  ring_score.assign(n, 0.0);
  confidence.assign(n, 0.0);
  status.assign(n, PointStatus::Ok);
  k_used.assign(n, 0);
  first_of.resize(n);
  for (std::size_t i = 0; i < n; ++i) first_of[i] = static_cast<std::uint32_t>(i);
  duplicates_merged = 0;
}

}  // namespace onering
