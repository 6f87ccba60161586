#!/usr/bin/env bash
# Scores one training run for the ablation table of docs/RESULTS.md: its model on
# the meshes the run held out for validation (on which options are chosen) and on
# the test split. Writes docs/ablations/<run folder name>.json (replacing an
# earlier record of the same run); scripts/results.sh renders every record.
#
#   scripts/record_ablation.sh LABEL RUN [--data DIR]
#
# RUN is a `patchseg train --out` folder with run.json, best.json and model.psm.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
data="$root/../shared/data/human_seg"
[ $# -ge 2 ] || { echo "usage: scripts/record_ablation.sh LABEL RUN [--data DIR]" >&2; exit 2; }
label="$1"
run_dir="$(cd "$2" && pwd)" || { echo "record_ablation.sh: no run folder $2" >&2; exit 2; }
shift 2
while [ $# -gt 0 ]; do
  case "$1" in
    --data) data="$2"; shift 2 ;;
    *) echo "record_ablation.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
for f in run.json best.json model.psm; do
  [ -s "$run_dir/$f" ] || { echo "record_ablation.sh: no $f in $run_dir" >&2; exit 2; }
done
build="${PATCHSEG_BUILD_DIR:-$root/build}"
patchseg="$build/tools/patchseg"
name="$(basename "$run_dir")"
work="$build/results/ablations/$name"
rm -rf "$work"
mkdir -p "$work"
export POCL_CACHE_DIR="${POCL_CACHE_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/patchseg/pocl}"
score() {  # NAME EVALUATE-OPTIONS...
  local name="$1"
  shift
  local cmd=("$patchseg" evaluate --dataset "$data" "$@" --model "$run_dir/model.psm" --json)
  printf '%s\n' "${cmd[*]}" > "$work/$name.cmd"
  echo "record_ablation: ${cmd[*]}" >&2
  "${cmd[@]}" > "$work/$name.out"
}
score validation --held-out "$run_dir"
score test
python3 "$root/scripts/ablation_record.py" --label "$label" --run "$run_dir" --work "$work" --root "$root" \
  --out "$root/docs/ablations/$name.json"
echo "record_ablation: wrote docs/ablations/$name.json" >&2
