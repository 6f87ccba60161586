#!/usr/bin/env bash
# gpu_path_test.sh segment|train PATCHSEG WORKDIR [DATA]: the GPU path
# (--device-path gpu: CLBlast GEMMs, Winograd on every layer) beside the
# device's own path, on the same device.
#   segment: the benchmark's test meshes (DATA/test) segmented both ways give
#            the same face labels on at least 99.9% of the faces; skipped
#            (exit 77) only where DATA/test is absent.
#   train:   one training epoch on a small cache (a generated mannequin) ends
#            with a loss within 1e-3 relative of the own path's.
set -euo pipefail
unset PATCHSEG_GEMM PATCHSEG_CONV PATCHSEG_DEVICE_PATH PATCHSEG_MODEL
mode="$1"
patchseg="$2"
work="$3"
rm -rf "$work"
mkdir -p "$work"
fail() { echo "FAIL: $*"; exit 1; }
case "$mode" in
  segment)
    data="$4"
    if [ ! -d "$data/test" ]; then
      echo "skipped: no benchmark test meshes at $data/test"
      exit 77
    fi
    for path in auto gpu; do
      "$patchseg" --device-path "$path" segment "$data/test" --out-dir "$work/$path" --no-png > "$work/$path.log" 2>&1 ||
        { cat "$work/$path.log"; fail "segment on the $path path"; }
    done
    python3 - "$work" <<'PY'
import pathlib, sys
work = pathlib.Path(sys.argv[1])
total = same = 0
for own in sorted((work / "auto").glob("*.face.txt")):
    gpu = work / "gpu" / own.name
    a, b = own.read_text().split(), gpu.read_text().split()
    if len(a) != len(b):
        sys.exit(f"FAIL: {own.name}: {len(a)} face labels on the own path, {len(b)} on the GPU path")
    agree = sum(x == y for x, y in zip(a, b))
    print(f"{own.name[:-len('.face.txt')]}: {agree} of {len(a)} faces agree")
    total += len(a)
    same += agree
meshes = len(list((work / "auto").glob("*.face.txt")))
if meshes == 0:
    sys.exit("FAIL: no face labels written")
share = same / total
print(f"{meshes} meshes: {same} of {total} faces ({100 * share:.3f}%) labelled alike on both paths")
sys.exit(0 if share >= 0.999 else "FAIL: below 99.9%")
PY
    ;;
  train)
    mkdir -p "$work/data/train"
    "$patchseg" mannequin -o "$work/data/train/pose1.obj" --labels "$work/data/train/pose1.txt" --seed 1 \
      --cell-size 0.1 > /dev/null
    "$patchseg" preprocess --dataset "$work/data" --out "$work/cache" --m 50 > /dev/null 2>&1
    for path in auto gpu; do
      "$patchseg" --device-path "$path" train --cache "$work/cache" --out "$work/$path" --width 0.125 --epochs 1 \
        --samples-per-class 16 --schedule constant --lr-start 0.02 --dropout 0 --validation-fraction 0 \
        --progress-every 1000 > "$work/$path.log" 2>&1 || { cat "$work/$path.log"; fail "train on the $path path"; }
    done
    # log.csv: epoch, ..., loss in the fourth column.
    own="$(awk -F, 'NR == 2 { print $4 }' "$work/auto/log.csv")"
    gpu="$(awk -F, 'NR == 2 { print $4 }' "$work/gpu/log.csv")"
    echo "epoch loss: $own on the own path, $gpu on the GPU path"
    python3 -c "import sys; a, b = float('$own'), float('$gpu'); sys.exit(0 if abs(a - b) <= 1e-3 * abs(a) else 1)" ||
      fail "losses differ by more than 1e-3 relative"
    ;;
  *)
    fail "unknown mode $mode (segment or train)"
    ;;
esac
