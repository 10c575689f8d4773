#!/bin/bash
# The harbour floors of issue 7 (docs/benchmarks.md, "Simulated harbour"): simulates the 60 s
# harbour for seeds 1-3 and runs `liotrack fuse` with the default configuration (telemetry
# poses) and with the ground-truth poses; prints one table row per run. Needs python3.
#   bench/harbour_fusion.sh BUILD_DIR [WORK_DIR] [-- extra fuse options, e.g. --set k=v]
set -euo pipefail
build=${1:?usage: harbour_fusion.sh BUILD_DIR [WORK_DIR] [-- fuse options]}
work=${2:-$(mktemp -d)}
shift $(( $# >= 2 ? 2 : 1 ))
[[ "${1:-}" == "--" ]] && shift
exe="$build/apps/liotrack/liotrack"
echo "| seed | poses | matched / labelled | centre median all (moving) m | heading median deg | id switches (moving) | false moving | moving tracks off their label | ms/frame |"
echo "|---|---|---:|---:|---:|---:|---:|---:|---:|"
for seed in 1 2 3; do
  sim="$work/sim$seed"
  [[ -f "$sim/meta.json" ]] || "$exe" sim harbour --frames 600 --set seed=$seed --out "$sim" -q > /dev/null
  for poses in telemetry oxts; do
    out="$work/fuse_${seed}_$poses"
    "$exe" fuse --sim "$sim" --poses $poses --out "$out" --no-report -q "$@" > "$out.log"
    python3 - "$seed" "$poses" "$out/summary.json" <<'PY'
import json, sys
seed, poses, path = sys.argv[1:4]
d = json.load(open(path)); e = d["evaluation"]; a = e["all"]; m = e["moving"]
print(f"| {seed} | {poses} | {a['matched']} / {a['labelled']} | {a['centre_error_m']['median']:.3f} "
      f"({m['centre_error_m']['median']:.3f}) | {a['heading_error_deg_median']:.2f} | {m['id_switches']} | "
      f"{e['false_moving_reports']} | {e['misplaced_moving_reports']} | {d['ms_per_frame']:.2f} |")
PY
  done
done
