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
allowed host/core host/core/
allowed host/cl host/core/ host/cl/
allowed host/mesh host/core/ host/mesh/
allowed host/dataset host/core/ host/mesh/ host/dataset/
allowed host/eval host/core/ host/mesh/ host/dataset/ host/eval/
allowed host/geodesic host/core/ host/mesh/ host/geodesic/
allowed host/render host/core/ host/mesh/ host/render/
allowed host/patch host/core/ host/mesh/ host/geodesic/ host/patch/
allowed host/descriptors host/core/ host/mesh/ host/geodesic/ host/descriptors/
exit "$status"
