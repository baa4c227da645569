# SPDX-License-Identifier: BSD-3-Clause
# The thin `ifs` command-line tool.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
file(GLOB IFS_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(ifs_cli ${IFS_CLI_SOURCES})
set_target_properties(ifs_cli PROPERTIES OUTPUT_NAME ifs RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(ifs_cli PRIVATE ifs::core ifs::sim ifs::io ifs::odometry ifs::opencv ifs::flann CLI11::CLI11 nlohmann_json::nlohmann_json
                      ${IFS_OPENCV_LINK})
target_include_directories(ifs_cli PRIVATE ${OpenCV_INCLUDE_DIRS})
if(IFS_HAVE_OPENNI2)
  target_link_libraries(ifs_cli PRIVATE ifs::openni2)
  target_compile_definitions(ifs_cli PRIVATE IFS_HAVE_OPENNI2=1)
endif()
ifs_target_warnings(ifs_cli)

# The report's interactive viewer inlines three.js (npm package three, MIT), which
# scripts/setup.sh fetches into the build tree; it is never part of the repository. The CLI
# looks for it at report time ($IFS_VIEWER_JS, <exe dir>/../share/ifs/viewer/three.min.js, then
# this path); it is installed as a data file when it is there at configure time.
set(IFS_VIEWER_JS "${PROJECT_BINARY_DIR}/viewer/node_modules/three/build/three.min.js" CACHE FILEPATH
    "three.min.js for the report's interactive viewer (scripts/setup.sh fetches it with npm)")
target_compile_definitions(ifs_cli PRIVATE IFS_VIEWER_BUILD_JS="${IFS_VIEWER_JS}")
if(EXISTS "${IFS_VIEWER_JS}")
  if(IFS_INSTALL)
    install(FILES "${IFS_VIEWER_JS}" DESTINATION ${CMAKE_INSTALL_DATADIR}/ifs/viewer RENAME three.min.js)
    get_filename_component(three_dir "${IFS_VIEWER_JS}" DIRECTORY)
    if(EXISTS "${three_dir}/../LICENSE")
      install(FILES "${three_dir}/../LICENSE" DESTINATION ${CMAKE_INSTALL_DATADIR}/ifs/viewer RENAME three.LICENSE)
    endif()
  endif()
else()
  message(STATUS "ifs: ${IFS_VIEWER_JS} not found (scripts/setup.sh fetches it): reports have no interactive viewer")
endif()
