#pragma once
/// \file cgal_baselines.hpp
/// CGAL's point-set smoothing, for comparison in `onering bench smooth` (never in a pipeline).

#include "onering/core/point_set.hpp"

#include <cstddef>

namespace onering {

/// CGAL::jet_smooth_point_set with k neighbours, `iterations` times (sequential).
PointSet cgal_jet_smooth(const PointSet& points, std::size_t k, int iterations);

}  // namespace onering
