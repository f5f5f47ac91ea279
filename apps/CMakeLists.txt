# Thin command-line tools: parse flags and YAML, call the library, report.
# Compile-time defaults, which flags and environment variables override: the ICT-FaceKit checkout beside this
# one (as the tests use it) and this source tree (launch_configs/, the shipped model).
get_filename_component(MLW_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" ABSOLUTE)
set(MLW_ICT_DIR "${MLW_SHARED_DIR}/data/ict-facekit" CACHE PATH "ICT-FaceKit checkout (optional)")

# What the tools share (flags, scan loading, fit outputs), compiled once.
file(GLOB app_support_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp")
add_library(mlw_app_support STATIC ${app_support_sources})
target_include_directories(mlw_app_support PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/support")
target_link_libraries(mlw_app_support PUBLIC pcl_mlwave CLI11::CLI11)
target_compile_definitions(mlw_app_support PUBLIC
  MLW_DEFAULT_ICT_DIR="${MLW_ICT_DIR}"
  MLW_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}"
  MLW_DEFAULT_LAUNCH_CONFIG_DIR="${PROJECT_SOURCE_DIR}/launch_configs")

function(mlw_add_app name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE mlw_app_support pcl_mlwave CLI11::CLI11 yaml-cpp)
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  install(TARGETS ${name} RUNTIME DESTINATION bin)
endfunction()

file(GLOB app_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
foreach(source ${app_sources})
  get_filename_component(name ${source} NAME_WE)
  mlw_add_app(${name} ${source})
endforeach()

# PNG charts (VTK, rendered offscreen): one static library around one translation unit, so that VTK's
# heavy headers and its render-window factories (vtk_module_autoinit) stay out of everything else.
add_library(mlw_plot STATIC plot/chart_png.cpp)
target_include_directories(mlw_plot PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/plot")
set(MLW_PLOT_VTK_MODULES VTK::ChartsCore VTK::ViewsContext2D VTK::RenderingContextOpenGL2 VTK::RenderingOpenGL2
  VTK::IOImage VTK::InteractionStyle VTK::RenderingFreeType)
if(VTK_FOUND AND TARGET VTK::ChartsCore AND TARGET VTK::RenderingContextOpenGL2 AND X11_FOUND)
  target_link_libraries(mlw_plot PRIVATE ${MLW_PLOT_VTK_MODULES} X11::X11)
  target_compile_definitions(mlw_plot PRIVATE MLW_WITH_VTK=1)
  vtk_module_autoinit(TARGETS mlw_plot MODULES ${MLW_PLOT_VTK_MODULES})
else()
  message(STATUS "pcl_mlwave: VTK charts or X11 not found; mlw_eval will write tables without plots")
  target_compile_definitions(mlw_plot PRIVATE MLW_WITH_VTK=0)
endif()
target_link_libraries(mlw_eval PRIVATE mlw_plot)
