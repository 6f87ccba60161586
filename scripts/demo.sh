#!/usr/bin/env bash
# Set-up, build, and the main job on inputs the repository makes itself: the
# README's first command. Outputs go to demo/ (or $PATCHSEG_DEMO_DIR).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${PATCHSEG_BUILD_DIR:-$root/build}"
out="${PATCHSEG_DEMO_DIR:-$root/demo}"
"$root/scripts/setup.sh"
"$root/scripts/build.sh"
export POCL_CACHE_DIR="${POCL_CACHE_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/patchseg/pocl}"
mkdir -p "$POCL_CACHE_DIR" "$out"
patchseg="$build/tools/patchseg"
set -x
# A generated, labelled human figure (nothing downloaded), segmented by the
# bundled model (models/default.psm): a PLY with a colour and label per vertex
# and face, label files and a front/back PNG; then the same figure scored
# against its own labels, and the OpenCL devices.
mkdir -p "$out/figure/test"
"$patchseg" mannequin --seed 7 --cell-size 0.05 --out "$out/figure/test/mannequin.obj" \
  --labels "$out/figure/test/mannequin.vertex.txt"
"$patchseg" info "$out/figure/test/mannequin.obj"
"$patchseg" segment "$out/figure/test/mannequin.obj" -o "$out/mannequin_segmented.ply"
"$patchseg" evaluate --dataset "$out/figure" --model "$root/models/default.psm"
"$patchseg" devices
