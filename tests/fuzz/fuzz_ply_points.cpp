// libFuzzer target: io::read_points on a .ply file (ascii, binary little- and big-endian).
// The first byte chooses ReadOptions::drop_invalid; the rest is the file.

#include "fuzz_common.hpp"

#include "onering/core/io/point_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  onering::io::ReadOptions o;
  o.drop_invalid = (data[0] & 1) != 0;
  const auto file = onering::fuzz::write_scratch(".ply", data + 1, size - 1);
  onering::fuzz::only_input_errors([&] {
    const onering::io::ReadResult r = onering::io::read_points(file, o);
    onering::fuzz::check_points(r.points);
    if (r.format.rfind("ply-", 0) != 0) onering::fuzz::finding("format is not ply-*");
  });
  return 0;
}
