#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Renders a named split of synthetic hallway trials (`ifs synth hallway`) into OUT/SPLIT/:
#
#   scripts/hallway_set.sh SPLIT OUT [--threads N] [--ifs PATH] [--list]
#
# The splits are the lines of scripts/hallway_splits.txt (split trial variant seed length_m), so
# that every script reads the same list (the file says what each split is and when it was
# added): tune (the trials defaults may be chosen on), and the held-out confirm, holdout,
# holdout2, holdout3, holdout4 and holdout5. A 44 m trial renders in 30-60 s on 2 cores.
# THE CONFIRMATION TRIALS MUST NEVER BE USED FOR TUNING: choose parameters and defaults on `tune`
# only, then run `confirm` once to check that they carry over to hallways they were not chosen on.
#
# Each trial goes to OUT/SPLIT/<trial>-<variant>-s<seed>-<length>m/ (a TUM folder with
# groundtruth.txt and hallway.json). A trial whose hallway.json equals what the options give now
# (`ifs synth hallway --print-spec`) is skipped; anything else is rendered into a .partial folder
# and moved in place when complete. Times go to OUT/SPLIT/render_log.txt.
# The ifs binary: --ifs PATH, else $IFS_BIN, else build/bin/ifs of this checkout, else `ifs` on PATH.
set -euo pipefail

usage() { sed -n '3,4p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }
[[ $# -ge 2 ]] || usage
split=$1 out=$2
shift 2
threads=0 ifs=${IFS_BIN:-} list_only=0
while [[ $# -gt 0 ]]; do
  case $1 in
    --threads) threads=$2; shift 2 ;;
    --ifs) ifs=$2; shift 2 ;;
    --list) list_only=1; shift ;;
    *) echo "hallway_set.sh: unknown option $1" >&2; usage ;;
  esac
done
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
splits=$here/hallway_splits.txt
if [[ -z $ifs ]]; then
  if [[ -x $here/../build/bin/ifs ]]; then ifs=$here/../build/bin/ifs; else ifs=$(command -v ifs || true); fi
fi
[[ -n $ifs && -x $ifs ]] || { echo "hallway_set.sh: no ifs binary (--ifs PATH or IFS_BIN)" >&2; exit 2; }

mapfile -t rows < <(awk -v s="$split" '!/^#/ && NF >= 5 && $1 == s { print $2, $3, $4, $5 }' "$splits")
[[ ${#rows[@]} -gt 0 ]] || {
  echo "hallway_set.sh: no split '$split' in $splits (have: $(awk '!/^#/ && NF >= 5 {print $1}' "$splits" | sort -u | tr '\n' ' '))" >&2
  exit 2
}
dest=$out/$split
mkdir -p "$dest"
log=$dest/render_log.txt
t_all=$(date +%s)
for row in "${rows[@]}"; do
  read -r trial variant seed length <<<"$row"
  name=$trial-$variant-s$seed-${length}m
  dir=$dest/$name
  if [[ $list_only == 1 ]]; then echo "$dir"; continue; fi
  args=(synth hallway --trial "$trial" --variant "$variant" --seed "$seed" --length "$length" --threads "$threads")
  spec=$("$ifs" "${args[@]}" --out "$dir" --print-spec)
  if [[ -f $dir/hallway.json ]] && [[ "$(cat "$dir/hallway.json")" == "$spec" ]]; then
    echo "$name: already rendered, skipped"
    continue
  fi
  rm -rf "$dir.partial"
  t0=$(date +%s)
  "$ifs" "${args[@]}" --quiet --out "$dir.partial"
  rm -rf "$dir"
  mv "$dir.partial" "$dir"
  t1=$(date +%s)
  echo "$name: rendered in $((t1 - t0)) s"
  echo "$(date -u +%FT%TZ) $name $((t1 - t0)) s threads=$threads" >>"$log"
done
[[ $list_only == 1 ]] || echo "$split: done in $(( $(date +%s) - t_all )) s -> $dest"
