#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Reproduces the mesh-quality figures of README.md ("Mesh quality"):
#  (a) 7scenes-seq at the defaults: the mesh of the run's keyframes at their estimated poses
#      (SE(3)-aligned to the ground truth) against the mesh of the same keyframes at their
#      ground-truth poses: symmetric Chamfer distance (target <= 2.5 cm), as the trajectory
#      alignment leaves them and after the rigid ICP refinement of `ifs eval mesh --refine`;
#  (b) the synthetic hallway, trial slow1, 44 m: the mesh of the run's keyframes at their
#      ground-truth poses and at their estimated poses (SE(3)-aligned), each against the true
#      surfaces: median / p95 vertex distance.
# Usage: scripts/mesh_quality.sh [OUT_DIR]   (default out/mesh-quality)
# Environment: IFS_BIN (the ifs binary, default build/bin/ifs; not IFS, the shell's field separator), IFS_DATA_DIR (default ../shared/data),
#   HALLWAY (an existing `ifs synth hallway --trial slow1 --length 44` folder; else it is
#   rendered into OUT_DIR, which takes long: 1320 frames with motion blur; the README figures
#   used `ifs synth hallway --trial slow1 --variant sparse --seed 13 --length 44`).
set -euo pipefail
IFS_BIN=${IFS_BIN:-build/bin/ifs}
DATA=${IFS_DATA_DIR:-../shared/data}
OUT=${1:-out/mesh-quality}
SEQ="$DATA/7scenes-seq"
mkdir -p "$OUT"

figure() {  # figure NAME JSON: the JSON's figures on one line
  python3 - "$1" "$2" <<'PY'
import json, sys
name, path = sys.argv[1], sys.argv[2]
j = json.load(open(path))
if "chamfer" in j:
    for label, r in [("", j)] + ([(" refined", j["refined"])] if "refined" in j else []):
        a, b = r["est_to_ref"], r["ref_to_est"]
        moved = f" (moved {r['translation_m']*100:.2f} cm, {r['rotation_deg']:.3f} deg)" if label else ""
        print(f"{name}{label}: Chamfer {r['chamfer']*100:.2f} cm{moved} (est->ref mean {a['mean']*100:.2f} median {a['median']*100:.2f} "
              f"p90 {a['p90']*100:.2f} cm; ref->est mean {b['mean']*100:.2f} median {b['median']*100:.2f} p90 {b['p90']*100:.2f} cm)")
else:
    s = j["to_surfaces"]
    print(f"{name}: {s['count']} vertices, median {s['median']*100:.2f} cm, p95 {s['p95']*100:.2f} cm, "
          f"mean {s['mean']*100:.2f} cm")
PY
}

# ---- (a) 7-Scenes ----------------------------------------------------------------------------
"$IFS_BIN" run "$SEQ" --out "$OUT/7scenes-run" --quiet
"$IFS_BIN" eval ape "$SEQ" "$OUT/7scenes-run/trajectory.tum" --json > "$OUT/7scenes-ape.json"
"$IFS_BIN" mesh "$SEQ" --trajectory "$SEQ" --stamps "$OUT/7scenes-run/trajectory.tum" --out "$OUT/7scenes-gt.ply"
"$IFS_BIN" mesh "$SEQ" --trajectory "$OUT/7scenes-run/trajectory.tum" --align-to "$SEQ" --out "$OUT/7scenes-est.ply"
"$IFS_BIN" eval mesh "$OUT/7scenes-est.ply" "$OUT/7scenes-gt.ply" --refine --json "$OUT/7scenes-chamfer.json"

# ---- (b) hallway slow1, 44 m -------------------------------------------------------------------
H=${HALLWAY:-$OUT/slow1}
if [ ! -f "$H/hallway.json" ]; then
  "$IFS_BIN" synth hallway --trial slow1 --length 44 --out "$H" --quiet
fi
"$IFS_BIN" run "$H" --out "$OUT/slow1-run" --quiet
"$IFS_BIN" eval ape "$H/groundtruth.txt" "$OUT/slow1-run/trajectory.tum" --json > "$OUT/slow1-ape.json"
"$IFS_BIN" mesh "$H" --trajectory "$H/groundtruth.txt" --stamps "$OUT/slow1-run/trajectory.tum" --out "$OUT/slow1-gt.ply"
"$IFS_BIN" mesh "$H" --trajectory "$OUT/slow1-run/trajectory.tum" --align-to "$H/groundtruth.txt" --out "$OUT/slow1-est.ply"
"$IFS_BIN" eval mesh "$OUT/slow1-gt.ply" --hallway "$H" --json "$OUT/slow1-gt-surfaces.json"
"$IFS_BIN" eval mesh "$OUT/slow1-est.ply" --hallway "$H" --json "$OUT/slow1-est-surfaces.json"
"$IFS_BIN" eval mesh "$OUT/slow1-est.ply" "$OUT/slow1-gt.ply" --refine --json "$OUT/slow1-chamfer.json"

echo "---- figures ($OUT) ----"
python3 -c "import json;j=json.load(open('$OUT/7scenes-ape.json'));print(f\"7scenes keyframe ATE RMSE {j['rmse']*100:.2f} cm over {j['pairs']} keyframes\")"
figure "7scenes est vs gt mesh" "$OUT/7scenes-chamfer.json"
python3 -c "import json;j=json.load(open('$OUT/slow1-ape.json'));print(f\"slow1 keyframe ATE RMSE {j['rmse']*100:.2f} cm over {j['pairs']} keyframes\")"
figure "slow1 gt-pose mesh to true surfaces" "$OUT/slow1-gt-surfaces.json"
figure "slow1 est-pose mesh to true surfaces" "$OUT/slow1-est-surfaces.json"
figure "slow1 est vs gt mesh" "$OUT/slow1-chamfer.json"
