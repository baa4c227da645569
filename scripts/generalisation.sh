#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Copyright (c) 2026 The ifs authors
#
# The generalisation protocol: every default that changed is measured on the part of the data
# that chose it (tune) and on a part that did not (confirm), side by side.
#
#   bash scripts/generalisation.sh [OUT]          (default OUT: out/generalisation)
#
# Parts (the hallway trials are listed in scripts/hallway_splits.txt, rendered by
# scripts/hallway_set.sh; the confirm trials were never run while a default was chosen):
#   tune     7scenes-seq frames 0-499 (stride 1, and stride 6 with gait blur);
#            hallway trials of split "tune"
#   confirm  7scenes-seq frames 500-999 (the same two ways); hallway trials of splits "confirm",
#            "holdout", "holdout2", "holdout3", "holdout4" and "holdout5" (other seeds, and the plain / dim / sparse / noisy variants)
# Methods: the defaults; `--preset paper` (the defaults before this change); each changed
# default reverted alone; the consecutive selector (the ATE the defaults must beat).
# Output: OUT/protocol.md (one table per part and input kind), and the `ifs compare` folders.
# Environment: IFS_BIN (binary, default build/bin/ifs), IFS_DATA_DIR (default ../shared/data),
# HSET (rendered hallways, default OUT/hallways), JOBS (compare runs at once, default 2).
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${1:-out/generalisation}
IFS_BIN=${IFS_BIN:-build/bin/ifs}
DATA=${IFS_DATA_DIR:-../shared/data}
HSET=${HSET:-$OUT/hallways}
JOBS=${JOBS:-2}
SEQ="$DATA/7scenes-seq"
mkdir -p "$OUT"
[ -x "$IFS_BIN" ] || { echo "generalisation.sh: $IFS_BIN not built (run scripts/setup.sh)" >&2; exit 1; }
[ -d "$SEQ" ] || { echo "generalisation.sh: $SEQ not found (set IFS_DATA_DIR)" >&2; exit 1; }

cat > "$OUT/plan.json" <<'EOF'
{"methods": [
  {"name": "defaults", "args": []},
  {"name": "paper preset", "args": ["--preset", "paper"]},
  {"name": "opencv ORB", "args": ["--orb-detector", "opencv"]},
  {"name": "ransac only", "args": ["--estimator", "ransac"]},
  {"name": "no guided", "args": ["--no-guided"]},
  {"name": "no dense fallback", "args": ["--no-dense-fallback"]},
  {"name": "no sigma gate", "args": ["--max-sigma", "0"]},
  {"name": "no motion gate", "args": ["--motion-gate", "0"]},
  {"name": "rotation rate 600", "args": ["--max-rotation-rate", "600"]},
  {"name": "no ICP override", "args": ["--dense-override-dof", "-1"]},
  {"name": "2 unobserved dof", "args": ["--max-unobserved-dof", "2"]},
  {"name": "consecutive", "args": ["--selector", "consecutive"]}
]}
EOF
# On the hallways the consecutive selector is not a contender (it breaks at every pace but slow).
python3 -c "
import json; p = json.load(open('$OUT/plan.json'))
p['methods'] = [m for m in p['methods'] if m['name'] != 'consecutive']
json.dump(p, open('$OUT/plan-hallway.json', 'w'))"

if [[ " ${KINDS:-7scenes hallway} " == *" hallway "* && -z ${NO_RENDER:-} ]]; then  # NO_RENDER=1: use what is rendered
  for split in tune confirm holdout holdout2 holdout3 holdout4 holdout5; do
    IFS_BIN="$IFS_BIN" bash scripts/hallway_set.sh "$split" "$HSET" --threads 2
  done
fi

hallways_of() {  # the rendered folders of a split, in the splits file's order
  bash scripts/hallway_set.sh "$1" "$HSET" --list
}

run_compare() {  # NAME ARGS... [--plan PLAN] (default: plan.json)
  local name=$1
  shift
  if [ -f "$OUT/$name/results.csv" ]; then
    echo "$name: done before (delete $OUT/$name to rerun)"
    return 0
  fi
  local plan=(--plan "$OUT/plan.json")
  [[ " $* " == *" --plan "* ]] && plan=()
  echo "$name: ifs compare $*"
  mkdir -p "$(dirname "$OUT/$name")"
  # --models none: no run fuses a model, so the methods' times compare as before the model views.
  "$IFS_BIN" compare "$@" "${plan[@]}" --models none --out "$OUT/$name" > "$OUT/$name.log" 2>&1 ||
    { echo "$name failed: see $OUT/$name.log" >&2; return 1; }
}

pids=()
wait_slot() {
  while [ "$(jobs -rp | wc -l)" -ge "$JOBS" ]; do sleep 1; done
}
KINDS=${KINDS:-7scenes hallway}  # what to run (the report needs both)
for part in "tune:--last 499" "confirm:--first 500"; do
  split=${part%%:*}
  range=${part#*:}
  if [[ " $KINDS " == *" 7scenes "* ]]; then
    wait_slot; run_compare "$split-7scenes" "$SEQ" $range & pids+=($!)
    wait_slot; run_compare "$split-7scenes-stride6-gait" "$SEQ" $range --stride 6 --gait-blur & pids+=($!)
  fi
  if [[ " $KINDS " == *" hallway "* ]]; then
    halls=()
    for hs in $split $([[ $split == confirm ]] && echo holdout holdout2 holdout3 holdout4 holdout5); do  # the held-out splits confirm
      mapfile -t -O "${#halls[@]}" halls < <(hallways_of "$hs")
    done
    for h in "${halls[@]}"; do
      [[ -f $h/rgb.txt ]] || { echo "$h: not rendered (yet), skipped"; continue; }
      wait_slot; run_compare "$split-hallway/$(basename "$h")" "$h" --plan "$OUT/plan-hallway.json" & pids+=($!)
    done
  fi
done
status=0
for p in "${pids[@]}"; do wait "$p" || status=1; done
[ "$status" = 0 ] || { echo "generalisation.sh: a compare run failed" >&2; exit 1; }
[[ " $KINDS " == *" 7scenes "* && " $KINDS " == *" hallway "* ]] || { echo "KINDS=$KINDS: no report"; exit 0; }

python3 - "$OUT" <<'PY'
import csv, sys, statistics as st
out = sys.argv[1]
parts = [("7-Scenes stride 1", "7scenes"), ("7-Scenes stride 6 + gait blur", "7scenes-stride6-gait"), ("hallway trials", "hallway")]
import glob, os
def load(name):
    files = [f"{out}/{name}/results.csv"] if os.path.exists(f"{out}/{name}/results.csv") else sorted(glob.glob(f"{out}/{name}/*/results.csv"))
    rows = []
    for fn in files:
        with open(fn) as f:
            rows += list(csv.DictReader(f))
    return rows
def num(x):
    try: return float(x)
    except (TypeError, ValueError): return None
lines = ["# Generalisation protocol", "",
         "Each changed default on the data that chose it (tune) and on data that did not (confirm). "
         "Per method: mean ATE RMSE [m] over the inputs, mean consistent coverage, the worst input's consistent "
         "coverage, mean segments. Command: `bash scripts/generalisation.sh`.", ""]
for title, key in parts:
    lines += [f"## {title}", "", "| method | tune ATE | confirm ATE | tune consistent (mean / worst) | confirm consistent (mean / worst) | tune segments | confirm segments |", "|---|---|---|---|---|---|---|"]
    rows = {s: load(f"{s}-{key}") for s in ("tune", "confirm")}
    methods = list(dict.fromkeys(r["method"] for r in rows["tune"]))
    for m in methods:
        cells = []
        stats = {}
        for s in ("tune", "confirm"):
            rs = [r for r in rows[s] if r["method"] == m]
            ate = [num(r["ate_rmse_m"]) for r in rs if num(r["ate_rmse_m"]) is not None]
            con = [num(r["consistent_coverage"]) for r in rs if num(r["consistent_coverage"]) is not None]
            seg = [num(r["segments"]) for r in rs if num(r["segments"]) is not None]
            stats[s] = (f"{st.mean(ate):.3f}" if ate else "-",
                        f"{100*st.mean(con):.1f}% / {100*min(con):.1f}%" if con else "-",
                        f"{st.mean(seg):.1f}" if seg else "-")
        lines.append(f"| {m} | {stats['tune'][0]} | {stats['confirm'][0]} | {stats['tune'][1]} | {stats['confirm'][1]} | {stats['tune'][2]} | {stats['confirm'][2]} |")
    lines.append("")
    lines += [f"Per input ({title}, defaults):", ""]
    for s in ("tune", "confirm"):
        for r in rows[s]:
            if r["method"] == "defaults":
                c = num(r["consistent_coverage"])
                lines.append(f"- {s} {r['input']}: ATE {r['ate_rmse_m']} m, consistent {'-' if c is None else f'{100*c:.1f}%'}, segments {r['segments']}")
    lines.append("")
open(f"{out}/protocol.md", "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
print(f"wrote {out}/protocol.md")
PY
