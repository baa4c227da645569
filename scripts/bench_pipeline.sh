#!/usr/bin/env bash
# The concurrent pipeline's speed: `ifs run --no-backend --model none` (the odometry alone,
# decoding included) on 7scenes-seq at the defaults (every core), with `--threads 1`, at
# `--stride 3` and `--stride 6`, with `--estimator hybrid` (and it on one thread), and on a
# hallway trial (PNG colour and depth) when HALLWAY names one; ROUNDS interleaved rounds. Prints
# wall and CPU seconds, fps (frames read / wall), the stage sums from run.json, keyframes and
# ATE per run, then the medians and the issue's ratios.
# Usage: [HYBRID=1] [HALLWAY=DIR] scripts/bench_pipeline.sh [DATA_DIR] [ROUNDS]
set -euo pipefail
cd "$(dirname "$0")/.."
DATA=${1:-../shared/data}
ROUNDS=${2:-3}
IFS_BIN=${IFS_BIN:-build/bin/ifs}
SEQ="$DATA/7scenes-seq"
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
declare -A INPUT ARGS
for c in defaults threads1 stride3 stride6 hybrid hybrid1; do INPUT[$c]=$SEQ; done
ARGS=([defaults]="" [threads1]="--threads 1" [stride3]="--stride 3" [stride6]="--stride 6"
      [hybrid]="--estimator hybrid" [hybrid1]="--estimator hybrid --threads 1")
ORDER="defaults threads1 stride3 stride6"
if [ -n "${HYBRID:-}" ]; then ORDER="$ORDER hybrid hybrid1"; fi
if [ -n "${HALLWAY:-}" ]; then
  INPUT[hallway]=$HALLWAY; ARGS[hallway]=""; INPUT[hallway1]=$HALLWAY; ARGS[hallway1]="--threads 1"
  ORDER="$ORDER hallway hallway1"
fi
echo "# $(date -u +%FT%TZ) $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg), commit $(git rev-parse --short HEAD 2>/dev/null || echo -)"
printf "| round | config | wall s | cpu s | fps | decode s | features s | matching s | estimation s | keyframes | ATE m |\n|---|---|---|---|---|---|---|---|---|---|---|\n"
for r in $(seq 1 "$ROUNDS"); do
  for c in $ORDER; do
    d="$OUT/$c-$r"
    # shellcheck disable=SC2086
    /usr/bin/time -f "%e %U %S" -o "$d.time" "$IFS_BIN" run "${INPUT[$c]}" --quiet --no-backend --model none --out "$d" ${ARGS[$c]}
    read -r wall user sys < "$d.time"
    python3 - "$d" "$r" "$c" "$wall" "$user" "$sys" <<'PY'
import json, sys
d, r, c, wall, user, sys_ = sys.argv[1:]
j = json.load(open(d + "/run.json"))
t, n = j["times"], j["counts"]
fps = n["frames"] / float(wall)
print("| %s | %s | %s | %.2f | %.1f | %.2f | %.2f | %.2f | %.2f | %d | %.4f |" % (r, c, wall, float(user) + float(sys_), fps,
      t["decode_s"], t["features_s"], t["matching_s"], t["ransac_s"], n["keyframes"], j["ate"]["rmse_m"]))
with open(d + ".fps", "w") as o: o.write("%s %f" % (wall, fps))
PY
  done
done
python3 - "$OUT" "$ROUNDS" $ORDER <<'PY'
import sys, statistics
out, rounds, order = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
wall, fps = {}, {}
for c in order:
    v = [open("%s/%s-%d.fps" % (out, c, r)).read().split() for r in range(1, rounds + 1)]
    wall[c] = statistics.median(float(a) for a, _ in v)
    fps[c] = statistics.median(float(b) for _, b in v)
print()
for c in order: print("median %-9s wall %6.2f s  %6.1f fps" % (c, wall[c], fps[c]))
print("defaults fps / --threads 1 fps:            %.2f" % (fps["defaults"] / fps["threads1"]))
print("--stride 6 wall / stride 1 wall:           %.3f" % (wall["stride6"] / wall["defaults"]))
print("--stride 3 wall / stride 1 wall:           %.3f" % (wall["stride3"] / wall["defaults"]))
if "hybrid" in wall: print("hybrid fps / hybrid --threads 1 fps:       %.2f" % (fps["hybrid"] / fps["hybrid1"]))
if "hallway" in wall: print("hallway fps / hallway --threads 1 fps:     %.2f" % (fps["hallway"] / fps["hallway1"]))
PY
