#!/usr/bin/env bash
# Builds (when needed) and runs the libFuzzer targets of fuzz/ for SECONDS each (default 60):
#   bash scripts/run_fuzz.sh [SECONDS]
# Each target runs on a copy of its seed corpus in the build folder (the repository's corpus is
# never written to). Exits non-zero on any finding (crash, sanitizer report, leak, timeout,
# out-of-memory) and prints the path of the input that caused it. docs/FUZZING.md.
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_PER_TARGET="${1:-60}"
BUILD_DIR="${FUZZ_BUILD_DIR:-build-fuzz}"
JOBS="${JOBS:-2}"
if [ ! -f "$BUILD_DIR/CMakeCache.txt" ]; then
  # -g1: line tables are enough for symbolized stack traces and build much faster than -g.
  CXX=clang++ cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1" -DFLAPBODY_FUZZ=ON \
    -DFLAPBODY_BUILD_TESTS=OFF -DFLAPBODY_BUILD_BENCH=OFF >/dev/null
fi
nice -n 15 cmake --build "$BUILD_DIR" --target fuzz_model_loader fuzz_morphology -j"$JOBS"
source scripts/sanitizers/options.sh

# run_target TARGET CORPUS DICT: one libFuzzer run; returns its status.
run_target() {
  local target="$1" corpus="$2" dict="$3"
  local work="$BUILD_DIR/fuzz/run/$corpus"
  mkdir -p "$work/corpus" "$work/findings"
  local seed
  for seed in fuzz/corpus/"$corpus"/*; do
    [ -e "$work/corpus/$(basename "$seed")" ] || cp "$seed" "$work/corpus/"
  done
  echo "run_fuzz: $target for ${SECONDS_PER_TARGET} s (log: $work/log.txt)" >&2
  local status=0
  nice -n 15 "$BUILD_DIR/fuzz/$target" -max_total_time="$SECONDS_PER_TARGET" -timeout=10 \
    -rss_limit_mb=4096 -dict="$dict" -print_final_stats=1 \
    -artifact_prefix="$work/findings/" "$work/corpus" >"$work/log.txt" 2>&1 || status=$?
  grep -E '^(#[0-9]+[[:space:]]+DONE|stat::)' "$work/log.txt" >&2 || true
  if [ "$status" -ne 0 ]; then
    # The report's first lines and summary (a stack overflow's trace has hundreds of frames).
    echo "run_fuzz: FINDING in $target (status $status); full report in $work/log.txt:" >&2
    grep -E -A12 '^==[0-9]+==ERROR|runtime error|^SUMMARY|ALARM|out-of-memory' "$work/log.txt" \
      | head -n 40 >&2 || true
    grep -h -o "Test unit written to .*" "$work/log.txt" >&2 || true
  fi
  return "$status"
}

failed=0
run_target fuzz_model_loader model_loader fuzz/urdf.dict || failed=1
run_target fuzz_morphology morphology fuzz/morphology.dict || failed=1
if [ "$failed" -ne 0 ]; then
  echo "run_fuzz: findings above; see docs/FUZZING.md for turning one into a corpus file" >&2
fi
exit "$failed"
