# SPDX-License-Identifier: BSD-3-Clause
# ifs::odometry: what `ifs run` does, as a library (open_input, make_pipeline with its registries,
# run_odometry). Needs ifs::opencv and ifs::flann (and ifs::openni2 where built, for .oni input).
file(GLOB IFS_ODOMETRY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ifs_odometry ${IFS_ODOMETRY_SOURCES})
add_library(ifs::odometry ALIAS ifs_odometry)
set_target_properties(ifs_odometry PROPERTIES EXPORT_NAME odometry OUTPUT_NAME ifs_odometry
                      POSITION_INDEPENDENT_CODE ON)
target_link_libraries(ifs_odometry PUBLIC ifs_core ifs_opencv ifs_flann $<TARGET_NAME_IF_EXISTS:ifs_io> $<TARGET_NAME_IF_EXISTS:ifs_sim>
                      PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
if(IFS_HAVE_OPENNI2)
  target_link_libraries(ifs_odometry PRIVATE ifs_openni2)
  target_compile_definitions(ifs_odometry PRIVATE IFS_HAVE_OPENNI2=1)
endif()
target_compile_features(ifs_odometry PUBLIC cxx_std_17)
ifs_target_warnings(ifs_odometry)
if(IFS_HAVE_CERES)
  # The back-end's pose-graph optimiser (without it the graph is built but not optimised).
  target_link_libraries(ifs_odometry PRIVATE ifs_ceres)
  target_compile_definitions(ifs_odometry PRIVATE IFS_HAVE_CERES=1)
endif()
