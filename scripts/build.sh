#!/usr/bin/env bash
# Configures and builds flapbody (Release, with -DNDEBUG stripped: docs/theory/SIMBODY_ON_DEBIAN.md
# item 1).
#   bash scripts/build.sh          everything: libraries, the command, tests, benchmarks, Python
#   bash scripts/build.sh main     only the `flapbody` command and the libraries it links (the
#                                  main job); tests, benchmarks and the Python module are
#                                  switched off in the cache until the next full build
# Both use the same folder, so a full build after a main one recompiles nothing twice.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR="${BUILD_DIR:-build}"
what="${1:-all}"
case "$what" in
  all) extras=ON ;;
  main) extras=OFF ;;
  *) echo "build.sh: unknown set '$what' (all, main)" >&2; exit 2 ;;
esac
cmake -S . -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release -DFLAPBODY_BUILD_TESTS=$extras \
  -DFLAPBODY_BUILD_BENCH=$extras -DFLAPBODY_BUILD_PYTHON=$extras >/dev/null
if [ "$what" = main ]; then
  cmake --build "$BUILD_DIR" -j"$(nproc)" --target flapbody
else
  cmake --build "$BUILD_DIR" -j"$(nproc)"
fi
