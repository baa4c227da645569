#!/usr/bin/env bash
# Builds `ifs` at two commits and compares what they produce on fixed runs, byte for byte:
# trajectory.tum and keyframes.txt of
#   ifs run 7scenes-seq                                  (defaults)
#   ifs run 7scenes-seq --stride 4 --gait-blur
#   ifs run 7scenes-seq --estimator hybrid --last 299
#   ifs run 7scenes-seq --correspondence klt --last 299
#   ifs synth hallway --trial medium1 --length 20, then ifs run on it
# A tool for redesigns that must not change behaviour (not a ctest: later work changes
# defaults on purpose). Usage (after scripts/setup.sh):
#   scripts/compare_behaviour.sh OLD_COMMIT NEW_COMMIT [DATA_DIR]
# Exit 0 when every file is identical, 1 otherwise (the differing files are listed).
set -euo pipefail
cd "$(dirname "$0")/.."
old=${1:?usage: compare_behaviour.sh OLD_COMMIT NEW_COMMIT [DATA_DIR]}
new=${2:?usage: compare_behaviour.sh OLD_COMMIT NEW_COMMIT [DATA_DIR]}
data=$(realpath "${3:-${IFS_DATA_DIR:-../shared/data}}")
work=${IFS_COMPARE_DIR:-out/compare-behaviour}
mkdir -p "$work"
work=$(realpath "$work")

build_at() {  # commit -> path of its ifs binary
  local commit=$1 sha
  sha=$(git rev-parse --verify "$commit^{commit}")
  local src="$work/src-$sha" bin="$work/build-$sha"
  if [ ! -x "$bin/bin/ifs" ]; then
    rm -rf "$src"
    mkdir -p "$src"
    git archive "$sha" | tar -x -C "$src"
    local launcher=""
    if command -v ccache >/dev/null; then launcher="-DCMAKE_CXX_COMPILER_LAUNCHER=ccache"; fi
    cmake -S "$src" -B "$bin" -DCMAKE_BUILD_TYPE=Release -DIFS_BUILD_TESTS=OFF -DIFS_BUILD_EXAMPLES=OFF \
      -DIFS_INSTALL=OFF $launcher >"$work/cmake-$sha.log"
    cmake --build "$bin" -j"$(nproc)" --target ifs_cli >"$work/build-$sha.log"
  fi
  echo "$bin/bin/ifs"
}

run_all() {  # ifs binary, output folder
  local ifs=$1 out=$2
  rm -rf "$out"
  mkdir -p "$out"
  "$ifs" run "$data/7scenes-seq" --out "$out/default" --no-map --quiet
  "$ifs" run "$data/7scenes-seq" --out "$out/stride4-gait" --no-map --quiet --stride 4 --gait-blur
  "$ifs" run "$data/7scenes-seq" --out "$out/hybrid" --no-map --quiet --estimator hybrid --last 299
  "$ifs" run "$data/7scenes-seq" --out "$out/klt" --no-map --quiet --correspondence klt --last 299
  "$ifs" synth hallway --trial medium1 --length 20 --out "$out/hallway-data" >/dev/null
  "$ifs" run "$out/hallway-data" --out "$out/hallway" --no-map --quiet
}

status=0
old_bin=$(build_at "$old")
new_bin=$(build_at "$new")
echo "old $old: $old_bin"
echo "new $new: $new_bin"
run_all "$old_bin" "$work/runs-old"
run_all "$new_bin" "$work/runs-new"
for run in default stride4-gait hybrid klt hallway; do
  for f in trajectory.tum keyframes.txt; do
    if cmp -s "$work/runs-old/$run/$f" "$work/runs-new/$run/$f"; then
      echo "same    $run/$f ($(grep -vc '^#' "$work/runs-old/$run/$f") lines)"
    else
      echo "DIFFERS $run/$f"
      status=1
    fi
  done
done
exit $status
