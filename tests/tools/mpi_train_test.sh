#!/usr/bin/env bash
# mpi_train_test.sh PATCHSEG CHECKPOINT_DIFFERENCE WORKDIR MPIRUN: data-parallel
# training under mpirun on a tiny network (docs/SCALE_OUT.md):
#   - 20 steps at 2 ranks give the weights of 20 steps in one process with
#     the same global batch (largest relative difference below 1e-4: only the
#     order of sums differs), with dropout, mirroring and synchronised batch
#     norm all drawing;
#   - a 2-rank run killed three times at random moments and resumed at 2
#     ranks ends bit for bit as an uninterrupted 2-rank run;
#   - a 2-rank run's checkpoint resumes in one process and ends as the 2-rank
#     run does (below 1e-3 after 24 steps).
set -euo pipefail
unset PATCHSEG_MODEL
patchseg="$1"
difference="$2"
work="$3"
mpirun_executable="$4"
RANDOM=11  # the kill moments are random but repeatable
# One thread per rank: the two ranks share the machine's cores.
mpirun=("$mpirun_executable" --oversubscribe --allow-run-as-root -np 2 -x POCL_MAX_PTHREAD_COUNT=1
        -x OPENBLAS_NUM_THREADS=1)
rm -rf "$work"
mkdir -p "$work/data/train"
fail() {
  echo "FAIL: $*"
  exit 1
}

for seed in 1 2 3; do
  "$patchseg" mannequin -o "$work/data/train/pose$seed.obj" --labels "$work/data/train/pose$seed.txt" \
    --seed "$seed" --cell-size 0.12 > /dev/null
done
"$patchseg" preprocess --dataset "$work/data" --m 40 --out "$work/cache" > /dev/null 2>&1

# A rank that fails ends the run with its exit code (3: a cache that is not there).
status=0
"${mpirun[@]}" "$patchseg" train --cache "$work/missing" --out "$work/failed" > "$work/failed.log" 2>&1 || status=$?
[ "$status" -eq 3 ] || fail "a missing cache under mpirun exited $status, not 3: $(tail -n 3 "$work/failed.log")"
grep -q "missing/train" "$work/failed.log" || fail "the error does not name the cache: $(tail -n 3 "$work/failed.log")"
[ ! -e "$work/failed" ] || fail "a failed start left its run folder"

# 8 labels x 40 samples / batch 16 = 20 steps.
steps=(train --cache "$work/cache" --width 0.0625 --samples-per-class 40 --batch 16 --epochs 1 --lr-start 0.02
       --lr-end 0.02 --validation-fraction 0 --mirror 0.5 --progress-every 1000)
POCL_MAX_PTHREAD_COUNT=1 "$patchseg" "${steps[@]}" --out "$work/one" > "$work/one.log" 2>&1 ||
  fail "one process: $(tail -n 5 "$work/one.log")"
"${mpirun[@]}" "$patchseg" "${steps[@]}" --out "$work/two" > "$work/two.log" 2>&1 ||
  fail "2 ranks: $(tail -n 5 "$work/two.log")"
grep -q "rank 0 of 2" "$work/two.log" || fail "the 2-rank run did not run as 2 ranks: $(tail -n 5 "$work/two.log")"
[ "$(grep -c "reading" "$work/two.log")" -eq 1 ] || fail "a rank other than 0 reported the run"
report="$("$difference" "$work/one/checkpoint.psm" "$work/two/checkpoint.psm")"
echo "1 process against 2 ranks after 20 steps: $report"
python3 -c "import sys; d = float(sys.argv[1].split()[3]); sys.exit(0 if d < 1e-4 else 1)" "$report" ||
  fail "2 ranks differ from one process: $report"

# --- kill and resume at 2 ranks: every process of the run is killed at once
# (SIGKILL, as a lost node would), the run resumed from its last checkpoint.
# A constant rate: the run resumed in one process below with more epochs than
# it started with follows the same curve.
train=(train --cache "$work/cache" --width 0.0625 --samples-per-class 8 --batch 8 --schedule constant --lr-start 0.01
       --validation-fraction 0.6 --validation-samples 64 --mirror 0.5 --progress-every 1000)
"${mpirun[@]}" "$patchseg" "${train[@]}" --epochs 6 --out "$work/whole" > "$work/whole.log" 2>&1 ||
  fail "uninterrupted 2-rank run: $(tail -n 5 "$work/whole.log")"
grep -q " 1 validation meshes" "$work/whole.log" || fail "no validation mesh (rank 0 validates): $(grep starting "$work/whole.log")"
for ((i = 1; i <= 3; i++)); do
  if [ -e "$work/killed/checkpoint.psm" ]; then
    command=("$patchseg" train --out "$work/killed" --resume --progress-every 1000)
  else
    command=("$patchseg" "${train[@]}" --epochs 6 --out "$work/killed")
  fi
  "${mpirun[@]}" "${command[@]}" > "$work/killed.$i.log" 2>&1 &
  launcher=$!
  delay=$((4000 + RANDOM % 12000))  # a start takes about 5 s, an epoch 1 to 3
  sleep "$(printf '%d.%03d' $((delay / 1000)) $((delay % 1000)))"
  pkill -KILL -P "$launcher" || true  # the ranks, children of mpirun
  wait "$launcher" 2> /dev/null || true
  echo "kill $i after $delay ms: $(ls "$work/killed" 2> /dev/null | tr '\n' ' ')"
done
if [ -e "$work/killed/checkpoint.psm" ]; then
  "${mpirun[@]}" "$patchseg" train --out "$work/killed" --resume --progress-every 1000 > "$work/killed.final.log" 2>&1 ||
    fail "the resumed 2-rank run did not finish: $(tail -n 5 "$work/killed.final.log")"
else
  "${mpirun[@]}" "$patchseg" "${train[@]}" --epochs 6 --out "$work/killed" > "$work/killed.final.log" 2>&1 ||
    fail "the restarted 2-rank run did not finish: $(tail -n 5 "$work/killed.final.log")"
fi
for f in checkpoint.psm model.psm best.json; do
  cmp "$work/whole/$f" "$work/killed/$f" || fail "the killed and resumed 2-rank run differs in $f"
done
[ "$(wc -l < "$work/killed/log.csv")" -eq "$(wc -l < "$work/whole/log.csv")" ] || fail "log.csv has lost or repeated epochs"

# --- another rank count: 3 epochs at 2 ranks, then 3 more in one process.
"${mpirun[@]}" "$patchseg" "${train[@]}" --epochs 3 --out "$work/switched" > "$work/switched.log" 2>&1 ||
  fail "3 epochs at 2 ranks: $(tail -n 5 "$work/switched.log")"
"$patchseg" train --out "$work/switched" --resume --epochs 6 --progress-every 1000 > "$work/switched.1.log" 2>&1 ||
  fail "resuming a 2-rank checkpoint in one process: $(tail -n 5 "$work/switched.1.log")"
[ "$(wc -l < "$work/switched/log.csv")" -eq 7 ] || fail "the run resumed in one process does not log 6 epochs"
report="$("$difference" "$work/whole/checkpoint.psm" "$work/switched/checkpoint.psm")"
echo "6 epochs at 2 ranks against 3 at 2 ranks and 3 in one process: $report"
python3 -c "import sys; d = float(sys.argv[1].split()[3]); sys.exit(0 if d < 1e-3 else 1)" "$report" ||
  fail "resumed in one process, the run differs from the 2-rank run: $report"
echo "mpi train: pass"
