#!/usr/bin/env bash
# The mapping back-end's cost on 7scenes-seq: `ifs run` at the defaults (back-end and mesh)
# against `--no-loops --no-optimize --model none` (the issue's baseline), odometry alone
# (`--no-backend --model none`) and the defaults on one thread (`--threads 1`), in ROUNDS
# interleaved rounds; prints wall and CPU seconds, peak RSS, keyframes and ATE per run and the
# medians' ratios. Usage: scripts/bench_backend.sh [DATA_DIR] [ROUNDS]
set -euo pipefail
cd "$(dirname "$0")/.."
DATA=${1:-../shared/data}
ROUNDS=${2:-3}
IFS_BIN=${IFS_BIN:-build/bin/ifs}
SEQ="$DATA/7scenes-seq"
OUT=$(mktemp -d)
trap 'rm -rf "$OUT"' EXIT
declare -A ARGS=(
  [defaults]=""
  [baseline]="--no-loops --no-optimize --model none"
  [odometry]="--no-backend --model none"
  [threads1]="--threads 1"
)
ORDER="defaults baseline odometry threads1"
echo "# $(date -u +%FT%TZ) $(nproc) cores, load $(cut -d' ' -f1-3 /proc/loadavg), commit $(git rev-parse --short HEAD 2>/dev/null || echo -)"
printf "| round | config | wall s | cpu s | peak RSS MB | keyframes | ATE m | back-end s | mesh s |\n|---|---|---|---|---|---|---|---|---|\n"
for r in $(seq 1 "$ROUNDS"); do
  for c in $ORDER; do
    d="$OUT/$c-$r"
    # shellcheck disable=SC2086
    /usr/bin/time -f "%e %U %S %M" -o "$d.time" "$IFS_BIN" run "$SEQ" --quiet --out "$d" ${ARGS[$c]}
    read -r wall user sys rss < "$d.time"
    python3 - "$d" "$r" "$c" "$wall" "$user" "$sys" "$rss" <<'PY'
import json, sys
d, r, c, wall, user, sys_, rss = sys.argv[1:]
j = json.load(open(d + "/run.json"))
be = j.get("backend", {}).get("seconds")
mo = j.get("model", {})
mesh = (mo.get("integrate_s", 0) + mo.get("extract_s", 0)) if mo else None
f = lambda x: "-" if x is None else "%.2f" % x
print("| %s | %s | %s | %.2f | %.0f | %d | %.4f | %s | %s |" % (r, c, wall, float(user) + float(sys_), int(rss) / 1024,
      j["counts"]["keyframes"], j["ate"]["rmse_m"], f(be), f(mesh)))
with open(d + ".wall", "w") as o: o.write(wall)
PY
  done
done
python3 - "$OUT" "$ROUNDS" <<'PY'
import sys, statistics
out, rounds = sys.argv[1], int(sys.argv[2])
med = {c: statistics.median(float(open("%s/%s-%d.wall" % (out, c, r)).read()) for r in range(1, rounds + 1))
       for c in ["defaults", "baseline", "odometry", "threads1"]}
print()
for c, v in med.items(): print("median wall %-9s %.2f s" % (c, v))
print("defaults / baseline (--no-loops --no-optimize --model none): %.3f" % (med["defaults"] / med["baseline"]))
print("defaults / odometry alone (--no-backend --model none):      %.3f" % (med["defaults"] / med["odometry"]))
print("defaults --threads 1 / defaults:                            %.3f" % (med["threads1"] / med["defaults"]))
PY
