find_package(GTest 1.12 REQUIRED)
include(GoogleTest)

add_library(onering_test_support STATIC
  support/test_support.cpp
  support/cli_run.cpp
)
target_include_directories(onering_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_link_libraries(onering_test_support PUBLIC onering::evaluation GTest::gtest PRIVATE onering_warnings)

add_executable(onering_tests
  # core: point set, kNN, point and mesh I/O, the mesh type
  core/test_point_set.cpp
  core/test_knn_index.cpp
  core/test_winding_tree.cpp
  core/test_point_io.cpp
  core/test_mesh_io.cpp
  core/test_mesh.cpp
  core/test_reader_fuzz_findings.cpp  # what scripts/fuzz found in the readers (issue 14)
  # analysis: the method
  analysis/test_one_ring.cpp
  analysis/test_ring_score.cpp
  analysis/test_shape_models.cpp
  analysis/test_analyze.cpp
  analysis/test_features.cpp
  analysis/test_noise_refit.cpp
  analysis/test_low_noise.cpp  # issue 12
  analysis/test_gap_jet.cpp
  analysis/test_slice_normal.cpp
  analysis/test_misfit_fallback.cpp  # issue 13, claim (d)
  analysis/test_face_points.cpp  # issue 13, claim (d)
  analysis/test_flat_refit.cpp  # issue 12, bench noise on flat points
  # evaluation: synthetic suite, baselines, sweeps, mesh cases, metrics, the real-data claim
  evaluation/test_baselines.cpp
  evaluation/test_synthetic.cpp
  evaluation/test_synthetic_sweep.cpp
  evaluation/test_mesh_cases.cpp
  evaluation/test_normal_metrics.cpp
  evaluation/test_bench_claims.cpp
  evaluation/test_surface_distance.cpp
  evaluation/test_orientation_metrics.cpp
  evaluation/test_outer_boundary.cpp
)
target_link_libraries(onering_tests PRIVATE onering_test_support onering::evaluation GTest::gtest_main
                      OpenMP::OpenMP_CXX onering_warnings)
# Unit tests of internals (RingScorer, the method's stages) include the libraries' src/ headers.
target_include_directories(onering_tests PRIVATE ${PROJECT_SOURCE_DIR}/libanalysis/src)
gtest_discover_tests(onering_tests DISCOVERY_TIMEOUT 60)
target_compile_definitions(onering_tests PRIVATE ONERING_DATA_DIR="${PROJECT_SOURCE_DIR}/data")  # evaluation/test_bench_claims.cpp

# Open3D interop test (core/test_point_io.cpp): compiled only when Debian's python3 can import open3d.
execute_process(COMMAND /usr/bin/python3 -c "import open3d" RESULT_VARIABLE onering_open3d_result
                OUTPUT_QUIET ERROR_QUIET)
if(onering_open3d_result EQUAL 0)
  target_compile_definitions(onering_tests PRIVATE ONERING_OPEN3D_PYTHON="/usr/bin/python3")
endif()

# libreconstruct: section 8 (orientation, filtering, soup, repair, spherical embedding).
add_executable(onering_reconstruct_tests
  reconstruct/test_neighbourhood_graph.cpp
  reconstruct/test_orientation.cpp
  reconstruct/test_min_cut.cpp
  reconstruct/test_graph_reach.cpp
  reconstruct/test_filtering.cpp
  reconstruct/test_triangle_soup.cpp
  # -- further libreconstruct tests are listed below this line --
  # the spherical embedding of section 8.1, one file per step, and the whole (embedding_cases: shared inputs)
  reconstruct/embedding_cases.cpp
  reconstruct/test_embedding_input.cpp
  reconstruct/test_disk_growing.cpp
  reconstruct/test_isomap_equator.cpp
  reconstruct/test_sphere_placement.cpp
  reconstruct/test_convex_hull.cpp
  reconstruct/test_edge_swaps.cpp
  reconstruct/test_fold_repair.cpp
  reconstruct/test_spherical_embedding.cpp
)
target_link_libraries(onering_reconstruct_tests PRIVATE onering_test_support onering::reconstruct onering::evaluation GTest::gtest_main
                      OpenMP::OpenMP_CXX onering_warnings)
target_include_directories(onering_reconstruct_tests PRIVATE ${PROJECT_SOURCE_DIR}/libreconstruct/src)
target_compile_definitions(onering_reconstruct_tests PRIVATE ONERING_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
gtest_discover_tests(onering_reconstruct_tests DISCOVERY_TIMEOUT 60)
if(ONERING_WITH_CGAL)  # the volumetric repair: its own executable, since only it links CGAL's target
  add_executable(onering_repair_tests reconstruct/test_repair.cpp)
  target_link_libraries(onering_repair_tests PRIVATE onering_test_support onering::reconstruct onering::repair
                        onering::evaluation GTest::gtest_main onering_warnings)
  gtest_discover_tests(onering_repair_tests DISCOVERY_TIMEOUT 60)
endif()

# The command line, driven as a user would: exit codes, error messages, thread independence.
add_executable(onering_cli_tests cli/test_cli.cpp)
target_sources(onering_cli_tests PRIVATE cli/test_bench_synthetic.cpp)  # onering generate, bench synthetic
target_sources(onering_cli_tests PRIVATE cli/test_bench_mesh.cpp)  # bench mesh, bench noise
target_sources(onering_cli_tests PRIVATE cli/test_robustness.cpp)  # issue 14: degenerate input, interrupts, progress
if(ONERING_WITH_CGAL)
  target_compile_definitions(onering_cli_tests PRIVATE ONERING_TEST_WITH_REPAIR=1)  # test_robustness.cpp
endif()
target_sources(onering_cli_tests PRIVATE cli/test_reconstruct_cli.cpp)  # reconstruct, bench reconstruct
target_sources(onering_cli_tests PRIVATE cli/test_bench_orient.cpp)  # bench orient
target_compile_definitions(onering_cli_tests PRIVATE ONERING_DATA_DIR="${PROJECT_SOURCE_DIR}/data")  # test_bench_mesh.cpp
# test_bench_synthetic.cpp checks the PNG plots only when Debian's python3 can import matplotlib.
execute_process(COMMAND /usr/bin/python3 -c "import matplotlib" RESULT_VARIABLE onering_matplotlib_result
                OUTPUT_QUIET ERROR_QUIET)
if(onering_matplotlib_result EQUAL 0)
  target_compile_definitions(onering_cli_tests PRIVATE ONERING_HAVE_MATPLOTLIB=1)
endif()
target_compile_definitions(onering_cli_tests PRIVATE ONERING_CLI="$<TARGET_FILE:onering>")
if(ONERING_SANITIZE)  # the contract's 60 s is the release build's (test_robustness.cpp)
  target_compile_definitions(onering_cli_tests PRIVATE ONERING_SANITIZED_BUILD=1)
endif()
target_link_libraries(onering_cli_tests PRIVATE onering_test_support GTest::gtest_main onering_warnings)
add_dependencies(onering_cli_tests onering)
# CleanSphere holds every command to issue 14's 60 s for 60k points, a wall-clock budget: `smooth`
# (11 analyses) takes about 46 s alone on the 2-core machine and 80 s beside another test, so
# those cases run alone.
gtest_discover_tests(onering_cli_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "-Commands/CleanSphere.*")
gtest_discover_tests(onering_cli_tests DISCOVERY_TIMEOUT 60 TEST_FILTER "Commands/CleanSphere.*"
                     PROPERTIES RUN_SERIAL TRUE)

# find_package(onering COMPONENTS ...) from a separate project, against an installed copy.
add_test(NAME Package.FindPackageFromASeparateProject
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/package/run.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}/data/kitten.xyz)
set_tests_properties(Package.FindPackageFromASeparateProject PROPERTIES TIMEOUT 600
                     PASS_REGULAR_EXPRESSION "5210 points, mean confidence.*sphere: 2000 vertices, Euler characteristic 2")
