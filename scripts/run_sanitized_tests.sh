#!/usr/bin/env bash
# The GoogleTest executables of tests/plugin, tests/averaging and tests/periodic built with
# ASan + UBSan (GCC) in their own build folder and run through ctest (docs/FUZZING.md).
# Builds only those executables and the libraries they link (target flapbody_sanitized_tests).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR="${ASAN_BUILD_DIR:-build-asan}"
JOBS="${JOBS:-2}"
# -g1: line tables are enough for the sanitizers' stack traces and build much faster than -g.
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1" \
  -DFLAPBODY_SANITIZE=ON \
  -DFLAPBODY_BUILD_BENCH=OFF >/dev/null
nice -n 15 cmake --build "$BUILD_DIR" --target flapbody_sanitized_tests -j"$JOBS"
source scripts/sanitizers/options.sh
ctest --test-dir "$BUILD_DIR" --output-on-failure -j"$JOBS" -R '^(plugin|averaging|periodic)\.'
