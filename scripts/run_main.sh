#!/usr/bin/env bash
# The main job: install dependencies, build, and run the tethered-hover simulation of the
# shipped hawkmoth at the eq.-19 trim torque with its summary.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh
bash scripts/build.sh
BUILD_DIR="${BUILD_DIR:-build}"
mkdir -p out
"$BUILD_DIR"/apps/flapbody info urdf/hawkmoth.urdf
"$BUILD_DIR"/apps/flapbody simulate urdf/hawkmoth.urdf --cycles 10 --U eq19 \
  --fix heave body_pitch --out out/hawkmoth_tethered.csv
