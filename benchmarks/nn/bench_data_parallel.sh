#!/usr/bin/env bash
# bench_data_parallel.sh [BUILD] [bench_data_parallel options]: data-parallel
# training speed at one global batch in three set-ups, each round of them in
# turn (so a machine whose load drifts slows all alike):
#   1 rank of one thread, 1 rank of two threads, 2 ranks of one thread each
# (PoCL and OpenBLAS threads; mpirun binds each rank to a core of its own),
# and two independent 1-rank runs of one thread at once, one per core: the
# machine's own ceiling for two cores (shared clock, caches and memory), which
# no communication pays for.
# Prints each run's JSON lines, then the medians over the rounds and
#   {"bench": "data_parallel_scaling", "speedup_2_ranks": ..., "efficiency_2_ranks": ...,
#    "speedup_2_threads": ..., "speedup_2_independent": ..., ...}
# speedup = samples/s over that of 1 rank of one thread; efficiency = speedup / 2.
# PATCHSEG_BENCH_ROUNDS rounds (default 3).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="${1:-$root/build}"
shift || true
bench="$build/benchmarks/nn/bench_data_parallel"
[ -x "$bench" ] || { echo "bench_data_parallel.sh: no $bench (cmake --build $build --target bench_data_parallel)" >&2; exit 2; }
rounds="${PATCHSEG_BENCH_ROUNDS:-3}"
mpirun=(mpirun --oversubscribe --allow-run-as-root)
lines="$(mktemp)"
trap 'rm -f "$lines" "$lines".0 "$lines".1' EXIT
for ((round = 1; round <= rounds; round++)); do
  POCL_MAX_PTHREAD_COUNT=1 OPENBLAS_NUM_THREADS=1 "$bench" "$@" | sed "s/^{/{\"setup\": \"1 rank x 1 thread\", \"round\": $round, /" | tee -a "$lines"
  POCL_MAX_PTHREAD_COUNT=2 OPENBLAS_NUM_THREADS=2 "$bench" "$@" | sed "s/^{/{\"setup\": \"1 rank x 2 threads\", \"round\": $round, /" | tee -a "$lines"
  "${mpirun[@]}" -np 2 --bind-to core -x POCL_MAX_PTHREAD_COUNT=1 -x OPENBLAS_NUM_THREADS=1 "$bench" "$@" |
    sed "s/^{/{\"setup\": \"2 ranks x 1 thread\", \"round\": $round, /" | tee -a "$lines"
  for core in 0 1; do
    POCL_MAX_PTHREAD_COUNT=1 OPENBLAS_NUM_THREADS=1 taskset -c "$core" "$bench" "$@" >"$lines.$core" &
  done
  wait
  for core in 0 1; do
    sed "s/^{/{\"setup\": \"2 independent x 1 thread\", \"core\": $core, \"round\": $round, /" "$lines.$core" | tee -a "$lines"
  done
done
python3 - "$lines" <<'PY'
import json, statistics, sys
runs = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
summaries = [r for r in runs if r.get("kind") == "summary"]
median = {}
for setup in ("1 rank x 1 thread", "1 rank x 2 threads", "2 ranks x 1 thread"):
    of = [r for r in summaries if r["setup"] == setup]
    m = {k: statistics.median(r[k] for r in of) for k in ("samples_per_s", "step_s", "wait_s", "allreduce_s", "allreduce_share")}
    m.update({k: of[0][k] for k in ("ranks", "width", "batch", "gradient_bytes", "bucket_bytes", "buckets")})
    median[setup] = m
    print(json.dumps({"bench": "data_parallel_median", "setup": setup, "rounds": len(of), **m}))
# The two independent runs: their samples/s summed per round, then the median.
independent = [sum(r["samples_per_s"] for r in summaries if r["setup"] == "2 independent x 1 thread" and r["round"] == k)
               for k in sorted({r["round"] for r in summaries})]
base = median["1 rank x 1 thread"]["samples_per_s"]
two_ranks = median["2 ranks x 1 thread"]["samples_per_s"] / base
two_threads = median["1 rank x 2 threads"]["samples_per_s"] / base
print(json.dumps({"bench": "data_parallel_scaling", "speedup_2_ranks": round(two_ranks, 3),
                  "efficiency_2_ranks": round(two_ranks / 2, 3), "speedup_2_threads": round(two_threads, 3),
                  "efficiency_2_threads": round(two_threads / 2, 3),
                  "speedup_2_independent": round(statistics.median(independent) / base, 3),
                  "wait_share_2_ranks": round(median["2 ranks x 1 thread"]["wait_s"] / median["2 ranks x 1 thread"]["step_s"], 4)}))
PY
