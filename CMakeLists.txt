# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 The ifs authors
cmake_minimum_required(VERSION 3.16)
project(ifs VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Intelligent Frame Selector: RGB-D odometry for shaky, motion-blurred recordings")

if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(IFS_MASTER_PROJECT ON)
else()
  set(IFS_MASTER_PROJECT OFF)
endif()

option(IFS_BUILD_TESTS "Build the ifs tests" ${IFS_MASTER_PROJECT})
option(IFS_BUILD_CLI "Build the ifs command-line tool" ${IFS_MASTER_PROJECT})
option(IFS_BUILD_EXAMPLES "Build the examples" ${IFS_MASTER_PROJECT})
option(IFS_BUILD_BENCHMARKS "Build the benchmarks" OFF)
option(IFS_INSTALL "Generate the install target" ${IFS_MASTER_PROJECT})
option(IFS_WITH_OPENCV "Build ifs::opencv (image I/O, folder sources, features)" ON)
option(IFS_WITH_OPENNI2 "Build ifs::openni2 when OpenNI2 is found" ON)
option(IFS_WITH_FLANN "Build ifs::flann (FLANN descriptor matcher, FLANN 3D KD-tree)" ON)
option(IFS_WITH_NANOFLANN "Build ifs::nanoflann (nanoflann 3D KD-tree) when nanoflann is found" ON)
# Like OpenCV's OPENCV_ENABLE_NONFREE: algorithms patented in some jurisdictions. ON builds ifs's
# own SURF into ifs::opencv (--features surf without OpenCV's xfeatures2d).
option(IFS_ENABLE_NONFREE "Build the patent-encumbered algorithms (ifs's own SURF)" OFF)
set(IFS_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder with the real RGB-D data sets the tests read (overridden at run time by IFS_DATA_DIR)")

if(IFS_MASTER_PROJECT AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
include(cmake/IfsWarnings.cmake)
include(cmake/IfsSanitizers.cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# ---- ifs::core: header only, Eigen only ---------------------------------------------------
add_library(ifs_core INTERFACE)
add_library(ifs::core ALIAS ifs_core)
set_target_properties(ifs_core PROPERTIES EXPORT_NAME core)
target_include_directories(ifs_core INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(ifs_core INTERFACE Eigen3::Eigen)
target_compile_features(ifs_core INTERFACE cxx_std_17)
set(IFS_EXPORTED_TARGETS ifs_core)

# ---- ifs::sim: the synthetic hallway renderer and the gait blur (Eigen only) ---------------
add_subdirectory(src/sim)
list(APPEND IFS_EXPORTED_TARGETS ifs_sim)
# ---- end ifs::sim ---------------------------------------------------------------------------

# ---- ifs::io: the run folder `ifs run` writes and `ifs compare` reads (RunRecord) ----------
find_package(nlohmann_json 3 REQUIRED)
add_subdirectory(src/io)
list(APPEND IFS_EXPORTED_TARGETS ifs_io)

# ---- ifs::opencv ---------------------------------------------------------------------------
if(IFS_WITH_OPENCV)
  find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs features2d flann video calib3d)
  # The modules ifs's libraries and tool link. Not imgcodecs: its GDAL, HEIF, OpenEXR, ...
  # dependencies (about 115 shared libraries) cost every process about 0.1 s of loading, and
  # ifs encodes and decodes its images itself (image_codec.hpp). Tests may link OpenCV_LIBS.
  set(IFS_OPENCV_LINK opencv_core opencv_imgproc opencv_features2d opencv_flann opencv_video opencv_calib3d)
  find_package(flann REQUIRED)
  add_subdirectory(src/opencv)
  list(APPEND IFS_EXPORTED_TARGETS ifs_opencv)
endif()

# ---- ifs::flann: FLANN descriptor matcher (LSH for binary, KD-tree for float) -------------
if(IFS_WITH_FLANN)
  find_package(flann REQUIRED)
  add_subdirectory(src/flann)
  list(APPEND IFS_EXPORTED_TARGETS ifs_flann)
endif()

# ---- ifs::nanoflann: header only, a nanoflann 3D KD-tree for the ICP estimators (optional) --
set(IFS_HAVE_NANOFLANN OFF)
if(IFS_WITH_NANOFLANN)
  find_package(nanoflann QUIET)
  if(nanoflann_FOUND)
    set(IFS_HAVE_NANOFLANN ON)
    add_library(ifs_nanoflann INTERFACE)
    add_library(ifs::nanoflann ALIAS ifs_nanoflann)
    set_target_properties(ifs_nanoflann PROPERTIES EXPORT_NAME nanoflann)
    target_link_libraries(ifs_nanoflann INTERFACE ifs_core nanoflann::nanoflann)
    list(APPEND IFS_EXPORTED_TARGETS ifs_nanoflann)
  else()
    message(STATUS "ifs: nanoflann not found, ifs::nanoflann is not built")
  endif()
endif()

# ---- ifs::ceres: pose-graph optimisation with Ceres (optional) -----------------------------
option(IFS_WITH_CERES "Build ifs::ceres (pose-graph optimisation) when Ceres is found" ON)
set(IFS_HAVE_CERES OFF)
if(IFS_WITH_CERES)
  find_package(Ceres QUIET)
  if(Ceres_FOUND AND TARGET Ceres::ceres)
    set(IFS_HAVE_CERES ON)
    add_subdirectory(src/ceres)
    list(APPEND IFS_EXPORTED_TARGETS ifs_ceres)
  else()
    message(STATUS "ifs: Ceres not found, ifs::ceres is not built")
  endif()
endif()
# ---- end of ifs::ceres ----------------------------------------------------------------------

# ---- ifs::testing: header only, GoogleTest conformance suites for user policies (optional) ----
# include/ifs/testing/*.hpp: one typed test suite per pipeline seam and for NeighbourIndex.
# Built and exported (component `testing` of the package) only when GoogleTest is found.
option(IFS_WITH_TESTING "Build ifs::testing (conformance suites) when GoogleTest is found" ON)
set(IFS_HAVE_TESTING OFF)
if(IFS_WITH_TESTING)
  find_package(GTest QUIET)
  if(TARGET GTest::gtest)
    set(IFS_HAVE_TESTING ON)
    add_library(ifs_testing INTERFACE)
    add_library(ifs::testing ALIAS ifs_testing)
    set_target_properties(ifs_testing PROPERTIES EXPORT_NAME testing)
    target_link_libraries(ifs_testing INTERFACE ifs_core GTest::gtest)
  else()
    message(STATUS "ifs: GoogleTest not found, ifs::testing is not built")
  endif()
endif()
# ---- end of ifs::testing ------------------------------------------------------------------

# ---- ifs::openni2 (optional) ------------------------------------------------------------
set(IFS_HAVE_OPENNI2 OFF)
if(IFS_WITH_OPENNI2)
  find_package(PkgConfig QUIET)
  if(PkgConfig_FOUND)
    pkg_check_modules(OPENNI2 QUIET IMPORTED_TARGET libopenni2)
  endif()
  if(OPENNI2_FOUND)
    set(IFS_HAVE_OPENNI2 ON)
    add_subdirectory(src/openni2)
    list(APPEND IFS_EXPORTED_TARGETS ifs_openni2)
  else()
    message(STATUS "ifs: OpenNI2 not found, ifs::openni2 is not built")
  endif()
endif()

# ---- ifs::odometry: `ifs run` as a library (open_input, make_pipeline, run_odometry) ----------
if(IFS_WITH_OPENCV AND IFS_WITH_FLANN)
  find_package(nlohmann_json 3 REQUIRED)
  add_subdirectory(src/odometry)
  list(APPEND IFS_EXPORTED_TARGETS ifs_odometry)
endif()

if(IFS_BUILD_CLI AND IFS_WITH_OPENCV)
  add_subdirectory(src/cli)
endif()

if(IFS_BUILD_EXAMPLES AND IFS_WITH_OPENCV)
  add_subdirectory(examples)
endif()

if(IFS_BUILD_BENCHMARKS AND IFS_WITH_OPENCV)
  add_subdirectory(bench)
endif()

if(IFS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  add_subdirectory(fuzz)  # the corpus replays (ctest fuzz_replay.*); the libFuzzer binaries with IFS_FUZZ
endif()

if(IFS_INSTALL)
  include(cmake/IfsInstall.cmake)
endif()
