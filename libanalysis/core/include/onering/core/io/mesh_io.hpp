#pragma once
/// \file io/mesh_io.hpp
/// Reading and writing triangle meshes (docs/file-formats.md, "Meshes").
///
/// Read: OFF, PLY (ascii or binary) and OBJ. Faces are read by OpenMesh's readers; vertices
/// also by our own point reader (io::read_points), which gives them in double precision
/// (OpenMesh 9's readers parse floats) and names the line of malformed vertex data; the two
/// must agree. Polygons are fan-triangulated; vertex indices and order are the file's, also for
/// non-manifold input (OpenMesh's vertex copies for non-manifold faces are not used).
/// Write: PLY (binary little-endian or ascii), OFF (NOFF with normals), OBJ and binary STL, by
/// extension. Coordinates keep the soup's precision (shortest round-trip text, or double in
/// binary PLY); STL stores float32 by definition. Atomic, like every writer (point_io.hpp).

#include "onering/core/io/point_io.hpp"
#include "onering/core/mesh.hpp"

#include <Eigen/Core>

#include <filesystem>
#include <vector>

namespace onering::io {

/// Reads a triangle mesh from an OFF, PLY or OBJ file (by extension, case-insensitive).
/// '#' comments in ASCII OFF files are removed before OpenMesh reads them (its OFF reader does
/// not skip them). OpenMesh's messages are captured, not printed.
/// \throws InputError "FILE: problem" (one line) for a missing or unreadable file, an
///         unsupported extension, a file that either reader cannot parse, a face that refers to a
///         vertex that does not exist, fewer faces than the header declares, a NaN or infinite
///         coordinate, or a mesh without faces.
TriangleSoup read_mesh(const std::filesystem::path& file);

struct MeshWriteOptions {
  bool ascii = false;  ///< PLY only: ASCII instead of binary little-endian
  /// V unit vertex normals to write (PLY nx ny nz, OFF as NOFF, OBJ vn), or null for none.
  const std::vector<Eigen::Vector3d>* vertex_normals = nullptr;
};

/// The mesh formats write_mesh knows, by extension: ".ply", ".off", ".obj", ".stl".
bool is_mesh_extension(const std::filesystem::path& file);

/// Writes the soup as a mesh file chosen by extension (.ply .off .obj .stl, case-insensitive).
/// \throws InputError for an unknown extension or a file that cannot be written; ParameterError
///         when a face index or the normals' count does not match the positions.
void write_mesh(const std::filesystem::path& file, const TriangleSoup& soup, const MeshWriteOptions& options = {});

/// Writes a Mesh: its vertices in handle order, its faces, and (when `with_normals`) its vertex
/// normals, which the caller has set (e.g. Mesh::update_normals()). Positions in `precision`.
void write_mesh(const std::filesystem::path& file, const Mesh& mesh, bool with_normals,
                Precision precision = Precision::Float64, bool ascii = false);

}  // namespace onering::io
