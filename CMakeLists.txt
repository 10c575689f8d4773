cmake_minimum_required(VERSION 3.25)
project(liotrack VERSION 0.1.0 LANGUAGES CXX C)

# Never force the build type; the scripts pass -DCMAKE_BUILD_TYPE=Release.
option(LIOTRACK_WERROR "Treat compiler warnings as errors" OFF)
option(LIOTRACK_BUILD_TESTS "Build the GoogleTest suite" ON)
option(LIOTRACK_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(LIOTRACK_WITH_PCL "Build the PCL adapter when PCL is found" ON)

set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(LiotrackModule)

find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(TBB REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
pkg_check_modules(GEOGRAPHICLIB REQUIRED IMPORTED_TARGET geographiclib)
find_package(tsl-robin-map REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

# Where tests look for the shared KITTI data (skipped with a message when absent).
set(LIOTRACK_KITTI_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data/kitti-tracking"
    CACHE PATH "KITTI tracking subset used by the data tests")

add_subdirectory(src)
add_subdirectory(apps/liotrack)

if(LIOTRACK_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  include(GoogleTest)
  add_subdirectory(tests)
endif()
add_subdirectory(viewer)

if(LIOTRACK_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
