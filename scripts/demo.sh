#!/usr/bin/env bash
# Set-up, build, and the main job on inputs the repository makes itself: the
# README's first command. Outputs go to demo/ (or $PATCHSEG_DEMO_DIR).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${PATCHSEG_BUILD_DIR:-$root/build}"
out="${PATCHSEG_DEMO_DIR:-$root/demo}"
"$root/scripts/setup.sh"
"$root/scripts/build.sh"
export POCL_CACHE_DIR="${POCL_CACHE_DIR:-$build/pocl-cache}"
mkdir -p "$POCL_CACHE_DIR" "$out"
patchseg="$build/tools/patchseg"
set -x
"$patchseg" info "$root/tests/data/mesh/cube_quads.obj"
