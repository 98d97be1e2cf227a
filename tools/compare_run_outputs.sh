#!/usr/bin/env bash
# Runs two ratslam programs on the same inputs and compares every output file byte for byte, to
# show a refactoring changed no result: the demo, Gardens Point day_left -> day_right (raw),
# day_left with the hsi and the gist front ends (FFTW_ESTIMATE plans: the same in every run) and
# the RTAB-Map loop samples. summary.json is compared without the keys that differ between any
# two runs of one program: the wall time (seconds, frames_per_second) and
# templates_read_fraction (how much the parallel pruned scans read depends on thread timing;
# their matches do not).
# IGNORE_KEYS="k1 k2" drops more keys (for a change that redefines a count on purpose). Exits 1 if
# anything differs.
#
#   tools/compare_run_outputs.sh OLD_RATSLAM NEW_RATSLAM [WORK_DIR]
set -euo pipefail
[ $# -ge 2 ] || { sed -n '2,10p' "$0"; exit 2; }
old=$1 new=$2 work=${3:-$(mktemp -d)}
data=${RATSLAM_SHARED_DATA_DIR:-$(cd "$(dirname "$0")/.." && pwd)/../shared/data}
gp=$data/gardens_point_walking rtab=$data/rtabmap_loop_samples
mkdir -p "$work"

run_case() {  # name, then the arguments after the program
  local name=$1; shift
  for side in old new; do
    local program=$old; [ $side = new ] && program=$new
    rm -rf "$work/$name-$side"
    "$program" "$@" --out "$work/$name-$side" > "$work/$name-$side.log" 2>&1 ||
      { echo "$name: $side program failed (log: $work/$name-$side.log)"; return 1; }
  done
}

differs=0
compare_case() {
  local name=$1 a=$work/$1-old b=$work/$1-new
  local files
  files=$( (cd "$a" && find . -type f; cd "$b" && find . -type f) | sort -u | grep -v '^./route/')
  for f in $files; do
    if [ ! -f "$a/$f" ] || [ ! -f "$b/$f" ]; then
      echo "$name: $f only in one run"; differs=1; continue
    fi
    if [ "$(basename "$f")" = summary.json ]; then
      if ! /usr/bin/python3 - "$a/$f" "$b/$f" "${IGNORE_KEYS:-}" <<'PY'
import json, sys
drop = {"seconds", "frames_per_second", "templates_read_fraction"} | set(sys.argv[3].split())
a, b = (json.load(open(p)) for p in sys.argv[1:3])
for d in (a, b):
    for k in drop: d.pop(k, None)
sys.exit(0 if a == b else 1)
PY
      then echo "$name: $f differs (beyond the run-to-run keys)"; differs=1; fi
    elif ! cmp -s "$a/$f" "$b/$f"; then
      echo "$name: $f differs"; differs=1
    fi
  done
  echo "$name: compared $(echo "$files" | wc -w) files"
}

run_case demo demo --no-progress && compare_case demo
run_case gardens_point run --preset gardens_point --images "$gp/day_left" \
  --images "$gp/day_right" --frontend raw --backend cpu --no-progress && compare_case gardens_point
for frontend in hsi gist; do
  run_case gardens_point_$frontend run --preset gardens_point --images "$gp/day_left" \
    --frontend $frontend --backend cpu --no-progress && compare_case gardens_point_$frontend
done
run_case rtabmap run --preset gardens_point --images "$rtab/images" --frontend raw --backend cpu \
  --no-progress && compare_case rtabmap
[ $differs = 0 ] && echo "identical outputs" || echo "outputs differ"
exit $differs
