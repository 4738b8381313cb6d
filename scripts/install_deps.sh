#!/usr/bin/env bash
# Installs the Debian 12 packages flapbody needs, when missing.
#   bash scripts/install_deps.sh        everything: build, tests, Python, fuzzing, browser tests
#   bash scripts/install_deps.sh main   what the main job needs: build the command, write the
#                                       report and its figures
set -euo pipefail
main_packages=(
  cmake g++ make pkg-config
  libsimbody-dev            # Simbody 3.7 (multibody dynamics)
  liburdfdom-dev liburdfdom-tools  # URDF parser, check_urdf
  libeigen3-dev libtinyxml2-dev
  libcli11-dev nlohmann-json3-dev libboost-dev
  python3 python3-matplotlib  # the report's figures
)
test_packages=(
  libgtest-dev libgmock-dev libbenchmark-dev
  pybind11-dev python3-dev python3-numpy python3-pytest  # the Python package (python/)
  python3-dask python3-distributed                      # flapbody.sweep on Dask
  clang libclang-rt-14-dev  # libFuzzer and clang's ASan/UBSan runtimes (scripts/run_fuzz.sh)
  chromium                  # the viewer's browser test (docs/VIEW.md)
  ffmpeg                    # flapbody view --mp4 (matplotlib's FFMpegWriter) and its test
)
case "${1:-all}" in
  all) packages=("${main_packages[@]}" "${test_packages[@]}") ;;
  main) packages=("${main_packages[@]}") ;;
  *) echo "install_deps.sh: unknown set '$1' (all, main)" >&2; exit 2 ;;
esac
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# node and npm fetch and bundle three.js for the viewer (docs/VIEW.md), which the report embeds;
# any install will do (Debian's nodejs + npm, or a nodejs that ships npm).
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then missing+=(nodejs npm); fi
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages present" >&2
  exit 0
fi
echo "install_deps: installing ${missing[*]}" >&2
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
