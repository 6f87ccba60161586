#!/usr/bin/env bash
# bundled_accuracy_test.sh PATCHSEG MODEL DATA RESULTS_MD: the bundled model scores
# the benchmark's test meshes within 0.3 point of the area-weighted accuracy
# docs/RESULTS.md reports for it ("As given"). Skipped (exit 77) only where
# the benchmark data is absent; a missing or unreadable figure fails.
set -euo pipefail
patchseg="$1"
model="$2"
data="$3"
results="$4"
if [ ! -d "$data/test" ]; then
  echo "skipped: no benchmark data at $data"
  exit 77
fi
# The first table row under "### As given": | meshes | area-weighted % | ...
reported="$(awk '/^### As given/ { section = 1 } section && /^\| [0-9]+ \|/ { print $4; exit }' "$results")"
[[ "$reported" =~ ^[0-9]+\.[0-9]+$ ]] || { echo "FAIL: no area-weighted figure under '### As given' in $results"; exit 1; }
measured="$("$patchseg" evaluate --dataset "$data" --model "$model" --json |
  python3 -c 'import json, sys; print("%.2f" % (100 * json.load(sys.stdin)["mean"]["area_accuracy"]))')"
echo "bundled model on $data: $measured% area-weighted, $reported% in $results"
python3 -c "import sys; sys.exit(0 if $measured >= $reported - 0.3 else 1)" ||
  { echo "FAIL: $measured% is more than 0.3 point below the $reported% reported"; exit 1; }
