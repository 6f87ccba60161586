#!/usr/bin/env bash
# kill_resume_test.sh PATCHSEG WORKDIR [SEED]: SIGKILLs `patchseg preprocess`
# and `patchseg train` ten times each at random moments, restarts them each
# time, and checks that every file on disk is always whole (each restart reads
# every entry or checkpoint there is) and that the finished results equal those
# of an uninterrupted run byte for byte. The kernels and the OpenBLAS GEMMs
# are deterministic on one device, so no tolerance is needed.
set -euo pipefail
unset PATCHSEG_MODEL
patchseg="$1"
work="$2"
RANDOM="${3:-7}"  # the kill moments are random but repeatable
kills=10
rm -rf "$work"
mkdir -p "$work/data/train" "$work/data/test"
fail() {
  echo "FAIL: $*"
  exit 1
}

for seed in 1 2 3 4 5 6; do
  split=train
  [ "$seed" -eq 6 ] && split=test
  "$patchseg" mannequin -o "$work/data/$split/pose$seed.obj" --labels "$work/data/$split/pose$seed.txt" \
    --seed "$seed" --cell-size 0.1 > /dev/null
done

# run_with_kills NAME MS_MAX COMMAND...: starts COMMAND, kills it after a
# random 100 .. MS_MAX ms, restarts it (COMMAND itself must resume), ten
# times, then lets it finish. Prints where each kill landed.
run_with_kills() {
  local name="$1" max_ms="$2" pid delay status i
  shift 2
  for ((i = 1; i <= kills; i++)); do
    delay="$((100 + (RANDOM * 32768 + RANDOM) % max_ms))"
    "$@" > "$work/$name.kill$i.log" 2>&1 &
    pid=$!
    sleep "$(printf '%d.%03d' $((delay / 1000)) $((delay % 1000)))"
    if kill -KILL "$pid" 2> /dev/null; then
      wait "$pid" 2> /dev/null || true
      echo "$name: kill $i after ${delay} ms: $(tail -c 200 "$work/$name.kill$i.log" | tr '\r' '\n' | grep . | tail -n 1)"
    else
      status=0
      wait "$pid" || status=$?
      [ "$status" -eq 0 ] || fail "$name exited $status before kill $i: $(tail -n 5 "$work/$name.kill$i.log")"
      echo "$name: finished before kill $i (${delay} ms)"
    fi
  done
  ("$@") > "$work/$name.final.log" 2>&1 || fail "$name did not finish after the kills: $(tail -n 5 "$work/$name.final.log")"
}

# --- preprocess: entries are written atomically and kept when current, so a
# restart only makes the missing ones; a damaged entry would be remade or fail.
preprocess=(preprocess --dataset "$work/data" --m 50)
"$patchseg" "${preprocess[@]}" --out "$work/cache_whole" > /dev/null 2>&1
run_with_kills preprocess 1500 "$patchseg" "${preprocess[@]}" --out "$work/cache"
grep -q "remaking" "$work"/preprocess.*.log && fail "a killed preprocess left a damaged entry"
for entry in "$work"/cache_whole/*/*.psc; do
  relative="${entry#"$work/cache_whole/"}"
  cmp "$entry" "$work/cache/$relative" || fail "interrupted preprocess differs in $relative"
done
[ -z "$(find "$work/cache" -name '*.tmp*')" ] || fail "temporary files left in the cache"

# --- train: the checkpoint of each epoch is written atomically; a restart
# resumes from the last one (or starts afresh before the first), given only
# the run folder (the other options come from its run.json).
train=(train --cache "$work/cache_whole" --width 0.0625 --samples-per-class 32 --epochs 8 --schedule exponential
       --lr-start 0.02 --lr-end 0.002 --validation-fraction 0.2 --mirror 0.5 --progress-every 1000)
"$patchseg" "${train[@]}" --out "$work/whole" > /dev/null 2>&1
train_resuming() {  # --resume once a checkpoint exists; exec, so that the kill reaches patchseg
  if [ -e "$work/killed/checkpoint.psm" ]; then
    exec "$patchseg" train --out "$work/killed" --resume --progress-every 1000
  else
    exec "$patchseg" "${train[@]}" --out "$work/killed"
  fi
}
run_with_kills train 7000 train_resuming
for f in checkpoint.psm model.psm best.json; do
  cmp "$work/whole/$f" "$work/killed/$f" || fail "interrupted training differs in $f"
done
[ "$(wc -l < "$work/killed/log.csv")" -eq "$(wc -l < "$work/whole/log.csv")" ] || fail "log.csv has lost or repeated epochs"
echo "kill and resume: pass"
