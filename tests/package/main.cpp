// Reads a point file, analyses it and prints the point count and mean confidence: proof that an
// installed onering::analysis links and runs from another project.
#include <onering/analysis/analyze.hpp>
#include <onering/core/io/point_io.hpp>

#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const onering::PointSet points = onering::io::read_points(argv[1]).points;
  const onering::PointAnalysis a = onering::analyze(points);
  double confidence = 0;
  for (const double c : a.confidence) confidence += c;
  std::printf("%zu points, mean confidence %.3f\n", a.size(), confidence / static_cast<double>(a.size()));
  return a.size() == points.size() ? 0 : 1;
}
