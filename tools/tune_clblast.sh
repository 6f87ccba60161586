#!/usr/bin/env bash
# Tunes CLBlast's GEMM kernels for one OpenCL device within a time budget and
# writes the per-device tuning store read at run time (host/cl/clblast_tuning.hpp).
#
# Usage: tools/tune_clblast.sh [options]
#   -b MINUTES   total wall-clock budget for all tuners (default 22)
#   -w DIR       work folder for the tuners' logs and JSON files
#                (default ./clblast-tuning-<date>)
#   -p INDEX     OpenCL platform index for the CLBlast tuners (default 0)
#   -d INDEX     OpenCL device index within that platform (default 0)
#   -x PATH      the patchseg executable used to import the results
#                (default: patchseg on PATH, else build/tools/patchseg)
#   -o FILE      store to write (default: what `patchseg tune` chooses, i.e.
#                $PATCHSEG_TUNING_DIR/clblast/<device>.json, else the per-user
#                ~/.local/share/patchseg/tuning/clblast/<device>.json)
#   -i           only import an existing work folder (-w), run no tuner
#   -m SECONDS   the least time any tuner gets (default 30)
#
# Every tuner runs under `nice -n 19` with its share of the budget (see JOBS
# below) as a hard timeout; a tuner that is cut off keeps the configurations it
# measured (its table is line-buffered into tuner.log), so a short budget gives
# a partial but valid tuning. Long runs are best started in the background:
#   nohup tools/tune_clblast.sh -b 22 > tune.log 2>&1 &
set -euo pipefail

budget_min=22
work=""
platform=0
device=0
patchseg=""
output=""
import_only=0
least_s=30
while getopts "b:w:p:d:x:o:m:ih" opt; do
  case "$opt" in
    b) budget_min="$OPTARG" ;;
    w) work="$OPTARG" ;;
    p) platform="$OPTARG" ;;
    d) device="$OPTARG" ;;
    x) patchseg="$OPTARG" ;;
    o) output="$OPTARG" ;;
    i) import_only=1 ;;
    m) least_s="$OPTARG" ;;
    h) sed -n '2,26p' "$0"; exit 0 ;;
    *) sed -n '2,26p' "$0" >&2; exit 2 ;;
  esac
done
[[ -n "$work" ]] || work="clblast-tuning-$(date +%Y%m%d-%H%M%S)"
mkdir -p "$work"
work="$(cd "$work" && pwd)"

# One job per line: name | tuner | share of the budget | tuner arguments.
# Shapes (M x N x K of the GEMMs of VGG16 on 32x32 grids, batch 64; see
# docs/METHOD.md "CLBlast tuning"):
#   xgemm_square   512^3, the mid layers (conv3..conv5 forward and gradients)
#   xgemm_skinny   64 x 4096 x 576, the wide early layers (conv1, conv2: M = 64
#                  or 128 output channels, N = batch * pixels in the ten thousands)
#   xgemm_direct   256 x 64 x 512, the classifier (N = batch), which CLBlast
#                  runs with the direct kernel below XGEMM_MIN_INDIRECT_SIZE
#   copy/pad/transpose/padtranspose: the pre-processing kernels of indirect GEMM
#   routine        the direct/indirect switch point XGEMM_MIN_INDIRECT_SIZE,
#                  measured with the xgemm_square and xgemm_direct results
# A fraction F > 1 makes a tuner try a random 1/F of its configurations (fixed
# seed); the xgemm tuner applies it to each of its four search spaces in turn.
JOBS=$(cat <<'EOF'
xgemm_square|xgemm|0.36|-m 512 -n 512 -k 512 -fraction 2 -runs 1
xgemm_skinny|xgemm|0.18|-m 64 -n 4096 -k 576 -fraction 4 -runs 1
xgemm_direct|xgemm_direct|0.13|-m 256 -n 64 -k 512 -fraction 4 -runs 1
copy|copy_fast|0.06|-m 1024 -n 1024 -fraction 2 -runs 1
pad|copy_pad|0.06|-m 1024 -n 1024 -fraction 2 -runs 1
transpose|transpose_fast|0.06|-m 1024 -n 1024 -fraction 2 -runs 1
padtranspose|transpose_pad|0.06|-m 1024 -n 1024 -fraction 2 -runs 1
routine|routine_xgemm|0.09|-from 64 -to 576 -step 64 -runs 1
EOF
)

run_job() {
  local name="$1" tuner="$2" share="$3" args="$4"
  local dir="$work/$name"
  local seconds
  seconds=$(awk -v b="$budget_min" -v s="$share" -v l="$least_s" 'BEGIN { t = int(b * 60 * s); if (t < l) t = l; print t }')
  mkdir -p "$dir"
  if [[ "$name" == routine ]]; then
    # The routine tuner reads the kernel results from its working folder.
    cp -f "$work"/xgemm_square/clblast_xgemm_1_32.json "$dir"/ 2>/dev/null || true
    cp -f "$work"/xgemm_direct/clblast_xgemm_direct_1_32.json "$dir"/ 2>/dev/null || true
  fi
  printf '{"job": "%s", "tuner": "clblast_tuner_%s", "arguments": "%s", "timeout_s": %s, "platform": %s, "device": %s}\n' \
    "$name" "$tuner" "$args" "$seconds" "$platform" "$device" > "$dir/job.json"
  echo "[$(date +%T)] $name: clblast_tuner_$tuner $args (at most ${seconds} s)"
  local rc=0
  # shellcheck disable=SC2086
  (cd "$dir" && CLBLAST_PLATFORM="$platform" CLBLAST_DEVICE="$device" \
     timeout --signal=TERM "$seconds" nice -n 19 stdbuf -oL -eL \
     "clblast_tuner_$tuner" -platform "$platform" -device "$device" $args > tuner.log 2>&1) || rc=$?
  if [[ $rc -eq 124 ]]; then
    echo "[$(date +%T)] $name: budget reached, keeping the configurations measured so far"
  elif [[ $rc -ne 0 ]]; then
    echo "[$(date +%T)] $name: tuner exited with status $rc (see $dir/tuner.log)"
  fi
}

if [[ $import_only -eq 0 ]]; then
  command -v clblast_tuner_xgemm > /dev/null || {
    echo "clblast_tuner_xgemm not found: install the CLBlast tuners (Debian: clblast-utils)" >&2
    exit 3
  }
  echo "Tuning CLBlast on platform $platform device $device, budget $budget_min min, work folder $work"
  while IFS='|' read -r name tuner share args; do
    [[ -n "$name" ]] && run_job "$name" "$tuner" "$share" "$args"
  done <<< "$JOBS"
fi

if [[ -z "$patchseg" ]]; then
  if command -v patchseg > /dev/null; then
    patchseg=patchseg
  else
    patchseg="$(dirname "$0")/../build/tools/patchseg"
  fi
fi
import=("$patchseg" tune --from "$work")
[[ -n "$output" ]] && import+=(--output "$output")
if [[ -x "$patchseg" ]] || command -v "$patchseg" > /dev/null; then
  echo "[$(date +%T)] importing: ${import[*]}"
  "${import[@]}"
else
  echo "patchseg executable not found; import the results later with:" >&2
  echo "  ${import[*]}" >&2
  exit 4
fi
