#pragma once
/// \file io/point_io.hpp
/// Reading point sets and writing per-point results.
///
/// Read: PLY (ascii, binary_little_endian, binary_big_endian; vertex x y z as float or double,
/// optional nx ny nz; every other property and element skipped), XYZ / XYZN / PTS / PWN / TXT
/// text (separators: spaces, tabs or commas; 3 columns = positions, 6 = positions + normals,
/// decided by content), and the vertices of OFF and OBJ meshes.
/// Write: PLY, binary little-endian by default, with standard property names
/// (x y z, nx ny nz, red green blue) so MeshLab, CloudCompare and Open3D read it.
/// All writers write to a temporary file beside the target and rename it, so a failed write
/// never leaves a partial file. Errors throw InputError with "FILE: element: problem".

#include "onering/core/point_set.hpp"

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace onering::io {

struct ReadOptions {
  /// Drop points with a NaN or infinite coordinate (reported in ReadResult::dropped_invalid)
  /// instead of rejecting the file.
  bool drop_invalid = false;
};

struct ReadResult {
  PointSet points;
  std::size_t dropped_invalid = 0;  ///< points dropped because of NaN/Inf (only with drop_invalid)
  std::string format;               ///< "ply-ascii", "ply-binary-le", "ply-binary-be", "xyz", "xyzn", "off", "obj"
};

/// Reads a point set; the format comes from the extension (.ply .xyz .xyzn .pts .pwn .txt .csv
/// .off .obj, case-insensitive) and, for text, the column count from the content.
/// \throws InputError for a missing/empty file, unknown extension, truncated or malformed data,
///         element counts that do not match, non-numeric tokens, NaN/Inf (unless drop_invalid).
ReadResult read_points(const std::filesystem::path& file, const ReadOptions& options = {});

/// One named per-point scalar column of a PLY file.
struct ScalarColumn {
  enum class Type : std::uint8_t { Int32, Float32, Float64 };
  std::string name;
  Type type = Type::Float32;
  std::vector<double> values;  ///< N values (Int32 columns hold integers)
};

/// What to write per point. Only `positions` is required; empty vectors are left out.
struct PointTable {
  const std::vector<Eigen::Vector3d>* positions = nullptr;  ///< N positions
  Precision precision = Precision::Float64;                 ///< "float" or "double" for x y z
  const std::vector<Eigen::Vector3d>* normals = nullptr;    ///< N normals (written as float), or null
  std::vector<std::array<std::uint8_t, 3>> colours;         ///< N colours, or empty
  std::vector<ScalarColumn> scalars;                        ///< each N values
};

struct WriteOptions {
  bool ascii = false;  ///< ASCII PLY instead of binary little-endian
};

/// Writes a vertex-only PLY. \throws InputError when the file cannot be written.
void write_point_ply(const std::filesystem::path& file, const PointTable& table, const WriteOptions& options = {});

/// Positions and normals only (the baselines' output).
void write_normals_ply(const std::filesystem::path& file, const PointSet& points,
                       const std::vector<Eigen::Vector3d>& normals, const WriteOptions& options = {});

/// A process-wide check that every writer of the library runs before it creates its file: when
/// the hook throws, the exception propagates and the target is left as it was. The command-line
/// tool uses it to stop at SIGINT/SIGTERM before any output exists (docs/robustness.md). Null (the
/// default) checks nothing; set it before writers run on other threads.
using BeforeWriteHook = void (*)();
void set_before_write_hook(BeforeWriteHook hook);
/// Runs the hook, if one is set: for writers outside the library.
void before_write();

}  // namespace onering::io
