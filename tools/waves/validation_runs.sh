#!/usr/bin/env bash
# The wave-flume runs behind docs/validation/waves.md: piston at kd = 0.5, 1.0 and 2.0 and
# the flap at kd = 1.0, at d/dp = 20, then the plots. Usage, from the repository root:
#   bash tools/waves/validation_runs.sh [OUT_DIR (default results/waves)] [THREADS (default 2)]
# About 25 minutes on 2 cores. A finished run (its summary.json present) is kept.
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${1:-results/waves}
threads=${2:-2}
flumen=build/bin/flumen
scene=configs/waveflume2d.json
# The regression tests' faster scheme: one rate evaluation a step.
vv='{"type": "integrator.velocity_verlet", "predict": true, "cfl": 0.2}'
gauges() {  # name:x ... -> a probes list
  local list="" sep=""
  for g in "$@"; do
    list+="$sep{\"type\": \"probe.wave_gauge\", \"name\": \"${g%%:*}\", \"x\": ${g##*:}, \"interval\": 0.01}"
    sep=", "
  done
  echo "[$list]"
}
run() {  # name, then --set arguments
  local name=$1
  shift
  if [[ -f $out/$name/summary.json ]]; then
    echo "$name: kept"
    return
  fi
  echo "$name: running"
  "$flumen" run "$scene" --overwrite --threads "$threads" --out "$out/$name" \
    --set discretisation.spacing=0.025 --set output.frame_interval=0 --set "integrator=$vv" "$@" \
    > "$out/$name.log" 2>&1 || { tail -n 5 "$out/$name.log"; exit 1; }
}
short_flume() {  # the flume's end = the damping zone's end, and where the zone starts
  echo --set geometry.0.max.0="$1" --set geometry.1.max.0="$1" --set domain.max.0="$(python3 -c "print($1 + 0.3)")" \
    --set components.6.x_start="$2" --set components.6.x_end="$1"
}
mkdir -p "$out"
# kd = 1.0 in the shipped 24 m flume: the decay of H along it and the phase speed.
run piston_kd1.0 --set run.end_time=20 \
  --set "probes=$(gauges gauge_1:1.0 gauge_1.5:1.5 gauge_2:2.0 gauge_2.785:2.785 gauge_4:4.0 gauge_6:6.0 gauge_8:8.0 gauge_10:10.0 gauge_12:12.0 gauge_14:14.0 gauge_16:16.0)"
# shellcheck disable=SC2046
run piston_kd0.5 --set run.end_time=28 --set components.5.period=2.9510 --set components.5.wave_height=0.05 \
  $(short_flume 9.3 3.0) --set "probes=$(gauges gauge_1:1.0 gauge_1.5:1.5 gauge_2:2.0 gauge_2.571:2.571)"
# shellcheck disable=SC2046
run piston_kd2.0 --set run.end_time=12.5 --set components.5.period=1.0216 --set components.5.wave_height=0.03 \
  $(short_flume 4.9 2.5) --set "probes=$(gauges gauge_1:1.0 gauge_1.393:1.393 gauge_1.5:1.5 gauge_2:2.0)"
# shellcheck disable=SC2046
run flap_kd1.0 --set run.end_time=16 --set components.5.type=wavemaker.flap \
  $(short_flume 9.7 5.0) --set "probes=$(gauges gauge_1:1.0 gauge_1.5:1.5 gauge_2:2.0 gauge_2.785:2.785)"
/usr/bin/python3 tools/waves/plot_waves.py "$out" docs/validation
