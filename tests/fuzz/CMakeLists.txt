# libFuzzer targets for every reader: a separate clang build (scripts/run_fuzzers.sh configures it),
# compiling the I/O sources, which depend only on the standard library, Eigen and zlib.
cmake_minimum_required(VERSION 3.22)
project(pcl_mlwave_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(ZLIB REQUIRED)

get_filename_component(MLW_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)
file(GLOB io_sources CONFIGURE_DEPENDS "${MLW_ROOT}/pcl_mlwave/src/io/*.cpp")
set(core_sources
  "${MLW_ROOT}/pcl_mlwave/src/common/exceptions.cpp"
  "${MLW_ROOT}/pcl_mlwave/src/common/units.cpp"
  "${MLW_ROOT}/pcl_mlwave/src/common/mesh.cpp"
  "${MLW_ROOT}/pcl_mlwave/src/common/landmark_set.cpp"
  # The face template reader builds a FaceTemplate: its unit and the grid helpers are std + Eigen too.
  "${MLW_ROOT}/pcl_mlwave/src/template/face_template.cpp"
  "${MLW_ROOT}/pcl_mlwave/src/template/grid_size.cpp"
  # The global multilinear model reader builds the model: its classes are std + Eigen too.
  "${MLW_ROOT}/pcl_mlwave/src/model/multilinear_model.cpp"
  "${MLW_ROOT}/pcl_mlwave/src/model/global_multilinear_model.cpp"
  # The fit output files hold a similarity (std + Eigen).
  "${MLW_ROOT}/pcl_mlwave/src/common/similarity_transform.cpp")

set(sanitizers -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
add_library(mlw_fuzz_io STATIC ${io_sources} ${core_sources})
target_include_directories(mlw_fuzz_io PUBLIC "${MLW_ROOT}/pcl_mlwave/include" "${MLW_ROOT}/pcl_mlwave/src")
target_compile_options(mlw_fuzz_io PUBLIC -g -O1 ${sanitizers} -fsanitize=fuzzer-no-link)
target_link_options(mlw_fuzz_io PUBLIC ${sanitizers})
target_link_libraries(mlw_fuzz_io PUBLIC Eigen3::Eigen ZLIB::ZLIB)

# The landmark mapping reader sits on yaml-cpp (not instrumented); built only where yaml-cpp is found.
find_package(yaml-cpp QUIET)
set(fuzz_landmark_mapping_sources "${MLW_ROOT}/pcl_mlwave/src/template/landmark_mapping.cpp")

file(GLOB fuzz_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp")
foreach(source ${fuzz_sources})
  get_filename_component(name ${source} NAME_WE)
  if(name STREQUAL "fuzz_landmark_mapping" AND NOT yaml-cpp_FOUND)
    continue()
  endif()
  add_executable(${name} ${source} ${${name}_sources})
  target_link_libraries(${name} PRIVATE mlw_fuzz_io)
  if(name STREQUAL "fuzz_landmark_mapping")
    target_link_libraries(${name} PRIVATE yaml-cpp)
  endif()
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endforeach()
