# SPDX-License-Identifier: BSD-3-Clause
# ifs::openni2: ONI playback through OpenNI2, ONI writing, live recording.
file(GLOB IFS_OPENNI2_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(ifs_openni2 ${IFS_OPENNI2_SOURCES})
add_library(ifs::openni2 ALIAS ifs_openni2)
set_target_properties(ifs_openni2 PROPERTIES EXPORT_NAME openni2 OUTPUT_NAME ifs_openni2
                      POSITION_INDEPENDENT_CODE ON)
target_link_libraries(ifs_openni2 PUBLIC ifs_core PRIVATE PkgConfig::OPENNI2
                      $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)  # the .oni.json sidecar
if(IFS_WITH_OPENCV)
  # JPEG decoding/encoding of ONI color streams (ifs::opencv's image_codec.hpp).
  target_link_libraries(ifs_openni2 PRIVATE ifs_opencv ${IFS_OPENCV_LINK})
  target_include_directories(ifs_openni2 PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_compile_definitions(ifs_openni2 PRIVATE IFS_OPENNI2_WITH_OPENCV=1)
endif()
target_compile_features(ifs_openni2 PUBLIC cxx_std_17)
ifs_target_warnings(ifs_openni2)
