// libFuzzer target: io::read_points on the vertices of OFF and OBJ meshes.
// The first byte chooses .off or .obj (bit 0) and ReadOptions::drop_invalid (bit 1).

#include "fuzz_common.hpp"

#include "onering/core/io/point_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  onering::io::ReadOptions o;
  o.drop_invalid = (data[0] & 2) != 0;
  const bool off = (data[0] & 1) == 0;
  const auto file = onering::fuzz::write_scratch(off ? ".off" : ".obj", data + 1, size - 1);
  onering::fuzz::only_input_errors([&] {
    const onering::io::ReadResult r = onering::io::read_points(file, o);
    onering::fuzz::check_points(r.points);
    if (r.format != (off ? "off" : "obj")) onering::fuzz::finding("wrong format name");
  });
  return 0;
}
