#!/usr/bin/env bash
# Sanitizer builds and their tests (docs/reliability.md, "Sanitizers"):
#   address  AddressSanitizer + UndefinedBehaviorSanitizer (build-asan/): the unit and
#            plugin tests (ctest -L unit) and a short regression subset;
#   thread   ThreadSanitizer (build-tsan/): the tests that run the parallel stages with
#            two threads (the thread-count identity tests and a regression subset).
# Usage: bash tools/sanitize.sh [address|thread|all] (default all). Each build is a
# Debug build at -O1 with the sanitizer's flags; any report fails the test that made it
# (halt_on_error / abort_on_error), so the script's exit code is the verdict.
set -euo pipefail
cd "$(dirname "$0")/.."
which="${1:-all}"
jobs="$(nproc)"

# The regression cases short enough for a sanitizer build (each a few seconds at -O3).
regression_subset='FusedFluidPass|MomentumConservation|GradientCorrection|RidingProbe|TaylorGreen2D|KernelValues'

build() {  # build DIR FLAGS [CMAKE ARGS...]
  local dir="$1" flags="$2"
  shift 2
  cmake -S . -B "$dir" "$@" -DCMAKE_BUILD_TYPE=Debug -DFLUMEN_BUILD_TESTS=ON \
    -DCMAKE_CXX_FLAGS="-O1 -g -fno-omit-frame-pointer $flags" \
    -DCMAKE_EXE_LINKER_FLAGS="$flags" -DCMAKE_SHARED_LINKER_FLAGS="$flags" \
    -DCMAKE_MODULE_LINKER_FLAGS="$flags" >/dev/null
  cmake --build "$dir" -j"$jobs"
}

if [[ "$which" == address || "$which" == all ]]; then
  start=$(date +%s)
  build build-asan "-fsanitize=address,undefined -fno-sanitize-recover=undefined"
  export ASAN_OPTIONS="abort_on_error=1:detect_leaks=1:detect_stack_use_after_return=1"
  export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
  (cd build-asan && ctest --output-on-failure --timeout 1800 -j"$jobs" -L unit &&
    ctest --output-on-failure --timeout 1800 -j"$jobs" -R "$regression_subset")
  echo "sanitize.sh: AddressSanitizer + UndefinedBehaviorSanitizer clean in $(($(date +%s) - start)) s"
fi

if [[ "$which" == thread || "$which" == all ]]; then
  start=$(date +%s)
  # With clang: GCC's libtsan symbolises plugins unreliably (short names or none, so
  # suppressions cannot match) and has no ignore list. TBB is not instrumented: its
  # headers are left out of instrumentation (tools/tsan_ignore.txt), flumen/parallel.hpp
  # tells TSan each loop's fork and join, and tools/tsan.supp names what remains of
  # TBB's internals (reports in flumen's code still fail).
  command -v clang++ >/dev/null || { echo "sanitize.sh: thread needs clang (apt-get install clang)"; exit 2; }
  build build-tsan "-fsanitize=thread -fsanitize-ignorelist=$PWD/tools/tsan_ignore.txt" \
    -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++
  export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$PWD/tools/tsan.supp"
  # First, that this set-up sees a race and only a race (tools/sanitizer/tsan_self_check.cpp).
  for variant in clean race; do
    clang++ -std=c++20 -O1 -g -fsanitize=thread -fsanitize-ignorelist="$PWD/tools/tsan_ignore.txt" \
      -Icore/include $([[ $variant == race ]] && echo -DRACE) tools/sanitizer/tsan_self_check.cpp \
      -ltbb -o "build-tsan/tsan_self_check_$variant"
    if "build-tsan/tsan_self_check_$variant" >"build-tsan/tsan_self_check_$variant.log" 2>&1; then
      [[ $variant == clean ]] || { echo "sanitize.sh: ThreadSanitizer missed the deliberate race"; exit 1; }
    else
      [[ $variant == race ]] || { cat "build-tsan/tsan_self_check_$variant.log"; exit 1; }
    fi
  done
  echo "sanitize.sh: ThreadSanitizer reports the deliberate race and nothing in the race-free loop"
  # Two threads per test process, so that every parallel stage runs concurrently: the
  # test programs directly (ctest would set FLUMEN_TEST_THREADS=1), and through them the
  # flumen runs with --threads 2.
  (cd build-tsan/bin &&
    FLUMEN_TEST_THREADS=2 FLUMEN_PLUGIN_PATH= ./regression_tests \
      --gtest_filter="*${regression_subset//|/*:*}*" &&
    FLUMEN_TEST_THREADS=2 FLUMEN_PLUGIN_PATH= ./cli_tests \
      --gtest_filter='CliCommands.SameStateHashForOneAndTwoThreads:Checkpoint.KilledAndResumedRunEndsAsTheUninterruptedRun')
  echo "sanitize.sh: ThreadSanitizer clean in $(($(date +%s) - start)) s"
fi
