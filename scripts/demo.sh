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
# Until a trained model ships, the demo runs the pipeline as far as it goes:
# a labelled figure, its validation report, geodesics, descriptors, one
# vertex's patch with its planar map and grid, and the OpenCL devices.
"$patchseg" mannequin --seed 7 --out "$out/mannequin.ply" --labels "$out/mannequin.labels.txt"
"$patchseg" info "$out/mannequin.ply"
"$patchseg" geodesic "$out/mannequin.ply" --source 0 --out "$out/geodesic_from_0.txt"
"$patchseg" features "$out/mannequin.ply" --out "$out/features.npy"
"$patchseg" patch "$out/mannequin.ply" --vertex 100 --m 50 --out "$out/patch_100.png"
"$patchseg" devices
