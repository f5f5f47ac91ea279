# Every tests/<module>/test_<unit>.cpp becomes one GoogleTest executable, test_<module>_<unit>.
include(GoogleTest)

set(MLW_TEST_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data")
# ICT-FaceKit lives beside the checkout in CI and for developers; tests that need it skip without it.
get_filename_component(MLW_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" ABSOLUTE)
set(MLW_ICT_DIR "${MLW_SHARED_DIR}/data/ict-facekit" CACHE PATH "ICT-FaceKit checkout (optional)")

# The viewer's tests (tests/view) link its libraries. Those named test_render_* draw: with Xvfb installed they run
# on a private display of their own (tests/view/with_xvfb.sh, set as the executable's emulator, which
# gtest_discover_tests uses for listing and running), otherwise they skip when no display opens.
find_program(MLW_XVFB Xvfb)

file(GLOB MLW_TEST_MODULES LIST_DIRECTORIES true RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}" "${CMAKE_CURRENT_SOURCE_DIR}/*")
foreach(module ${MLW_TEST_MODULES})
  if(NOT IS_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/${module}" OR module MATCHES "^(data|fuzz|consumer|install)$")
    continue()
  endif()
  if(module STREQUAL "view" AND NOT TARGET mlw_view_render)
    continue()  # built with the apps
  endif()
  file(GLOB test_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/test_*.cpp")
  foreach(source ${test_sources})
    get_filename_component(unit ${source} NAME_WE)
    string(REGEX REPLACE "^test_" "" unit ${unit})
    set(target test_${module}_${unit})
    add_executable(${target} ${source})
    target_link_libraries(${target} PRIVATE pcl_mlwave Ceres::ceres GTest::gtest GTest::gtest_main Threads::Threads)
    target_include_directories(${target} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
    if(module MATCHES "^(fitting|common|wavelet|model)$")
      # Internals the tests check directly: the Ceres cost functions and the vertex-coefficient map (src/fitting),
      # the thread pool (src/parallel_for.h), OpenSubdiv's reference refinement (src/hierarchy) and model quality's
      # solvers (src/model).
      target_include_directories(${target} PRIVATE "${PROJECT_SOURCE_DIR}/pcl_mlwave/src")
    endif()
    if(module STREQUAL "apps")
      # Tests of the command-line tools run the built executables.
      # Every tool, and the common flag table they share (apps/support/common_flags.h).
      target_compile_definitions(${target} PRIVATE MLW_APPS_DIR="$<TARGET_FILE_DIR:mlw_fit>")
      target_link_libraries(${target} PRIVATE mlw_app_support)
      add_dependencies(${target} mlw_fit mlw_pcl_pipeline mlw_track mlw_train mlw_synth mlw_eval mlw_info mlw_view
        mlw_batch)
    endif()
    if(module STREQUAL "view")
      target_link_libraries(${target} PRIVATE mlw_view_render)
      target_compile_definitions(${target} PRIVATE MLW_VIEW_EXECUTABLE="$<TARGET_FILE:mlw_view>")
      add_dependencies(${target} mlw_view)
      if(unit MATCHES "^render_" AND MLW_XVFB)
        set_target_properties(${target} PROPERTIES
          CROSSCOMPILING_EMULATOR "${CMAKE_CURRENT_SOURCE_DIR}/view/with_xvfb.sh;${MLW_XVFB}")
      endif()
    endif()
    if(module STREQUAL "tracking")
      # End-to-end tests of mlw_track on sequences that mlw_synth generates.
      target_compile_definitions(${target} PRIVATE MLW_TRACK_EXECUTABLE="$<TARGET_FILE:mlw_track>"
        MLW_SYNTH_EXECUTABLE="$<TARGET_FILE:mlw_synth>")
      add_dependencies(${target} mlw_track mlw_synth)
    endif()
    if(module STREQUAL "batch" OR module STREQUAL "slurm")
      # mlw_batch end to end on scans of the small fitting-test model.
      target_compile_definitions(${target} PRIVATE MLW_BATCH_EXECUTABLE="$<TARGET_FILE:mlw_batch>")
      add_dependencies(${target} mlw_batch)
    endif()
    target_compile_definitions(${target} PRIVATE
      MLW_TEST_DATA_DIR="${MLW_TEST_DATA_DIR}"
      MLW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      MLW_ICT_DIR="${MLW_ICT_DIR}")
    if(module STREQUAL "slurm")
      # One ctest beside a private Slurm cluster that tests/slurm/with_slurm.sh starts and stops (as root with
      # Debian's munge and slurm packages; otherwise the test says why and is reported skipped).
      add_test(NAME ${target} COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/slurm/with_slurm.sh" $<TARGET_FILE:${target}>
        WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
      set_tests_properties(${target} PROPERTIES LABELS slurm TIMEOUT 900
        SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]")
    else()
      gtest_discover_tests(${target} DISCOVERY_MODE PRE_TEST
        WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}"
        PROPERTIES LABELS ${module})
    endif()
  endforeach()
endforeach()

add_subdirectory(consumer)
add_subdirectory(install)
