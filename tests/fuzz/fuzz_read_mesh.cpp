// libFuzzer target: io::read_mesh (faces through OpenMesh's readers, vertices through ours) on
// OFF, OBJ and PLY files. The first byte chooses the extension (0: .off, 1: .obj, 2-3: .ply).

#include "fuzz_common.hpp"

#include "onering/core/io/mesh_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const char* const kExt[] = {".off", ".obj", ".ply", ".ply"};
  const auto file = onering::fuzz::write_scratch(kExt[data[0] & 3], data + 1, size - 1);
  onering::fuzz::only_input_errors([&] {
    const onering::TriangleSoup s = onering::io::read_mesh(file);
    if (s.faces.empty()) onering::fuzz::finding("read_mesh succeeded without faces");
    for (const auto& f : s.faces)
      for (const std::uint32_t v : f)
        if (v >= s.positions.size()) onering::fuzz::finding("face index out of range");
    for (const auto& x : s.positions)
      if (!x.allFinite()) onering::fuzz::finding("a non-finite vertex was returned");
  });
  return 0;
}
