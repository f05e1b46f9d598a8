#include "onering/repair/cgal_baselines.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/jet_smooth_point_set.h>

#include <vector>

namespace onering {

PointSet cgal_jet_smooth(const PointSet& points, std::size_t k, int iterations) {
  using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
  std::vector<Kernel::Point_3> p;
  p.reserve(points.size());
  for (const Eigen::Vector3d& x : points.positions) p.emplace_back(x.x(), x.y(), x.z());
  for (int it = 0; it < iterations; ++it)
    CGAL::jet_smooth_point_set<CGAL::Sequential_tag>(p, static_cast<unsigned int>(k));
  PointSet out = points;
  for (std::size_t i = 0; i < p.size(); ++i) out.positions[i] = Eigen::Vector3d(p[i].x(), p[i].y(), p[i].z());
  return out;
}

}  // namespace onering
