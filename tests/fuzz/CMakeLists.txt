# libFuzzer targets for every reader (scripts/fuzz builds and runs them; tests/fuzz/README.md).
# Configured only with -DONERING_FUZZ=ON and CMAKE_CXX_COMPILER=clang++-14, in a build folder of
# their own: the top-level CMakeLists.txt then compiles every library with
# -fsanitize=fuzzer-no-link,address,undefined, and these executables link libFuzzer's main.
set(onering_fuzz_targets fuzz_ply_points fuzz_text_points fuzz_mesh_vertices fuzz_read_mesh fuzz_rings_ply)
foreach(t IN LISTS onering_fuzz_targets)
  add_executable(${t} ${t}.cpp)
  target_link_libraries(${t} PRIVATE onering::core onering::analysis onering_warnings)
  target_link_options(${t} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
add_custom_target(onering_fuzz DEPENDS ${onering_fuzz_targets})
