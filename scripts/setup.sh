#!/usr/bin/env bash
# Installs the Debian packages floc needs (idempotent, non-interactive) and
# configures + builds the project in build/ (Release).
# Usage: scripts/setup.sh [--deps-only] [--jobs N] [--target T] [--package P ...]
#   --package  one more Debian package to install (repeatable), for a script that needs one
#              beyond floc's own (e.g. mv_diagnosis.sh: python3-numpy)
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
deps_only=0
jobs="$(nproc)"
target=""
extra=()
while [ $# -gt 0 ]; do
  case "$1" in
    --deps-only) deps_only=1 ;;
    --jobs) jobs="$2"; shift ;;
    --target) target="$2"; shift ;;
    --package) extra+=("$2"); shift ;;
    *) echo "setup.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
  shift
done

packages=(
  build-essential cmake pkg-config ccache git clang-format
  libtorch-dev
  # LibTorch's matrix products (attention, linear layers, the multi-view cost volume) go through
  # the system BLAS: without OpenBLAS that is the reference BLAS, 3 GFLOP/s here instead of 84
  # (floc bench-models prints the roofline it gets). The OpenMP build shares torch's threads.
  libopenblas0-openmp
  libopencv-dev libopencv-contrib-dev
  libeigen3-dev libyaml-cpp-dev libspdlog-dev libfmt-dev
  catch2 libigraph-dev libgloo-dev libcli11-dev nlohmann-json3-dev
  "${extra[@]}"
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo_cmd apt-get update -q
  $sudo_cmd apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
[ "$deps_only" -eq 1 ] && exit 0

# ccache shares compiled objects between clones in other folders (paths relative to the clone).
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$here}"
if [ ! -f "$here/build/CMakeCache.txt" ]; then
  cmake -S "$here" -B "$here/build" -DCMAKE_BUILD_TYPE=Release
fi
if [ -n "$target" ]; then
  cmake --build "$here/build" -j "$jobs" --target "$target"
else
  cmake --build "$here/build" -j "$jobs"
fi
