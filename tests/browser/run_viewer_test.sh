#!/usr/bin/env bash
# The browser tests on what flapbody writes now: the viewer (tests/browser/viewer_test.js) and
# the report's first screen (tests/browser/report_page_test.js).
# usage: run_viewer_test.sh FLAPBODY CHROMIUM NODE OUT_DIR MODE
#   MODE orbit:    `flapbody view MODEL` (hover orbit + ten periods along the leading mode)
#   MODE simulate: `flapbody view MODEL --simulate --cycles 2` (reversals between frames)
#   MODE report:   `flapbody report MODEL --quick --no-sweeps` (about 30 s)
# The screenshots stay in OUT_DIR (the test's artefacts).
set -euo pipefail
exe=$1 chromium=$2 node=$3 out=$4 mode=$5
here=$(cd "$(dirname "$0")" && pwd)
model="$(cd "$here/../.." && pwd)/urdf/hawkmoth.urdf"
rm -rf "$out/viewer" "$out/report"
mkdir -p "$out"
if [ "$mode" = report ]; then
  "$exe" report "$model" -o "$out/report" --quick --no-sweeps --json > "$out/report.json"
  exec "$node" "$here/report_page_test.js" "$chromium" "$out/report" "$out"
elif [ "$mode" = orbit ]; then
  "$exe" view "$model" -o "$out/viewer" --periods 10 --json > "$out/view.json"
  motions=2 tolerance=1e-9
else
  "$exe" view "$model" --simulate --cycles 2 --frames-per-period 40 -o "$out/viewer" --json \
    > "$out/view.json"
  # A simulation is sampled at fixed times: a reversal shows at the first sample after it.
  motions=1 tolerance=0.026
fi
du -sb "$out/viewer" | sed 's/^/viewer folder bytes: /'
exec "$node" "$here/viewer_test.js" "$chromium" "$out/viewer" "$out" "$motions" "$tolerance"
