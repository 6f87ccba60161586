#!/usr/bin/env bash
# gpu_check.sh [--dry-run] [--bundle DIR] [--build DIR] [--out DIR] [--budget SECONDS]
#
# The GPU check, on a machine with an NVIDIA GPU that runs another Linux image,
# reaches no network and has only the source tree with gpu_bundle/ in it
# (scripts/gpu_bundle.sh makes it on the Debian build machine). In at most
# --budget seconds (default 300) it
#   1. finds NVIDIA's OpenCL driver (libnvidia-opencl.so.1) and lists devices,
#   2. runs the device-dependent test programs on the GPU,
#   3. runs bench_vgg16 beside PyTorch on CUDA (plain fp32, no TF32) at widths
#      0.25, 0.5 and 1, training and inference,
#   4. times `segment` of a 12k-vertex mannequin (grid cells on the host, then
#      on the device: --raster device) and `preprocess` of 40, and the grid
#      cells on the device beside the host (bench_raster),
#   5. tunes CLBlast for the VGG16 GEMM shapes (tools/tune_clblast.sh) and
#      keeps the tuning store in the output folder (tuning/),
# writing one JSON line per step to OUT/gpu_check.jsonl as it goes, so a run
# cut short still reports; scripts/results.sh turns the folder into the GPU
# section of docs/RESULTS.md. OUT is --out, else $OUT, else gpu_check_out/.
# Without NVIDIA's OpenCL driver the first line says so and the OpenCL steps
# are skipped (the PyTorch peer still runs where CUDA does).
#
# The bundled programs run under the bundle's own dynamic loader with its
# libraries (--library-path, the loader's LD_LIBRARY_PATH for that process
# alone: the PyTorch peer that bench_vgg16 starts must get the image's own C
# library) and OCL_ICD_VENDORS pointing at gpu_bundle/icd.
#
# --dry-run: the same steps in small (one test per program, width 0.25, two
# meshes, a few seconds of tuning) on whatever device there is, PoCL's CPU
# device on the build machine, with the programs of --build DIR (default
# build/) on the system's libraries unless --bundle is given: under 2 minutes
# (a CTest test, gpu_check:dry_run).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
dry_run=0
bundle=""
build=""
out="${OUT:-$root/gpu_check_out}"
budget=300
while [ $# -gt 0 ]; do
  case "$1" in
    --dry-run) dry_run=1 ;;
    --bundle) bundle="$2"; shift ;;
    --build) build="$2"; shift ;;
    --out) out="$2"; shift ;;
    --budget) budget="$2"; shift ;;
    -h|--help) sed -n '2,32p' "$0"; exit 0 ;;
    *) echo "gpu_check: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
  shift
done
if [ -z "$bundle" ] && [ -z "$build" ]; then
  if [ "$dry_run" -eq 1 ]; then build="$root/build"; else bundle="$root/gpu_bundle"; fi
fi
start=$SECONDS
mkdir -p "$out/logs"
out="$(cd "$out" && pwd)"
jsonl="$out/gpu_check.jsonl"
: > "$jsonl"

# record STEP STATUS SECONDS [KEY=JSON ...]: one line of gpu_check.jsonl.
record() {
  python3 - "$jsonl" "$@" <<'PY'
import json, sys
path, step, status, seconds, *fields = sys.argv[1:]
line = {"step": step, "status": status, "seconds": round(float(seconds), 2)}
for field in fields:
    key, value = field.split("=", 1)
    try:
        line[key] = json.loads(value)
    except ValueError:
        line[key] = value
with open(path, "a") as f:
    f.write(json.dumps(line) + "\n")
PY
}
# The seconds left of the budget, less `reserve`.
left() { echo $((budget - (SECONDS - start) - ${1:-0})); }
json_string() { python3 -c 'import json, sys; print(json.dumps(sys.argv[1]))' "$1"; }

# How a program runs: the bundle's loader and libraries, or the build's.
if [ -n "$bundle" ]; then
  [ -f "$bundle/bundle.tar.xz" ] || { echo "gpu_check: no $bundle/bundle.tar.xz (run scripts/gpu_bundle.sh)" >&2; exit 3; }
  rm -rf "$out/bundle"
  mkdir -p "$out/bundle"
  tar -C "$out/bundle" -xJf "$bundle/bundle.tar.xz"
  bundle="$out/bundle"
  loader="$(find "$bundle/root" -name 'ld-linux-x86-64.so.2' -type f | head -1)"
  libs="$bundle/root/usr/lib/x86_64-linux-gnu:$bundle/root/lib/x86_64-linux-gnu"
  libs="$libs:$bundle/root/usr/lib/x86_64-linux-gnu/openblas-pthread"
  export PATCHSEG_MODEL="$bundle/share/patchseg/models/default.psm"
  export PATCHSEG_TEST_DATA="$root/tests/data"
  program() {  # NAME ARGS...
    local name="$1"
    shift
    local file="$bundle/bin/$name"
    [ -x "$file" ] || file="$bundle/root/usr/bin/$name"
    "$loader" --library-path "$libs${driver_dir:+:$driver_dir}" "$file" "$@"
  }
else
  build="$(cd "$build" && pwd)"
  program() {  # NAME ARGS...: the build's program, else the system's (the tuners)
    local name="$1" file
    shift
    for file in tools/$name tests/nn/$name tests/nn/layers/$name tests/nn/models/$name tests/nn/optim/$name \
      tests/host/cl/$name tests/host/raster/$name tests/host/grid_maps/$name benchmarks/nn/$name benchmarks/raster/$name; do
      [ -x "$build/$file" ] && break
    done
    if [ -x "$build/$file" ]; then file="$build/$file"; else file="/usr/bin/$name"; fi
    "$file" "$@"
  }
fi
# Wrappers for tools/tune_clblast.sh, which calls patchseg and, by name on
# PATH, the tuners (the system's when running from a build).
mkdir -p "$out/wrappers"
wrapped=(patchseg)
[ -n "$bundle" ] && wrapped+=($(cd "$bundle/root/usr/bin" && ls clblast_tuner_*))
for name in "${wrapped[@]}"; do
  printf '#!/usr/bin/env bash\nsource "%s/wrappers/program.sh"\nprogram %s "$@"\n' "$out" "$name" > "$out/wrappers/$name"
  chmod +x "$out/wrappers/$name"
done
{
  declare -p bundle build libs loader 2> /dev/null || true
  declare -f program
} > "$out/wrappers/program.sh"

# 1. The driver and the devices.
driver=""
for dir in $(ldconfig -p 2> /dev/null | awk '/libnvidia-opencl\.so\.1/ { print $NF }' | xargs -r -n1 dirname) \
  /usr/lib/x86_64-linux-gnu /usr/lib64 /usr/local/nvidia/lib64 /usr/lib/wsl/lib; do
  if [ -e "$dir/libnvidia-opencl.so.1" ]; then
    driver="$dir/libnvidia-opencl.so.1"
    break
  fi
done
driver_dir=""
gpu_name="$(nvidia-smi --query-gpu=name,driver_version --format=csv,noheader 2> /dev/null | head -1 || true)"
if [ -n "$driver" ]; then
  driver_dir="$(dirname "$driver")"
  [ -n "$bundle" ] && export OCL_ICD_VENDORS="$bundle/icd"
  record driver ok 0 "library=$(json_string "$driver")" "gpu=$(json_string "$gpu_name")" "dry_run=$dry_run"
else
  record driver "no NVIDIA OpenCL driver" 0 "gpu=$(json_string "$gpu_name")" "dry_run=$dry_run" \
    "searched=$(json_string 'ldconfig -p, /usr/lib/x86_64-linux-gnu, /usr/lib64, /usr/local/nvidia/lib64, /usr/lib/wsl/lib')"
fi
declare -p driver_dir >> "$out/wrappers/program.sh"
opencl=1
[ -n "$driver" ] || [ "$dry_run" -eq 1 ] || opencl=0
t0=$SECONDS
if [ "$opencl" -eq 1 ] && program patchseg devices > "$out/logs/devices.log" 2>&1; then
  record devices ok $((SECONDS - t0)) "device=$(json_string "$(grep -m1 'default' "$out/logs/devices.log" | sed 's/^ *//' || true)")" \
    "smoke=$(json_string "$(grep -m1 'smoke kernel' "$out/logs/devices.log" | sed 's/.*: *//' || true)")"
else
  opencl=0
  record devices failed $((SECONDS - t0)) "log=$(json_string "$(tail -5 "$out/logs/devices.log" 2> /dev/null || true)")"
fi
export PATCHSEG_TUNING_DIR="$out/tuning"
export XDG_CACHE_HOME="$out/cache"

# 2. The test programs (whole on the GPU; their first test in a dry run).
tests=(test_host_cl test_host_raster_cl test_host_grid_maps test_nn test_nn_layers test_nn_optim test_nn_models)
for name in "${tests[@]}"; do
  [ "$opencl" -eq 1 ] || break
  filter=()
  if [ "$dry_run" -eq 1 ]; then
    # The first test whose name needs no escaping in a Catch2 test spec.
    first="$(program "$name" --list-test-names-only 2> /dev/null | grep -v '[],[]' | head -1 || true)"
    filter=("$first")
  fi
  t0=$SECONDS
  status=passed
  # Each program at most 90 s, and 150 s kept for the steps after the tests.
  limit=$(left 150)
  [ "$limit" -le 90 ] || limit=90
  [ "$limit" -ge 10 ] || limit=10
  timeout "$limit" bash -c 'source "$1/wrappers/program.sh"; shift; program "$@"' _ \
    "$out" "$name" "${filter[@]}" > "$out/logs/$name.log" 2>&1 || status=failed
  grep -q "^All tests passed" "$out/logs/$name.log" || status=failed
  record "test:$name" "$status" $((SECONDS - t0)) "summary=$(json_string "$(tail -2 "$out/logs/$name.log" | head -1)")"
done

# 3. VGG16 beside PyTorch (the peer runs where python3 imports torch).
widths=(0.25 0.5 1)
bench=(--iterations 3 --rounds 1)
[ "$dry_run" -eq 1 ] && widths=(0.25) && bench=(--iterations 1 --warmup 0 --rounds 1 --batch 8)
peer=()
python3 -c 'import torch' 2> /dev/null && peer=(--peer-python python3 --peer-script "$root/benchmarks/nn/torch_vgg16.py")
if [ "$opencl" -eq 1 ]; then
  t0=$SECONDS
  status=ok
  timeout "$(($(left 100) > 10 ? $(left 100) : 10))" bash -c 'source "$1/wrappers/program.sh"; shift; program "$@"' _ \
    "$out" bench_vgg16 --widths "${widths[@]}" "${bench[@]}" "${peer[@]}" > "$out/logs/bench_vgg16.jsonl" \
    2> "$out/logs/bench_vgg16.log" || status=failed
  record bench_vgg16 "$status" $((SECONDS - t0)) \
    "lines=$(python3 -c 'import json, sys; print(json.dumps([json.loads(l) for l in open(sys.argv[1]) if l.startswith("{")]))' \
      "$out/logs/bench_vgg16.jsonl")"
fi

# 4. segment of a 12k-vertex mesh, preprocess of 40 meshes.
meshes="$out/meshes"
count=40
cell=0.028
train_cell=0.05
[ "$dry_run" -eq 1 ] && count=2 && cell=0.08 && train_cell=0.1
mkdir -p "$meshes/train"
if [ "$opencl" -eq 1 ]; then
  program patchseg mannequin -o "$meshes/body.obj" --cell-size "$cell" > "$out/logs/mannequin.log" 2>&1
  vertices="$(grep -c '^v ' "$meshes/body.obj")"
  # Once with the grid cells on the host (the default), once on the device
  # (--raster device), each with its raster stage's seconds (--timings); the
  # face labels must agree.
  for raster in host device; do
    t0=$SECONDS
    status=ok
    timeout "$(($(left 70) > 10 ? $(left 70) : 10))" bash -c 'source "$1/wrappers/program.sh"; shift; program "$@"' _ \
      "$out" patchseg segment "$meshes/body.obj" -o "$out/segmented/$raster/body.ply" --no-png --raster "$raster" \
      --timings > "$out/logs/segment_$raster.log" 2>&1 || status=failed
    raster_s="$(awk '$1 == "raster" && $3 == "s" { print $2 }' "$out/logs/segment_$raster.log")"
    step=segment
    same=()
    if [ "$raster" = device ]; then
      step=segment_raster_device
      cmp -s "$out/segmented/host/body.face.txt" "$out/segmented/device/body.face.txt" && same=(same_labels=true) ||
        same=(same_labels=false)
    fi
    record "$step" "$status" $((SECONDS - t0)) "vertices=$vertices" "raster=$raster" "raster_s=${raster_s:-null}" \
      "${same[@]}"
  done
  for seed in $(seq 1 "$count"); do
    program patchseg mannequin -o "$meshes/train/pose$seed.obj" --labels "$meshes/train/pose$seed.txt" --seed "$seed" \
      --cell-size "$train_cell" > /dev/null 2>&1
  done
  t0=$SECONDS
  status=ok
  timeout "$(($(left 45) > 10 ? $(left 45) : 10))" bash -c 'source "$1/wrappers/program.sh"; shift; program "$@"' _ \
    "$out" patchseg preprocess --dataset "$meshes" --out "$out/cache_psc" > "$out/logs/preprocess.log" 2>&1 ||
    status=failed
  record preprocess "$status" $((SECONDS - t0)) "meshes=$count" \
    "vertices_each=$(grep -c '^v ' "$meshes/train/pose1.obj")"
fi

# The grid cells on the device beside the host's (bench_raster, mode cells).
if [ "$opencl" -eq 1 ] && [ "$(left 40)" -ge 20 ]; then
  t0=$SECONDS
  status=ok
  timeout "$(left 40)" bash -c 'source "$1/wrappers/program.sh"; shift; program "$@"' _ \
    "$out" bench_raster "$meshes/train/pose1.obj" --reps 3 > "$out/logs/bench_raster.jsonl" \
    2> "$out/logs/bench_raster.log" || status=failed
  record bench_raster "$status" $((SECONDS - t0)) \
    "lines=$(python3 -c 'import json, sys; print(json.dumps([json.loads(l) for l in open(sys.argv[1]) if l.startswith("{")]))' \
      "$out/logs/bench_raster.jsonl")"
fi

# 5. CLBlast tuning for the VGG16 GEMM shapes, the store kept in OUT/tuning.
if [ "$opencl" -eq 1 ]; then
  seconds=$(left 5)
  [ "$dry_run" -eq 1 ] && seconds=16
  t0=$SECONDS
  status=ok
  if [ "$seconds" -ge 16 ]; then
    # Eight tuners: each at least 1/8 of the time left.
    PATH="$out/wrappers:$PATH" timeout "$seconds" "$root/tools/tune_clblast.sh" -b "$(awk -v s="$seconds" 'BEGIN { print (s - 4) / 60 }')" \
      -m $(((seconds - 4) / 8)) -w "$out/tuning_work" -x "$out/wrappers/patchseg" > "$out/logs/tune.log" 2>&1 ||
      status=failed
  else
    status="no time left"
  fi
  record tune "$status" $((SECONDS - t0)) "stores=$(json_string "$(ls "$out/tuning/clblast" 2> /dev/null | paste -sd' ')")" \
    "log=$(json_string "$(tail -1 "$out/logs/tune.log" 2> /dev/null || true)")"
fi
record done ok $((SECONDS - start)) "budget_s=$budget"
echo "gpu_check: $(wc -l < "$jsonl") steps in $((SECONDS - start)) s; $jsonl"
