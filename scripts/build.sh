#!/usr/bin/env bash
# Configures and builds flapbody (Release, with -DNDEBUG stripped: docs/theory/SIMBODY_ON_DEBIAN.md
# item 1).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR="${BUILD_DIR:-build}"
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$BUILD_DIR" -j"$(nproc)"
