#pragma once
/// \file convex_hull.hpp
/// Section 8.1, step 4: "Once the point data set is embedded on the sphere we run a convex hull
/// algorithm (Barber et al., 1996) to triangulate it. This is guaranteed to produce a
/// water-tight, manifold mesh of spherical topology." Qhull, behind this header.
///
/// Points on a sphere are all extreme, so in exact arithmetic every one is a hull vertex and the
/// hull is a triangulation of the sphere. Two degeneracies remain:
/// - co-spherical points (four or more on one plane, e.g. on a circle) give non-simplicial
///   facets: Qhull's `Qt` triangulates them;
/// - near-duplicates (points closer than Qhull's precision, where the embedding crowds them)
///   are merged into a neighbour or left inside: they are returned in `missing`, and the caller
///   inserts them into the triangulation (spherical_embedding.hpp).
/// When Qhull still fails on precision, the hull is recomputed with joggled input (`QJ`), which
/// always gives simplicial facets; the joggle moves points on the sphere only, never in 3-D.
///
/// This header is also compiled as C++17 (the Qhull C++ headers do not compile as C++20 with
/// g++ 12, DEPENDENCIES.md): it uses nothing newer.

#include <Eigen/Core>

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace onering {

/// The hull's triangles over the given points.
struct SphereHull {
  std::vector<std::array<std::uint32_t, 3>> faces;  ///< indices into the points, counter-clockwise seen from outside
  std::vector<std::uint32_t> missing;               ///< points that are not hull vertices, ascending
  bool joggled = false;                             ///< the hull needed joggled input
  std::string options;                              ///< the Qhull options that succeeded
};

/// The convex hull of points on (or near) the unit sphere around the origin.
/// \pre at least 4 points, not all on one plane.
/// \throws InputError when Qhull fails even with joggled input (the message is Qhull's first line).
SphereHull sphere_hull(const std::vector<Eigen::Vector3d>& points);

}  // namespace onering
