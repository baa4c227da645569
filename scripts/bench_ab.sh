#!/usr/bin/env bash
# Two builds of ifs side by side on 7scenes-seq, odometry alone (`--no-backend --model none`,
# decoding included): the defaults (every core), `--threads 1`, `--stride 3`, `--stride 6` and
# `--estimator hybrid`, ROUNDS interleaved rounds (each configuration runs with BEFORE then
# AFTER before the next one). Prints wall and CPU seconds and ATE per run, then per build the
# medians, fps and the performance issue's ratios.
# Usage: scripts/bench_ab.sh BEFORE_IFS AFTER_IFS [DATA_DIR] [ROUNDS]
set -euo pipefail
BEFORE=$1
AFTER=$2
DATA=${3:-../shared/data}
ROUNDS=${4:-3}
SEQ="$DATA/7scenes-seq"
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
declare -A ARGS=([defaults]="" [threads1]="--threads 1" [stride3]="--stride 3" [stride6]="--stride 6"
                 [hybrid]="--estimator hybrid")
ORDER="defaults threads1 stride3 stride6 hybrid"
echo "# $(date -u +%FT%TZ) $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg)"
echo "| round | config | build | wall s | cpu s | ATE m |"
echo "|---|---|---|---|---|---|"
for r in $(seq 1 "$ROUNDS"); do
  for c in $ORDER; do
    for v in before after; do
      bin=$BEFORE
      [ "$v" = after ] && bin=$AFTER
      d="$OUT/$v-$c-$r"
      # shellcheck disable=SC2086
      /usr/bin/time -f "%e %U %S" -o "$d.time" "$bin" run "$SEQ" --quiet --no-backend --model none --out "$d" ${ARGS[$c]}
      read -r wall user sys < "$d.time"
      ate=$(python3 -c "import json,sys; print('%.4f' % json.load(open(sys.argv[1]))['ate']['rmse_m'])" "$d/run.json")
      cpu=$(python3 -c "import sys; print('%.2f' % (float(sys.argv[1]) + float(sys.argv[2])))" "$user" "$sys")
      echo "| $r | $c | $v | $wall | $cpu | $ate |"
      echo "$c $v $wall" >> "$OUT/walls"
    done
  done
done
python3 - "$OUT/walls" <<'PY'
import sys, statistics as st
w = {}
for line in open(sys.argv[1]):
    c, v, wall = line.split()
    w.setdefault((c, v), []).append(float(wall))
print()
for v in ("before", "after"):
    m = {c: st.median(w[(c, v)]) for c in ("defaults", "threads1", "stride3", "stride6", "hybrid")}
    print("%-6s median wall: %s" % (v, ", ".join("%s %.2f s" % (c, m[c]) for c in m)))
    print("       fps: defaults %.1f, --threads 1 %.1f, hybrid %.1f; defaults / --threads 1 %.2fx; "
          "--stride 6 / stride 1 wall %.3f; --stride 3 / stride 1 %.3f"
          % (1000 / m["defaults"], 1000 / m["threads1"], 1000 / m["hybrid"], m["threads1"] / m["defaults"],
             m["stride6"] / m["defaults"], m["stride3"] / m["defaults"]))
PY
