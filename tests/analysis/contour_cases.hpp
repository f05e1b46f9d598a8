#pragma once
// Contour cases of the bundled meshes and their RMS angle error, shared by the tests of the
// stages that work across slices (gap jets, normals across slices).

#include "onering/analysis/point_analysis.hpp"
#include "onering/evaluation/mesh_cases.hpp"
#include "onering/evaluation/reference_surface.hpp"

#include "test_support.hpp"

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace onering::test {

/// The bundled mesh's contour case: about n points, planes `ratio` contour spacings apart.
inline evaluation::MeshCase contour_case(const std::string& mesh, std::size_t n, double ratio, std::uint64_t seed = 5) {
  const ReferenceSurface m = read_reference_surface(std::filesystem::path(ONERING_DATA_DIR) / mesh);
  evaluation::MeshCaseParams p;
  p.n = n;
  p.seed = seed;
  p.contour_ratio = ratio;
  return evaluation::make_mesh_case(m, evaluation::MeshVariant::Contour, p);
}

/// RMS of the unoriented angles between the analysis' normals and `truth`, in degrees.
inline double rms_deg(const PointAnalysis& a, const std::vector<Eigen::Vector3d>& truth) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double e = unoriented_angle_deg(a.normals[i], truth[i]);
    s += e * e;
  }
  return std::sqrt(s / static_cast<double>(a.size()));
}

}  // namespace onering::test
