# An installation is self-contained (label install): the tools find libpcl_mlwave through their RUNPATH and the
# shipped data through the install prefix, also after the prefix moved; and the Debian packages that
# `cpack -G DEB` makes install, work from /usr and remove cleanly (needs root, skips otherwise).
if(NOT TARGET mlw_fit OR NOT TARGET mlw_info)
  return()
endif()
add_test(NAME install_relocated_prefix
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/relocated_prefix_test.sh" "${PROJECT_BINARY_DIR}"
    "${CMAKE_CURRENT_BINARY_DIR}/relocated_prefix")
add_test(NAME install_debian_package
  COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/debian_package_test.sh" "${PROJECT_BINARY_DIR}"
    "${CMAKE_CURRENT_BINARY_DIR}/debian_package")
set_tests_properties(install_relocated_prefix install_debian_package PROPERTIES
  LABELS install TIMEOUT 600 SKIP_RETURN_CODE 77
  ENVIRONMENT_MODIFICATION "MLW_DATA_DIR=unset:;LD_LIBRARY_PATH=unset:")
