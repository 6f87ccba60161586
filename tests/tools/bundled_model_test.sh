#!/usr/bin/env bash
# bundled_model_test.sh PATCHSEG WORKDIR: without --model and PATCHSEG_MODEL,
# segment finds the bundled model beside the executable
# (<folder of the executable>/../share/patchseg/models/default.psm, see
# host/core/bundled_data.hpp) from any working directory; a copy of the
# executable without that folder fails naming the path it looked at, and
# PATCHSEG_MODEL still overrides the lookup.
set -euo pipefail
unset PATCHSEG_MODEL
patchseg="$(realpath "$1")"
work="$2"
mesh="$(realpath "$(dirname "$0")/../../tests/data/mesh/tetrahedron.obj")"
rm -rf "$work"
mkdir -p "$work/elsewhere" "$work/copy/bin"
fail() { echo "FAIL: $*"; exit 1; }
# run CODE PATTERN COMMAND...: COMMAND exits with CODE and its output matches PATTERN.
run() {
  local code="$1" pattern="$2" status=0 output
  shift 2
  output="$("$@" 2>&1)" || status=$?
  [ "$status" -eq "$code" ] || fail "exit $status, expected $code: $* -> $output"
  grep -Eq -- "$pattern" <<<"$output" || fail "no /$pattern/ in: $output"
}

bundled="$(dirname "$(dirname "$patchseg")")/share/patchseg/models/default.psm"
[ -f "$bundled" ] || fail "the build did not bundle $bundled"

# From another working directory, with the build's own executable.
cd "$work/elsewhere"
run 0 "model .*share/patchseg/models/default.psm" "$patchseg" segment "$mesh" -o "$work/elsewhere/t.ply" --no-png
[ -s "$work/elsewhere/t.face.txt" ] || fail "no face labels written"

# A copy of the executable with no share/ beside it: exit 3 naming the path.
cp "$patchseg" "$work/copy/bin/patchseg"
run 3 "$work/copy/share/patchseg/models/default.psm: bundled model not found.*PATCHSEG_MODEL" \
  "$work/copy/bin/patchseg" segment "$mesh" -o "$work/elsewhere/never.ply" --no-png
[ ! -e "$work/elsewhere/never.ply" ] || fail "an output was written without a model"
# PATCHSEG_MODEL overrides the lookup.
run 0 "model .*$bundled" env PATCHSEG_MODEL="$bundled" "$work/copy/bin/patchseg" segment "$mesh" \
  -o "$work/elsewhere/env.ply" --no-png
cmp -s "$work/elsewhere/t.face.txt" "$work/elsewhere/env.face.txt" || fail "the override gave other labels"
# An installed layout, <prefix>/bin and <prefix>/share/patchseg, finds its own copy.
mkdir -p "$work/copy/share/patchseg/models"
cp "$bundled" "$work/copy/share/patchseg/models/default.psm"
run 0 "model .*$work/copy/share/patchseg/models/default.psm" "$work/copy/bin/patchseg" segment "$mesh" \
  -o "$work/elsewhere/installed.ply" --no-png
echo "bundled model: ok"
