#!/usr/bin/env bash
# Configures and builds PatchSeg in build/ (Release) with every target.
# Unity builds (each target's sources compiled in batches, so the Eigen,
# OpenMesh and Catch2 headers are parsed once a batch, not once a file): the
# whole tree in 612 s against 1097 s on 2 cores. Arguments go after, so
# -DCMAKE_UNITY_BUILD=OFF gives file-by-file builds for editing one file.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${PATCHSEG_BUILD_DIR:-$root/build}"
jobs="${PATCHSEG_JOBS:-$(nproc)}"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_UNITY_BUILD=ON "$@"
cmake --build "$build" -j "$jobs"
