# SPDX-License-Identifier: BSD-3-Clause
# Micro benchmarks (Google Benchmark), built with -DIFS_BUILD_BENCHMARKS=ON. They read the real
# data from $IFS_DATA_DIR, else from the configure-time IFS_DATA_DIR.
find_package(benchmark REQUIRED)

# ifs_add_benchmark(<name> <libraries...>): builds bench_<name>.cpp into ifs_bench_<name>.
function(ifs_add_benchmark name)
  add_executable(ifs_bench_${name} ${CMAKE_CURRENT_SOURCE_DIR}/bench_${name}.cpp)
  target_link_libraries(ifs_bench_${name} PRIVATE benchmark::benchmark ${ARGN})
  target_compile_definitions(ifs_bench_${name} PRIVATE IFS_BENCH_DATA_DIR="${IFS_DATA_DIR}")
  ifs_target_warnings(ifs_bench_${name})
endfunction()

# ifs_add_bench_program(<name> <libraries...>): a plain program bench_<name>.cpp (prints a table)
# into ifs_bench_<name>, reading the data as the benchmarks do.
function(ifs_add_bench_program name)
  add_executable(ifs_bench_${name} ${CMAKE_CURRENT_SOURCE_DIR}/bench_${name}.cpp)
  target_link_libraries(ifs_bench_${name} PRIVATE ${ARGN})
  target_include_directories(ifs_bench_${name} PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_compile_definitions(ifs_bench_${name} PRIVATE IFS_BENCH_DATA_DIR="${IFS_DATA_DIR}")
  ifs_target_warnings(ifs_bench_${name})
endfunction()

# The benchmark programs, one line each.
if(TARGET ifs_flann)
  ifs_add_benchmark(features ifs::opencv ifs::flann ${OpenCV_LIBS})
  ifs_add_benchmark(kdtree ifs::opencv ifs::flann ${OpenCV_LIBS})
  if(TARGET ifs_nanoflann)
    target_link_libraries(ifs_bench_kdtree PRIVATE ifs::nanoflann)
    target_compile_definitions(ifs_bench_kdtree PRIVATE IFS_BENCH_HAVE_NANOFLANN=1)
  endif()
endif()

# The whole pipeline end to end on 7-Scenes (a plain program: prints a table, writes JSON).
if(TARGET ifs_flann)
  find_package(nlohmann_json 3 REQUIRED)
  ifs_add_bench_program(pipeline ifs::opencv ifs::flann nlohmann_json::nlohmann_json ${OpenCV_LIBS})
endif()

# ORB's two detectors (grid, opencv) on 7-Scenes frames, sharp, gait-blurred and low in contrast
# (a plain program: prints a markdown table).
find_package(nlohmann_json 3 REQUIRED)
ifs_add_bench_program(orb ifs::opencv ifs::sim nlohmann_json::nlohmann_json ${OpenCV_LIBS})

# The registration estimators against OpenCV's rgbd odometry (contrib) and, where PCL 1.13 is
# installed (libpcl-dev), PCL's ICP / GICP, on 7-Scenes pairs (a plain program, like the above).
# PCL's config finds VTK, whose MPI target needs the C language: enabled here, for this only.
if(TARGET opencv_rgbd)
  find_package(nlohmann_json 3 REQUIRED)
  ifs_add_bench_program(registration ifs::opencv nlohmann_json::nlohmann_json ${OpenCV_LIBS} opencv_rgbd)
  # ifs end to end against OpenCV's rgbd odometry on the same stream.
  ifs_add_bench_program(peers ifs::odometry ifs::opencv nlohmann_json::nlohmann_json ${OpenCV_LIBS} opencv_rgbd)
  enable_language(C)
  find_package(PCL 1.13 QUIET COMPONENTS common registration kdtree filters)
  if(PCL_FOUND)
    target_include_directories(ifs_bench_registration SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
    target_link_libraries(ifs_bench_registration PRIVATE ${PCL_REGISTRATION_LIBRARIES} ${PCL_KDTREE_LIBRARIES}
                          ${PCL_SEARCH_LIBRARIES} ${PCL_COMMON_LIBRARIES})
    target_compile_definitions(ifs_bench_registration PRIVATE IFS_BENCH_HAVE_PCL=1)
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      # GCC 12 reports Eigen's 4-float loads of 3-vectors inside PCL's templates (a false positive).
      target_compile_options(ifs_bench_registration PRIVATE -Wno-array-bounds)
    endif()
  else()
    message(STATUS "ifs: PCL 1.13 not found, ifs_bench_registration runs without the PCL peers")
  endif()
else()
  message(STATUS "ifs: OpenCV's rgbd module not found, ifs_bench_registration is not built")
endif()

# Resident memory over a 10,000-frame stream with the mapping back-end (a plain program).
ifs_add_bench_program(backend_memory ifs::odometry)

# The frame decoders side by side (OpenCV, libturbojpeg, libspng): built where Debian's
# libturbojpeg0-dev and libspng-dev are installed (scripts/setup.sh installs them).
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(IFS_TURBOJPEG QUIET IMPORTED_TARGET libturbojpeg)
  pkg_check_modules(IFS_SPNG QUIET IMPORTED_TARGET spng)
endif()
if(IFS_TURBOJPEG_FOUND AND IFS_SPNG_FOUND)
  ifs_add_bench_program(decode ifs::opencv PkgConfig::IFS_TURBOJPEG PkgConfig::IFS_SPNG ${OpenCV_LIBS})
else()
  message(STATUS "ifs: ifs_bench_decode not built (needs libturbojpeg0-dev and libspng-dev)")
endif()

# The TSDF model's integration and extraction on 7-Scenes frames, by thread count (a plain program).
ifs_add_bench_program(tsdf ifs::odometry)
