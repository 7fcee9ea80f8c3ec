#!/usr/bin/env bash
# The rigid-body validation runs of docs/validation/bodies.md, at the shipped resolution
# and at half its spacing, each with its wall time in OUT/times.txt, then the plots:
#   bash tools/bodies/validation_runs.sh [OUT]   (default /tmp/flumen_bodies; about 1 h on 2 cores)
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
out="${1:-/tmp/flumen_bodies}"
flumen="$root/build/bin/flumen"
mkdir -p "$out"
run() {  # name, scene, options...
  local name="$1" scene="$2"
  shift 2
  local t0=$(date +%s.%N)
  "$flumen" run "$root/configs/$scene" --out "$out/$name" --overwrite --log-level warn \
    --set output.frame_interval=0 "$@"
  echo "$name $(echo "$(date +%s.%N) - $t0" | bc) s" | tee -a "$out/times.txt"
}
tilt="--set geometry.2.angle=10"
tall="--set geometry.2.min=[0.9,0.3] --set geometry.2.max=[1.1,0.7]"
for dp in 0.02 0.01; do
  run "archimedes_dp$dp" floating_box2d.json --set discretisation.spacing=$dp
  run "decay_dp$dp" heave_decay2d.json --set discretisation.spacing=$dp
  run "roll_stable_dp$dp" floating_box2d.json --set discretisation.spacing=$dp $tilt
  run "roll_unstable_dp$dp" floating_box2d.json --set discretisation.spacing=$dp $tilt $tall
done
for dp in 0.02 0.01; do
  run "sinking_dp$dp" sinking_box2d.json --set discretisation.spacing=$dp
done
for dp in 0.04 0.02; do
  run "cube_dp$dp" floating_cube3d.json --set discretisation.spacing=$dp
  run "cube_tilted_dp$dp" floating_cube3d.json --set discretisation.spacing=$dp $tilt
done
for dp in 0.02 0.01; do
  /usr/bin/python3 "$root/tools/bodies/plot_bodies.py" archimedes="$out/archimedes_dp$dp" \
    decay="$out/decay_dp$dp" roll_stable="$out/roll_stable_dp$dp" \
    roll_unstable="$out/roll_unstable_dp$dp" sinking="$out/sinking_dp$dp" \
    --out "$out/bodies_dp$dp.png"
done
