#pragma once
/// \file winding_tree.hpp
/// The generalised winding number of a triangle soup at many points, in O(log n) per point
/// (Barill et al. 2018, "Fast winding numbers for soups and clouds"): the triangles are grouped
/// in a tree, and a group far from the query point (at least `accuracy` times its radius away)
/// winds about it as its expansion to second order about its centroid: the dipole of its summed
/// area vector, and the first moment of the area vectors about the centroid. Near groups are
/// summed exactly (winding_number.hpp).
///
/// With the default accuracy of 2 the winding of closed surfaces comes out within 0.06 of the
/// exact sum at points more than a triangle away (tested: 0.047, 0.050 with groups of 6; 0.013
/// at accuracy 4): enough to tell inside from outside, not a quadrature.

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace onering {

class WindingTree {
 public:
  using Triangle = std::array<std::uint32_t, 3>;

  /// \param vertices the soup's vertex positions; they must outlive the tree.
  /// \param triangles vertex indices, oriented (counter-clockwise seen from outside).
  /// \param groups optional offsets (groups + 1 of them, from 0 to the triangles' count) of runs
  ///        of triangles that stay together in the tree, such as one point's fan: the tree then
  ///        splits groups, fewer records than triangles. Empty: each triangle on its own.
  /// \param accuracy how far, in radii of a node, the node must be to count as its expansion (> 1).
  WindingTree(std::span<const Eigen::Vector3d> vertices, std::span<const Triangle> triangles,
              std::span<const std::uint32_t> groups = {}, double accuracy = 2.0);

  /// The soup's winding number about q: 1 inside a closed outward surface, 0 outside.
  /// Allocation-free and thread-safe (a const query).
  double at(const Eigen::Vector3d& q) const;

  std::size_t size() const { return triangles_.size(); }

 private:
  struct Node {
    Eigen::Vector3d centre;             ///< the mean of its triangles' centroids
    Eigen::Vector3d area;               ///< sum of the group's area vectors (half the cross products)
    Eigen::Matrix3d moment;             ///< sum of (triangle centroid - centre) area^T
    double radius2 = 0;                 ///< squared radius of a ball about the centre that holds its triangles
    std::uint32_t begin = 0, end = 0;   ///< its triangles in triangles_
    std::uint32_t triangles = 0;        ///< how many (end - begin, kept while begin and end count records)
    std::uint32_t left = 0, right = 0;  ///< children; 0 for a leaf (the root is never a child)
  };
  struct Group {
    Eigen::Vector3d centre;     ///< the mean of its triangles' centroids
    std::uint32_t first, size;  ///< its triangles in the input
  };
  std::uint32_t build(std::span<const Triangle> triangles, std::vector<Group>& records, std::uint32_t begin,
                      std::uint32_t end, int depth);

  std::span<const Eigen::Vector3d> vertices_;
  std::vector<Triangle> triangles_;  ///< in the order of the leaves
  std::vector<Node> nodes_;
  double accuracy2_;
};

}  // namespace onering
