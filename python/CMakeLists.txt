# The Python package pcl_mlwave: pybind11 bindings (_core) of the public library API plus a thin pure-Python layer.
# In the build tree the package is assembled in <build>/python/pcl_mlwave, so PYTHONPATH=<build>/python imports it;
# cmake --install puts it into the Python site directory under the install prefix (MLW_PYTHON_INSTALL_DIR).

# Debian's python3-numpy and pybind11-dev belong to /usr/bin/python3: prefer it over other interpreters on PATH
# (pyenv shims and the like, which lack numpy). -DPython3_EXECUTABLE=... picks another one.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG)
if(Python3_FOUND)
  execute_process(COMMAND "${Python3_EXECUTABLE}" -c "import numpy"
    RESULT_VARIABLE MLW_NUMPY_MISSING OUTPUT_QUIET ERROR_QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND OR MLW_NUMPY_MISSING)
  message(FATAL_ERROR "pcl_mlwave: the Python bindings need python3-dev, pybind11-dev and python3-numpy "
    "(scripts/setup.sh installs them; interpreter: '${Python3_EXECUTABLE}'), or configure with -DMLW_BUILD_PYTHON=OFF")
endif()

set(MLW_PYTHON_PACKAGE_DIR "${CMAKE_CURRENT_BINARY_DIR}/pcl_mlwave")
# No link-time optimisation (pybind11's default in Release): it makes the link minutes long on two cores.
set(CMAKE_INTERPROCEDURAL_OPTIMIZATION OFF)
file(GLOB MLW_PYTHON_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
pybind11_add_module(mlw_python_core MODULE ${MLW_PYTHON_SOURCES})
target_link_libraries(mlw_python_core PRIVATE pcl_mlwave)
target_include_directories(mlw_python_core PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/src")
target_compile_options(mlw_python_core PRIVATE -Wall -Wextra)
# Shipped files (launch configs, landmark tables, the default model): $MLW_DATA_DIR or this source tree, as for the tools.
target_compile_definitions(mlw_python_core PRIVATE
  MLW_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}"
  MLW_VERSION="${PROJECT_VERSION}")
set_target_properties(mlw_python_core PROPERTIES
  OUTPUT_NAME _core
  LIBRARY_OUTPUT_DIRECTORY "${MLW_PYTHON_PACKAGE_DIR}")

# The pure-Python files are copied next to _core at build time, so the build tree is an importable package.
file(GLOB MLW_PYTHON_FILES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/pcl_mlwave/*.py")
set(MLW_PYTHON_COPIES)
foreach(file ${MLW_PYTHON_FILES})
  get_filename_component(name "${file}" NAME)
  add_custom_command(OUTPUT "${MLW_PYTHON_PACKAGE_DIR}/${name}"
    COMMAND ${CMAKE_COMMAND} -E copy_if_different "${file}" "${MLW_PYTHON_PACKAGE_DIR}/${name}"
    DEPENDS "${file}" VERBATIM)
  list(APPEND MLW_PYTHON_COPIES "${MLW_PYTHON_PACKAGE_DIR}/${name}")
endforeach()
add_custom_target(mlw_python ALL DEPENDS ${MLW_PYTHON_COPIES} mlw_python_core)

# Install: <prefix>/lib/python3.X/dist-packages on Debian (on sys.path for the prefix /usr/local; lib/python3/dist-packages
# for the prefix /usr), site-packages elsewhere. The module finds libpcl_mlwave through a relative RPATH.
include(GNUInstallDirs)
if(Python3_SITEARCH MATCHES "dist-packages")
  set(MLW_PYTHON_SITE_NAME dist-packages)
else()
  set(MLW_PYTHON_SITE_NAME site-packages)
endif()
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr" AND MLW_PYTHON_SITE_NAME STREQUAL "dist-packages")
  set(MLW_PYTHON_SITE_DEFAULT "lib/python3/dist-packages")  # Debian's own packages' directory
else()
  set(MLW_PYTHON_SITE_DEFAULT "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/${MLW_PYTHON_SITE_NAME}")
endif()
set(MLW_PYTHON_INSTALL_DIR "${MLW_PYTHON_SITE_DEFAULT}" CACHE STRING "Python site directory relative to the install prefix")
file(RELATIVE_PATH MLW_PYTHON_TO_LIB "/prefix/${MLW_PYTHON_INSTALL_DIR}/pcl_mlwave" "/prefix/${CMAKE_INSTALL_LIBDIR}")
set_target_properties(mlw_python_core PROPERTIES INSTALL_RPATH "$ORIGIN/${MLW_PYTHON_TO_LIB}")
install(TARGETS mlw_python_core LIBRARY DESTINATION "${MLW_PYTHON_INSTALL_DIR}/pcl_mlwave" COMPONENT python)
install(FILES ${MLW_PYTHON_FILES} DESTINATION "${MLW_PYTHON_INSTALL_DIR}/pcl_mlwave" COMPONENT python)

if(MLW_BUILD_TESTS)
  # Built outside build/python, so that PYTHONPATH=build/python holds the package and nothing that imports as "tests".
  add_subdirectory(tests "${PROJECT_BINARY_DIR}/python_tests")
endif()
