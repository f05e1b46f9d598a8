find_package(GTest 1.12 REQUIRED)
include(GoogleTest)

add_library(onering_test_support STATIC
  support/test_support.cpp
  support/cli_run.cpp
)
target_include_directories(onering_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(onering_test_support PUBLIC onering::evaluation GTest::gtest PRIVATE onering_warnings)

add_executable(onering_tests
  analysis/test_point_set.cpp
  analysis/test_knn_index.cpp
  analysis/test_point_io.cpp
  analysis/test_baselines.cpp
  analysis/test_synthetic.cpp
  analysis/test_one_ring.cpp
  analysis/test_ring_score.cpp
  analysis/test_shape_models.cpp
  analysis/test_analyze.cpp
  analysis/test_synthetic_sweep.cpp
  analysis/test_mesh_io.cpp
  analysis/test_mesh_cases.cpp
  analysis/test_normal_metrics.cpp
  analysis/test_bench_claims.cpp
  analysis/test_features.cpp
)
target_link_libraries(onering_tests PRIVATE onering_test_support onering::evaluation GTest::gtest_main
                      OpenMP::OpenMP_CXX onering_warnings)
# Unit tests of internals (RingScorer, the method's stages) include the libraries' src/ headers.
target_include_directories(onering_tests PRIVATE ${PROJECT_SOURCE_DIR}/libanalysis/src)
gtest_discover_tests(onering_tests DISCOVERY_TIMEOUT 60)
target_compile_definitions(onering_tests PRIVATE ONERING_DATA_DIR="${PROJECT_SOURCE_DIR}/data")  # test_bench_claims.cpp

# Open3D interop test (test_point_io.cpp): compiled only when Debian's python3 can import open3d.
execute_process(COMMAND /usr/bin/python3 -c "import open3d" RESULT_VARIABLE onering_open3d_result
                OUTPUT_QUIET ERROR_QUIET)
if(onering_open3d_result EQUAL 0)
  target_compile_definitions(onering_tests PRIVATE ONERING_OPEN3D_PYTHON="/usr/bin/python3")
endif()

# The command line, driven as a user would: exit codes, error messages, thread independence.
add_executable(onering_cli_tests cli/test_cli.cpp)
target_sources(onering_cli_tests PRIVATE cli/test_bench_synthetic.cpp)  # onering generate, bench synthetic
target_sources(onering_cli_tests PRIVATE cli/test_bench_mesh.cpp)  # bench mesh, bench noise
target_compile_definitions(onering_cli_tests PRIVATE ONERING_DATA_DIR="${PROJECT_SOURCE_DIR}/data")  # test_bench_mesh.cpp
# test_bench_synthetic.cpp checks the PNG plots only when Debian's python3 can import matplotlib.
execute_process(COMMAND /usr/bin/python3 -c "import matplotlib" RESULT_VARIABLE onering_matplotlib_result
                OUTPUT_QUIET ERROR_QUIET)
if(onering_matplotlib_result EQUAL 0)
  target_compile_definitions(onering_cli_tests PRIVATE ONERING_HAVE_MATPLOTLIB=1)
endif()
target_compile_definitions(onering_cli_tests PRIVATE ONERING_CLI="$<TARGET_FILE:onering>")
target_link_libraries(onering_cli_tests PRIVATE onering_test_support GTest::gtest_main onering_warnings)
add_dependencies(onering_cli_tests onering)
gtest_discover_tests(onering_cli_tests DISCOVERY_TIMEOUT 60)
