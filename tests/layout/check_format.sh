#!/usr/bin/env bash
# Every C++ and OpenCL C file of the tree is laid out as .clang-format says.
# Prints the files that are not and fails if there is one; `clang-format -i
# FILE` lays one out.
#   check_format.sh SOURCE_ROOT
set -euo pipefail
cd "$1"
command -v clang-format > /dev/null || { echo "check_format: clang-format is not installed (scripts/setup.sh)"; exit 1; }
mapfile -t files < <(find host nn pipeline tools tests benchmarks kernels \
  \( -path tests/data -o -path tests/fuzz/corpus -o -path tests/fuzz/regressions \) -prune -o \
  -type f \( -name '*.cpp' -o -name '*.hpp' -o -name '*.cl' \) -print | sort)
status=0
for file in "${files[@]}"; do
  if ! clang-format --dry-run --Werror "$file" > /dev/null 2>&1; then
    echo "check_format: $file differs from .clang-format's layout"
    status=1
  fi
done
echo "check_format: ${#files[@]} files checked"
exit "$status"
