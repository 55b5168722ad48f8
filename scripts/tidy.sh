#!/usr/bin/env bash
# clang-tidy (the repository's .clang-tidy) over the given C++ files, or over every .cpp file,
# with the flags of build/compile_commands.json (build first: scripts/setup.sh). Advisory: it
# prints findings and exits non-zero when there are any.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
# shellcheck source=scripts/need_tool.sh
source scripts/need_tool.sh
need_tool tidy.sh clang-tidy
[ -f build/compile_commands.json ] || {
  echo "tidy.sh: build/compile_commands.json is missing: run scripts/setup.sh first" >&2
  exit 2
}
if [ $# -gt 0 ]; then files=("$@"); else mapfile -t files < <(git ls-files '*.cpp'); fi
clang-tidy -p build --quiet "${files[@]}"
