#!/usr/bin/env bash
# Prints the odometry figures of the IFS issue: ATE on 7-Scenes at stride 1 (IFS and the
# consecutive baseline), and at stride 4 with gait blur (IFS, consecutive, sharpness).
# Usage: scripts/odometry_figures.sh [DATA_DIR] [OUT_DIR]   (after scripts/setup.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
data=${1:-${IFS_DATA_DIR:-../shared/data}}
out=${2:-out/figures}
run() {
  local name=$1
  shift
  echo "== $name: ifs run $data/7scenes-seq $*"
  ${IFS_BIN:-./build/bin/ifs} run "$data/7scenes-seq" --no-map --out "$out/$name" "$@" | grep -v '^wrote'
  grep -o '"longest_segment_fraction": [0-9.]*' "$out/$name/run.json"
}
run ifs
run consecutive --selector consecutive
run ifs-stride4-gait --stride 4 --gait-blur
run consecutive-stride4-gait --stride 4 --gait-blur --selector consecutive
run sharpness-stride4-gait --stride 4 --gait-blur --selector sharpness
run ifs-stride6-gait --stride 6 --gait-blur
run consecutive-stride6-gait --stride 6 --gait-blur --selector consecutive
run paper-stride6-gait --stride 6 --gait-blur --preset paper
