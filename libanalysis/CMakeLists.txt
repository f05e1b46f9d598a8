# The analysis house: the shared core, the method, and its evaluation, three targets.
add_subdirectory(core)

# onering::analysis — the method of sections 3-6: per-point normals, one-rings, shape classes.
add_library(onering_analysis
  src/params.cpp
  src/point_analysis.cpp
  src/neighbourhood.cpp
  src/one_ring.cpp
  src/normal_from_ring.cpp
  src/ring_score.cpp
  src/shape_models.cpp
  src/feature_models.cpp
  src/ring_scorer.cpp
  src/confidence.cpp
  src/local_frame.cpp
  # the per-point method, one file per stage of figure 2 (src/method/search_state.hpp)
  src/method/point_search.cpp
  src/method/initial_pairs.cpp
  src/method/ring_optimisation.cpp
  src/method/model_choice.cpp
  src/method/feature_search.cpp
  src/method/final_choice.cpp
  src/method/adaptive_retry.cpp
  src/analyze.cpp
  src/io/analysis_io.cpp
)
add_library(onering::analysis ALIAS onering_analysis)
set_target_properties(onering_analysis PROPERTIES EXPORT_NAME analysis OUTPUT_NAME onering_analysis
                      POSITION_INDEPENDENT_CODE ON)
target_include_directories(onering_analysis PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(onering_analysis PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(onering_analysis
  PUBLIC onering::core
  PRIVATE $<BUILD_INTERFACE:onering_warnings>)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

add_subdirectory(evaluation)
