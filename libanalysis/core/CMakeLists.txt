# onering::core — what every library of the project uses: the point set, errors, run control and
# the parallel loop, the seeded RNG, k-nearest neighbours, the mesh type and the winding number of
# triangles, and file I/O for points and meshes (docs/architecture.md says why kNN and I/O live
# here).
onering_add_library(onering_core core
  src/error.cpp
  src/point_set.cpp
  src/knn_index.cpp
  src/param_table.cpp
  src/winding_tree.cpp
  src/mesh.cpp
  src/openmesh_messages.cpp
  src/io/point_io.cpp
  src/io/ply.cpp
  src/io/text_formats.cpp
  src/io/mesh_io.cpp
)
# Eigen, OpenMesh (the Mesh type) and OpenMP (parallel_for.hpp) appear in public headers.
target_link_libraries(onering_core
  PUBLIC Eigen3::Eigen OpenMeshCore OpenMP::OpenMP_CXX
  PRIVATE nanoflann::nanoflann)
