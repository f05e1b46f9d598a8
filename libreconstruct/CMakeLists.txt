# onering::reconstruct — section 8 on the one-rings: the neighbourhood graph, outward
# orientation, one-ring filtering, the one-ring triangle soup, and the watertight genus-0
# reconstruction by spherical embedding. The volumetric repair (CGAL, GPL-3+) is a target of its
# own below, built only with ONERING_WITH_CGAL.
onering_add_library(onering_reconstruct reconstruct
  src/neighbourhood_graph.cpp
  # the outward orientation, one file per step (orientation/state.hpp)
  src/orientation.cpp
  src/orientation/edge_votes.cpp
  src/orientation/propagation.cpp
  src/orientation/outward.cpp
  src/orientation/visibility.cpp
  src/orientation/single_points.cpp
  src/orientation/confidence.cpp
  src/orientation_params.cpp
  src/min_cut.cpp
  src/graph_reach.cpp
  src/filtering.cpp
  src/triangle_soup.cpp
  # the spherical embedding of section 8.1, one file per step (spherical_embedding.hpp)
  src/embedding_input.cpp
  src/disk_growing.cpp
  src/isomap_equator.cpp
  src/sphere_placement.cpp
  src/mesh_assembly.cpp
  src/edge_swaps.cpp
  src/fold_repair.cpp
  src/spherical_embedding.cpp
)
target_link_libraries(onering_reconstruct PUBLIC onering::analysis)
# Qhull's C++ headers do not compile as C++20 with g++ 12 (DEPENDENCIES.md): the one file that
# includes them is C++17, in an object library whose objects go into onering_reconstruct.
add_library(onering_reconstruct_hull OBJECT src/convex_hull.cpp)
set_target_properties(onering_reconstruct_hull PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON
                      CXX_EXTENSIONS OFF POSITION_INDEPENDENT_CODE ON)
target_include_directories(onering_reconstruct_hull PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include
                           ${PROJECT_SOURCE_DIR}/libanalysis/core/include)
target_link_libraries(onering_reconstruct_hull PRIVATE Eigen3::Eigen Qhull::qhullcpp onering_warnings)
target_sources(onering_reconstruct PRIVATE $<TARGET_OBJECTS:onering_reconstruct_hull>)
target_link_libraries(onering_reconstruct PRIVATE Qhull::qhullcpp Spectra::Spectra)

if(ONERING_WITH_CGAL)
  add_subdirectory(repair)
endif()
