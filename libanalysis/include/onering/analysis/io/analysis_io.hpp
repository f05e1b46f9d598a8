#pragma once
/// \file io/analysis_io.hpp
/// The analysis' own files: the per-point analysis PLY and the one-rings PLY
/// (docs/file-formats.md). Written with the project's PLY writer (onering/core/io/ply.hpp).

#include "onering/analysis/point_analysis.hpp"
#include "onering/core/io/ply.hpp"
#include "onering/core/io/point_io.hpp"
#include "onering/core/point_set.hpp"

#include <filesystem>

namespace onering::io {

/// The analysis output: x y z (input precision), nx ny nz, red green blue (class colour), and
/// the scalars shape, feature_size, confidence, noise_score, ring_score, ring_size, then any
/// `extra` columns (e.g. the orientation's `oriented` flag).
/// \throws ParameterError when an array's length is not N; InputError when the file cannot be written.
void write_analysis_ply(const std::filesystem::path& file, const PointSet& points, const PointAnalysis& analysis,
                        const WriteOptions& options = {}, const std::vector<PlyColumn>& extra = {});

/// The one-rings file: a PLY with `element vertex N` (x y z nx ny nz) followed by
/// `element onering N` with `property list uchar int vertex_indices`, ring i belonging to
/// vertex i. Tools that do not know the `onering` element skip it.
void write_rings_ply(const std::filesystem::path& file, const PointSet& points, const PointAnalysis& analysis,
                     const WriteOptions& options = {});

/// A one-rings file read back.
struct RingsFile {
  PointSet points;  ///< positions and normals
  OneRings rings;   ///< one ring per point
};

/// Reads a file written by write_rings_ply (ascii or binary).
/// \throws InputError when the file is malformed or a ring index is out of range.
RingsFile read_rings_ply(const std::filesystem::path& file);

}  // namespace onering::io
