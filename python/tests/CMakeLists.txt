# pytest suites of the Python package, one ctest test per file (label python), run against the build tree's package.
execute_process(COMMAND "${Python3_EXECUTABLE}" -c "import pytest"
  RESULT_VARIABLE MLW_PYTEST_MISSING OUTPUT_QUIET ERROR_QUIET)
if(MLW_PYTEST_MISSING)
  message(FATAL_ERROR "pcl_mlwave: the Python tests need python3-pytest (scripts/setup.sh installs it), "
    "or configure with -DMLW_BUILD_TESTS=OFF or -DMLW_BUILD_PYTHON=OFF")
endif()

# The small model of the C++ fitting tests, written to a file by the tests' session fixture.
add_executable(mlw_python_test_model make_test_model.cpp)
target_link_libraries(mlw_python_test_model PRIVATE pcl_mlwave)
target_include_directories(mlw_python_test_model PRIVATE "${PROJECT_SOURCE_DIR}/tests")
add_dependencies(mlw_python mlw_python_test_model)

set(MLW_PYTHON_TEST_ENV
  "PYTHONPATH=${PROJECT_BINARY_DIR}/python"
  "PYTHONDONTWRITEBYTECODE=1"
  "MLW_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "MLW_BUILD_DIR=${PROJECT_BINARY_DIR}"
  "MLW_CMAKE=${CMAKE_COMMAND}"
  "MLW_INSTALL_LIBDIR=${CMAKE_INSTALL_LIBDIR}"
  "MLW_LIBRARY=$<TARGET_FILE:pcl_mlwave>"
  "MLW_TEST_MODEL_TOOL=$<TARGET_FILE:mlw_python_test_model>")
if(TARGET mlw_fit)
  list(APPEND MLW_PYTHON_TEST_ENV "MLW_FIT=$<TARGET_FILE:mlw_fit>")
endif()

file(GLOB MLW_PYTHON_TEST_FILES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test_*.py")
foreach(file ${MLW_PYTHON_TEST_FILES})
  get_filename_component(name "${file}" NAME_WE)
  # -p no:cacheprovider: no .pytest_cache in the source tree; a scratch folder of its own per test, so that tests run
  # in parallel (ctest -j) never share pytest's numbered temporary folders.
  add_test(NAME python_${name}
    COMMAND "${Python3_EXECUTABLE}" -m pytest -q -p no:cacheprovider "--basetemp=${CMAKE_CURRENT_BINARY_DIR}/scratch_${name}"
      "${file}"
    WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
  set_tests_properties(python_${name} PROPERTIES LABELS python ENVIRONMENT "${MLW_PYTHON_TEST_ENV}" TIMEOUT 600)
endforeach()
