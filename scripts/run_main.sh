#!/usr/bin/env bash
# The main job: install dependencies, build, and write the report of the shipped hawkmoth
# (flapbody report: HTML, Markdown, JSON and figures; docs/REPORT.md) to out/hawkmoth_report/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install_deps.sh main
bash scripts/build.sh main
BUILD_DIR="${BUILD_DIR:-build}"
mkdir -p out
"$BUILD_DIR"/apps/flapbody report urdf/hawkmoth.urdf -o out/hawkmoth_report
echo "open out/hawkmoth_report/report.html (Markdown: report.md, every number: report.json)"
