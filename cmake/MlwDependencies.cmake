# Every third-party dependency is found here, once, from Debian packages.

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)
# PCL pulls in VTK, Boost and FLANN; only the modules named here are linked.
find_package(PCL 1.12 REQUIRED COMPONENTS common io kdtree search features filters registration)
find_package(Ceres REQUIRED)
# CGAL is header-only here; it is included by src/geometry/triangle_mesh_search.cpp alone.
find_package(CGAL REQUIRED)
find_package(MlwOpenSubdiv REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 CONFIG QUIET)
if(NOT CLI11_FOUND)
  find_path(MLW_CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
  add_library(CLI11::CLI11 INTERFACE IMPORTED)
  target_include_directories(CLI11::CLI11 INTERFACE "${MLW_CLI11_INCLUDE_DIR}")
endif()
find_package(nanoflann QUIET)
if(NOT nanoflann_FOUND)
  find_path(MLW_NANOFLANN_INCLUDE_DIR nanoflann.hpp REQUIRED)
  add_library(nanoflann::nanoflann INTERFACE IMPORTED)
  target_include_directories(nanoflann::nanoflann INTERFACE "${MLW_NANOFLANN_INCLUDE_DIR}")
endif()
if(MLW_BUILD_APPS)
  # Charts for mlw_eval (apps/plot) and the viewer mlw_view (apps/view), each one VTK translation unit in a
  # static library. Optional: without them mlw_eval writes its tables without plots and mlw_view says it
  # cannot draw. The viewer's extra modules are optional components, so that their absence costs the charts nothing.
  find_package(VTK QUIET COMPONENTS ChartsCore ViewsContext2D RenderingContextOpenGL2 RenderingOpenGL2 IOImage
    InteractionStyle RenderingFreeType
    OPTIONAL_COMPONENTS RenderingCore RenderingAnnotation InteractionWidgets FiltersCore FiltersSources)
  find_package(X11 QUIET)
endif()
if(MLW_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(MLW_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
