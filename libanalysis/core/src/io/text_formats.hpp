#pragma once
// Private: readers for the text point formats and for the vertices of OFF and OBJ meshes
// (see docs/file-formats.md for the exact rules).

#include "onering/core/io/point_io.hpp"

#include <string>
#include <string_view>

namespace onering::io::detail {

/// XYZ / XYZN / PTS / PWN / TXT / CSV: 3 or 6 numeric columns separated by spaces, tabs or commas;
/// an optional first line holding only the point count; with `csv`, an optional column-name line.
ReadResult read_text_points(const std::string& file, std::string_view data, bool csv, const ReadOptions& options);

/// The vertex list of an OFF (also COFF, NOFF, CNOFF) mesh; faces are not read.
ReadResult read_off_vertices(const std::string& file, std::string_view data, const ReadOptions& options);

/// The `v x y z` lines of an OBJ file; every other line is ignored.
ReadResult read_obj_vertices(const std::string& file, std::string_view data, const ReadOptions& options);

}  // namespace onering::io::detail
