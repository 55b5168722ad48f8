#!/usr/bin/env bash
# Formats every C++ file of the repository with the project's .clang-format (Google base, 100
# columns). `scripts/format.sh --check` changes nothing and exits non-zero naming each file that
# is not formatted (what .ci/run calls).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
# shellcheck source=scripts/need_tool.sh
source scripts/need_tool.sh
need_tool format.sh clang-format
mapfile -t files < <(git ls-files --cached --others --exclude-standard '*.cpp' '*.h' '*.hpp' '*.cc')
if [ "${1:-}" = "--check" ]; then
  clang-format --style=file --dry-run -Werror "${files[@]}"
  echo "format.sh: ${#files[@]} files formatted"
else
  clang-format --style=file -i "${files[@]}"
fi
