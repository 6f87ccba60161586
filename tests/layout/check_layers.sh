#!/usr/bin/env bash
# The layers include downwards only: tools -> pipeline -> nn -> host, and
# inside host/ each module includes only the modules below it. Prints every
# include that breaks the rule and fails if there is one.
#   check_layers.sh SOURCE_ROOT
set -euo pipefail
root="$1"
cd "$root"
status=0

# allowed DIR PREFIX...: every project include in DIR's sources starts with one of the prefixes.
allowed() {
  local dir="$1"
  shift
  local pattern
  pattern="$(printf '%s|' "$@")"
  pattern="${pattern%|}"
  while IFS= read -r line; do
    echo "layers: $line"
    status=1
  done < <(grep -rnE '^#include "(host|nn|pipeline|tools|tests|benchmarks)/' "$dir" --include='*.hpp' --include='*.cpp' |
           grep -vE "#include \"($pattern)")
}

allowed nn host/core/ host/cl/ nn/
allowed pipeline host/ nn/ pipeline/
# The Python module is an entry point: it reads the environment as tools/ does.
allowed python host/ nn/ pipeline/ python/ tools/runtime_settings
# api/, the public API: an entry point like tools/, reading the environment through its settings.
allowed api host/ nn/ pipeline/ tools/runtime_settings.hpp
# host/, as linked in host/*/CMakeLists.txt.
allowed host/core host/core/
allowed host/mesh host/core/ host/mesh/
allowed host/cl host/core/ host/cl/
allowed host/geodesic host/core/ host/mesh/ host/geodesic/
allowed host/geometry host/core/ host/mesh/ host/geometry/
allowed host/patch host/core/ host/mesh/ host/geodesic/ host/patch/
allowed host/param host/core/ host/mesh/ host/geodesic/ host/geometry/ host/patch/ host/param/
allowed host/raster host/core/ host/cl/ host/raster/
allowed host/grid_maps host/core/ host/mesh/ host/cl/ host/geodesic/ host/geometry/ host/patch/ host/param/ \
  host/raster/ host/grid_maps/
allowed host/descriptors host/core/ host/mesh/ host/geodesic/ host/geometry/ host/descriptors/
allowed host/dataset host/core/ host/mesh/ host/dataset/
allowed host/eval host/core/ host/mesh/ host/dataset/ host/eval/
allowed host/render host/core/ host/mesh/ host/render/
exit "$status"
