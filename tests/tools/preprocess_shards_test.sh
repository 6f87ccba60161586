#!/usr/bin/env bash
# preprocess_shards_test.sh PATCHSEG WORKDIR [MPIRUN]: `patchseg preprocess
# --shard K/N` makes only its share of the entries; three shards (and, given
# MPIRUN, two ranks of mpirun that shard by rank) together make the cache one
# process makes, byte for byte; a finished entry is kept, never remade; a bad
# shard exits 2 naming --shard.
set -euo pipefail
patchseg="$1"
work="$2"
mpirun_executable="${3:-}"
rm -rf "$work"
mkdir -p "$work/data/train" "$work/data/test"
fail() {
  echo "FAIL: $*"
  exit 1
}
for seed in 1 2 3 4; do
  split=train
  [ "$seed" -eq 4 ] && split=test
  "$patchseg" mannequin -o "$work/data/$split/pose$seed.obj" --labels "$work/data/$split/pose$seed.txt" \
    --seed "$seed" --cell-size 0.12 > /dev/null
done
preprocess=(preprocess --dataset "$work/data" --m 40)
"$patchseg" "${preprocess[@]}" --out "$work/whole" > /dev/null 2>&1

same_cache() {  # same_cache DIR: DIR holds exactly the entries of whole/, byte for byte
  [ "$(cd "$work/whole" && find . -type f | sort)" = "$(cd "$1" && find . -type f | sort)" ] ||
    fail "$1 holds other files than the one-process cache: $(cd "$1" && find . -type f | sort | tr '\n' ' ')"
  for entry in "$work"/whole/*/*.psc; do
    cmp "$entry" "$1/${entry#"$work/whole/"}" || fail "$1 differs in ${entry#"$work/whole/"}"
  done
}

for k in 0 1 2; do
  "$patchseg" "${preprocess[@]}" --out "$work/sharded" --shard "$k/3" > "$work/shard$k.log" 2>&1 ||
    fail "shard $k/3: $(tail -n 3 "$work/shard$k.log")"
done
grep -q "preprocessed 2 meshes, kept 0 current entries in .* (shard 0/3)" "$work/shard0.log" ||
  fail "shard 0/3 did not make meshes 0 and 3: $(tail -n 1 "$work/shard0.log")"
grep -q "preprocessed 1 meshes" "$work/shard2.log" || fail "shard 2/3 did not make one mesh"
same_cache "$work/sharded"
"$patchseg" "${preprocess[@]}" --out "$work/sharded" --shard 1/3 > "$work/again.log" 2>&1
grep -q "preprocessed 0 meshes, kept 1 current entries" "$work/again.log" || fail "a finished shard was redone"
# More shards than meshes: the shards past the last mesh have nothing to do.
"$patchseg" "${preprocess[@]}" --out "$work/sparse" --shard 7/8 > "$work/sparse.log" 2>&1 ||
  fail "an empty shard failed: $(tail -n 3 "$work/sparse.log")"
grep -q "preprocessed 0 meshes, kept 0" "$work/sparse.log" || fail "shard 7/8 of 4 meshes made something"

for bad in 3/3 -1/2 2 a/b 0/0; do
  status=0
  "$patchseg" "${preprocess[@]}" --out "$work/bad" --shard "$bad" > "$work/bad.log" 2>&1 || status=$?
  [ "$status" -eq 2 ] || fail "--shard $bad exited $status, not 2"
  grep -q -- "--shard" "$work/bad.log" || fail "--shard $bad: the message does not name --shard"
done

if [ -n "$mpirun_executable" ]; then
  "$mpirun_executable" --oversubscribe --allow-run-as-root -np 2 "$patchseg" "${preprocess[@]}" --out "$work/ranks" \
    > "$work/ranks.log" 2>&1 || fail "preprocess under mpirun: $(tail -n 5 "$work/ranks.log")"
  grep -q "(shard 1/2)" "$work/ranks.log" || fail "the ranks did not take a shard each"
  same_cache "$work/ranks"
fi
echo "preprocess shards: pass"
