#!/usr/bin/env bash
# stage_timings_test.sh PATCHSEG WORKDIR: `segment --timings` and `preprocess
# --timings` print a line per stage and the total to stderr, the stages' sum
# within the total; timing a run leaves its outputs byte for byte the same.
set -euo pipefail
unset PATCHSEG_MODEL
patchseg="$1"
work="$2"
rm -rf "$work"
mkdir -p "$work/data"
fail() { echo "FAIL: $*"; exit 1; }
export XDG_CACHE_HOME="$work/cache"

"$patchseg" mannequin -o "$work/data/pose3.obj" --labels "$work/data/pose3.txt" --seed 3 --cell-size 0.1 > /dev/null

# check_table FILE STAGE...: every stage named, each seconds value a number, their sum no more than the total.
check_table() {
  local file="$1"
  shift
  for stage in "$@" total; do
    grep -Eq "^  $stage +[0-9]+\.[0-9]{3} s" "$file" || fail "no '$stage' line in: $(cat "$file")"
  done
  awk '/^  .* s +-?[0-9.]+%$/ && !/^  other/ { sum += $(NF - 2) } /^  total/ { total = $(NF - 1) }
       END { if (!(total > 0 && sum <= total * 1.01 + 0.01)) { print "stages sum to " sum " of " total; exit 1 } }' \
    "$file" || fail "the stages do not fit in the total: $(cat "$file")"
}

# segment, timed and not: the same files; simplified (--max-vertices) to time that stage too.
"$patchseg" segment "$work/data/pose3.obj" -o "$work/plain.ply" --max-vertices 400 --no-png > /dev/null 2>&1
"$patchseg" segment "$work/data/pose3.obj" -o "$work/timed.ply" --max-vertices 400 --no-png --timings \
  > /dev/null 2> "$work/segment.err"
check_table "$work/segment.err" "reading and validation" "model and device" simplification spectrum descriptors \
  "AGD geodesics" "geodesics and patches" maps "grid maps" raster network "smoothing and vote" writing
for suffix in .ply .vertex.txt .face.txt .confidence.txt; do
  cmp -s "$work/plain$suffix" "$work/timed$suffix" || fail "--timings changed the $suffix output"
done

# preprocess: summed over the meshes, with the thread count.
"$patchseg" preprocess --dataset "$work/data" --out "$work/cache_entries" --m 50 --resolution 8 --timings \
  > /dev/null 2> "$work/preprocess.err"
grep -q "preprocess timings, summed over 1 meshes made, one per thread on [0-9]* threads" "$work/preprocess.err" ||
  fail "no preprocess heading: $(cat "$work/preprocess.err")"
check_table "$work/preprocess.err" "reading and validation" spectrum descriptors "geodesics and patches" maps \
  "grid maps" writing
echo "stage timings: ok"
