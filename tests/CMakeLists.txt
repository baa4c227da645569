# SPDX-License-Identifier: BSD-3-Clause
find_package(GTest REQUIRED)
include(GoogleTest)

# Each folder is one test binary; its *.cpp files are globbed so components add their own.
function(ifs_add_test_binary name dir)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  if(NOT srcs)
    return()
  endif()
  add_executable(${name} ${srcs})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE IFS_TEST_DATA_DIR="${IFS_DATA_DIR}"
                             IFS_TEST_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}")
  ifs_target_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endfunction()

ifs_add_test_binary(ifs_core_tests core ifs::core)

# Public headers compile as C++17 and, where the compiler has it, as C++20 (concepts on).
file(GLOB_RECURSE IFS_CORE_HEADERS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/ifs/core/*.hpp)
foreach(std 17 20)
  set(tu ${CMAKE_CURRENT_BINARY_DIR}/headers_cxx${std}.cpp)
  set(content "")
  foreach(h ${IFS_CORE_HEADERS})
    file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR}/include ${h})
    string(APPEND content "#include <${rel}>\n")
  endforeach()
  string(APPEND content "int main() { return 0; }\n")
  file(GENERATE OUTPUT ${tu} CONTENT "${content}")
  add_executable(ifs_headers_cxx${std} ${tu})
  target_link_libraries(ifs_headers_cxx${std} PRIVATE ifs::core)
  set_target_properties(ifs_headers_cxx${std} PROPERTIES CXX_STANDARD ${std} CXX_STANDARD_REQUIRED ON
                        CXX_EXTENSIONS OFF)
  ifs_target_warnings(ifs_headers_cxx${std})
endforeach()

if(TARGET ifs_opencv)
  ifs_add_test_binary(ifs_opencv_tests opencv ifs::opencv ${OpenCV_LIBS})
  if(TARGET ifs_opencv_tests AND TARGET ifs_flann)
    target_link_libraries(ifs_opencv_tests PRIVATE ifs::flann)  # FLANN vs brute force on real features
    target_compile_definitions(ifs_opencv_tests PRIVATE IFS_TEST_HAVE_FLANN=1)
  endif()
  if(TARGET ifs_opencv_tests AND TARGET ifs_nanoflann)
    target_link_libraries(ifs_opencv_tests PRIVATE ifs::nanoflann)  # KD-tree conformance on real clouds
    target_compile_definitions(ifs_opencv_tests PRIVATE IFS_TEST_HAVE_NANOFLANN=1)
  endif()
endif()
if(TARGET ifs_openni2)
  ifs_add_test_binary(ifs_openni2_tests openni2 ifs::openni2 ifs::opencv PkgConfig::OPENNI2 ${OpenCV_LIBS})
endif()
if(TARGET ifs_cli)
  ifs_add_test_binary(ifs_cli_tests cli ifs::core)
  if(TARGET ifs_cli_tests)
    target_compile_definitions(ifs_cli_tests PRIVATE IFS_CLI_PATH="$<TARGET_FILE:ifs_cli>")
    find_package(nlohmann_json 3 REQUIRED)
    target_link_libraries(ifs_cli_tests PRIVATE nlohmann_json::nlohmann_json ${OpenCV_LIBS})
    target_include_directories(ifs_cli_tests PRIVATE ${OpenCV_INCLUDE_DIRS})
    add_dependencies(ifs_cli_tests ifs_cli)
  endif()
endif()

# ---- packaging: two tiny consumer projects -----------------------------------------------
if(IFS_INSTALL)
  set(prefix ${CMAKE_CURRENT_BINARY_DIR}/consumer-install)
  add_test(NAME package.install
           COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${prefix} --config $<CONFIG>)
  set_tests_properties(package.install PROPERTIES FIXTURES_SETUP ifs_installed)
  add_test(NAME package.find_package
           COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/consumer/find_package
                   ${CMAKE_CURRENT_BINARY_DIR}/consumer-find_package
                   --build-generator ${CMAKE_GENERATOR} --build-makeprogram ${CMAKE_MAKE_PROGRAM}
                   --build-options -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=$<CONFIG>
                   --test-command consumer_find_package)
  set_tests_properties(package.find_package PROPERTIES FIXTURES_REQUIRED ifs_installed)
endif()
add_test(NAME package.add_subdirectory
         COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/consumer/add_subdirectory
                 ${CMAKE_CURRENT_BINARY_DIR}/consumer-add_subdirectory
                 --build-generator ${CMAKE_GENERATOR} --build-makeprogram ${CMAKE_MAKE_PROGRAM}
                 --build-options -DIFS_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DCMAKE_BUILD_TYPE=$<CONFIG>
                 --test-command consumer_add_subdirectory)

# ---- examples on the real data, checked by a small trajectory checker ---------------------
if(TARGET ifs_example_custom_selector OR TARGET ifs_example_oni_odometry)
  add_subdirectory(examples)
endif()
