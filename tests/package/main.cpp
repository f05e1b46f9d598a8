// Proof that an installed onering::analysis and onering::reconstruct link and run from another
// project: analyses a point file and prints the point count and mean confidence, then orients and
// reconstructs a sphere of points and prints the mesh's Euler characteristic.
#include <onering/analysis/analyze.hpp>
#include <onering/core/io/point_io.hpp>
#include <onering/reconstruct/orientation.hpp>
#include <onering/reconstruct/spherical_embedding.hpp>

#include <cmath>
#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const onering::PointSet points = onering::io::read_points(argv[1]).points;
  const onering::PointAnalysis a = onering::analyze(points);
  double confidence = 0;
  for (const double c : a.confidence) confidence += c;
  std::printf("%zu points, mean confidence %.3f\n", a.size(), confidence / static_cast<double>(a.size()));

  // A Fibonacci sphere: evenly spread, genus 0, so the embedding must close it.
  onering::PointSet sphere;
  const int n = 2000;
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n, r = std::sqrt(1.0 - z * z), phi = 2.399963229728653 * i;
    sphere.positions.emplace_back(r * std::cos(phi), r * std::sin(phi), z);
  }
  onering::PointAnalysis sa = onering::analyze(sphere);
  onering::apply_orientation(sa, onering::orient_normals(sphere, sa));
  const onering::Mesh mesh = onering::spherical_embedding(sphere, sa).mesh;
  const long euler = static_cast<long>(mesh.n_vertices()) - static_cast<long>(mesh.n_edges()) +
                     static_cast<long>(mesh.n_faces());
  std::printf("sphere: %zu vertices, Euler characteristic %ld\n", static_cast<std::size_t>(mesh.n_vertices()), euler);
  return a.size() == points.size() && mesh.n_vertices() == static_cast<std::size_t>(n) && euler == 2 ? 0 : 1;
}
