# Thin command-line tools: parse flags and YAML, call the library, report.
# Compile-time defaults, which flags and environment variables override: the ICT-FaceKit checkout beside this
# one (as the tests use it), and for the shipped data (launch_configs/, models/, data/sample) the install prefix
# relative to the executable (bin/ -> share/pcl_mlwave), else this source tree (support/data_directory.h).
get_filename_component(MLW_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" ABSOLUTE)
set(MLW_ICT_DIR "${MLW_SHARED_DIR}/data/ict-facekit" CACHE PATH "ICT-FaceKit checkout (optional)")

# What the tools share (flags, scan loading, fit outputs), compiled once.
file(GLOB app_support_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp")
add_library(mlw_app_support STATIC ${app_support_sources})
target_include_directories(mlw_app_support PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/support")
target_link_libraries(mlw_app_support PUBLIC pcl_mlwave CLI11::CLI11)
target_compile_definitions(mlw_app_support PUBLIC MLW_DEFAULT_ICT_DIR="${MLW_ICT_DIR}")
file(RELATIVE_PATH MLW_INSTALL_DATA_RELATIVE "${CMAKE_INSTALL_FULL_BINDIR}" "${CMAKE_INSTALL_FULL_DATADIR}/pcl_mlwave")
target_compile_definitions(mlw_app_support PRIVATE
  MLW_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}"
  MLW_INSTALL_DATA_RELATIVE="${MLW_INSTALL_DATA_RELATIVE}")

# Installed tools find libpcl_mlwave relative to themselves, so that any prefix, also a moved one, works.
file(RELATIVE_PATH MLW_BIN_TO_LIB "${CMAKE_INSTALL_FULL_BINDIR}" "${CMAKE_INSTALL_FULL_LIBDIR}")
function(mlw_add_app name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE mlw_app_support pcl_mlwave CLI11::CLI11 yaml-cpp)
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  set_target_properties(${name} PROPERTIES INSTALL_RPATH "\$ORIGIN/${MLW_BIN_TO_LIB}")
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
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
target_link_libraries(mlw_batch PRIVATE mlw_plot)

# The viewer: its scenes, sequences and shape-space explorer in plain C++ (mlw_view_scene), and all of its VTK in
# one translation unit behind the plain header render.h (mlw_view_render), as for the charts. The tests link both.
add_library(mlw_view_scene STATIC view/scene.cpp view/view_state.cpp view/sequence.cpp view/shape_explorer.cpp)
target_include_directories(mlw_view_scene PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}/view")
target_link_libraries(mlw_view_scene PUBLIC pcl_mlwave PRIVATE nanoflann::nanoflann)
add_library(mlw_view_render STATIC view/render_vtk.cpp)
target_link_libraries(mlw_view_render PUBLIC mlw_view_scene PRIVATE ZLIB::ZLIB)
set(MLW_VIEW_VTK_MODULES VTK::CommonCore VTK::CommonDataModel VTK::FiltersCore VTK::FiltersSources VTK::IOImage
  VTK::InteractionStyle VTK::InteractionWidgets VTK::RenderingAnnotation VTK::RenderingCore VTK::RenderingFreeType
  VTK::RenderingOpenGL2)
set(MLW_VIEW_VTK_FOUND ${VTK_FOUND})
foreach(module ${MLW_VIEW_VTK_MODULES})
  if(NOT TARGET ${module})
    set(MLW_VIEW_VTK_FOUND FALSE)
  endif()
endforeach()
if(MLW_VIEW_VTK_FOUND AND X11_FOUND)
  target_link_libraries(mlw_view_render PRIVATE ${MLW_VIEW_VTK_MODULES} X11::X11)
  target_compile_definitions(mlw_view_render PRIVATE MLW_WITH_VTK=1)
  vtk_module_autoinit(TARGETS mlw_view_render MODULES ${MLW_VIEW_VTK_MODULES})
else()
  message(STATUS "pcl_mlwave: VTK rendering modules or X11 not found; mlw_view will say that it cannot draw")
  target_compile_definitions(mlw_view_render PRIVATE MLW_WITH_VTK=0)
endif()
target_link_libraries(mlw_view PRIVATE mlw_view_render)
