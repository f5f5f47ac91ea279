cmake_minimum_required(VERSION 3.22)
# C is enabled because Debian VTK 9.1 (pulled in by PCL) finds MPI::MPI_C.
project(pcl_mlwave VERSION 0.1.0 LANGUAGES C CXX)

# pcl_mlwave: the multilinear wavelet face model (Brunton, Bolkart, Wuhrer, ECCV 2014).

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MLW_BUILD_TESTS "Build the GoogleTest suite" ON)
option(MLW_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(MLW_BUILD_APPS "Build the command-line tools" ON)
option(MLW_BUILD_PYTHON "Build the Python package pcl_mlwave (pybind11)" ON)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(MlwCompilerCache)
include(MlwDependencies)

add_subdirectory(pcl_mlwave)
if(MLW_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(MLW_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MLW_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(MLW_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
# The shipped data under share/pcl_mlwave, and `cpack -G DEB` (packages pcl-mlwave and pcl-mlwave-dev).
include(MlwPackaging)
