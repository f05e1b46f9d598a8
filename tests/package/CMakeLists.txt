# A separate project that uses an installed OneRing, as a user's would (tests/package/run.sh).
cmake_minimum_required(VERSION 3.25)
project(onering_package_check LANGUAGES CXX)
find_package(onering REQUIRED COMPONENTS analysis reconstruct)
add_executable(package_check main.cpp)
target_link_libraries(package_check PRIVATE onering::analysis onering::reconstruct)
