# SPDX-License-Identifier: BSD-3-Clause
# A SLAM project linking an installed ifs through find_package, and enrolling its own policies
# in the installed conformance suites (the `testing` component: ifs::testing, GoogleTest).
cmake_minimum_required(VERSION 3.16)
project(consumer_find_package LANGUAGES CXX)
find_package(ifs 0.1 REQUIRED COMPONENTS testing)
if(NOT ifs_testing_FOUND OR NOT TARGET ifs::testing)
  message(FATAL_ERROR "find_package(ifs COMPONENTS testing) gave no ifs::testing")
endif()
add_executable(consumer_find_package main.cpp)
target_link_libraries(consumer_find_package PRIVATE ifs::core)
if(TARGET ifs::opencv)
  target_link_libraries(consumer_find_package PRIVATE ifs::opencv)
  target_compile_definitions(consumer_find_package PRIVATE CONSUMER_HAS_OPENCV=1)
endif()
if(TARGET ifs::nanoflann)
  target_link_libraries(consumer_find_package PRIVATE ifs::nanoflann)
  target_compile_definitions(consumer_find_package PRIVATE CONSUMER_HAS_NANOFLANN=1)
endif()

# The consumer's own selector and estimators through the installed suites; they run as the
# build's last step, so a policy that breaks its contract fails the build.
add_executable(consumer_conformance conformance.cpp)
target_link_libraries(consumer_conformance PRIVATE ifs::testing)
add_custom_command(TARGET consumer_conformance POST_BUILD COMMAND consumer_conformance --gtest_brief=1
                   COMMENT "ifs conformance suites on the consumer's policies")
add_dependencies(consumer_find_package consumer_conformance)
