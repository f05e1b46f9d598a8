#pragma once
// Inputs with independent answers for the spherical-embedding tests: analytic shapes sampled at
// random (seeded) with their exact surface and normal, a hand-made one-ring analysis over a kNN
// graph for the graph-level units, and the analysis + outward orientation the pipeline expects.

#include "onering/analysis/point_analysis.hpp"
#include "onering/core/mesh.hpp"
#include "onering/core/point_set.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace onering::test {

/// An axis-aligned ellipsoid (x/a)^2 + (y/b)^2 + (z/c)^2 = 1 (a sphere when a = b = c).
struct Ellipsoid {
  Eigen::Vector3d radii{1, 1, 1};
  /// The outward unit normal at (or, for a point off the surface, for the level set through) q.
  [[nodiscard]] Eigen::Vector3d normal(const Eigen::Vector3d& q) const;
  /// Distance of q to the surface: exact for a sphere; for an ellipsoid the first-order
  /// estimate |f(q)| / |grad f(q)| with f = sum (x_i / r_i)^2 - 1, which is exact to second order
  /// in the distance (what the tests' 1e-4-scale distances need).
  [[nodiscard]] double distance(const Eigen::Vector3d& q) const;
  /// n points uniform by area (rejection from the sphere map), seeded.
  [[nodiscard]] std::vector<Eigen::Vector3d> sample(std::size_t n, std::uint64_t seed) const;
  /// Length of the bounding-box diagonal.
  [[nodiscard]] double diagonal() const { return 2 * radii.norm(); }
};

/// n points uniform by area on the torus with tube radius r about a circle of radius R, seeded.
std::vector<Eigen::Vector3d> torus_points(std::size_t n, double big, double small, std::uint64_t seed);

/// The analysis of sections 3-6 with default parameters, then the outward orientation, as
/// onering reconstruct runs them.
PointAnalysis oriented_analysis(const PointSet& points, int threads = 0);

/// An analysis whose one-rings are the k nearest neighbours of each point (ordered by angle about
/// the given normals), for the units that only walk the graph.
PointAnalysis knn_analysis(const std::vector<Eigen::Vector3d>& points, const std::vector<Eigen::Vector3d>& normals,
                           std::size_t k);

/// Scores of a mesh against an ellipsoid.
struct AnalyticScore {
  double mean_to_truth = 0, max_to_truth = 0;      ///< area samples of the mesh -> surface, / diagonal
  double mean_from_truth = 0, max_from_truth = 0;  ///< area samples of the surface -> mesh, / diagonal
  std::size_t faces_against = 0;                   ///< faces whose normal points against the true one
};
AnalyticScore score_against(const Mesh& mesh, const Ellipsoid& e, std::size_t samples, std::uint64_t seed);

}  // namespace onering::test
