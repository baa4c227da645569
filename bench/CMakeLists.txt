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
endif()
