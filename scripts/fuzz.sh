#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz with clang (-DPATCHSEG_FUZZ=ON:
# libFuzzer, ASan, UBSan) and runs each for SECONDS_PER_TARGET seconds, one
# after the other.
#
#   scripts/fuzz.sh [SECONDS_PER_TARGET (600)] [BUILD_DIR (build-fuzz)]
#
# PATCHSEG_FUZZ_TARGETS picks targets (default: all, "obj off ply stl labels
# dataset body cache checkpoint"); PATCHSEG_JOBS the build's parallelism;
# PATCHSEG_FUZZ_SEED fixes libFuzzer's random seed (default 0: a new seed
# each run; a fixed seed makes short runs repeat the same inputs);
# PATCHSEG_FUZZ_KEEP_GOING=1 keeps fuzzing past a crash, leak or timeout for
# the whole time (libFuzzer's -fork=1 -ignore_*: still one process at a
# time), collecting every artifact instead of stopping at the first. Each
# target fuzzes a working copy of its seeds (BUILD_DIR/fuzz/corpus/<name>,
# kept between runs; the repository's corpus is never written), its log goes
# to BUILD_DIR/fuzz/logs/<name>.log and its crashes, leaks and timeouts to
# BUILD_DIR/fuzz/artifacts/<name>/. Exits non-zero, naming the artifacts,
# when any target failed; add each (minimized: -minimize_crash=1) to
# tests/fuzz/regressions/<name>/ once the reader is fixed.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-600}"
build="${2:-$root/build-fuzz}"
jobs="${PATCHSEG_JOBS:-$(nproc)}"
targets=(${PATCHSEG_FUZZ_TARGETS:-obj off ply stl labels dataset body cache checkpoint})

# -g1 (line tables only) as in scripts/sanitize.sh: enough for the stack
# traces; a unity build as in scripts/build.sh.
CC=clang CXX=clang++ cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_UNITY_BUILD=ON \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" \
  -DPATCHSEG_FUZZ=ON -DPATCHSEG_BUILD_TOOLS=OFF -DPATCHSEG_BUILD_TESTS=OFF -DPATCHSEG_BUILD_BENCHMARKS=OFF
cmake --build "$build" -j "$jobs" --target "${targets[@]/#/fuzz_}"

# One thread per run: the readers do not need more, and runs stay comparable.
export OMP_NUM_THREADS=1
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1}"
keep_going=()
if [ "${PATCHSEG_FUZZ_KEEP_GOING:-0}" = 1 ]; then
  keep_going=(-fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1)
fi
failed=()
for name in "${targets[@]}"; do
  work="$build/fuzz/corpus/$name"
  artifacts="$build/fuzz/artifacts/$name"
  log="$build/fuzz/logs/$name.log"
  mkdir -p "$work" "$(dirname "$log")"
  rm -rf "$artifacts" && mkdir -p "$artifacts"
  cp -n "$root/tests/fuzz/corpus/$name/"* "$work/" 2>/dev/null || true
  cp -n "$root/tests/fuzz/regressions/$name/"* "$work/" 2>/dev/null || true
  echo "fuzz: $name for ${seconds}s (log $log)"
  status=0
  "$build/tests/fuzz/fuzz_$name" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
    -seed="${PATCHSEG_FUZZ_SEED:-0}" -artifact_prefix="$artifacts/" -print_final_stats=1 "${keep_going[@]}" "$work" >"$log" 2>&1 || status=$?
  grep -aE '^#[0-9]+:? +(DONE|cov)|^Done [0-9]+ runs' "$log" | tail -n 1 || true
  found=$(find "$artifacts" -type f \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' -o -name 'oom-*' \))
  if [ "$status" -ne 0 ] || [ -n "$found" ]; then
    echo "fuzz: $name FAILED (exit $status); see $log"
    grep -aE 'ERROR|runtime error|SUMMARY|uncaught|terminate' "$log" | head -n 20 || true
    for artifact in $found; do echo "  $artifact"; done
    failed+=("$name")
  fi
done

if [ ${#failed[@]} -ne 0 ]; then
  echo "fuzz: failures in ${failed[*]}"
  exit 1
fi
echo "fuzz: ${#targets[@]} targets, no failures"
