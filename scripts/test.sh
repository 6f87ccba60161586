#!/usr/bin/env bash
# Set-up, build, and every test: the README's second command and what CI runs.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${PATCHSEG_BUILD_DIR:-$root/build}"
"$root/scripts/setup.sh"
"$root/scripts/build.sh"
# PoCL compiles each OpenCL program on first use; keep its cache between runs.
export POCL_CACHE_DIR="${POCL_CACHE_DIR:-$build/pocl-cache}"
mkdir -p "$POCL_CACHE_DIR"
ctest --test-dir "$build" --output-on-failure -j "${PATCHSEG_JOBS:-$(nproc)}" --timeout 900
