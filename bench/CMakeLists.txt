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
  add_executable(ifs_bench_pipeline ${CMAKE_CURRENT_SOURCE_DIR}/bench_pipeline.cpp)
  target_link_libraries(ifs_bench_pipeline PRIVATE ifs::opencv ifs::flann nlohmann_json::nlohmann_json ${OpenCV_LIBS})
  target_include_directories(ifs_bench_pipeline PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_compile_definitions(ifs_bench_pipeline PRIVATE IFS_BENCH_DATA_DIR="${IFS_DATA_DIR}")
  ifs_target_warnings(ifs_bench_pipeline)
endif()
