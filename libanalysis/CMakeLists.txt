# The analysis house: the shared core, the method, and its evaluation, three targets.
add_subdirectory(core)

# onering::analysis — the method of sections 3-6: per-point normals, one-rings, shape classes.
onering_add_library(onering_analysis analysis
  src/params.cpp
  src/params_table.cpp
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
  src/method/misfit_fallback.cpp
  src/method/local_fit.cpp
  src/method/noise_refit.cpp
  src/method/low_noise.cpp
  src/method/gap_jet.cpp
  src/method/slice_normal.cpp
  src/method/flat_refit.cpp
  src/analyze.cpp
  src/io/analysis_io.cpp
)
target_link_libraries(onering_analysis PUBLIC onering::core)

add_subdirectory(evaluation)
