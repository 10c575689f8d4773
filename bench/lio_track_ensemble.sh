#!/usr/bin/env bash
# Plain LIO against full LIO-Track over an ensemble: seeds x registration voxel sizes. On the
# simulator the APE of one configuration is chaotic at the centimetre level (a 3 % change of
# odometry.registration_voxel moves plain LIO's APE on urban seed 3 from 0.0149 to 0.0060-
# 0.0194 m), so a comparison of single runs says little; this script reports every run and the
# means (docs/benchmarks.md, "LIO-Track ensemble").
#   bench/lio_track_ensemble.sh LIOTRACK_BINARY SCENE OUT_DIR [SEEDS] [VOXELS]
# e.g. bench/lio_track_ensemble.sh build-joint/apps/liotrack/liotrack intersection /tmp/ens "1 2 3" "1.4 1.45 1.5 1.55 1.6"
set -euo pipefail
bin=$1
scene=$2
out=$3
seeds=${4:-"1 2 3"}
voxels=${5:-"1.4 1.45 1.5 1.55 1.6"}
mkdir -p "$out"
run() {  # mode seed voxel
  local mode=$1 seed=$2 voxel=$3 extra=()
  [ "$mode" = plain ] && extra=(--set joint.coupling=none --set corridor.online=false)
  "$bin" run --sim-scene "$scene" --frames 300 -q --no-report --set input.sim.seed="$seed" \
    --set odometry.registration_voxel="$voxel" "${extra[@]}" --out "$out/$mode-$seed-$voxel" > /dev/null
}
for seed in $seeds; do
  for voxel in $voxels; do
    run plain "$seed" "$voxel" &
    run full "$seed" "$voxel"
    wait
  done
done
python3 - "$out" "$seeds" "$voxels" <<'PY'
import json, sys
out, seeds, voxels = sys.argv[1], sys.argv[2].split(), sys.argv[3].split()
def m(mode, s, v, key):
    return json.load(open(f"{out}/{mode}-{s}-{v}/metrics.json"))[key]
print("| seed | registration voxel m | plain APE m | full APE m | full / plain | plain HOTA Car | full HOTA Car |")
print("|---|---|---|---|---|---|---|")
ratios, ps, fs, better = [], [], [], 0
for s in seeds:
    for v in voxels:
        p, f = m("plain", s, v, "ape.translation_m.rmse"), m("full", s, v, "ape.translation_m.rmse")
        hp, hf = m("plain", s, v, "mot.car.hota.hota"), m("full", s, v, "mot.car.hota.hota")
        ps.append(p); fs.append(f); ratios.append(f / p); better += f < p
        print(f"| {s} | {v} | {p:.4f} | {f:.4f} | {f / p:.2f} | {hp:.3f} | {hf:.3f} |")
n = len(ratios)
srt = sorted(ratios)
med = srt[n // 2] if n % 2 else 0.5 * (srt[n // 2 - 1] + srt[n // 2])
print(f"\nmean APE plain {sum(ps) / n:.4f} m, full {sum(fs) / n:.4f} m ({100 * (sum(fs) / sum(ps) - 1):+.0f} %); "
      f"median full/plain {med:.2f}; full lower in {better} of {n} runs")
PY
