#!/usr/bin/env bash
# The sanitizer job: builds ifs with AddressSanitizer (and its LeakSanitizer) and
# UndefinedBehaviorSanitizer in ./build-asan and runs the ctest suite under them, less the tests
# labelled `slow` (tests/CMakeLists.txt; the release build runs them). Any sanitizer report
# fails the test that caused it. Leaks inside OpenNI2's own drivers are suppressed by library
# name (tests/sanitizers/lsan.supp), never ifs's own. Needs the packages of scripts/setup.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
export ASAN_OPTIONS="detect_leaks=1:check_initialization_order=1:strict_string_checks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$root/tests/sanitizers/lsan.supp:print_suppressions=0"
# clang-14 at -O2: it compiles sanitized code in a third of the time GCC takes at -O3 (measured
# on tests/core/icp_test.cpp: 62 s against 173 s; the release build's GCC -O3 alone: 46 s). The
# examples and the compile-only header checks are left out (the release build has them).
CC=clang-14 CXX=clang++-14 cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Release "-DCMAKE_CXX_FLAGS_RELEASE=-O2 -DNDEBUG" \
  -DIFS_SANITIZE=address,undefined -DIFS_BUILD_EXAMPLES=OFF \
  "-DIFS_VIEWER_JS=$root/build/viewer/node_modules/three/build/three.min.js" ${IFS_CMAKE_ARGS:-}  # (setup.sh's)
cmake --build build-asan -j"$(nproc)"
cd build-asan
ctest --output-on-failure -j"$(nproc)" --timeout 1200 -LE slow
