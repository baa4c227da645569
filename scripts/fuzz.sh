#!/usr/bin/env bash
# Fuzzes every parser ifs has with libFuzzer (clang-14, libfuzzer-14-dev; scripts/setup.sh
# installs them): builds build-fuzz/ with ASan + UBSan and -DIFS_FUZZ=ON, seeds each target's
# corpus (build-fuzz/corpus/NAME, never the repository) from its kept regression inputs and the
# data folder's files of its kind, then runs each target for SECONDS (default 300) or 1,000,000
# executions, whichever comes first. Prints a table: target, executions, seconds, corpus size,
# crashes / hangs found (their inputs are left in build-fuzz/findings/NAME: fix the bug, then
# keep the input in fuzz/regressions/NAME, where the ctest replay runs it from then on).
# Usage: scripts/fuzz.sh [SECONDS] [DATA_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_EACH=${1:-300}
DATA=${2:-../shared/data}
B=build-fuzz
SAN="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
cmake -S . -B "$B" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 \
  -DCMAKE_CXX_FLAGS="$SAN -fsanitize=fuzzer-no-link" -DCMAKE_EXE_LINKER_FLAGS="$SAN" -DIFS_FUZZ=ON \
  -DIFS_DATA_DIR="$(realpath "$DATA")" -DIFS_BUILD_EXAMPLES=OFF -DIFS_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$B" -j"$(nproc)" --target ifs_fuzz_all
export ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
printf "| target | executions | seconds | corpus files | crashes | hangs / timeouts |\n|---|---|---|---|---|---|\n"
status=0
for bin in "$B"/fuzz/ifs_fuzz_*; do
  case "$bin" in *replay*) continue ;; esac
  name=${bin##*/ifs_fuzz_}
  corpus="$B/corpus/$name" findings="$B/findings/$name"
  rm -rf "$findings"
  mkdir -p "$corpus" "$findings"
  cp -r fuzz/regressions/"$name"/. "$corpus"/ 2>/dev/null || true
  # seed files of the target's kind from the data (a few of each, small ones)
  case "$name" in
    tum_trajectory) find "$DATA/tum-trajectories" -name '*.txt' -size -200k -exec cp {} "$corpus"/ \; ;;
    pose_files) cp "$DATA"/7scenes-seq/frame-00000[0-4].pose.txt "$DATA"/kinect-5-wide/pose.txt "$corpus"/ 2>/dev/null || true ;;
    png | images) find "$DATA/tum-fr2desk-pair" "$DATA/kinect-5-wide" -name '*.png' -size -400k | head -8 | xargs -r cp -t "$corpus"/ ;;
    oni_scan) find "$DATA/oni" -name '*.oni' -size -2M -exec cp {} "$corpus"/ \; ;;
    compare_plan) cp examples/plans/*.json "$corpus"/ ;;
  esac
  log="$B/fuzz-$name.log"
  start=$(date +%s)
  set +e
  "$bin" "$corpus" -max_total_time="$SECONDS_EACH" -runs=1000000 -timeout=10 -rss_limit_mb=4096 \
    -artifact_prefix="$findings/" -print_final_stats=1 >"$log" 2>&1
  rc=$?
  set -e
  took=$(( $(date +%s) - start ))
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  crashes=$(find "$findings" -name 'crash-*' -o -name 'leak-*' -o -name 'oom-*' | wc -l)
  hangs=$(find "$findings" -name 'timeout-*' | wc -l)
  files=$(find "$corpus" -type f | wc -l)
  printf "| %s | %s | %s | %s | %s | %s |\n" "$name" "$execs" "$took" "$files" "$crashes" "$hangs"
  if [ "$rc" != 0 ] || [ "$crashes" != 0 ] || [ "$hangs" != 0 ]; then status=1; echo "  see $log" >&2; fi
done
exit $status
