# onering::evaluation — the paper's section 7: synthetic shapes, the fitting baselines, sweeps,
# the exhaustive search, mesh cases and metrics. The CLI and the tests link it; the method never does.
add_library(onering_evaluation
  src/synthetic.cpp
  src/synthetic_patterns.cpp
  src/baselines.cpp
  src/reference_surface.cpp
  src/synthetic_sweep.cpp
  src/exhaustive_search.cpp
  src/mesh_cases.cpp
  src/contour_sampling.cpp
  src/normal_metrics.cpp
  src/estimators.cpp
)
add_library(onering::evaluation ALIAS onering_evaluation)
set_target_properties(onering_evaluation PROPERTIES EXPORT_NAME evaluation OUTPUT_NAME onering_evaluation
                      POSITION_INDEPENDENT_CODE ON)
target_include_directories(onering_evaluation PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(onering_evaluation PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(onering_evaluation
  PUBLIC onering::analysis
  PRIVATE $<BUILD_INTERFACE:onering_warnings>)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
