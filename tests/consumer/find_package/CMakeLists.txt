# SPDX-License-Identifier: BSD-3-Clause
# A SLAM project linking an installed ifs through find_package.
cmake_minimum_required(VERSION 3.16)
project(consumer_find_package LANGUAGES CXX)
find_package(ifs 0.1 REQUIRED)
add_executable(consumer_find_package main.cpp)
target_link_libraries(consumer_find_package PRIVATE ifs::core)
if(TARGET ifs::opencv)
  target_link_libraries(consumer_find_package PRIVATE ifs::opencv)
  target_compile_definitions(consumer_find_package PRIVATE CONSUMER_HAS_OPENCV=1)
endif()
