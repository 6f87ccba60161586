#!/usr/bin/env bash
# refine_test.sh PATCHSEG WORKDIR: the global refinement from the command
# line on generated mannequins: segment --probabilities writes the patch
# network's probabilities, refine train learns from them (the loss falls,
# --resume continues), segment and evaluate --refiner apply it, alone and with
# --part-graph; bad input gets its exit code.
set -euo pipefail
unset PATCHSEG_MODEL
patchseg="$1"
work="$2"
here="$(cd "$(dirname "$0")" && pwd)"
expect_exit() { "$here/expect_exit.sh" "$1" "$2" "$patchseg" "${@:3}"; }
fail() {
  echo "FAIL: $*"
  exit 1
}
rm -rf "$work"
mkdir -p "$work/data/train" "$work/data/test"
for seed in 1 2; do
  "$patchseg" mannequin -o "$work/data/train/pose$seed.obj" --labels "$work/data/train/pose$seed.txt" \
    --seed "$seed" --cell-size 0.12 > /dev/null
done
"$patchseg" mannequin -o "$work/data/test/pose9.obj" --labels "$work/data/test/pose9.txt" --seed 9 \
  --cell-size 0.12 > /dev/null

# The bundled model's probabilities, one row of 8 float32 per vertex.
"$patchseg" segment "$work/data/train" --out-dir "$work/pred" --probabilities --no-png > "$work/segment.log" 2>&1 ||
  fail "segment --probabilities: $(tail -n 5 "$work/segment.log")"
vertices="$(grep -c '^v ' "$work/data/train/pose1.obj")"
bytes="$(stat -c %s "$work/pred/pose1.probabilities.npy")"
[ "$bytes" -eq $((128 + vertices * 8 * 4)) ] || fail "pose1.probabilities.npy holds $bytes bytes for $vertices vertices"

refine=(refine train --dataset "$work/data" --predictions "$work/pred" --out "$work/refiner.psr"
  --eigenpairs 32 --width 16 --blocks 2 --lr 0.01 --validation-fraction 0)
"$patchseg" "${refine[@]}" --epochs 8 > "$work/train.out" 2> "$work/train.err" ||
  fail "refine train: $(tail -n 5 "$work/train.err")"
grep -Eq "^epoch 8/8: loss [0-9.]+, area accuracy [0-9.]+ \([0-9.]+ s, ETA" "$work/train.err" ||
  fail "no progress line with an ETA: $(cat "$work/train.err")"
read -r first last < <(sed -nE 's/.*: loss ([0-9.]+) -> ([0-9.]+);.*/\1 \2/p' "$work/train.out")
awk -v a="$first" -v b="$last" 'BEGIN { exit !(b < a) }' || fail "the loss did not fall: $(cat "$work/train.out")"
expect_exit 2 "exists: pass --resume" "${refine[@]}" --epochs 8
expect_exit 0 "from epoch 8 to 9" "${refine[@]}" --epochs 9 --resume

# Applied after the network: every vertex labelled, alone and before the part graph.
expect_exit 0 "wrote $work/one.ply" segment "$work/data/test/pose9.obj" -o "$work/one.ply" --refiner "$work/refiner.psr" \
  --no-png
[ "$(wc -l < "$work/one.vertex.txt")" -eq "$(grep -c '^v ' "$work/data/test/pose9.obj")" ] ||
  fail "refined labels miss vertices"
"$patchseg" dataset "$work/data" --part-boundaries "$work/costs.json" > /dev/null 2>&1
bundled="$(dirname "$patchseg")/../share/patchseg/models/default.psm"
expect_exit 0 "\"refiner\": \"$work/refiner.psr\"" evaluate --dataset "$work/data" --model "$bundled" \
  --refiner "$work/refiner.psr" --part-graph "$work/costs.json" --json

# Bad input: a missing refiner (3) before any work, a file that is no refiner (3).
expect_exit 3 "no such refiner" segment "$work/data/test/pose9.obj" -o "$work/never.ply" --refiner "$work/none.psr"
[ ! -e "$work/never.ply" ] || fail "a missing refiner wrote output"
expect_exit 3 "bad magic" segment "$work/data/test/pose9.obj" -o "$work/never.ply" \
  --refiner "$work/data/test/pose9.txt"
expect_exit 3 "no such predictions folder" refine train --dataset "$work/data" --predictions "$work/nowhere" \
  --out "$work/other.psr"
echo "refine: all checks passed"
