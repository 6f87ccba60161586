#!/usr/bin/env bash
# Builds the whole test suite with AddressSanitizer and UndefinedBehaviorSanitizer
# (-DPATCHSEG_SANITIZE=ON) in build-sanitize/ and runs it. Any report fails the
# test it occurs in (UBSan halts on the first error; ASan always does).
# LeakSanitizer ignores the OpenCL driver stack's own allocations, which it
# keeps until exit by design (tests/support/lsan_suppressions.txt).
#
#   scripts/sanitize.sh [ctest arguments, e.g. -R cli:]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${PATCHSEG_SANITIZE_BUILD_DIR:-$root/build-sanitize}"
# -g1: line tables only, all the sanitizers' stack traces use; full -g made
# the objects 2.7-3.7 times larger and their compile 1.2-1.4 times slower.
PATCHSEG_BUILD_DIR="$build" "$root/scripts/build.sh" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPATCHSEG_SANITIZE=ON \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -g1 -DNDEBUG" -DPATCHSEG_BUILD_BENCHMARKS=OFF
export POCL_CACHE_DIR="${POCL_CACHE_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/patchseg/pocl}"
mkdir -p "$POCL_CACHE_DIR"
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=0:strict_string_checks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$root/tests/support/lsan_suppressions.txt:print_suppressions=0}"
log="$build/Testing/sanitize.log"
mkdir -p "$build/Testing"
if ctest --test-dir "$build" --output-on-failure -j "${PATCHSEG_JOBS:-$(nproc)}" --timeout 1800 "$@" 2>&1 |
  tee "$log"; then
  exit 0
fi
# LeakSanitizer's tracer can itself crash while it stops the threads at exit
# (a runtime bug, google/sanitizers#1353): the test then passed and printed
# "LeakSanitizer has encountered a fatal error" instead of a report (and a
# test that reads the program's output loses it). Only then are the failed
# tests run once more, with PoCL on one worker thread, and they must all pass;
# a real report fails again. The crash is in stopping PoCL's workers: `patchseg
# devices` (which exits right after its smoke kernel) crashed the tracer in
# every run with the default worker count and in none with one.
if grep -q "LeakSanitizer has encountered a fatal error" "$log"; then
  echo "sanitize: LeakSanitizer's tracer crashed; running the failed tests once more on one PoCL worker" >&2
  POCL_MAX_PTHREAD_COUNT=1 ctest --test-dir "$build" --output-on-failure --timeout 1800 --rerun-failed
else
  exit 1
fi
