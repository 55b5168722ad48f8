#!/usr/bin/env bash
# Runs every test (unit, parity against ../shared/golden, CLI end-to-end). Sets up and builds
# first (scripts/setup.sh is incremental). Extra arguments go to ctest, e.g. -R parity.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$here/scripts/setup.sh"
cd "$here/build"
ctest --output-on-failure -j "$(nproc)" "$@"
