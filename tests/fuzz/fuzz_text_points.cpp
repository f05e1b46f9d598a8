// libFuzzer target: io::read_points on the text formats (.xyz .xyzn .pts .pwn .txt .csv).
// The first byte chooses the extension (bits 0-2) and ReadOptions::drop_invalid (bit 3).

#include "fuzz_common.hpp"

#include "onering/core/io/point_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const char* const kExt[] = {".xyz", ".xyzn", ".pts", ".pwn", ".txt", ".csv", ".csv", ".xyz"};
  onering::io::ReadOptions o;
  o.drop_invalid = (data[0] & 8) != 0;
  const auto file = onering::fuzz::write_scratch(kExt[data[0] & 7], data + 1, size - 1);
  onering::fuzz::only_input_errors([&] {
    const onering::io::ReadResult r = onering::io::read_points(file, o);
    onering::fuzz::check_points(r.points);
    if (r.format != "xyz" && r.format != "xyzn") onering::fuzz::finding("format is not xyz/xyzn");
    if ((r.format == "xyzn") != r.points.has_normals()) onering::fuzz::finding("xyzn without normals");
  });
  return 0;
}
