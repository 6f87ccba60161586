#!/usr/bin/env bash
# raster_option_test.sh PATCHSEG WORKDIR: `segment --raster device` (the grid
# cells found on the OpenCL device) writes the same labels and mesh as the
# default --raster host, times the cells in the raster stage (--timings has no
# "grid maps" line), and an unknown value is a usage error naming the option
# (on segment and evaluate).
set -euo pipefail
unset PATCHSEG_MODEL
patchseg="$1"
work="$2"
rm -rf "$work"
mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }

"$patchseg" mannequin -o "$work/body.obj" --seed 5 --cell-size 0.1 > /dev/null

for raster in host device; do
  "$patchseg" segment "$work/body.obj" -o "$work/$raster.ply" --max-vertices 400 --no-png --raster "$raster" \
    --timings > "$work/$raster.log" 2> "$work/$raster.err" || fail "--raster $raster: $(cat "$work/$raster.err")"
done
for suffix in .ply .vertex.txt .face.txt .confidence.txt; do
  cmp -s "$work/host$suffix" "$work/device$suffix" || fail "--raster device changed the $suffix output"
done
[ -s "$work/device.face.txt" ] || fail "no face labels written"
grep -Eq "^  raster +[0-9]+\.[0-9]{3} s" "$work/device.err" || fail "no raster stage: $(cat "$work/device.err")"
grep -Eq "^  grid maps " "$work/host.err" || fail "--raster host timed no grid maps: $(cat "$work/host.err")"
if grep -Eq "^  grid maps " "$work/device.err"; then fail "--raster device timed host grid maps: $(cat "$work/device.err")"; fi

# An unknown value: exit 2, the option named, nothing written.
status=0
"$patchseg" segment "$work/body.obj" -o "$work/never.ply" --raster gpu > /dev/null 2> "$work/bad.err" || status=$?
[ "$status" -eq 2 ] || fail "--raster gpu exited $status, not 2: $(cat "$work/bad.err")"
grep -q -- "--raster" "$work/bad.err" || fail "--raster gpu: the message names no option: $(cat "$work/bad.err")"
[ ! -e "$work/never.ply" ] || fail "--raster gpu wrote an output"
# evaluate --model takes the option too, and refuses the same value.
status=0
"$patchseg" evaluate --dataset "$work" --model never.psm --raster gpu > /dev/null 2> "$work/bad_evaluate.err" || status=$?
[ "$status" -eq 2 ] || fail "evaluate --raster gpu exited $status, not 2: $(cat "$work/bad_evaluate.err")"
grep -q -- "--raster" "$work/bad_evaluate.err" || fail "evaluate --raster gpu: no option named"
echo "raster option: ok"
