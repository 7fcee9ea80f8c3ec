#!/usr/bin/env bash
# The sediment validation runs of docs/validation/sediment.md, each with its wall time in
# OUT/times.txt, then the figures:
#   bash tools/sediment/validation_runs.sh [OUT]   (default /tmp/flumen_sediment; about 2 h on 2 cores)
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
out="${1:-/tmp/flumen_sediment}"
flumen="$root/build/bin/flumen"
mkdir -p "$out"
calc() { awk "BEGIN { printf \"%.10g\", $1 }"; }  # bc reads no 6.25e-5
run() {  # name, scene, options...
  local name="$1" scene="$2"
  shift 2
  local t0=$(date +%s.%N)
  "$flumen" run "$root/configs/$scene" --out "$out/$name" --overwrite --log-level warn "$@"
  echo "$name $(calc "$(date +%s.%N) - $t0") s" | tee -a "$out/times.txt"
}
bingham() {  # name, spacing, smoothing ratio, end time, options...
  local wall=$(calc "4 * $2")
  run "$1" bingham2d.json --set discretisation.spacing=$2 --set discretisation.smoothing_ratio=$3 \
    --set run.end_time=$4 --set output.frame_interval=$4 \
    --set "geometry.1.min=[0,-$wall]" --set "geometry.2.max=[2e-3,$(calc "1e-3 + $wall")]" \
    --set "domain.min=[0,-$(calc "5 * $2")]" --set "domain.max=[2e-3,$(calc "1e-3 + 5 * $2")]" "${@:5}"
  echo "$2" > "$out/$1/spacing"
}
# The shipped form (the plastic stress by its divergence) by resolution, then the Morris form.
bingham bingham_L16_h2.0 6.25e-5 2.0 1.2
bingham bingham_L24_h2.0 4.1666666666666665e-5 2.0 1.2
bingham bingham_L32_h2.0 3.125e-5 2.0 1.0
bingham bingham_morris_L16_h2.0 6.25e-5 2.0 1.2 --set components.1.viscous_form=morris
bingham bingham_morris_L24_h2.0 4.1666666666666665e-5 2.0 0.8 --set components.1.viscous_form=morris
run bed sediment_bed2d.json
run slope40 sediment_slope2d.json
run slope25 sediment_slope2d.json --set "geometry.0.points=[0,0,0.4289,0,0,0.2]"
run slope40_submerged sediment_slope_submerged2d.json
run slope25_submerged sediment_slope_submerged2d.json --set "geometry.0.points=[0,0,0.4289,0,0,0.2]" \
  --set "geometry.1.points=[0,0.2,0.4289,0,0.8,0,0.8,0.3,0,0.3]"
# The submerged slopes of the test, at H/10.
run slope40_submerged_H10 sediment_slope_submerged2d.json --set discretisation.spacing=0.02
run slope25_submerged_H10 sediment_slope_submerged2d.json --set discretisation.spacing=0.02 \
  --set "geometry.0.points=[0,0,0.4289,0,0,0.2]" \
  --set "geometry.1.points=[0,0.2,0.4289,0,0.8,0,0.8,0.3,0,0.3]"
run collapse_a0.5 column_collapse2d.json --set "geometry.0.max=[0.4,0.2]"
run collapse_a1 column_collapse2d.json
run collapse_a2 column_collapse2d.json --set "geometry.0.max=[0.1,0.2]"
run flushing flushing2d.json
/usr/bin/python3 "$root/tools/sediment/plot_sediment.py" "$out" --docs "$root/docs/validation"
