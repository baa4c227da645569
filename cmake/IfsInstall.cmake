# SPDX-License-Identifier: BSD-3-Clause
# Install and export the ifs package: ifsConfig.cmake, a version file and the ifs:: targets.
include(CMakePackageConfigHelpers)

set(IFS_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/ifs")

install(DIRECTORY include/ifs DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
if(EXISTS "${PROJECT_BINARY_DIR}/include/ifs")
  install(DIRECTORY "${PROJECT_BINARY_DIR}/include/ifs" DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()
install(TARGETS ${IFS_EXPORTED_TARGETS} EXPORT ifsTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT ifsTargets NAMESPACE ifs:: DESTINATION ${IFS_CMAKE_DIR})

set(IFS_PACKAGE_HAVE_OPENCV ${IFS_WITH_OPENCV})
set(IFS_PACKAGE_HAVE_OPENNI2 ${IFS_HAVE_OPENNI2})
configure_package_config_file(cmake/ifsConfig.cmake.in "${PROJECT_BINARY_DIR}/ifsConfig.cmake"
                              INSTALL_DESTINATION ${IFS_CMAKE_DIR})
write_basic_package_version_file("${PROJECT_BINARY_DIR}/ifsConfigVersion.cmake"
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES "${PROJECT_BINARY_DIR}/ifsConfig.cmake" "${PROJECT_BINARY_DIR}/ifsConfigVersion.cmake"
        DESTINATION ${IFS_CMAKE_DIR})
if(TARGET ifs_cli)
  install(TARGETS ifs_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
