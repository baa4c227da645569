# SPDX-License-Identifier: BSD-3-Clause
find_package(GTest REQUIRED)
include(GoogleTest)

# Tests that take long enough under the sanitizers (ASan and UBSan make them 2-4x slower) to
# push the CI past its time: they carry the label `slow`, the sanitizer job
# (scripts/sanitize.sh) leaves them out, the release build runs them with the rest. Each is a
# whole run on many real frames or many registrations; what it exercises runs in the shorter
# tests too. (gtest filter patterns: `*` matches any run of characters.)
set(IFS_SLOW_TESTS
    RunCli.KltWithTheBackEndOnItsOwnThreadGivesTheSameOutputAndCountsTheKeptImages
    KltCli.ChainUnderIfsOnTheFirst300FramesOf7Scenes
    IfsVerificationReal.ARegistrationMovedByOneTexturePeriodIsCaught
    Backend.OnAll7ScenesLoopsAgreeWithTheGroundTruthAndTheAteMeetsTheTarget
    OdometryReal.IfsBeatsConsecutiveAtStride4WithGaitBlur
    OdometryReal.IfsOnAllOf7ScenesMeetsTheAccuracyTarget
    SevenScenes.ReadsAllThousandFramesWithPlausibleDepthAndGroundTruth
    RunCli.DenseEstimatorsAndDepthFiltersAreSelectable
    SynthCli.ShortMediumHallwayIsATumFolderWithGroundTruth
    SynthCli.PlainWallsNeedALowerFastThresholdOrTheGridDetector
    RunCli.VerificationChecksAreRecordedAndCanBeSwitchedOff
    DemoCli.GeneratesAHallwayTrialRunsTheSelectorsAndWritesTheReport
    RunCli.TheBackEndOnItsOwnThreadGivesTheSameOutput
    # the honesty suite: 370 pairs by each estimator (635 s of CPU under the sanitizers)
    EveryEstimator/Honesty.*
    RunOdometry.TheDeferredHybridEqualsTheOneThatRefinesEveryRegistration
    Backend.ABreakForcedByBlankFramesIsRejoinedWithTheTrueRelativePose
    KltCli.ModesAreSelectableAndABadOneIsRejected
    # whole synthetic hallways rendered and run (the shorter sweeps, the pick of 7-Scenes frames
    # and frames.tum on real frames stay in the sanitizer job)
    CompareTableOne.CumulatedDeviationAtTheHallwaysMarksIsTheWaypointFigure
    CompareSweep.RansacInlierDistanceOverThePublishedRange
    Waypoints.AnIfsRunOfAHallwayWithMarksMeetsEveryMark
    RunCli.OneThreadAndTwoGiveTheSameOutputOnAHallwayTrial
    PickCli.HallwayHalfCyclesMatchTheGaitModelAndTheListRunsUnderTheManualSelector
    # the report rendered in Chromium: the browser's time, not ifs's (the compare runs behind
    # them are in CompareCli.WritesTheTablesAndReportsTheFailingMethod)
    CompareCli.ReportRendersInHeadlessChromium
    CompareCli.ModelViewsRenderInHeadlessChromium
    # 300-1000 real frames each, 13-19 s under the sanitizers; their shorter kin stay there
    # (InfoCli.RangeOfASevenScenesFolder, the conformance suites' typed pipelines, compare's
    # own tests, RunCli's outputs)
    InfoCli.SevenScenesFolder
    MeshCli.SevenScenesEstimateIsWithinTwoAndAHalfCentimetresOfTheGroundTruthModel
    RunOdometry.DefaultsEqualTheTypedPipelineOnRealFrames
    CompareJobs.RunsAtOnceGiveTheSameRowsAndTheTablesSaySo
    RunContext.TheGroundTruthPathIsThatOfTheFramesUsedAndAMissingAteIsSaid)
string(JOIN ":" IFS_SLOW_FILTER ${IFS_SLOW_TESTS})

option(IFS_UNITY_TESTS "Compile the test binaries in unity batches" ON)
set(IFS_UNITY_TEST_BATCH 8 CACHE STRING "Test files per unity batch")
# Each folder is one test binary; its *.cpp files are globbed so components add their own.
function(ifs_add_test_binary name dir)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  if(NOT srcs)
    return()
  endif()
  add_executable(${name} ${srcs})
  # Unity batches: a test binary's files compiled eight at a time in one translation unit, so
  # the inline code they share (Eigen, the pipeline's templates, gtest) is compiled once a batch
  # instead of once a file (the sanitizer build's test files took 645 s of compiler time against
  # 1641 s one by one, the latter with other builds sharing the 2-core machine: about half). A file-scope name that two files of a folder both define
  # breaks a batch, so helpers that files share live in tests/test_util.hpp and
  # tests/cli/cli_json.hpp; -DIFS_UNITY_TESTS=OFF compiles file by file.
  set_target_properties(${name} PROPERTIES UNITY_BUILD ${IFS_UNITY_TESTS} UNITY_BUILD_BATCH_SIZE ${IFS_UNITY_TEST_BATCH})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main ${ARGN})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE IFS_TEST_DATA_DIR="${IFS_DATA_DIR}"
                             IFS_TEST_BINARY_DIR="${CMAKE_CURRENT_BINARY_DIR}")
  ifs_target_warnings(${name})
  if(CMAKE_VERSION VERSION_LESS 3.22)  # (no TEST_FILTER: nothing labelled)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "-${IFS_SLOW_FILTER}" PROPERTIES TIMEOUT 900)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "${IFS_SLOW_FILTER}" PROPERTIES TIMEOUT 900 LABELS slow)
  endif()
endfunction()

ifs_add_test_binary(ifs_core_tests core ifs::core)
ifs_add_test_binary(ifs_sim_tests sim ifs::sim)  # the synthetic hallway and the gait blur
ifs_add_test_binary(ifs_io_tests io ifs::io)
ifs_add_test_binary(ifs_mapping_tests mapping ifs::core ifs::io ifs::sim)  # the TSDF volume and its PLY meshes

# ---- public headers of the Eigen-only modules ------------------------------------------------
# core, pipeline, registration, eval, io (its headers only: ifs::io's .cpp files may use more) and
# sim, with their umbrellas include/ifs/<module>.hpp. They compile with ifs::core and ifs::sim
# only: as C++17 one translation unit per header (each header is self-contained; linked into one
# program, so a non-inline definition in a header fails the link), as C++20 all in one
# (concepts on). tests/headers/check_headers.py checks, as ctests, that they include nothing but
# the standard library, Eigen and each other (no OpenCV, FLANN, nanoflann, OpenNI2, nlohmann-json),
# that no include/ifs header is in an include cycle, and that every umbrella is complete.
set(IFS_EIGEN_ONLY_MODULES core pipeline registration eval io sim mapping)
if(NOT IFS_SANITIZE)  # (they only compile: nothing for a sanitizer to see, and 90 translation units)
set(IFS_EIGEN_ONLY_HEADERS "")
foreach(m ${IFS_EIGEN_ONLY_MODULES})
  file(GLOB hs CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/ifs/${m}/*.hpp)
  list(SORT hs)
  list(APPEND IFS_EIGEN_ONLY_HEADERS ${hs})
  if(EXISTS ${PROJECT_SOURCE_DIR}/include/ifs/${m}.hpp)
    list(APPEND IFS_EIGEN_ONLY_HEADERS ${PROJECT_SOURCE_DIR}/include/ifs/${m}.hpp)
  endif()
endforeach()
set(cxx17_tus "")
set(cxx20_content "")
foreach(h ${IFS_EIGEN_ONLY_HEADERS})
  file(RELATIVE_PATH rel ${PROJECT_SOURCE_DIR}/include ${h})
  string(REPLACE "/" "__" stem ${rel})
  string(REPLACE ".hpp" ".cpp" stem ${stem})
  set(tu ${CMAKE_CURRENT_BINARY_DIR}/headers_cxx17/${stem})
  file(GENERATE OUTPUT ${tu} CONTENT "#include <${rel}>\n")
  list(APPEND cxx17_tus ${tu})
  string(APPEND cxx20_content "#include <${rel}>\n")
endforeach()
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/headers_cxx17_main.cpp CONTENT "int main() { return 0; }\n")
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/headers_cxx20.cpp CONTENT "${cxx20_content}int main() { return 0; }\n")
add_executable(ifs_headers_cxx17 ${cxx17_tus} ${CMAKE_CURRENT_BINARY_DIR}/headers_cxx17_main.cpp)
add_executable(ifs_headers_cxx20 ${CMAKE_CURRENT_BINARY_DIR}/headers_cxx20.cpp)
foreach(std 17 20)
  target_link_libraries(ifs_headers_cxx${std} PRIVATE ifs::core ifs::sim)
  set_target_properties(ifs_headers_cxx${std} PROPERTIES CXX_STANDARD ${std} CXX_STANDARD_REQUIRED ON
                        CXX_EXTENSIONS OFF)
  ifs_target_warnings(ifs_headers_cxx${std})
  # Compile-only checks: nothing of them runs, so no optimiser (-O0 after the build type's -O3
  # takes a quarter off each of the 74 translation units; the link still catches a non-inline
  # definition in a header).
  target_compile_options(ifs_headers_cxx${std} PRIVATE -O0)
  add_test(NAME headers.compile_cxx${std} COMMAND ifs_headers_cxx${std})
endforeach()
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  set(check ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/headers/check_headers.py)
  add_test(NAME headers.eigen_only COMMAND ${check} eigen-only ${PROJECT_SOURCE_DIR}/include ${IFS_EIGEN_ONLY_MODULES})
  add_test(NAME headers.no_cycles COMMAND ${check} no-cycles ${PROJECT_SOURCE_DIR}/include)
  add_test(NAME headers.umbrellas_complete
           COMMAND ${check} umbrellas ${PROJECT_SOURCE_DIR}/include ${IFS_EIGEN_ONLY_MODULES})
else()
  message(STATUS "ifs: no Python 3, the header checks headers.eigen_only/no_cycles/umbrellas_complete are off")
endif()
endif()
# ---- end of the public headers ---------------------------------------------------------------

# ---- ifs::ceres: the pose-graph optimiser ---------------------------------------------------
if(TARGET ifs::ceres)
  ifs_add_test_binary(ifs_ceres_tests ceres ifs::ceres ifs::core)
endif()
# ---- end of ifs::ceres ----------------------------------------------------------------------

if(TARGET ifs_opencv)
  ifs_add_test_binary(ifs_opencv_tests opencv ifs::opencv ifs::sim ${OpenCV_LIBS})  # sim: GaitBlur on 7-Scenes
  if(TARGET ifs_opencv_tests AND IFS_ENABLE_NONFREE)
    target_compile_definitions(ifs_opencv_tests PRIVATE IFS_TEST_HAVE_OWN_SURF=1)  # surf_test.cpp
  endif()
  if(TARGET ifs_opencv_tests AND TARGET ifs_flann)
    target_link_libraries(ifs_opencv_tests PRIVATE ifs::flann)  # FLANN vs brute force on real features
    target_compile_definitions(ifs_opencv_tests PRIVATE IFS_TEST_HAVE_FLANN=1)
  endif()
  if(TARGET ifs_opencv_tests AND TARGET ifs_nanoflann)
    target_link_libraries(ifs_opencv_tests PRIVATE ifs::nanoflann)  # KD-tree conformance on real clouds
    target_compile_definitions(ifs_opencv_tests PRIVATE IFS_TEST_HAVE_NANOFLANN=1)
  endif()
  # The cross-check of the TSDF against OpenCV's KinectFusion volume (contrib rgbd), where packaged
  # (OpenCV's config imports every module it was built with as a target).
  if(TARGET ifs_opencv_tests AND TARGET opencv_rgbd)
    target_link_libraries(ifs_opencv_tests PRIVATE opencv_rgbd)
    target_compile_definitions(ifs_opencv_tests PRIVATE IFS_TEST_HAVE_KINFU=1)
  endif()
endif()
if(TARGET ifs_odometry)
  find_package(nlohmann_json 3 REQUIRED)
  ifs_add_test_binary(ifs_odometry_tests odometry ifs::odometry nlohmann_json::nlohmann_json)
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
    if(IFS_ENABLE_NONFREE)
      target_compile_definitions(ifs_cli_tests PRIVATE IFS_TEST_HAVE_OWN_SURF=1)  # --features surf works
    endif()
  endif()
endif()

# ---- conformance: every built-in policy enrolled in the ifs::testing suites ---------------
# conformance/core: Eigen only; conformance/opencv: the OpenCV, FLANN and nanoflann policies,
# the folder sources on the real data and the examples' own policies.
if(TARGET ifs_testing)
  ifs_add_test_binary(ifs_conformance_core_tests conformance/core ifs::testing)
  if(TARGET ifs_opencv)
    ifs_add_test_binary(ifs_conformance_opencv_tests conformance/opencv ifs::testing ifs::opencv ${OpenCV_LIBS})
    if(TARGET ifs_conformance_opencv_tests)
      target_include_directories(ifs_conformance_opencv_tests PRIVATE ${PROJECT_SOURCE_DIR}/examples)
      if(TARGET ifs_flann)
        target_link_libraries(ifs_conformance_opencv_tests PRIVATE ifs::flann)
        target_compile_definitions(ifs_conformance_opencv_tests PRIVATE IFS_TEST_HAVE_FLANN=1)
      endif()
      if(TARGET ifs_nanoflann)
        target_link_libraries(ifs_conformance_opencv_tests PRIVATE ifs::nanoflann)
        target_compile_definitions(ifs_conformance_opencv_tests PRIVATE IFS_TEST_HAVE_NANOFLANN=1)
      endif()
    endif()
  endif()
endif()
# ---- end of conformance ---------------------------------------------------------------------

# ---- packaging: two tiny consumer projects -----------------------------------------------
# (Not in a sanitizer build: they build ifs again, without the sanitizers; the release build
# tests the packaging.)
if(IFS_INSTALL AND NOT IFS_SANITIZE)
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
if(NOT IFS_SANITIZE)
  add_test(NAME package.add_subdirectory
           COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test ${CMAKE_CURRENT_SOURCE_DIR}/consumer/add_subdirectory
                   ${CMAKE_CURRENT_BINARY_DIR}/consumer-add_subdirectory
                   --build-generator ${CMAKE_GENERATOR} --build-makeprogram ${CMAKE_MAKE_PROGRAM}
                   --build-target consumer_add_subdirectory
                   --build-options -DIFS_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DCMAKE_BUILD_TYPE=$<CONFIG>
                   --test-command consumer_add_subdirectory)
endif()

# ---- examples on the real data, checked by a small trajectory checker ---------------------
if(TARGET ifs_example_custom_selector OR TARGET ifs_example_oni_odometry OR TARGET ifs_example_table1_pipelines)
  add_subdirectory(examples)
endif()
