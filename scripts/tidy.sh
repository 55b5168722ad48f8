#!/usr/bin/env bash
# clang-tidy (the repository's .clang-tidy) over the given C++ files, or over every .cpp file,
# with each file's flags as CMake gives them. Advisory: it prints findings and exits non-zero
# when there are any.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$here"
# shellcheck source=scripts/need_tool.sh
source scripts/need_tool.sh
need_tool tidy.sh clang-tidy
# A unity build's compile_commands.json names its batches, not the files: build/tidy is
# configured file by file (configured only, nothing compiled) for the per-file flags, again on
# every run so that files added since are in it.
cmake -S "$here" -B build/tidy -DCMAKE_BUILD_TYPE=Release -DFLOC_UNITY=OFF \
  -DFLOC_TORCH_PCH=OFF > /dev/null
if [ $# -gt 0 ]; then files=("$@"); else mapfile -t files < <(git ls-files '*.cpp'); fi
clang-tidy -p build/tidy --quiet "${files[@]}"
