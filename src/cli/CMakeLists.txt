# SPDX-License-Identifier: BSD-3-Clause
# The thin `ifs` command-line tool.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
file(GLOB IFS_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(ifs_cli ${IFS_CLI_SOURCES})
set_target_properties(ifs_cli PROPERTIES OUTPUT_NAME ifs RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(ifs_cli PRIVATE ifs::core ifs::sim ifs::io ifs::odometry ifs::opencv ifs::flann CLI11::CLI11 nlohmann_json::nlohmann_json
                      ${OpenCV_LIBS})
target_include_directories(ifs_cli PRIVATE ${OpenCV_INCLUDE_DIRS})
if(IFS_HAVE_OPENNI2)
  target_link_libraries(ifs_cli PRIVATE ifs::openni2)
  target_compile_definitions(ifs_cli PRIVATE IFS_HAVE_OPENNI2=1)
endif()
ifs_target_warnings(ifs_cli)
