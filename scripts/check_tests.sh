#!/usr/bin/env bash
# Checks that CTest runs what the sources hold: one CTest entry per Catch2 TEST_CASE, and no
# test name with ';' (CMake splits such a name into entries that run nothing and pass).
# Run after a build (scripts/setup.sh). Exit 1 naming the difference.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
sources=$(git ls-files --cached --others --exclude-standard '*.cpp')
cases=$(cat $sources | grep -cE '^\s*TEST_CASE\(' || true)
if grep -nE '^\s*TEST_CASE\("[^"]*;' $sources; then
  echo "check_tests.sh: the test names above contain ';'" >&2
  exit 1
fi
entries=$(cd build && ctest -N | sed -n 's/^Total Tests: \([0-9]*\)$/\1/p')
if [ "$cases" != "$entries" ]; then
  echo "check_tests.sh: $cases TEST_CASEs in the sources but $entries CTest entries" >&2
  exit 1
fi
echo "check_tests.sh: $entries CTest entries = $cases TEST_CASEs"
