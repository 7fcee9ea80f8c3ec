#!/usr/bin/env bash
# The finer run of docs/validation/waves.md (the specification asks d/dp >= 20 and H/dp >= 8 with
# H/L <= 0.02): the piston at kd = 1.0, H = 0.06 m, dp = 7.5 mm (d/dp = 66.7, H/dp = 8.0),
# in an 8 m flume whose damping zone covers 3.3-8.0 m (1.5 wavelengths), for 16.5 s: the
# 5 periods after the whole train has reached 4 d. 77 000 particles, 230 000 steps: about
# 2 hours on 2 cores; it checkpoints every 10 minutes of wall time, so an interrupted run
# goes on with `build/bin/flumen resume OUT_DIR/piston_kd1.0_fine`.
# Usage, from the repository root: bash tools/waves/fine_run.sh [OUT_DIR (default results/waves)] [THREADS (default 2)]
# then tools/waves/plot_waves.py OUT_DIR docs/validation puts it in the table.
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${1:-results/waves}
threads=${2:-2}
mkdir -p "$out"
gauge() {  # name x [window start]: the analysis window over 5 periods from the start
  local fit=""
  [[ $# -gt 2 ]] && fit=", \"period\": 1.6254, \"window\": [$3, $(python3 -c "print(round($3 + 5 * 1.6254, 2))")], \"reference_height\": 0.06"
  echo "{\"type\": \"probe.wave_gauge\", \"name\": \"$1\", \"x\": $2, \"interval\": 0.01$fit}"
}
probes="[$(gauge gauge_1m 1.0 7.17), $(gauge gauge_1.5m 1.5 7.50), $(gauge gauge_2m 2.0 7.84), $(gauge gauge_2.785m 2.785)]"
build/bin/flumen run configs/waveflume2d.json --overwrite --threads "$threads" --out "$out/piston_kd1.0_fine" \
  --checkpoint-wall-interval 600 \
  --set discretisation.spacing=0.0075 --set output.frame_interval=0 \
  --set 'integrator={"type": "integrator.velocity_verlet", "predict": true, "cfl": 0.2}' \
  --set geometry.0.max.0=8.0 --set geometry.1.max.0=8.0 --set domain.max.0=8.3 \
  --set components.6.x_start=3.3 --set components.6.x_end=8.0 --set run.end_time=16.5 \
  --set "probes=$probes"
