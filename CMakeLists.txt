cmake_minimum_required(VERSION 3.25)
project(onering VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Shape classification and normal estimation for non-uniformly sampled, noisy point data")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ONERING_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ONERING_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(ONERING_FUZZ "Build the libFuzzer targets of the readers (tests/fuzz; clang++-14, a build folder of its own)" OFF)
option(ONERING_WERROR "Treat warnings as errors" OFF)
option(ONERING_WITH_CGAL "Build the volumetric repair (CGAL 3D alpha wrapping, GPL-3+) and `onering repair`" ON)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# One find_package per dependency, with the calls verified on Debian 12 (bookworm) packages.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nanoflann 1.4 REQUIRED)
find_package(OpenMesh REQUIRED)
find_package(OpenMP REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(Qhull 8.0 REQUIRED)     # Qhull 2020.2 reports its library version, 8.0.2
find_package(Spectra 1.0 REQUIRED)
if(ONERING_WITH_CGAL)
  find_package(CGAL REQUIRED)
endif()

# Warnings for our own targets only (third-party headers are included as SYSTEM by their imported targets).
add_library(onering_warnings INTERFACE)
target_compile_options(onering_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
  # OpenMesh 9.0's PropertyT<VectorT>::push_back trips GCC 12 at -O3 (DEPENDENCIES.md).
  $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
if(ONERING_WERROR)
  target_compile_options(onering_warnings INTERFACE -Werror)
endif()
if(ONERING_SANITIZE)
  # Every UBSan report is fatal, so that undefined behaviour fails the test that hit it.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined)
endif()
if(ONERING_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ONERING_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  # Coverage instrumentation and sanitizers for all code; the fuzz targets link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)  # before the libraries: their install rules use it
include(cmake/OneringLibrary.cmake)
add_subdirectory(libanalysis)
add_subdirectory(libreconstruct)
add_subdirectory(apps)

if(ONERING_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ONERING_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# Install + package config, so that another project can find_package(onering COMPONENTS ...).
include(CMakePackageConfigHelpers)
set(onering_installed onering_core onering_analysis onering_evaluation onering_reconstruct onering_warnings)
if(ONERING_WITH_CGAL)
  list(APPEND onering_installed onering_repair)
endif()
install(TARGETS ${onering_installed} EXPORT oneringTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS onering RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT oneringTargets NAMESPACE onering:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/onering)
configure_package_config_file(cmake/oneringConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/oneringConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/onering)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/oneringConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/oneringConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/oneringConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/onering)
