#!/usr/bin/env bash
# error_messages_test.sh PATCHSEG WORKDIR: broken, hostile and odd inputs and
# option values, each with its exit code (2 usage, 3 input, 4 device, never 1)
# and its message: it names the file (or the option) at fault, in plain words.
# No output of any case may hold a library's own message (a C++ type, an
# Eigen, Spectra, OpenMesh, OpenCL or CLBlast name, a function name as a
# prefix) or a byte that is not printable. Well-formed but odd meshes (faces
# reversed, duplicated, of zero area, two equal figures) must be segmented.
set -uo pipefail
unset PATCHSEG_MODEL PATCHSEG_GEMM PATCHSEG_CONV
patchseg="$1"
work="$2"
rm -rf "$work"
mkdir -p "$work/in" "$work/out"
cases=0
failures=0
log="$work/outputs.txt"  # every case's output, for the checks at the end
: > "$log"
fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}

# expect CODE NAME PATTERN ARGS...: `patchseg ARGS` exits CODE with a message
# naming NAME ("NAME: " for a file, the option itself for a usage error) and
# matching the extended regex PATTERN; for exit 0, PATTERN alone.
expect() {
  local code="$1" name="$2" pattern="$3" status=0 output
  shift 3
  cases=$((cases + 1))
  output="$(timeout 300 "$patchseg" "$@" 2>&1)" || status=$?
  printf '%s\n' "$output" >> "$log"
  [ "$status" -eq "$code" ] || { fail "exit $status, expected $code: patchseg $* -> $output"; return; }
  if [ "$code" -eq 3 ]; then
    grep -q "error: " <<<"$output" && grep -Fq -- "$name: " <<<"$output" ||
      fail "no error naming '$name: ' from patchseg $*: $output"
  elif [ "$code" -ne 0 ]; then
    grep -Fq -- "$name" <<<"$output" || fail "no mention of '$name' from patchseg $*: $output"
  fi
  grep -Eq -- "$pattern" <<<"$output" || fail "no /$pattern/ from patchseg $*: $output"
}

"$patchseg" mannequin -o "$work/good.obj" --labels "$work/good.txt" --seed 3 --cell-size 0.12 > /dev/null
vertices="$(grep -c '^v ' "$work/good.obj")"
m="$work/in"

# --- Truncated and garbled files of every format, through info.
{ head -n 40 "$work/good.obj"; printf 'v 0.5 0.25'; } > "$m/cut_in_vertex.obj"
{ grep '^v ' "$work/good.obj"; printf 'f 1 2 3\nf 4 5 '; head -c 16 /dev/urandom; printf '\n'; } > "$m/garbled_face.obj"
{ grep '^v ' "$work/good.obj"; printf 'f 1 2 %d\n' $((vertices + 1)); } > "$m/index_past_end.obj"
{ grep '^v ' "$work/good.obj"; printf 'f 1 2 -%d\n' $((vertices + 5)); } > "$m/index_before_start.obj"
printf 'v 0 0 0\nv 1 0 0\nv 0 -nan 0\nf 1 2 3\n' > "$m/minus_nan.obj"
printf 'v 0 0 0\nv infinity 0 0\nv 0 1 0\nf 1 2 3\n' > "$m/infinity.obj"
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 \033[2J\007\n' > "$m/escape_sequence.obj"
printf 'OFF\n3' > "$m/cut_in_header.off"
printf 'OFF\n3 1 0\n0 0 0\n1 0 zero\n0 1 0\n3 0 1 2\n' > "$m/word_coordinate.off"
printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n' > "$m/index_past_end.off"
printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n0 nan 0\n3 0 1 2\n' > "$m/nan.off"
printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 \377\376\n' > "$m/binary_index.off"
ply_head() {  # ply_head FORMAT VERTICES FACES
  printf 'ply\nformat %s 1.0\nelement vertex %d\nproperty float x\nproperty float y\nproperty float z\n' "$1" "$2"
  printf 'element face %d\nproperty list uchar int vertex_indices\nend_header\n' "$3"
}
{ ply_head ascii 3 2; printf '0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0'; } > "$m/cut_in_face.ply"
{ ply_head ascii 3 1; printf '0 0 0\n1 0 0\n0 1 #\n3 0 1 2\n'; } > "$m/garbled_value.ply"
{ ply_head ascii 3 1; printf '0 0 0\n1 0 0\nnan 1 0\n3 0 1 2\n'; } > "$m/nan_ascii.ply"
{ printf 'ply\nformat ascii 1.0\n'; head -c 200 /dev/urandom | tr -d '\n'; printf '\nend_header\n'; } > "$m/random_header.ply"
{ ply_head binary_little_endian 3 1; head -c 30 /dev/zero; } > "$m/cut_little_endian.ply"
{ ply_head binary_big_endian 3 1; head -c 37 /dev/zero; } > "$m/cut_big_endian.ply"
{ ply_head binary_little_endian 3 1; head -c 36 /dev/zero; printf '\003\000\000\000\000\001\000\000\000\377\000\000\000'; } \
  > "$m/index_past_end_binary.ply"
{ printf 'ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n'
  printf 'element face 1\nproperty list uchar float vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n'; } \
  > "$m/float_indices.ply"
{ head -c 80 /dev/zero; printf '\002\000\000\000'; head -c 60 /dev/zero; } > "$m/cut_binary.stl"
printf 'solid s\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 zero\n' > "$m/garbled_ascii.stl"
{ head -c 80 /dev/zero; printf '\377\377\377\377'; head -c 50 /dev/zero; } > "$m/huge_count.stl"
for ext in obj off ply stl; do printf '' > "$m/empty.$ext"; done
mkdir -p "$m/folder.ply"
for mesh in "$m"/*.obj "$m"/*.off "$m"/*.ply "$m"/*.stl; do
  expect 3 "$(basename "$mesh")" "[a-z]" info "$mesh"
done
# The random header's bytes are quoted escaped.
expect 3 random_header.ply 'PLY header line 3: unknown keyword' info "$m/random_header.ply"
expect 3 escape_sequence.obj "'\\\\x1B\[2J\\\\x07' is not a vertex index" info "$m/escape_sequence.obj"
expect 3 missing.off "no such file" info "$m/missing.off"
{ printf 'ply\nformat ascii 1.0\nelement vertex 3\nproperty fl\001oat\344t x\n'; } > "$m/control_in_type.ply"
expect 3 control_in_type.ply "'fl\\\\x01oat\\\\xE4t' is not a PLY type" info "$m/control_in_type.ply"

# --- A valid mesh that defeats a computation: exit 3 naming the file.
printf 'v 0 0 0\nv 1 0 0\nv 0.5 0.8660254037844386 0\nf 1 2 3\n' > "$m/equilateral.obj"
expect 3 equilateral.obj "nonzero eigenvalues .* are equal" features "$m/equilateral.obj" --out "$work/out/f.npy"

# --- Not enough memory: a large figure read under a limit on the address
# space just above what patchseg needs for a tiny mesh (one thread, so that
# the thread pools' stacks do not count).
# AddressSanitizer reserves terabytes of address space at start, so an
# instrumented build cannot run under such a limit: the case is left out there.
"$patchseg" mannequin -o "$m/large.obj" --cell-size 0.012 > /dev/null
tiny="$(dirname "$0")/../data/mesh/tetrahedron.obj"
if ldd "$patchseg" | grep -q libasan; then
  echo "error messages: an instrumented build, the memory-limit case left out"
else
  limit=""
  for kib in 60000 80000 100000 120000 160000 200000; do
    if (ulimit -v "$kib" && OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 "$patchseg" info "$tiny" > /dev/null 2>&1); then
      limit=$((kib + 30000))
      break
    fi
  done
  if [ -z "$limit" ]; then
    fail "patchseg info of a tetrahedron needs more than 200 MB of address space"
  else
    printf '#!/usr/bin/env bash\nulimit -v %d && OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1 exec %q "$@"\n' \
      "$limit" "$patchseg" > "$work/limited.sh"
    chmod +x "$work/limited.sh"
    patchseg_unlimited="$patchseg"
    patchseg="$work/limited.sh"
    expect 3 large.obj "not enough memory to (read|validate) .*(MiB|GiB)" info "$m/large.obj"
    patchseg="$patchseg_unlimited"
  fi
fi

# --- Outputs that cannot be written: exit 3 naming the output.
# A missing output folder is made; a file where it must go is refused.
expect 0 "" "" geodesic "$work/good.obj" --source 0 --out "$work/new_folder/g.txt"
[ -s "$work/new_folder/g.txt" ] || fail "geodesic --out did not make its folder"
: > "$work/a_file"
expect 3 "$work/a_file/g.txt" "cannot make the folder" geodesic "$work/good.obj" --source 0 --out "$work/a_file/g.txt"
expect 3 "/proc/f.npy" "cannot create" features "$work/good.obj" --set C --out /proc/f.npy
expect 3 "$work/a_file/s.ply" "cannot make the folder .*a_file is a file" segment "$work/good.obj" -o "$work/a_file/s.ply"
expect 3 "$work/a_file/p.png" "cannot make the folder" patch "$work/good.obj" --vertex 0 --out "$work/a_file/p.png"

# --- Label and prediction files holding unprintable bytes, and wrong counts.
d="$work/in/dataset"
mkdir -p "$d/test"
cp "$work/good.obj" "$d/test/fig.obj"
sed '3s/.*/\x1b[31mred/' "$work/good.txt" > "$d/test/fig.txt"
expect 3 fig.txt "line 3: '\\\\x1B\[31mred' is not an integer label" dataset "$d"
head -n 7 "$work/good.txt" > "$d/test/fig.txt"
expect 3 fig.txt "7 labels, but .* has $vertices vertices" dataset "$d"
cp "$work/good.txt" "$d/test/fig.txt"
p="$work/in/pred"
mkdir -p "$p"
sed '2s/.*/\xff\xfe/' "$work/good.txt" > "$p/fig.vertex.txt"
expect 3 fig.vertex.txt "'\\\\xFF\\\\xFE' is not an integer label" evaluate --dataset "$d" --pred "$p"
{ cat "$work/good.txt"; cat "$work/good.txt"; } > "$p/fig.vertex.txt"
expect 3 fig.vertex.txt "$((2 * vertices)) predicted labels|labels .*, but" evaluate --dataset "$d" --pred "$p"

# --- Models, caches and runs: random bytes, a folder, cut short.
head -c 4096 /dev/urandom > "$m/random.psm"
mkdir -p "$m/folder.psm"
expect 3 random.psm "not a PatchSeg" segment "$work/good.obj" --model "$m/random.psm" -o "$work/out/s.ply"
expect 3 folder.psm "cannot open|folder" segment "$work/good.obj" --model "$m/folder.psm" -o "$work/out/s.ply"
expect 3 missing.psm "no such model" segment "$work/good.obj" --model "$m/missing.psm" -o "$work/out/s.ply"
cache="$work/cache"
"$patchseg" preprocess --dataset "$(dirname "$0")/../data/datasets/meshcnn" --out "$cache" --m 4 --resolution 8 \
  > /dev/null 2>&1 || fail "preprocess of the fixture dataset"
entry="$(ls "$cache"/train/*.psc | head -n 1)"
head -c 200 "$entry" > "$work/cut.psc"
cp "$work/cut.psc" "$entry"
expect 3 "$(basename "$entry")" "truncated" train --cache "$cache" --out "$work/out/run" --epochs 1
head -c 2000 /dev/urandom > "$entry"
expect 3 "$(basename "$entry")" "not a PatchSeg" train --cache "$cache" --out "$work/out/run" --epochs 1
expect 3 checkpoint.psm "nothing to resume" train --out "$work/out/never_trained" --resume

# --- Option values a command cannot use: exit 2 naming the option.
expect 2 --source "not a vertex of" geodesic "$work/good.obj" --source "$vertices" --out "$work/out/g.txt"
expect 2 --source "not a vertex of" geodesic "$work/good.obj" --source -1 --out "$work/out/g.txt"
expect 2 --set "unknown letter 'Q'" features "$work/good.obj" --set WQ --out "$work/out/f.npy"
expect 2 --set "repeated" features "$work/good.obj" --set WW --out "$work/out/f.npy"
expect 2 --set "empty" features "$work/good.obj" --set "" --out "$work/out/f.npy"
expect 2 --features "unknown letter 'Z'" preprocess --dataset "$d" --out "$work/out/cache" --features Z
expect 2 --eigenpairs "" features "$work/good.obj" --eigenpairs -3 --out "$work/out/f.npy"
expect 2 --agd-sources "" features "$work/good.obj" --agd-sources -1 --out "$work/out/f.npy"
expect 2 --channel "no such channel" features "$work/good.obj" --png "$work/out/f.png" --channel nosuch
expect 2 --out "--png FILE or both" features "$work/good.obj"
expect 2 --vertex "not a vertex of" patch "$work/good.obj" --vertex 999999 --out "$work/out/p.png"
expect 2 --m "" patch "$work/good.obj" --vertex 0 --m -1 --out "$work/out/p.png"
expect 2 --epochs "" train --cache "$cache" --out "$work/out/run" --epochs -2
expect 2 --validation-fraction "\[0, 1\)" train --cache "$cache" --out "$work/out/run" --validation-fraction 1
expect 2 --dropout "\[0, 1\)" train --cache "$cache" --out "$work/out/run" --dropout 2
expect 2 --width "" train --cache "$cache" --out "$work/out/run" --width -1
expect 2 --levels "unchanged" subdivide --dataset "$d" --out "$work/out/sub" --levels 0
expect 2 --smoothing "" segment "$work/good.obj" -o "$work/out/s.ply" --smoothing -1
expect 2 --cell-size "must lie in \\(0.005, 0.2\\)" mannequin -o "$work/out/m.obj" --cell-size 0.5
PATCHSEG_CONV=fast expect 2 PATCHSEG_CONV "unknown convolution algorithm 'fast'" info "$work/good.obj"

# --- Well-formed but odd meshes: segmented, the oddity reported.
h="$work/in/odd"
mkdir -p "$h"
awk '/^f / { print "f " $2 " " $4 " " $3; next } { print }' "$work/good.obj" > "$h/inside_out.obj"
awk '{ print } /^f / { print }' "$work/good.obj" > "$h/every_face_twice.obj"
{ cat "$work/good.obj"; printf 'v 0 0 0\nv 0 0 0\nv 0 0 0\nf %d %d %d\nf 1 1 2\n' \
    $((vertices + 1)) $((vertices + 2)) $((vertices + 3)); } > "$h/zero_area.obj"
{ grep '^v ' "$work/good.obj"; grep '^v ' "$work/good.obj" | awk '{ printf "v %s %s %s\n", $2 + 3, $3, $4 }'
  grep '^f ' "$work/good.obj"
  grep '^f ' "$work/good.obj" | awk -v n="$vertices" '{ printf "f %d %d %d\n", $2 + n, $3 + n, $4 + n }'
} > "$h/twins.obj"
segments() {  # segments MESH PATTERN: exit 0, PATTERN reported, every output written
  rm -rf "$work/out" && mkdir "$work/out"
  expect 0 "" "$2" segment "$1" -o "$work/out/s.ply"
  for f in s.ply s.png s.vertex.txt s.face.txt s.confidence.txt; do
    [ -s "$work/out/$f" ] || fail "segment $(basename "$1") wrote no $f"
  done
}
components="$("$patchseg" info "$work/good.obj" | awk '$1 == "components" { print $2 }')"
segments "$h/inside_out.obj" "repaired: inverted orientation: $components components? "
segments "$h/every_face_twice.obj" "duplicate faces: [0-9]+ faces"
segments "$h/zero_area.obj" "zero-area faces: 1 face \\($(grep -c "^f " "$work/good.obj")\\)"
# Two equal figures side by side: each gets the labels the other gets.
segments "$h/twins.obj" "segmented .*twins.obj: $((2 * vertices)) vertices"
cmp -s <(head -n "$vertices" "$work/out/s.vertex.txt") <(tail -n +$((vertices + 1)) "$work/out/s.vertex.txt") ||
  fail "the two equal figures of twins.obj were labelled differently"

# Debris, stray vertices and extreme coordinates: tests/tools/scan_repair_test.sh.

# --- Checks over every output.
if grep -Eq 'std::|bad_alloc|basic_string|Eigen|Spectra|OpenMesh|CL_|clblast|CLBlast|terminate called|what\(\)' "$log"; then
  fail "a library's own message reached the user: $(grep -E 'std::|bad_alloc|basic_string|Eigen|Spectra|OpenMesh|CL_|clblast|CLBlast|terminate called|what\(\)' "$log" | head -n 3)"
fi
# A function name as a prefix ("wave_kernel_signature: "), once the paths are taken out.
if sed "s|$work[^ :']*||g" "$log" | grep -Eq '(^|[ (])[a-z0-9]+_[a-z0-9_]+: '; then
  fail "an identifier as a message prefix: $(sed "s|$work[^ :']*||g" "$log" | grep -E '(^|[ (])[a-z0-9]+_[a-z0-9_]+: ' | head -n 3)"
fi
# Only printable ASCII (and line ends) reaches the terminal.
LC_ALL=C grep -nq '[^[:print:][:space:]]' "$log" && fail "unprintable bytes in an output: $(LC_ALL=C grep -n '[^[:print:][:space:]]' "$log" | head -n 2 | cat -v)"
grep -q "internal error" "$log" && fail "a case ended as an internal error (exit 1)"

echo "error messages: $cases cases, $failures failures"
[ "$cases" -ge 50 ] || fail "only $cases cases"
[ "$failures" -eq 0 ] || exit 1
echo "error messages: pass"
