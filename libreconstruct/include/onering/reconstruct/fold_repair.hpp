#pragma once
/// \file fold_repair.hpp
/// Section 8.1 after step 5: where the sphere placement folded a patch (a thin part whose
/// one-rings reach across it is embedded mirrored), its faces point against the surface, and
/// edge swaps cannot unfold it: every swap inside a folded patch swaps one folded pair for another.
/// Not in the paper (docs/reconstruction.md, "Fold repair").
///
/// A *vertex move* takes a vertex v of a face against its corners' normals out of its star and
/// puts it into another face:
/// 1. v's star is retriangulated over its ring by ear clipping, best ear first (an ear's worth
///    is its face normal's worst dot with its corners' normals; a diagonal that is already an
///    edge of the mesh is never made);
/// 2. among the faces around v's `candidates` nearest vertices in 3-D (v's star excluded), v goes
///    into the nearest one whose three split faces each agree with their corners' normals
///    (1-to-3 split).
/// A move is made only when it lowers the number of faces against their corners' normals in the
/// faces it replaces (v's star and the split face). Moves are made in vertex order, in rounds,
/// until a round moves nothing or `rounds` is reached; single-threaded and deterministic. The
/// mesh stays a closed manifold with the same vertices (vertex v is still input point
/// point_of[v]); the faces are renumbered.

#include "onering/core/mesh.hpp"

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <span>

namespace onering {

struct FoldRepairParams {
  bool enabled = true;
  int rounds = 8;              ///< passes over the vertices of faces against their corners' normals
  std::size_t candidates = 32;  ///< nearest vertices (in 3-D) whose faces may take a moved vertex
};

struct FoldRepairReport {
  std::size_t against_before = 0;  ///< faces against their corners' normals before the moves
  std::size_t against_after = 0;   ///< ... and after
  std::size_t moved = 0;           ///< vertex moves made
  int rounds = 0;                  ///< rounds run
};

/// Faces of a mesh whose normal points against the sum of their corners' normals (vertex v's
/// normal is normals[point_of[v]]).
std::size_t count_faces_against(const Mesh& mesh, std::span<const std::uint32_t> point_of,
                                std::span<const Eigen::Vector3d> normals);

/// Moves vertices out of folded patches of a closed triangle mesh, in place (see the file comment).
/// \pre point_of.size() == mesh.n_vertices(); normals are unit and consistently oriented.
FoldRepairReport repair_folds(Mesh& mesh, std::span<const std::uint32_t> point_of,
                              std::span<const Eigen::Vector3d> normals, const FoldRepairParams& params = {});

}  // namespace onering
