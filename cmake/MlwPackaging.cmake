# The shipped data and the Debian packages.
#
# Data: models/, launch_configs/ (with landmarks/ and synth/) and data/sample go to share/pcl_mlwave, where the
# installed tools look first (apps/support/data_directory.h) and pcl_mlwave_DATA_DIR of the package config points.
#
# `cpack -G DEB` in the build folder makes two packages from the install components:
#   pcl-mlwave_<version>_<arch>.deb      "runtime": libpcl_mlwave.so.N, the tools, the data
#   pcl-mlwave-dev_<version>_<arch>.deb  "dev": headers, the .so link, the CMake package
# Runtime dependencies are read off the binaries by dpkg-shlibdeps (dpkg-dev); install with
# `apt-get install ./pcl-mlwave_<version>_<arch>.deb`.

set(MLW_DATA_DESTINATION "${CMAKE_INSTALL_DATADIR}/pcl_mlwave")
install(DIRECTORY "${PROJECT_SOURCE_DIR}/models" "${PROJECT_SOURCE_DIR}/launch_configs"
  DESTINATION "${MLW_DATA_DESTINATION}" COMPONENT runtime)
install(DIRECTORY "${PROJECT_SOURCE_DIR}/data/sample" DESTINATION "${MLW_DATA_DESTINATION}/data" COMPONENT runtime)

set(CPACK_PACKAGE_NAME "pcl-mlwave")
set(CPACK_PACKAGE_VERSION "${PROJECT_VERSION}")
set(CPACK_PACKAGE_VENDOR "pcl_mlwave")
# Debian requires a maintainer; whoever builds packages for others sets theirs.
set(MLW_PACKAGE_MAINTAINER "pcl_mlwave maintainers <pcl-mlwave@localhost>" CACHE STRING
  "Maintainer field of the Debian packages (name <email>)")
set(CPACK_PACKAGE_CONTACT "${MLW_PACKAGE_MAINTAINER}")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "multilinear wavelet face model: learn it and fit it to 3D face scans")
set(MLW_PACKAGE_LONG_DESCRIPTION
  "pcl_mlwave learns the multilinear wavelet statistical shape space of human faces (Brunton, Bolkart,\n"
  "Wuhrer, ECCV 2014) and fits it to noisy, holed and occluded 3D scans and 4D sequences: a PCL-style C++\n"
  "library with command-line tools.")
string(CONCAT CPACK_COMPONENT_RUNTIME_DESCRIPTION
  ${MLW_PACKAGE_LONG_DESCRIPTION} "\nThis package holds libpcl_mlwave, the tools (mlw_fit, mlw_track, mlw_train,\n"
  "mlw_info, mlw_view, mlw_eval, mlw_synth, mlw_pcl_pipeline), the default model, the launch configs and a\n"
  "sample scan (/usr/share/pcl_mlwave).")
string(CONCAT CPACK_COMPONENT_DEV_DESCRIPTION
  ${MLW_PACKAGE_LONG_DESCRIPTION} "\nThis package holds the headers and the CMake package (find_package(pcl_mlwave)).")
set(CPACK_GENERATOR "DEB")
set(CPACK_PACKAGING_INSTALL_PREFIX "/usr")
set(CPACK_STRIP_FILES ON)

set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL runtime dev)
set(CPACK_COMPONENT_RUNTIME_DISPLAY_NAME "pcl_mlwave library, tools and data")
set(CPACK_COMPONENT_DEV_DISPLAY_NAME "pcl_mlwave headers and CMake package")
set(CPACK_COMPONENT_DEV_DEPENDS runtime)

set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION "science")
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_GENERATE_SHLIBS ON)  # a shlibs file and the ldconfig trigger for libpcl_mlwave
set(CPACK_DEBIAN_ENABLE_COMPONENT_DEPENDS ON)   # pcl-mlwave-dev depends on pcl-mlwave (= version)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME "pcl-mlwave")
set(CPACK_DEBIAN_DEV_PACKAGE_NAME "pcl-mlwave-dev")
set(CPACK_DEBIAN_DEV_PACKAGE_SECTION "libdevel")
# What pcl_mlwaveConfig.cmake finds again (find_dependency) and the public headers include.
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS "libpcl-dev (>= 1.12), libeigen3-dev (>= 3.3)")
set(CPACK_DEBIAN_DEV_PACKAGE_SHLIBDEPS OFF)
include(CPack)
