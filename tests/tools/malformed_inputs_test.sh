#!/usr/bin/env bash
# malformed_inputs_test.sh PATCHSEG WORKDIR: every malformed input through
# every command that reads it. Each must exit 3 with "error:" and the name of
# the file at fault, and leave its output folder as it was (no partial or
# temporary file). Hostile but well-formed meshes (holes, two figures,
# needles, non-manifold fans, quads, isolated vertices) must be segmented
# completely, the problem reported as a warning or repair.
set -uo pipefail
unset PATCHSEG_MODEL
patchseg="$1"
work="$2"
fixtures="$(cd "$(dirname "$0")/../data" && pwd)"
rm -rf "$work"
mkdir -p "$work/in" "$work/out"
cases=0
runs=0
failures=0
fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}

# refuses CODE COMMAND...: COMMAND, run with an empty out/, exits CODE and
# leaves out/ empty; its output is left in $output for the caller's checks.
refuses() {
  local code="$1" status=0
  shift
  runs=$((runs + 1))
  rm -rf "$work/out"
  mkdir "$work/out"
  output="$(timeout 300 "$@" 2>&1)" || status=$?
  [ "$status" -eq "$code" ] || { fail "exit $status, expected $code: $* -> $output"; return 1; }
  [ -z "$(ls -A "$work/out")" ] || { fail "$* left $(ls -A "$work/out")"; return 1; }
}

# rejects NAME ARGS...: `patchseg ARGS` exits 3 with an error that names the
# file NAME ("NAME: problem"), and writes nothing.
rejects() {
  local name="$1"
  shift
  refuses 3 "$patchseg" "$@" || return 0
  { grep -q "error: " <<<"$output" && grep -Fq "$name: " <<<"$output"; } ||
    fail "no error naming '$name: ' from patchseg $*: $output"
}

# A labelled figure, the base of every dataset below.
"$patchseg" mannequin -o "$work/good.obj" --labels "$work/good.txt" --seed 3 --cell-size 0.12 > /dev/null
good_vertices="$(wc -l < "$work/good.txt")"

# dataset_with DIR MESH [LABELS]: a generic dataset holding the good figure in
# train/ and MESH (with LABELS, or one label per line of the good figure) in test/.
dataset_with() {
  local dir="$1" mesh="$2" labels="${3:-$work/good.txt}" name
  name="$(basename "$mesh")"
  mkdir -p "$dir/train" "$dir/test"
  cp "$work/good.obj" "$dir/train/good.obj"
  cp "$work/good.txt" "$dir/train/good.txt"
  cp "$mesh" "$dir/test/$name"
  cp "$labels" "$dir/test/${name%.*}.txt"
}

# --- Meshes: through info, features, geodesic, patch, segment, and inside a
# dataset through dataset, preprocess, subdivide and evaluate.
m="$work/in/mesh"
mkdir -p "$m"
printf '' > "$m/empty.obj"
printf '\n   \n\t\n' > "$m/blank_lines.obj"
printf 'v 0 0 0\n' > "$m/one_vertex.obj"
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n' > "$m/two_corner_face.obj"
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n' > "$m/zero_index.obj"
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -9\n' > "$m/negative_index.obj"
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 2147483647\n' > "$m/huge_index.obj"
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999999999999\n' > "$m/overflowing_index.obj"
printf 'v 1 abc 2\nv 0 0 0\nv 1 1 1\nf 1 2 3\n' > "$m/letters_as_coordinate.obj"
printf 'v 1 2\nv 0 0 0\nv 1 1 1\nf 1 2 3\n' > "$m/two_coordinates.obj"
printf 'v 0 0 0\nv 1 0 nan\nv 0 1 0\nf 1 2 3\n' > "$m/nan_coordinate.obj"
printf 'v 0 0 0\nv 1e999 0 0\nv 0 1 0\nf 1 2 3\n' > "$m/overflowing_coordinate.obj"
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 x 3\n' > "$m/letters_as_index.obj"
head -c 3000 /dev/zero | tr '\0' '\377' > "$m/binary_garbage.obj"
printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 inf\n' > "$m/inf_in_face.off"
printf 'OFF\n3 1 0\n0 0 0\ninf 0 0\n0 1 0\n3 0 1 2\n' > "$m/inf_coordinate.off"
printf 'OFF\n1000000000000 1 0\n0 0 0\n' > "$m/huge_counts.off"
printf 'OFF\n-3 1 0\n' > "$m/negative_counts.off"
printf 'OFF\n4 4 0\n0 0 0\n1 0 0\n' > "$m/truncated_vertices.off"
printf 'OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n' > "$m/truncated_faces.off"
printf 'OF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n' > "$m/bad_magic.off"
printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n5 0 1 2\n' > "$m/short_face_record.off"
printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n' > "$m/index_out_of_range.off"
printf 'ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nend_heder\n' > "$m/broken_header.ply"
printf 'ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n\001\002' > "$m/huge_count.ply"
printf 'ply\nformat binary_little_endian 1.0\nelement vertex 100\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n\001\002\003\004' > "$m/truncated_binary.ply"
printf 'ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 -5\n' > "$m/negative_index.ply"
printf 'ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n' > "$m/truncated_ascii.ply"
{ head -c 80 /dev/zero; printf '\350\003\000\000'; head -c 50 /dev/zero; } > "$m/truncated_binary.stl"
printf 'solid x\n facet normal garbage\n' > "$m/garbage_ascii.stl"
printf '' > "$m/empty.stl"
printf '0 0 0\n1 0 0\n' > "$m/unknown_format.xyz"
mkdir -p "$m/folder.obj"
cp "$fixtures/mesh/coincident_points.obj" "$fixtures/mesh/collinear_points.obj" "$m/"
for mesh in "$m"/*; do
  name="$(basename "$mesh")"
  cases=$((cases + 1))
  rejects "$name" info "$mesh"
  rejects "$name" features "$mesh" --out "$work/out/f.npy"
  rejects "$name" geodesic "$mesh" --source 0 --out "$work/out/g.txt"
  rejects "$name" patch "$mesh" --vertex 0 --out "$work/out/p.png"
  rejects "$name" segment "$mesh" -o "$work/out/s.ply"
  # Datasets take the files that have a mesh extension.
  case "$name" in folder.obj | *.xyz) continue ;; esac
  d="$work/in/dataset_${name//./_}"
  dataset_with "$d" "$mesh"
  rejects "$name" dataset "$d"
  rejects "$name" preprocess --dataset "$d" --out "$work/out/cache"
  rejects "$name" subdivide --dataset "$d" --out "$work/out/sub"
  rejects "$name" evaluate --dataset "$d" --model "$fixtures/../../models/default.psm"
done

# --- Label files (generic layout): through dataset, preprocess, subdivide,
# evaluate --model, and as predictions through evaluate --pred.
l="$work/in/labels"
mkdir -p "$l"
head -n $((good_vertices - 1)) "$work/good.txt" > "$l/one_line_short.txt"
{ cat "$work/good.txt"; echo 1; } > "$l/one_line_long.txt"
sed '5s/.*/9/' "$work/good.txt" > "$l/label_nine.txt"
sed '5s/.*/0/' "$work/good.txt" > "$l/label_zero.txt"
sed '5s/.*/-1/' "$work/good.txt" > "$l/label_negative.txt"
sed '5s/.*/2.5/' "$work/good.txt" > "$l/label_fraction.txt"
sed '5s/.*/head/' "$work/good.txt" > "$l/label_word.txt"
sed '5s/.*/99999999999999999999/' "$work/good.txt" > "$l/label_overflow.txt"
printf '' > "$l/empty_labels.txt"
for labels in "$l"/*; do
  name="$(basename "$labels" .txt)"
  cases=$((cases + 1))
  d="$work/in/dataset_$name"
  mkdir -p "$d/test"
  cp "$work/good.obj" "$d/test/$name.obj"
  cp "$labels" "$d/test/$name.txt"
  rejects "$name.txt" dataset "$d"
  rejects "$name.txt" preprocess --dataset "$d" --out "$work/out/cache"
  rejects "$name.txt" subdivide --dataset "$d" --out "$work/out/sub"
  rejects "$name.txt" evaluate --dataset "$d" --model "$fixtures/../../models/default.psm"
  # The same file as a prediction for a correct dataset.
  p="$work/in/pred_$name"
  mkdir -p "$p/data/test"
  cp "$work/good.obj" "$p/data/test/$name.obj"
  cp "$work/good.txt" "$p/data/test/$name.txt"
  cp "$labels" "$p/$name.vertex.txt"
  rejects "$name.vertex.txt" evaluate --dataset "$p/data" --pred "$p"
done
# MeshCNN layout: edge labels of the wrong count, soft labels that are not numbers.
for problem in eseg_count seseg_nan; do
  cases=$((cases + 1))
  d="$work/in/meshcnn_$problem"
  cp -r "$fixtures/datasets/meshcnn" "$d"
  eseg="$(ls "$d"/seg/*.eseg | head -n 1)"
  seseg="$(ls "$d"/sseg/*.seseg | head -n 1)"
  case "$problem" in
    eseg_count) sed -i '$d' "$eseg"; bad="$(basename "$eseg")" ;;
    seseg_nan) sed -i '1s/^[^ ]*/nan/' "$seseg"; bad="$(basename "$seseg")" ;;
  esac
  rejects "$bad" dataset "$d"
  rejects "$bad" preprocess --dataset "$d" --out "$work/out/cache" --m 4 --resolution 8
  rejects "$bad" subdivide --dataset "$d" --split all --out "$work/out/sub"
done
# A prediction folder whose confidences do not match the mesh.
cases=$((cases + 1))
p="$work/in/pred_confidence"
mkdir -p "$p/data/test"
cp "$work/good.obj" "$p/data/test/fig.obj"
cp "$work/good.txt" "$p/data/test/fig.txt"
cp "$work/good.txt" "$p/fig.vertex.txt"
printf '0.5\n0.25\n' > "$p/fig.confidence.txt"
rejects "fig.confidence.txt" evaluate --dataset "$p/data" --pred "$p" --tie-break confident

# --- A small cache and a tiny trained run, then damaged copies of them.
base="$work/base"
mkdir -p "$base/data/train" "$base/data/test"
cp "$work/good.obj" "$base/data/train/fig.obj"
cp "$work/good.txt" "$base/data/train/fig.txt"
"$patchseg" mannequin -o "$base/data/train/fig2.obj" --labels "$base/data/train/fig2.txt" --seed 5 \
  --cell-size 0.12 > /dev/null
"$patchseg" preprocess --dataset "$base/data" --out "$base/cache" --m 50 > /dev/null 2>&1 || fail "base preprocess"
common=(--samples-per-class 8 --validation-fraction 0 --progress-every 1000)
"$patchseg" train "${common[@]}" --width 0.0625 --epochs 1 --cache "$base/cache" --out "$base/run" > /dev/null 2>&1 ||
  fail "base training"
model="$base/run/model.psm"
entry="$(ls "$base"/cache/train/*.psc | head -n 1)"
size() { stat -c %s "$1"; }

# Models: through segment --model and evaluate --model.
k="$work/in/model"
mkdir -p "$k"
printf '' > "$k/empty.psm"
head -c 7 "$model" > "$k/truncated_in_magic.psm"
head -c 100 "$model" > "$k/truncated_in_header.psm"
head -c $(($(size "$model") / 2)) "$model" > "$k/truncated_in_tensors.psm"
cp "$model" "$k/flipped_byte.psm"
printf '\377' | dd of="$k/flipped_byte.psm" bs=1 seek=$(($(size "$model") - 100)) conv=notrunc 2> /dev/null
cp "$model" "$k/other_version.psm"
printf '\143\000\000\000' | dd of="$k/other_version.psm" bs=1 seek=8 conv=notrunc 2> /dev/null
cp "$entry" "$k/cache_entry_as_model.psm"
printf 'not a model at all, but text long enough to hold a checkpoint preamble\n' > "$k/text.psm"
for bad in "$k"/*; do
  name="$(basename "$bad")"
  cases=$((cases + 1))
  rejects "$name" segment "$base/data/train/fig.obj" --model "$bad" -o "$work/out/s.ply"
  rejects "$name" evaluate --dataset "$base/data" --split train --model "$bad"
done

# Checkpoints: train --resume on a damaged run leaves the run as it was.
for damage in truncated other_architecture malformed_best; do
  cases=$((cases + 1))
  r="$work/in/run_$damage"
  cp -r "$base/run" "$r"
  width=0.0625
  case "$damage" in
    truncated) head -c 5000 "$base/run/checkpoint.psm" > "$r/checkpoint.psm"; name=checkpoint.psm ;;
    other_architecture) width=0.125; name=checkpoint.psm ;;
    malformed_best) printf '{"epoch": ' > "$r/best.json"; name=best.json ;;
  esac
  args=(train "${common[@]}" --width "$width" --cache "$base/cache" --out "$r" --epochs 2 --resume)
  before="$(cd "$r" && sha256sum ./* | sha256sum)"
  rejects "$name" "${args[@]}"
  [ "$(cd "$r" && sha256sum ./* | sha256sum)" = "$before" ] || fail "a refused resume ($damage) changed the run"
done

# Caches: through train, which must not make its run folder.
for damage in truncated flipped_byte other_version not_an_entry empty_split mixed_options; do
  cases=$((cases + 1))
  c="$work/in/cache_$damage"
  cp -r "$base/cache" "$c"
  e="$c/train/$(basename "$entry")"
  name="$(basename "$entry")"
  case "$damage" in
    truncated) head -c $(($(size "$entry") - 10)) "$entry" > "$e" ;;
    flipped_byte) printf '\377' | dd of="$e" bs=1 seek=$(($(size "$entry") - 20)) conv=notrunc 2> /dev/null ;;
    other_version) printf '\143\000\000\000' | dd of="$e" bs=1 seek=8 conv=notrunc 2> /dev/null ;;
    not_an_entry) printf 'a text file where a cache entry should be, long enough for a preamble\n' > "$e" ;;
    empty_split) rm "$c"/train/*.psc; name=train ;;
    mixed_options)
      "$patchseg" preprocess --dataset "$base/data" --out "$c.m40" --m 40 > /dev/null 2>&1
      cp "$c.m40/train/$(basename "$entry")" "$e"
      name="$(ls "$c"/train/*.psc | sed -n 2p | xargs basename)" ;;  # the one unlike the first
  esac
  rejects "$name" train "${common[@]}" --width 0.0625 --epochs 1 --cache "$c" --out "$work/out/run"
done

# --- OpenCL faults: exit 4 with a message naming the device (or where the
# drivers were searched) and the limit; nothing written.
# device_fault PATTERN COMMAND...: exit 4 with a message matching PATTERN, nothing written.
device_fault() {
  local pattern="$1"
  shift
  refuses 4 "$@" || return 0
  grep -Eq -- "$pattern" <<<"$output" || fail "no /$pattern/ from $*: $output"
}
mkdir -p "$work/no_vendors"
no_driver=(env OCL_ICD_VENDORS="$work/no_vendors" PATCHSEG_DEVICE= "$patchseg")
searched="no OpenCL platform found.*OCL_ICD_VENDORS=$work/no_vendors"
device_fault "$searched" "${no_driver[@]}" devices
device_fault "$searched" "${no_driver[@]}" segment "$base/data/train/fig.obj" --model "$model" -o "$work/out/s.ply"
device_fault "$searched" "${no_driver[@]}" evaluate --dataset "$base/data" --split train --model "$model"
device_fault "$searched" "${no_driver[@]}" train "${common[@]}" --width 0.0625 --epochs 1 --cache "$base/cache" \
  --out "$work/out/run"
device_fault 'no OpenCL device matches "no such device"' "$patchseg" segment "$base/data/train/fig.obj" \
  --model "$model" -o "$work/out/s.ply" --device "no such device"
# A device of 1 GiB (PoCL's limit): a batch whose buffers exceed its largest allocation.
device_fault 'buffer of [0-9]+ bytes exceeds CL_DEVICE_MAX_MEM_ALLOC_SIZE \(268435456 bytes\) of device ".+"' \
  env POCL_MEMORY_LIMIT=1 "$patchseg" train --cache "$base/cache" --out "$work/out/run" --width 1 --batch 512 \
  --epochs 1 --samples-per-class 100 --validation-fraction 0

echo "malformed inputs: $cases inputs, $runs runs, $failures failures"
[ "$cases" -ge 40 ] || fail "only $cases malformed inputs"

# --- Hostile but well-formed meshes: segmented completely, problem reported.
# accepts MESH PATTERN: segment exits 0, reports PATTERN, writes every output.
accepts() {
  local mesh="$1" pattern="$2" status=0 output
  rm -rf "$work/out"
  mkdir "$work/out"
  output="$(timeout 300 "$patchseg" segment "$mesh" -o "$work/out/s.ply" 2>&1)" || status=$?
  [ "$status" -eq 0 ] || { fail "segment $(basename "$mesh") exited $status: $output"; return; }
  grep -Eq -- "$pattern" <<<"$output" || fail "segment $(basename "$mesh") does not report /$pattern/: $output"
  for f in s.ply s.png s.vertex.txt s.face.txt s.confidence.txt; do
    [ -s "$work/out/$f" ] || fail "segment $(basename "$mesh") wrote no $f"
  done
}
h="$work/in/hostile"
mkdir -p "$h"
# Two figures side by side in one file.
"$patchseg" mannequin -o "$h/second.obj" --seed 8 --cell-size 0.12 > /dev/null
vertices="$(grep -c '^v ' "$work/good.obj")"
{ grep '^v ' "$work/good.obj"; grep '^v ' "$h/second.obj" | awk '{ printf "v %s %s %s\n", $2 + 2, $3, $4 }'
  grep '^f ' "$work/good.obj"; grep '^f ' "$h/second.obj" | awk -v n="$vertices" '{ printf "f %d %d %d\n", $2 + n, $3 + n, $4 + n }'
} > "$h/two_figures.obj"
# Holes: every tenth face removed.
awk '/^f / { if (++f % 10 == 0) next } { print }' "$work/good.obj" > "$h/holes.obj"
# A needle: one vertex pulled far out of its surface.
awk '/^v / && ++v == 10 { printf "v %s %s %s\n", $2 * 30, $3, $4; next } { print }' "$work/good.obj" > "$h/needle.obj"
accepts "$h/two_figures.obj" "the body is [0-9]+ components"
accepts "$h/holes.obj" "open boundary"
accepts "$h/needle.obj" "segmented"
for fixture in non_manifold_vertex.obj non_manifold_edge.obj zero_area_face.obj cube_quads.obj \
               isolated_vertex.obj open_boundary.obj duplicate_face.obj; do
  accepts "$fixtures/mesh/$fixture" "warning|repaired"
done

[ "$failures" -eq 0 ] || { echo "$failures failures"; exit 1; }
echo "malformed and hostile inputs: pass"
