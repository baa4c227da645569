# SPDX-License-Identifier: BSD-3-Clause
# Install and export the ifs package: ifsConfig.cmake, a version file and the ifs:: targets.
include(CMakePackageConfigHelpers)

set(IFS_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/ifs")

if(IFS_HAVE_TESTING)
  install(DIRECTORY include/ifs DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
else()  # the conformance suites need GoogleTest
  install(DIRECTORY include/ifs DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} PATTERN testing EXCLUDE)
endif()
if(EXISTS "${PROJECT_BINARY_DIR}/include/ifs")
  install(DIRECTORY "${PROJECT_BINARY_DIR}/include/ifs" DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()
install(TARGETS ${IFS_EXPORTED_TARGETS} EXPORT ifsTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT ifsTargets NAMESPACE ifs:: DESTINATION ${IFS_CMAKE_DIR})
# ifs::testing (GoogleTest) in its own export set: ifsConfig.cmake loads it only when the
# `testing` component is requested, so other consumers never need GoogleTest.
if(IFS_HAVE_TESTING)
  install(TARGETS ifs_testing EXPORT ifsTestingTargets)
  install(EXPORT ifsTestingTargets NAMESPACE ifs:: DESTINATION ${IFS_CMAKE_DIR})
endif()

set(IFS_PACKAGE_HAVE_OPENCV ${IFS_WITH_OPENCV})
set(IFS_PACKAGE_HAVE_OPENNI2 ${IFS_HAVE_OPENNI2})
set(IFS_PACKAGE_HAVE_TESTING ${IFS_HAVE_TESTING})
configure_package_config_file(cmake/ifsConfig.cmake.in "${PROJECT_BINARY_DIR}/ifsConfig.cmake"
                              INSTALL_DESTINATION ${IFS_CMAKE_DIR})
write_basic_package_version_file("${PROJECT_BINARY_DIR}/ifsConfigVersion.cmake"
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/ifsConfig.cmake" "${PROJECT_BINARY_DIR}/ifsConfigVersion.cmake"
        DESTINATION ${IFS_CMAKE_DIR})
if(TARGET ifs_cli)
  install(TARGETS ifs_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
