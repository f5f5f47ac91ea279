# The pcl_mlwave library: one shared library, public headers under include/pcl/mlwave/<module>.
# Sources are globbed per module so that adding a unit needs no edit here.
file(GLOB_RECURSE MLW_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
file(GLOB_RECURSE MLW_HEADERS CONFIGURE_DEPENDS
  "${CMAKE_CURRENT_SOURCE_DIR}/include/pcl/mlwave/*.h"
  "${CMAKE_CURRENT_SOURCE_DIR}/include/pcl/mlwave/*.hpp")

add_library(pcl_mlwave SHARED ${MLW_SOURCES} ${MLW_HEADERS})
add_library(pcl_mlwave::pcl_mlwave ALIAS pcl_mlwave)
set_target_properties(pcl_mlwave PROPERTIES
  VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}
  EXPORT_NAME pcl_mlwave)
target_compile_features(pcl_mlwave PUBLIC cxx_std_17)
target_include_directories(pcl_mlwave
  PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:include>
  PRIVATE
    ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(pcl_mlwave PRIVATE -Wall -Wextra)

# Public: what our headers expose (Eigen types, PCL clouds and meshes).
target_link_libraries(pcl_mlwave
  PUBLIC
    Eigen3::Eigen
    pcl_common pcl_io pcl_kdtree pcl_search pcl_features pcl_filters pcl_registration
  PRIVATE
    ZLIB::ZLIB
    MlwOpenSubdiv::osdCPU
    Ceres::ceres
    CGAL::CGAL
    yaml-cpp
    Threads::Threads)

include(CMakePackageConfigHelpers)
# Components: "runtime" (the shared library, the tools, the data) and "dev" (headers, CMake package), the two
# Debian packages that cmake/MlwPackaging.cmake makes.
install(TARGETS pcl_mlwave EXPORT pcl_mlwaveTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT runtime NAMELINK_COMPONENT dev
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/pcl DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev)
install(EXPORT pcl_mlwaveTargets
  NAMESPACE pcl_mlwave::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pcl_mlwave
  COMPONENT dev)
# pcl_mlwave_DATA_DIR in the package config: the installed models/, launch_configs/ and data/sample.
set(MLW_INSTALL_DATADIR "${CMAKE_INSTALL_DATADIR}/pcl_mlwave")
configure_package_config_file(
  "${PROJECT_SOURCE_DIR}/cmake/pcl_mlwaveConfig.cmake.in"
  "${CMAKE_CURRENT_BINARY_DIR}/pcl_mlwaveConfig.cmake"
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pcl_mlwave
  PATH_VARS MLW_INSTALL_DATADIR)
write_basic_package_version_file(
  "${CMAKE_CURRENT_BINARY_DIR}/pcl_mlwaveConfigVersion.cmake"
  COMPATIBILITY SameMinorVersion)
install(FILES
  "${CMAKE_CURRENT_BINARY_DIR}/pcl_mlwaveConfig.cmake"
  "${CMAKE_CURRENT_BINARY_DIR}/pcl_mlwaveConfigVersion.cmake"
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pcl_mlwave
  COMPONENT dev)
