#!/usr/bin/env bash
# Cost per particle-step against the particle count, 1 and 2 threads (issue 12, point 3):
# fully periodic boxes without walls (configs/benchmarks/periodic_box{2,3}d.json: the same
# neighbours per particle at every size), then the SPHinXsys dam break in 2D
# (configs/benchmarks/sphinxsys_dambreak2d.json) and the still-water column in 3D
# (configs/still_water3d.json), whose wall share falls as N grows; all with the fused fluid pass,
# Wendland C2 at h = 1.3 dp, kick-drift-kick velocity Verlet and the neighbour list rebuilt
# at every step (neighbour_skin 0): one list build and one rate evaluation per step at
# every size, so that the figures compare. Prints one line per run; docs/performance.md.
# usage: [KERNEL_VALUES=stored|computed] [ONLY=label] tools/scaling_bench.sh [build/bin/flumen]
#   KERNEL_VALUES: discretisation.kernel_values (default stored);
#   ONLY: run only the sizes whose label is this (2D-box, 3D-box, 2D or 3D).
set -euo pipefail
flumen=${1:-build/bin/flumen}
common=(--set 'integrator={"type":"integrator.velocity_verlet","predict":true,"cfl":0.25}'
        --set discretisation.neighbour_skin=0
        --set discretisation.smoothing_ratio=1.3
        --set discretisation.kernel_values="${KERNEL_VALUES:-stored}")
fused='[{"type":"fluid.wcsph","alpha":0.02,"delta":0.1},{"type":"boundary.dummy"}]'
run() {  # label scene spacing steps threads
  local out walls=()
  [[ $2 == *periodic_box* ]] || walls=(--set "components=$fused")
  out=$("$flumen" bench "$2" --steps "$4" --threads "$5" --set discretisation.spacing="$3" \
        "${common[@]}" "${walls[@]}" 2>/dev/null)
  local n ns mem pairs
  n=$(grep 'particles (fluid' <<<"$out" | awk '{print $5}')
  ns=$(grep 'ns per particle per step' <<<"$out" | awk '{print $6}')
  pairs=$(grep 'neighbours per particle' <<<"$out" | awk '{print $4}')
  mem=$(grep 'peak memory' <<<"$out" | sed 's/.*(\([0-9]*\) B per particle)/\1/')
  printf '%-6s dp=%-8s particles=%-9s threads=%s steps=%-4s ns/particle-step=%-8s pairs/particle=%-5s ns/pair-step=%-6s B/particle=%s\n' \
    "$1" "$3" "$n" "$5" "$4" "$ns" "$pairs" "$(awk -v a="$ns" -v b="$pairs" 'BEGIN{printf "%.1f", a/b}')" "$mem"
}
# 1 and 2 threads one after the other for each size: the machine's speed drifts by tens of
# per cent over minutes, and the speed-up is read from neighbouring runs.
for size in "2D-box configs/benchmarks/periodic_box2d.json 0.0096 400" \
            "2D-box configs/benchmarks/periodic_box2d.json 0.003 40" \
            "2D-box configs/benchmarks/periodic_box2d.json 0.00096 6" \
            "3D-box configs/benchmarks/periodic_box3d.json 0.02 20" \
            "3D-box configs/benchmarks/periodic_box3d.json 0.0096 3" \
            "2D configs/benchmarks/sphinxsys_dambreak2d.json 0.02 400" \
            "2D configs/benchmarks/sphinxsys_dambreak2d.json 0.005 40" \
            "2D configs/benchmarks/sphinxsys_dambreak2d.json 0.0015 8" \
            "3D configs/still_water3d.json 0.0117 20" \
            "3D configs/still_water3d.json 0.0054 4"; do
  read -r label scene dp steps <<<"$size"
  [[ -z ${ONLY:-} || $label == "$ONLY" ]] || continue
  for threads in 1 2; do run "$label" "$scene" "$dp" "$steps" "$threads"; done
done
