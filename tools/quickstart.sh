#!/usr/bin/env bash
# Quick start: install dependencies, build flumen (Release) and run the default scene.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install_dependencies.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
./build/bin/flumen run configs/dambreak2d.json --out results/dambreak2d --overwrite
echo "open results/dambreak2d/particles.pvd in ParaView; the front is in results/dambreak2d/probes/front.csv"
