#!/usr/bin/env bash
# Sweeps --loop-threshold over a TUC run for each map back end given, and prints one table row
# per (variant, threshold): ATE of the final map, online, dead reckoning (m), loop closures and
# wall seconds. `ratslam eval --tuc` sweeps one configuration; this compares several side by side.
#
# Usage: tools/tuc_map_solver_sweep.sh DATASET OUT_DIR "THRESHOLDS" VARIANT...
#   DATASET: Lecture_Hall or Corridor (files in ../shared/data/tuc_slam)
#   VARIANT: name=key:value,key:value  ([ratslam] keys added to the tuc preset), e.g.
#            relax=  bounded=exp_bounded_loops:200  ceres_dcs=map_solver:ceres,map_robust:dcs
# Needs build/ratslam and python3 (to read summary.json).
set -euo pipefail
dataset=$1 out=$2 thresholds=$3
shift 3
data=${RATSLAM_TUC_DIR:-../shared/data/tuc_slam}
mkdir -p "$out"
preset='[general]
topic_root=tuc
[ratslam]
template_x_size=60
template_y_size=10
pc_dim_xy=30
pc_cell_x_size=0.5
exp_delta_pc_threshold=1.0
pc_vt_inject_energy=0.15
vt_active_decay=1.0
exp_loops=20'
printf '%-28s %6s %9s %9s %9s %6s %7s\n' variant thresh ate_map ate_onl ate_dr loops wall_s
for variant in "$@"; do
  name=${variant%%=*} keys=${variant#*=}
  ini="$out/$name.ini"
  { echo "$preset"; [ -n "$keys" ] && tr ',' '\n' <<<"$keys" | sed 's/:/=/'; } >"$ini"
  for t in $thresholds; do
    run="$out/${name}_$t"
    rm -rf "$run"
    start=$(date +%s.%N)
    build/ratslam run --tuc "$data/${dataset}_Input.txt" --trajectory-gt "$data/${dataset}_GT.txt" \
      --config "$ini" --loop-threshold "$t" --no-plots --no-progress --out "$run" >/dev/null 2>"$run.log"
    end=$(date +%s.%N)
    python3 - "$run/summary.json" "$name" "$t" "$start" "$end" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
print('%-28s %6s %9.3f %9.3f %9.3f %6d %7.1f' % (sys.argv[2], sys.argv[3], s['ate_rmse_m'],
      s['ate_rmse_online_m'], s['ate_rmse_dead_reckoning_m'], s['loop_closures'],
      float(sys.argv[5]) - float(sys.argv[4])))
PY
  done
done
