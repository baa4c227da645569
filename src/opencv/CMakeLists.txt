# SPDX-License-Identifier: BSD-3-Clause
# ifs::opencv: everything that needs OpenCV (image I/O, folder sources, features, matching).
# Sources are globbed so that each component adds its own files; CONFIGURE_DEPENDS re-globs.
file(GLOB IFS_OPENCV_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# ifs's own SURF is patent-encumbered in some jurisdictions: compiled only with IFS_ENABLE_NONFREE.
if(NOT IFS_ENABLE_NONFREE)
  list(FILTER IFS_OPENCV_SOURCES EXCLUDE REGEX "/surf\\.cpp$")
endif()
add_library(ifs_opencv ${IFS_OPENCV_SOURCES})
add_library(ifs::opencv ALIAS ifs_opencv)
set_target_properties(ifs_opencv PROPERTIES EXPORT_NAME opencv OUTPUT_NAME ifs_opencv
                      POSITION_INDEPENDENT_CODE ON)
# libdeflate (Debian libdeflate-dev) inflates PNG images (png_decoder.cpp); TurboJPEG (Debian
# libturbojpeg0-dev) decodes and encodes JPEG ones; libspng (Debian libspng-dev) encodes PNG
# and decodes the PNG kinds png_decoder.cpp leaves (image_codec.cpp).
target_link_libraries(ifs_opencv PUBLIC ifs_core PRIVATE ${IFS_OPENCV_LINK} flann::flann_cpp deflate turbojpeg spng)
target_include_directories(ifs_opencv PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_features(ifs_opencv PUBLIC cxx_std_17)
ifs_target_warnings(ifs_opencv)
# SURF lives in opencv_contrib's xfeatures2d (non-free); use it only when this OpenCV has it.
if(TARGET opencv_xfeatures2d)
  target_link_libraries(ifs_opencv PRIVATE opencv_xfeatures2d)
  target_compile_definitions(ifs_opencv PRIVATE IFS_HAVE_XFEATURES2D)
endif()
if(IFS_ENABLE_NONFREE)
  target_compile_definitions(ifs_opencv PRIVATE IFS_HAVE_OWN_SURF)
endif()
