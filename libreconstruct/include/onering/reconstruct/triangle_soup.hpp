#pragma once
/// \file triangle_soup.hpp
/// The one-ring triangle soup (section 8.1, "Polymender reconstruction: the one-ring can be
/// treated as a collection of triangles"): every one-ring as a fan of triangles (d, p_i, p_i+1),
/// their union over the distinct input points.

#include "onering/analysis/point_analysis.hpp"
#include "onering/core/mesh.hpp"
#include "onering/core/point_set.hpp"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace onering {

struct SoupParams {
  /// Points below this confidence are left out: they are vertices of no triangle.
  double min_confidence = 0;
  /// A triangle is degenerate (dropped) when it repeats an index or its area is at most this
  /// fraction of the squared bounding-box diagonal.
  double degenerate_area = 1e-12;
};

struct SoupReport {
  std::size_t fan_triangles = 0;       ///< triangles of all fans before merging
  std::size_t merged = 0;              ///< fan triangles that repeated a triangle already in the soup
  std::size_t degenerate = 0;          ///< dropped as degenerate
  std::size_t gap_wedges = 0;          ///< fan wedges left out: against their centre's normal (ring gaps)
  std::size_t low_confidence = 0;      ///< fan triangles left out by min_confidence
  std::size_t faces = 0;               ///< triangles of the soup
  std::size_t points_in_faces = 0;     ///< input points (copies included) that are a vertex of a face
  std::size_t faces_against_normals = 0;  ///< faces whose normal has a negative dot with a vertex normal
  SoupTopology topology;               ///< boundary, non-manifold and inconsistent edges of the soup
};

/// The soup over the distinct input points. vertex_of[i] is the soup vertex of input point i
/// (copies share their first's); soup vertex v is input point point_of[v].
struct OneRingSoup {
  TriangleSoup soup;
  std::vector<Eigen::Vector3d> vertex_normals;  ///< per soup vertex: the oriented analysis normal
  std::vector<std::uint32_t> vertex_of;          ///< N entries
  std::vector<std::uint32_t> point_of;           ///< V entries
};

/// Builds the soup from an analysis whose normals are oriented (apply_orientation), so that each
/// ring winds counter-clockwise about its outward normal. The same triangle from several fans is
/// kept once, oriented to agree with the sum of its vertices' normals; a fan wedge whose triangle
/// points against its centre's normal (the wedge across a boundary gap) is left out.
OneRingSoup one_ring_soup(const PointSet& points, const PointAnalysis& oriented, const SoupParams& params = {},
                          SoupReport* report = nullptr);

}  // namespace onering
