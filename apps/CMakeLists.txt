# The onering command-line tool: main.cpp holds the subcommand table (the only CLI11 user),
# each cmd_<name>.cpp the thin glue of one subcommand over the libraries.
add_executable(onering
  onering/main.cpp
  onering/progress.cpp
  onering/cmd_common.cpp
  onering/analysis_input.cpp
  onering/cmd_analyze.cpp
  onering/cmd_normals.cpp
  onering/cmd_smooth.cpp
  onering/cmd_soup.cpp
  onering/cmd_bench_smooth.cpp
  onering/cmd_info.cpp
  onering/cmd_bench.cpp
  onering/cmd_generate.cpp
  onering/cmd_bench_synthetic.cpp
  onering/cmd_bench_mesh.cpp
  onering/cmd_bench_noise.cpp
  onering/cmd_bench_orient.cpp
  onering/bench_report.cpp
  onering/bench_scoring.cpp
  onering/cmd_reconstruct.cpp
  onering/cmd_bench_reconstruct.cpp
  onering/reconstruct_report.cpp
)
target_compile_definitions(onering PRIVATE ONERING_VERSION="${PROJECT_VERSION}")
target_compile_definitions(onering PRIVATE ONERING_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")  # plot scripts, peers
target_compile_definitions(onering PRIVATE ONERING_SOURCE_DIR="${PROJECT_SOURCE_DIR}")  # bench orient: ../shared/peers
target_link_libraries(onering PRIVATE onering::analysis onering::evaluation onering::reconstruct CLI11::CLI11 OpenMP::OpenMP_CXX onering_warnings)
if(ONERING_WITH_CGAL)  # onering repair and bench repair, and CGAL's jet smoothing in bench smooth
  target_sources(onering PRIVATE onering/cmd_repair.cpp onering/cmd_bench_repair.cpp)
  target_compile_definitions(onering PRIVATE ONERING_WITH_CGAL=1)
  target_link_libraries(onering PRIVATE onering::repair)
endif()
