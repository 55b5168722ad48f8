#!/usr/bin/env bash
# Runs the tests: unit, parity against the reference fixtures in tests/golden, CLI end to end.
# Sets up and builds first (scripts/setup.sh is incremental). Needs nothing outside the
# repository.
#   scripts/test.sh            every test except those tagged [slow] (soak and multi-process
#                              tests; CTest label `slow`)
#   scripts/test.sh --slow     only the slow ones (CI runs both)
#   scripts/test.sh --all      everything
# Other arguments go to ctest, e.g. scripts/test.sh -R parity.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
select=(-LE slow)
args=()
for a in "$@"; do
  case "$a" in
    --slow) select=(-L slow) ;;
    --all) select=() ;;
    *) args+=("$a") ;;
  esac
done
"$here/scripts/setup.sh"
cd "$here/build"
ctest --output-on-failure -j "$(nproc)" "${select[@]}" "${args[@]}"
