#!/usr/bin/env bash
# Every test: install dependencies, build, run the GoogleTest suite and the Python tests (ctest
# python.pytest: /usr/bin/python3 -m pytest python/tests, PYTHONPATH=build/python) through
# ctest; then the plugin, averaging and periodic tests under ASan + UBSan and a 60 s run of
# each fuzz target, each in its own build folder (docs/FUZZING.md).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
bash scripts/build.sh
BUILD_DIR="${BUILD_DIR:-build}"
ctest --test-dir "$BUILD_DIR" --output-on-failure -j"$(nproc)"
bash scripts/run_sanitized_tests.sh
bash scripts/run_fuzz.sh 60
