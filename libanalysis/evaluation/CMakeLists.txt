# onering::evaluation — the paper's section 7: synthetic shapes, the fitting baselines, sweeps,
# the exhaustive search, mesh cases and metrics. The CLI and the tests link it; the method never does.
onering_add_library(onering_evaluation evaluation
  src/synthetic.cpp
  src/synthetic_patterns.cpp
  src/baselines.cpp
  src/reference_surface.cpp
  src/surface_distance.cpp
  src/orientation_metrics.cpp
  src/outer_boundary.cpp
  src/solids.cpp
  src/synthetic_sweep.cpp
  src/exhaustive_search.cpp
  src/mesh_cases.cpp
  src/contour_sampling.cpp
  src/normal_metrics.cpp
  src/estimators.cpp
)
target_link_libraries(onering_evaluation PUBLIC onering::analysis)
