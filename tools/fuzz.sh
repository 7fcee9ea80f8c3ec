#!/usr/bin/env bash
# Fuzzing (docs/reliability.md, "Fuzzing"): libFuzzer targets for the scene loader and
# validator and for the STL reader, built with Debian's clang, AddressSanitizer and
# UndefinedBehaviorSanitizer in build-fuzz/, seeded with the shipped scenes and the meshes
# of fuzz/corpus/stl.
# Usage: bash tools/fuzz.sh [RUNS] [scene|stl|all]   (default 1000000 executions, all)
# A crash, a hang (10 s), a leak or an exception other than flumen::InputError stops a
# fuzzer and leaves the input in build-fuzz/artifacts/; copy it into
# tests/data/fuzz/<target>/ so that FuzzRegressions.* keeps it fixed.
set -euo pipefail
cd "$(dirname "$0")/.."
runs="${1:-1000000}"
which="${2:-all}"
command -v clang++ >/dev/null || { echo "fuzz.sh: needs clang (apt-get install clang)"; exit 2; }
flags="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined"
CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=Debug -DFLUMEN_BUILD_TESTS=OFF \
  -DFLUMEN_BUILD_FUZZERS=ON -DCMAKE_CXX_FLAGS="-O1 -g -fno-omit-frame-pointer $flags" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DCMAKE_MODULE_LINKER_FLAGS="-fsanitize=address,undefined" >/dev/null
cmake --build build-fuzz -j"$(nproc)" --target scene_fuzzer stl_fuzzer
mkdir -p build-fuzz/corpus/scene build-fuzz/corpus/stl build-fuzz/artifacts
# Seeds: every shipped scene (and any input that once failed), every seed mesh.
cp configs/*.json configs/benchmarks/*.json build-fuzz/corpus/scene/
cp fuzz/corpus/stl/* build-fuzz/corpus/stl/
for target in scene stl; do
  [[ -d tests/data/fuzz/$target ]] && cp tests/data/fuzz/$target/* build-fuzz/corpus/$target/ 2>/dev/null || true
done
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
for target in scene stl; do
  [[ "$which" == all || "$which" == "$target" ]] || continue
  start=$(date +%s)
  ./build-fuzz/bin/${target}_fuzzer -runs="$runs" -timeout=10 -rss_limit_mb=4096 \
    -max_len=$([[ $target == scene ]] && echo 16384 || echo 65536) \
    -artifact_prefix=build-fuzz/artifacts/${target}- -print_final_stats=1 \
    build-fuzz/corpus/$target > build-fuzz/${target}_fuzzer.log 2>&1 ||
    { grep -B2 -A30 -m1 "not an InputError\|ERROR:\|runtime error\|deadly signal\|timeout" \
        build-fuzz/${target}_fuzzer.log; echo "fuzz.sh: ${target}_fuzzer failed (build-fuzz/${target}_fuzzer.log)"; exit 1; }
  grep "^stat::\|^Done" build-fuzz/${target}_fuzzer.log
  echo "fuzz.sh: ${target}_fuzzer: $runs executions without a failure in $(($(date +%s) - start)) s"
done
