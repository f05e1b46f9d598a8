#pragma once
/// \file isomap_equator.hpp
/// Section 8.1, step 2: the boundary band between the two disks is "a band of points, instead of
/// a single, closed curve, around the equator. To sort these points we use a modified version of
/// Isomap (Pless and Simon, 2002) which maps the points to a circle."
///
/// Geodesic distances within the band (Dijkstra over the graph restricted to the band), then
/// classical MDS to two dimensions: the top eigenpairs of the double-centred squared-distance
/// matrix, by Spectra. Large bands use landmark MDS (de Silva & Tenenbaum 2003): m landmarks by
/// farthest-point sampling, MDS of their m x m matrix, every other band point placed by the
/// landmarks' distance-based triangulation. The angle of each point about the centre of its 2-D
/// image orders the band around the circle.

#include "onering/reconstruct/neighbourhood_graph.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace onering {

struct IsomapParams {
  /// Landmarks of landmark MDS; bands of at most this many points use every point (classical
  /// MDS). 64 kept the circle order within 0.16 rad on 5 000-point bands (RECONSTRUCTION.md).
  std::size_t landmarks = 64;
  /// Eigenpairs asked of Spectra beyond the two used: the two circle coordinates of a round
  /// loop have (nearly) equal eigenvalues, and Lanczos can miss one copy of a repeated pair.
  int extra_eigenpairs = 2;
};

/// The band in circle order, with the angle of each of its points.
struct Equator {
  std::vector<std::uint32_t> order;  ///< band points (input indices), by increasing angle
  std::vector<double> angle;         ///< order.size() angles in [0, 2 pi), ascending
  /// The two eigenvalues used, largest first: a band that is a loop gives lambda_2 / lambda_1
  /// near 1; a band that is a line segment or a blob gives a small ratio.
  double lambda1 = 0, lambda2 = 0;
  std::size_t landmarks = 0;            ///< landmarks used (= band size for classical MDS)
  std::size_t band_components = 0;      ///< connected components of the band's own subgraph
  double largest_gap = 0;               ///< largest angle between circle neighbours, radians
};

/// Orders the band points (band[i] != 0) around a circle.
/// \pre band.size() == positions.size() == graph.size(); at least 3 band points.
/// \throws InputError when the band's points are not connected through the band and its
///         neighbours (the surface is then not one closed sheet around the band).
Equator isomap_equator(const NeighbourhoodGraph& graph, std::span<const Eigen::Vector3d> positions,
                       std::span<const std::uint8_t> band, const IsomapParams& params = {});

}  // namespace onering
