# onering::repair — the volumetric repair of the one-ring soup by CGAL's 3D alpha wrapping, and
# CGAL's jet smoothing as a benchmark comparison. CGAL's Alpha_wrap_3 is GPL-3+, so this target
# is optional (ONERING_WITH_CGAL) and only it includes CGAL.
onering_add_library(onering_repair repair
  src/repair.cpp
  src/cgal_baselines.cpp
)
target_compile_definitions(onering_repair PRIVATE CGAL_DISABLE_ROUNDING_MATH_CHECK)
target_link_libraries(onering_repair PUBLIC onering::core PRIVATE CGAL::CGAL)
