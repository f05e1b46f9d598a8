// onering info FILE: what a point file or a one-rings file holds.

#include "cmd_common.hpp"
#include "commands.hpp"

#include "onering/analysis/io/analysis_io.hpp"
#include "onering/core/point_set.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>

namespace onering::cli {

namespace {
bool is_rings_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string head(4096, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  const auto end = head.find("end_header");
  return head.rfind("ply", 0) == 0 && head.find("element onering") < end;
}

void print_points(const PointSet& p) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto& q : p.positions) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  std::printf("points      %zu\n", p.size());
  std::printf("coordinates %s\n", p.precision == Precision::Float32 ? "float" : "double");
  std::printf("normals     %s\n", p.has_normals() ? "yes" : "no");
  if (p.size() > 0) {
    std::printf("bounding box [%.9g %.9g %.9g] .. [%.9g %.9g %.9g], diagonal %.6g\n", lo.x(), lo.y(), lo.z(), hi.x(),
                hi.y(), hi.z(), (hi - lo).norm());
    const DuplicateMerge m = merge_exact_duplicates(p.positions);
    std::printf("exact duplicates %zu\n", m.duplicates());
  }
}
}  // namespace

int run_info(const InfoOptions& o) {
  if (is_rings_file(o.input)) {
    const io::RingsFile r = io::read_rings_ply(o.input);
    std::printf("file        %s (one-rings)\n", o.input.string().c_str());
    print_points(r.points);
    std::size_t empty = 0, total = 0, largest = 0;
    for (std::size_t i = 0; i < r.rings.size(); ++i) {
      const std::size_t s = r.rings.ring(i).size();
      empty += s == 0;
      total += s;
      largest = std::max(largest, s);
    }
    std::printf("one-rings   %zu, mean size %.2f, largest %zu, empty %zu\n", r.rings.size(),
                r.rings.size() ? static_cast<double>(total) / static_cast<double>(r.rings.size()) : 0.0, largest,
                empty);
    return kOk;
  }
  const io::ReadResult r = read_input(o.input, false, true);
  std::printf("file        %s (%s)\n", o.input.string().c_str(), r.format.c_str());
  print_points(r.points);
  return kOk;
}

}  // namespace onering::cli
