// libFuzzer target: io::read_rings_ply, the one-rings file (ascii or binary PLY with an
// `onering` list element). The whole input is the file.

#include "fuzz_common.hpp"

#include "onering/analysis/io/analysis_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = onering::fuzz::write_scratch(".ply", data, size);
  onering::fuzz::only_input_errors([&] {
    const onering::io::RingsFile r = onering::io::read_rings_ply(file);
    onering::fuzz::check_points(r.points);
    const auto& o = r.rings.offsets;
    if (o.size() != r.points.size() + 1 || o.front() != 0 || o.back() != r.rings.indices.size())
      onering::fuzz::finding("ring offsets are not a CSR index over the points");
    for (std::size_t i = 0; i + 1 < o.size(); ++i)
      if (o[i] > o[i + 1]) onering::fuzz::finding("ring offsets decrease");
    for (const std::uint32_t j : r.rings.indices)
      if (j >= r.points.size()) onering::fuzz::finding("ring index out of range");
  });
  return 0;
}
