#!/usr/bin/env bash
# Measures everything docs/RESULTS.md reports and writes it: accuracy of the
# bundled model on human_seg's test split (as given, also with the paper's
# majority vote, after one and two Loop subdivisions and remeshed), the
# end-to-end segment time and memory of a ~12k-vertex and of a ~1M-vertex
# mesh, preprocessing of the whole dataset, and training/inference throughput
# of the OpenCL path beside PyTorch. Every figure is printed with the command
# that produced it, the machine and the date.
#
#   scripts/results.sh [--data DIR] [--model FILE] [--torch-python PY] [--skip-preprocess]
#                      [--keep-throughput | --throughput-only | --raw-scans-only | --render-only]
#   scripts/results.sh --gpu DIR
#
# PY is a Python with torch (e.g. a venv with `pip install torch`); without
# it the PyTorch rows say so. Work files go to build/results/.
# --keep-throughput reports the throughput measured by an earlier run (its
# files in build/results/, dated in the report) instead of measuring again:
# for runs on a machine busy with other work, where timings would mislead.
# --throughput-only measures the throughput again and keeps every other figure
# of the last run (each dated in the report): after a change to the kernels
# alone.
# --raw-scans-only measures the raw-scan copies alone and replaces that section
# of docs/RESULTS.md, the rest as it was: after a change to the repair of raw
# meshes.
# --gpu DIR writes the GPU section from scripts/gpu_check.sh's output folder
# DIR (scripts/gpu_results.py), the rest as it was; a later full report keeps
# it (the folder's gpu_check.jsonl is kept in build/results/gpu/).
# --render-only writes the report again from the files of the last run (after a
# new record in docs/ablations/, which scripts/record_ablation.sh writes: the
# ablation table renders every record there, with the date and machine of each).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
data="$root/../shared/data/human_seg"
model="$root/models/default.psm"
torch_python="${PATCHSEG_TORCH_PYTHON:-}"
skip_preprocess=0
keep_throughput=0
throughput_only=0
render_only=0
raw_scans_only=0
gpu=""
while [ $# -gt 0 ]; do
  case "$1" in
    --data) data="$2"; shift 2 ;;
    --model) model="$2"; shift 2 ;;
    --torch-python) torch_python="$2"; shift 2 ;;
    --skip-preprocess) skip_preprocess=1; shift ;;
    --keep-throughput) keep_throughput=1; shift ;;
    --throughput-only) throughput_only=1; shift ;;
    --raw-scans-only) raw_scans_only=1; shift ;;
    --render-only) render_only=1; shift ;;
    --gpu) gpu="$2"; shift 2 ;;
    *) echo "results.sh: unknown option $1" >&2; exit 2 ;;
  esac
done
build="${PATCHSEG_BUILD_DIR:-$root/build}"
patchseg="$build/tools/patchseg"
work="$build/results"
export POCL_CACHE_DIR="${POCL_CACHE_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/patchseg/pocl}"
report() {
  python3 "$root/scripts/results_report.py" --work "$work" --model "$model" --data "$data" --root "$root" \
    > "$root/docs/RESULTS.md.tmp"
  mv "$root/docs/RESULTS.md.tmp" "$root/docs/RESULTS.md"
  [ ! -s "$work/gpu/gpu_check.jsonl" ] || python3 "$root/scripts/gpu_results.py" "$work/gpu" "$root/docs/RESULTS.md"
  echo "results: wrote docs/RESULTS.md" >&2
}
if [ -n "$gpu" ]; then
  mkdir -p "$work/gpu"
  cp "$gpu/gpu_check.jsonl" "$work/gpu/"
  python3 "$root/scripts/gpu_results.py" "$work/gpu" "$root/docs/RESULTS.md"
  echo "results: wrote the GPU section of docs/RESULTS.md" >&2
  exit 0
fi
if [ "$render_only" -eq 1 ] || [ "$throughput_only" -eq 1 ]; then
  [ -s "$work/throughput.out" ] || { echo "results.sh: no earlier run in $work to render" >&2; exit 2; }
fi
if [ "$render_only" -eq 1 ]; then
  report
  exit 0
fi
if [ "$keep_throughput" -eq 1 ]; then
  [ -s "$work/throughput.out" ] || { echo "results.sh: no earlier throughput in $work to keep" >&2; exit 2; }
  find "$work" -mindepth 1 -maxdepth 1 ! -name 'throughput.*' -exec rm -rf {} +
elif [ "$throughput_only" -eq 0 ] && [ "$raw_scans_only" -eq 0 ]; then
  [ ! -d "$work" ] || find "$work" -mindepth 1 -maxdepth 1 ! -name gpu -exec rm -rf {} +
fi
mkdir -p "$work" "$POCL_CACHE_DIR"
log() { echo "results: $*" >&2; }
# run NAME CMD...: runs CMD with its stdout to $work/NAME.out, records the command line.
run() {
  local name="$1"
  shift
  printf '%s\n' "$*" > "$work/$name.cmd"
  log "$*"
  "$@" > "$work/$name.out"
}
# segment_split DATASET OUT: the model's labels of every test mesh of DATASET, files in OUT.
segment_split() {
  mkdir -p "$2"
  local mesh
  for mesh in "$1"/test/*.obj; do
    "$patchseg" segment "$mesh" --model "$model" --no-png -o "$2/$(basename "${mesh%.obj}").ply" > /dev/null
  done
}
# Raw scans: copies of the test meshes with the defects of scans (patchseg perturb), each scored
# against the ground truth and against the labels of the clean mesh (agreement: the same copy
# carrying the clean mesh's predicted face labels).
raw_scans() {
  local raw="$work/raw_scans"
  rm -rf "$raw"
  log "segment the clean test meshes"
  segment_split "$data" "$raw/clean_labels"
  local debris="--debris 150 --stray-vertices 5000" name defects
  while read -r name defects; do
    run "raw_${name}_copy" "$patchseg" perturb --dataset "$data" --out "$raw/$name" $defects
    run "raw_${name}_agreement_copy" "$patchseg" perturb --dataset "$data" --out "$raw/${name}_agreement" \
      --labels-from "$raw/clean_labels" $defects
    log "segment the $name copies"
    segment_split "$raw/$name" "$raw/${name}_labels"
    run "raw_$name" "$patchseg" evaluate --dataset "$raw/$name" --pred "$raw/${name}_labels" --pred-kind face --json
    run "raw_${name}_agreement" "$patchseg" evaluate --dataset "$raw/${name}_agreement" \
      --pred "$raw/${name}_labels" --pred-kind face --json
  done <<CASES
debris $debris
noise_0.2 --noise 0.002
noise_0.2_debris --noise 0.002 $debris
noise_0.5 --noise 0.005
noise_0.5_debris --noise 0.005 $debris
holes_5 --holes 0.05
holes_5_debris --holes 0.05 $debris
holes_20 --holes 0.2
holes_20_debris --holes 0.2 $debris
CASES
}

if [ "$raw_scans_only" -eq 1 ]; then
  raw_scans
  python3 "$root/scripts/results_report.py" --work "$work" --model "$model" --data "$data" --root "$root" \
    --replace-raw-scans "$root/docs/RESULTS.md" > "$root/docs/RESULTS.md.tmp"
  mv "$root/docs/RESULTS.md.tmp" "$root/docs/RESULTS.md"
  echo "results: wrote the raw-scan section of docs/RESULTS.md" >&2
  exit 0
fi

if [ "$throughput_only" -eq 0 ]; then
  # Each evaluation beside the ceiling of its tessellation: the vertex ground truth voted back to faces.
  run evaluate_test "$patchseg" evaluate --dataset "$data" --model "$model" --json
  run evaluate_test_majority "$patchseg" evaluate --dataset "$data" --model "$model" --face-vote majority --json
  # The paper's pipeline: the majority vote of unsmoothed per-vertex labels.
  paper=(--face-vote majority --smoothing 0)
  run evaluate_test_paper "$patchseg" evaluate --dataset "$data" --model "$model" "${paper[@]}" --json
  run ceiling_test "$patchseg" dataset "$data" --ceiling --json
  for levels in 1 2; do
    run "subdivide_$levels" "$patchseg" subdivide --dataset "$data" --levels "$levels" --out "$work/subdivided_$levels"
    run "evaluate_subdivided_$levels" "$patchseg" evaluate --dataset "$work/subdivided_$levels" --model "$model" --json
    run "ceiling_subdivided_$levels" "$patchseg" dataset "$work/subdivided_$levels" --ceiling --json
  done
  run evaluate_subdivided_2_paper "$patchseg" evaluate --dataset "$work/subdivided_2" --model "$model" "${paper[@]}" --json
  # Remeshed: subdivided once, then simplified back to the input's vertex count (new connectivity).
  run remeshed "$patchseg" subdivide --dataset "$data" --levels 1 --remesh 1 --out "$work/remeshed"
  run evaluate_remeshed "$patchseg" evaluate --dataset "$work/remeshed" --model "$model" --json
  run ceiling_remeshed "$patchseg" dataset "$work/remeshed" --ceiling --json
  run evaluate_remeshed_paper "$patchseg" evaluate --dataset "$work/remeshed" --model "$model" "${paper[@]}" --json
  raw_scans
  # End to end on one ~12k-vertex mesh: the first test mesh after two subdivisions.
  mesh="$(ls "$work"/subdivided_2/test/*.obj | sort -V | head -n 1)"
  run end_to_end "$root/benchmarks/pipeline/bench_end_to_end.sh" "$patchseg" segment "$mesh" "$model" "$work/e2e"
  if [ "$skip_preprocess" -eq 0 ]; then
    "$root/benchmarks/pipeline/bench_end_to_end.sh" "$patchseg" preprocess "$data" "$work/e2e" 50 >> "$work/end_to_end.out"
    printf '%s\n' "$root/benchmarks/pipeline/bench_end_to_end.sh $patchseg preprocess $data $work/e2e 50" \
      > "$work/end_to_end_preprocess.cmd"
  fi
  # Scale: a generated figure of ~63k vertices after two subdivisions (~1M vertices).
  mkdir -p "$work/scale/test"
  run scale_mannequin "$patchseg" mannequin -o "$work/scale/test/figure.obj" --labels "$work/scale/test/figure.txt" \
    --seed 2 --cell-size 0.0125
  run scale_subdivide "$patchseg" subdivide --dataset "$work/scale" --levels 2 --out "$work/scale_2"
  run scale "$root/benchmarks/pipeline/bench_end_to_end.sh" "$patchseg" segment "$work/scale_2/test/figure.obj" \
    "$model" "$work/scale_e2e"
fi
peer=()
[ -n "$torch_python" ] && peer=(--peer-python "$torch_python")
if [ "$keep_throughput" -eq 0 ]; then
  run throughput "$build/benchmarks/nn/bench_vgg16" --widths 0.25 0.5 1 --iterations 5 --rounds 5 "${peer[@]}"
fi

report
