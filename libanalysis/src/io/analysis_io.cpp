// The analysis PLY and the one-rings PLY, over the core PLY writer and list reader.

#include "onering/analysis/io/analysis_io.hpp"

#include "onering/core/error.hpp"
#include "onering/core/io/ply.hpp"

#include <algorithm>
#include <array>
#include <string>
#include <vector>

namespace onering::io {

namespace {

/// Offsets well-formed (N + 1 entries, from 0, non-decreasing, ending at indices.size()).
void check_rings(const std::string& file, const OneRings& rings, std::size_t n) {
  require_rows(file, "one-rings", rings.size(), n);
  if (rings.offsets.front() != 0 || rings.offsets.back() != rings.indices.size() ||
      !std::is_sorted(rings.offsets.begin(), rings.offsets.end()))
    writer_argument_error(file, "one-rings: offsets are not a valid CSR index");
}

}  // namespace

void write_analysis_ply(const std::filesystem::path& file, const PointSet& points, const PointAnalysis& analysis,
                        const WriteOptions& options, const std::vector<PlyColumn>& extra) {
  const std::string name = file.string();
  const std::size_t n = points.size();
  require_rows(name, "analysis normals", analysis.normals.size(), n);
  require_rows(name, "analysis shape", analysis.shape.size(), n);
  require_rows(name, "analysis feature_size", analysis.feature_size.size(), n);
  require_rows(name, "analysis confidence", analysis.confidence.size(), n);
  require_rows(name, "analysis noise_score", analysis.noise_score.size(), n);
  require_rows(name, "analysis ring_score", analysis.ring_score.size(), n);
  check_rings(name, analysis.rings, n);

  std::vector<std::array<std::uint8_t, 3>> colours(n);
  for (std::size_t i = 0; i < n; ++i) colours[i] = shape_colour(analysis.shape[i]);
  static_assert(sizeof(ShapeClass) == 1);
  PlyElementOut vertex{"vertex", n, {}, {}};
  add_position_columns(vertex, points.positions, points.precision);
  add_normal_columns(vertex, analysis.normals);
  add_colour_columns(vertex, colours);
  vertex.columns.push_back(
      PlyColumn::of_bytes("shape", PlyType::Int32, reinterpret_cast<const std::uint8_t*>(analysis.shape.data()), 1));
  vertex.columns.push_back(PlyColumn::of_doubles("feature_size", PlyType::Float32, analysis.feature_size));
  vertex.columns.push_back(PlyColumn::of_doubles("confidence", PlyType::Float32, analysis.confidence));
  vertex.columns.push_back(PlyColumn::of_doubles("noise_score", PlyType::Float32, analysis.noise_score));
  vertex.columns.push_back(PlyColumn::of_doubles("ring_score", PlyType::Float32, analysis.ring_score));
  vertex.columns.push_back(PlyColumn::of_list_sizes("ring_size", analysis.rings.offsets));
  for (const PlyColumn& c : extra) {
    if (std::any_of(vertex.columns.begin(), vertex.columns.end(), [&](const PlyColumn& x) { return x.name == c.name; }))
      writer_argument_error(name, "extra column name '" + c.name + "' is used twice");
    vertex.columns.push_back(c);
  }
  write_ply(file, {vertex}, options);
}

void write_rings_ply(const std::filesystem::path& file, const PointSet& points, const PointAnalysis& analysis,
                     const WriteOptions& options) {
  const std::string name = file.string();
  const std::size_t n = points.size();
  require_rows(name, "analysis normals", analysis.normals.size(), n);
  check_rings(name, analysis.rings, n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto ring = analysis.rings.ring(i);
    if (ring.size() > 255)
      writer_argument_error(name, "ring " + std::to_string(i) + " has " + std::to_string(ring.size()) +
                             " entries; the rings file stores at most 255 (uchar count)");
    for (const std::uint32_t j : ring)
      if (j >= n) writer_argument_error(name, "ring " + std::to_string(i) + ": index " + std::to_string(j) + " out of range");
  }
  PlyElementOut vertex{"vertex", n, {}, {}};
  add_position_columns(vertex, points.positions, points.precision);
  add_normal_columns(vertex, analysis.normals);
  PlyElementOut onering{"onering", n, {}, {}};
  onering.list.offsets = analysis.rings.offsets.data();
  onering.list.indices = analysis.rings.indices.data();
  if (analysis.rings.indices.empty()) {  // an element of empty lists still has its list property
    static const std::uint32_t kNone = 0;
    onering.list.indices = &kNone;
  }
  write_ply(file, {vertex, onering}, options);
}

RingsFile read_rings_ply(const std::filesystem::path& file) {
  PlyPointsAndLists in = read_ply_points_and_lists(file, "onering", {"vertex_indices"},
                                                   "header: no 'onering' element (not a one-rings file)");
  if (in.lists() != in.points.size())
    throw InputError(file.string() + ": header: element onering count " + std::to_string(in.lists()) +
                     " but element vertex count " + std::to_string(in.points.size()));
  RingsFile out;
  out.points = std::move(in.points);
  out.rings.offsets = std::move(in.offsets);
  out.rings.indices = std::move(in.indices);
  return out;
}

}  // namespace onering::io
