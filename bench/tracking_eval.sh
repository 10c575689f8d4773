#!/usr/bin/env bash
# The tracking evaluation of docs/benchmarks.md ("Tracking"), end to end with `liotrack track`:
#   1. the ablation (seed 000, Table III) on the ten shared KITTI sequences, world frame (OXTS);
#   2. the same without ego poses (sensor frame);
#   3. the tuning split: tune set 0002 0004 0005 0011 0020, check set 0000 0003 0007 0009 0017;
#   4. AB3DMOT's own setting for its published numbers: 3D IoU >= 0.25 (eval.preset=kitti_3d);
#   5. the ablation on the simulator (urban, 60 s each) at its default detector settings
#      (seeds 1-12, with the KITTI-tuned and with the library's default tracker preset), with
#      persistent flips of every parked car and 30 % random flips, and with 0.5 m position
#      noise (seeds 1-3).
# Usage: bench/tracking_eval.sh BUILD_DIR OUT_DIR [KITTI_DIR]
set -euo pipefail
build=${1:?usage: tracking_eval.sh BUILD_DIR OUT_DIR [KITTI_DIR]}
out=${2:?usage: tracking_eval.sh BUILD_DIR OUT_DIR [KITTI_DIR]}
kitti=${3:-${LIOTRACK_KITTI_DIR:-/work/shared/data/kitti-tracking}}
exe="$build/apps/liotrack/liotrack"
all=0000,0002,0003,0004,0005,0007,0009,0011,0017,0020
tune=0002,0004,0005,0011,0020
check=0000,0003,0007,0009,0017
mkdir -p "$out"

run() {  # name, arguments...
  local name=$1
  shift
  echo "== $name: liotrack track --ablation $*"
  "$exe" track --ablation "$@" --out "$out/$name" -q | tee "$out/$name.txt"
}

run kitti_world --kitti "$kitti" --sequence "$all"
run kitti_sensor --kitti "$kitti" --sequence "$all" --poses none
run kitti_tune --kitti "$kitti" --sequence "$tune" --methods lio_track,ab3dmot
run kitti_check --kitti "$kitti" --sequence "$check" --methods lio_track,ab3dmot
run kitti_ab3dmot_raw --kitti "$kitti" --sequence "$all" --methods ab3dmot --set score_filter.mode=off
run kitti_3d --kitti "$kitti" --sequence "$all" --methods lio_track,ab3dmot --set eval.preset=kitti_3d \
    --set score_filter.mode=off
run sim_default --sim-scene urban --sim-seed 1,2,3,4,5,6,7,8,9,10,11,12
run sim_default_preset --sim-scene urban --sim-seed 1,2,3,4,5,6,7,8,9,10,11,12 --tracker-preset default \
    --methods lio_track,no_ndd
run sim_flips --methods lio_track,no_ndd --sim-scene urban --sim-seed 1,2,3 --set sim.detector.persistent_flip_fraction=1.0 \
    --set sim.detector.flip_probability=0.3
run sim_noise --sim-scene urban --sim-seed 1,2,3 --set sim.detector.position_noise=0.5 \
    --set sim.detector.persistent_flip_fraction=1.0
echo "tables: $out/*/ablation.md, numbers: $out/*/ablation.json"
