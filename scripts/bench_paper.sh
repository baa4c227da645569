#!/usr/bin/env bash
# The evaluation paper's measurements from one script: Table I (every row of
# examples/plans/table1.json) and Fig. 8 over 7scenes-seq and three synthetic hallway trials
# with tape marks, then the papers' three sweeps on 7scenes-seq (RANSAC inlier distance for
# SURF and KLT, the point budget of point-to-plane ICP, the loop-candidate spacing with the
# back-end, KLT). Needs ifs built with -DIFS_ENABLE_NONFREE=ON (SURF).
#   bash scripts/bench_paper.sh [DATA_DIR] [OUT_DIR] [JOBS]
# PARTS="table1 sweeps" (the default) names what to run. A compare whose runs partly failed
# exits 3 and its tables say why: that is a result here, not an error.
set -euo pipefail
cd "$(dirname "$0")/.."
data=${1:-../shared/data}
out=${2:-out/paper}
jobs=${3:-2}
ifs=./build/bin/ifs
parts=${PARTS:-table1 sweeps}
compare() { "$ifs" compare "$@" || [ $? -eq 3 ]; }
mkdir -p "$out/hallway"
for trial in slow1 medium1 fast1; do
  [ -f "$out/hallway/$trial-20m/marks.txt" ] ||
    "$ifs" synth hallway --trial "$trial" --length 20 --mark-spacing 2 --quiet --out "$out/hallway/$trial-20m"
done
inputs=("$data/7scenes-seq" "$out/hallway/slow1-20m" "$out/hallway/medium1-20m" "$out/hallway/fast1-20m")
if [[ " $parts " == *" table1 "* ]]; then
  compare "${inputs[@]}" --plan examples/plans/table1.json -j "$jobs" --models none --out "$out/table1"
fi
[[ " $parts " == *" sweeps "* ]] || exit 0
cat > "$out/sweep-ransac.json" <<'PLAN'
{"methods": [
  {"name": "SURF", "args": ["--preset", "paper", "--features", "surf", "--selector", "consecutive"]},
  {"name": "KLT", "args": ["--preset", "paper", "--correspondence", "klt", "--selector", "consecutive"]}]}
PLAN
compare "$data/7scenes-seq" --plan "$out/sweep-ransac.json" --sweep ransac-threshold=0.03:0.065:0.005 \
  -j "$jobs" --models none --out "$out/sweep-ransac"
compare "$data/7scenes-seq" --selectors consecutive --run-option --preset --run-option paper \
  --run-option --estimator --run-option plane-icp --sweep dense-points=1000:5000:1000 -j "$jobs" --models none \
  --out "$out/sweep-points"
# (the paper's spacing experiment: KLT + TORO, track nodes every 40th against every 20th)
cat > "$out/sweep-loops.json" <<'PLAN'
{"methods": [
  {"name": "KLT + loops", "args": ["--preset", "paper", "--correspondence", "klt", "--selector", "consecutive", "--loops"]}]}
PLAN
compare "$data/7scenes-seq" --plan "$out/sweep-loops.json" --sweep loop-every=20:40:20 -j "$jobs" \
  --models none --out "$out/sweep-loops"
