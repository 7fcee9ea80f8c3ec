#!/usr/bin/env bash
# Builds flumen (Release, with tests) and runs the whole test suite through ctest, as many
# tests at a time as there are cores, each test process on one thread.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/install_dependencies.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DFLUMEN_BUILD_TESTS=ON
cmake --build build -j"$(nproc)"
cd build
ctest --output-on-failure --timeout 1800 -j"$(nproc)" "$@"
