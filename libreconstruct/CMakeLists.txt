# onering::reconstruct — section 8 on the one-rings: the neighbourhood graph, outward
# orientation, one-ring filtering, the one-ring triangle soup, and the watertight genus-0
# reconstruction by spherical embedding. The volumetric repair (CGAL, GPL-3+) is a target of its
# own below, built only with ONERING_WITH_CGAL.
onering_add_library(onering_reconstruct reconstruct
  src/neighbourhood_graph.cpp
  src/orientation.cpp
)
target_link_libraries(onering_reconstruct PUBLIC onering::analysis)
