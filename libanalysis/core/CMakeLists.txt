# onering::core — what every library of the project uses: the point set, errors, run control and
# the parallel loop, the seeded RNG, k-nearest neighbours, the mesh type, and file I/O for points
# and meshes (docs/architecture.md says why kNN and I/O live here).
add_library(onering_core
  src/error.cpp
  src/point_set.cpp
  src/knn_index.cpp
  src/mesh.cpp
  src/openmesh_messages.cpp
  src/io/point_io.cpp
  src/io/ply.cpp
  src/io/text_formats.cpp
  src/io/mesh_io.cpp
)
add_library(onering::core ALIAS onering_core)
set_target_properties(onering_core PROPERTIES EXPORT_NAME core OUTPUT_NAME onering_core POSITION_INDEPENDENT_CODE ON)
target_include_directories(onering_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(onering_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_features(onering_core PUBLIC cxx_std_20)
# Eigen, OpenMesh (the Mesh type) and OpenMP (parallel_for.hpp) appear in public headers.
target_link_libraries(onering_core
  PUBLIC Eigen3::Eigen OpenMeshCore OpenMP::OpenMP_CXX
  PRIVATE nanoflann::nanoflann $<BUILD_INTERFACE:onering_warnings>)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
