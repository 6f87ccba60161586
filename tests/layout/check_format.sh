#!/usr/bin/env bash
# Every C++ and OpenCL C file of the tree is laid out as .clang-format says.
# Prints the files that are not and fails if there is one; `clang-format -i
# FILE` lays one out.
#   check_format.sh SOURCE_ROOT
set -euo pipefail
cd "$1"
command -v clang-format > /dev/null || { echo "check_format: clang-format is not installed (scripts/setup.sh)"; exit 1; }
mapfile -t files < <(find host nn pipeline tools python api include examples tests benchmarks kernels \
  \( -path tests/data -o -path tests/fuzz/corpus -o -path tests/fuzz/regressions \) -prune -o \
  -type f \( -name '*.cpp' -o -name '*.hpp' -o -name '*.cl' \) -print | sort)
echo "check_format: ${#files[@]} files"
# One process for all: each file that differs gets "FILE:LINE:COL: error: code should be clang-formatted".
if ! report="$(clang-format --dry-run --Werror "${files[@]}" 2>&1)"; then
  grep -o '^[^:]*:[0-9]*:[0-9]*: error' <<< "$report" | cut -d: -f1 | sort -u |
    sed 's/^/check_format: differs from .clang-format: /'
  exit 1
fi
