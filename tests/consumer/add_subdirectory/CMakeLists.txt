# SPDX-License-Identifier: BSD-3-Clause
# A SLAM project vendoring ifs as a subdirectory.
cmake_minimum_required(VERSION 3.16)
project(consumer_add_subdirectory LANGUAGES CXX)
add_subdirectory(${IFS_SOURCE_DIR} ifs-build)
add_executable(consumer_add_subdirectory ../find_package/main.cpp)
target_link_libraries(consumer_add_subdirectory PRIVATE ifs::core ifs::opencv)
target_compile_definitions(consumer_add_subdirectory PRIVATE CONSUMER_HAS_OPENCV=1)
