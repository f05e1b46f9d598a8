#pragma once
/// \file disk_growing.hpp
/// Section 8.1, step 1 of the spherical embedding: "To create the initial hemispheres we grow two
/// disks starting with two widely-separated points [...] using the local neighborhoods as the
/// graph structure. If a point's local neighborhood lies in both disks we mark it as belonging to
/// the boundary."
///
/// The two points are the ends of a graph diameter found by a double sweep (the farthest point
/// from any start, then the farthest point from that one). Both disks grow at the same speed in
/// geodesic distance over the symmetrised one-ring graph (edge length = Euclidean distance), so
/// a point joins the disk whose seed is nearer; the two disks are then connected and, on a
/// genus-0 surface, meet along one closed curve. The band is every point with a graph neighbour
/// in the other disk: a strip about two points wide along that curve.

#include "onering/reconstruct/neighbourhood_graph.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace onering {

/// Which disk a point belongs to.
enum class Disk : std::uint8_t { North = 0, South = 1, None = 2 };

/// Geodesic distances over the graph from a set of sources (Dijkstra, edge length = Euclidean
/// distance between the points). `dist` gets N entries, +infinity where no source reaches.
/// \pre every source < graph.size() and positions.size() == graph.size().
void graph_distances(const NeighbourhoodGraph& graph, std::span<const Eigen::Vector3d> positions,
                     std::span<const std::uint32_t> sources, std::vector<double>& dist);

/// The two disks and the band between them.
struct Hemispheres {
  std::uint32_t north_seed = 0;  ///< one end of the diameter (the centre of the north disk)
  std::uint32_t south_seed = 0;  ///< the other end
  double diameter = 0;           ///< geodesic distance between the seeds
  std::vector<Disk> disk;        ///< N: the point's disk; None outside the seeds' component
  std::vector<std::uint8_t> band;  ///< N: 1 for a point with a neighbour in the other disk
  std::size_t north = 0, south = 0, band_size = 0;  ///< counts (band points are in a disk too)
};

/// Grows the two disks over the component of `start` (a point of the graph). Points outside
/// that component get Disk::None and are not in the band.
/// \pre start < graph.size() and positions.size() == graph.size().
Hemispheres grow_disks(const NeighbourhoodGraph& graph, std::span<const Eigen::Vector3d> positions,
                       std::uint32_t start);

}  // namespace onering
