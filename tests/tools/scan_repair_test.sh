#!/usr/bin/env bash
# scan_repair_test.sh PATCHSEG WORKDIR SIZES: raw-scan versions of a figure
# (tests/tools/make_scan_cases.py: debris from 2 to 10,000 components, 1 to
# 10^6 vertices in no face, zero-area and duplicated debris, units of length
# from 1e-6 to 1e308) are segmented with one warning, their body's faces
# labelled as the clean figure's (at least 99%), in memory linear in the
# input; meshes without a body fail with exit 3 and a message naming the
# file. SIZES `all` runs every case, `small` (sanitized builds) a few.
set -uo pipefail
unset PATCHSEG_MODEL
patchseg="$1"
work="$2"
sizes="$3"
here="$(cd "$(dirname "$0")" && pwd)"
rm -rf "$work"
mkdir -p "$work/cases" "$work/out"
failures=0
fail() {
  echo "FAIL: $*"
  failures=$((failures + 1))
}

# run_segment NAME ARGS...: patchseg segment NAME.obj into out/NAME.ply; sets
# $status, $output and $peak_kb (the largest resident set, from the kernel).
run_segment() {
  local name="$1"
  shift
  rm -f "$work/out/$name".*
  status=0
  output="$(python3 - "$patchseg" segment "$work/cases/$name.obj" -o "$work/out/$name.ply" --no-png "$@" \
    3>"$work/out/peak" <<'PY' 2>&1
import os, resource, subprocess, sys
status = subprocess.call(sys.argv[1:])
os.write(3, b"%d" % resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)
sys.exit(status)
PY
)" || status=$?
  peak_kb="$(cat "$work/out/peak")"
  if grep -Eq "std::|bad_alloc|basic_string|terminate called|Eigen|Spectra|OpenMesh" <<<"$output"; then
    fail "$name: a raw library message: $output"
  fi
}

# Share of the first N lines of FILE equal to the clean figure's face labels.
agreement() {
  python3 - "$work/clean.face.txt" "$1" <<'PY'
import sys
clean = open(sys.argv[1]).read().split()
got = open(sys.argv[2]).read().split()[:len(clean)]
print("%.4f" % (sum(a == b for a, b in zip(clean, got)) / len(clean)))
PY
}

# segments NAME PATTERN MIN_AGREEMENT [ARGS...]: exit 0, PATTERN in the
# output, and at least MIN_AGREEMENT of the figure's faces labelled as clean
# (0: NAME is no copy of the figure).
segments() {
  local name="$1" pattern="$2" least="$3"
  shift 3
  run_segment "$name" "$@"
  [ "$status" -eq 0 ] || { fail "$name: exit $status: $output"; return; }
  grep -Eq -- "$pattern" <<<"$output" || fail "$name: no /$pattern/ in: $output"
  [ "$(grep -c "took the labels of the nearest point\|left unlabelled" <<<"$output")" -le 1 ] ||
    fail "$name: more than one warning about what the body left out: $output"
  [ "$least" = 0 ] && return  # not the figure
  local share
  share="$(agreement "$work/out/$name.face.txt")"
  python3 -c "import sys; sys.exit(0 if $share >= $least else 1)" ||
    fail "$name: $share of the figure's faces labelled as the clean figure's, below $least"
  echo "$name: agreement $share, peak ${peak_kb} KiB"
}

# refuses NAME PATTERN: exit 3, an error naming the file and matching PATTERN, no output written.
refuses() {
  local name="$1" pattern="$2"
  run_segment "$name"
  [ "$status" -eq 3 ] || fail "$name: exit $status, expected 3: $output"
  grep -Eq -- "error: .*$name.obj: .*$pattern" <<<"$output" || fail "$name: no error naming the file with /$pattern/: $output"
  [ -z "$(ls "$work/out/$name".* 2>/dev/null)" ] || fail "$name: wrote $(ls "$work/out/$name".*)"
}

# The rest pose at this spacing is one closed component.
"$patchseg" mannequin -o "$work/cases/clean.obj" --seed 0 --cell-size 0.1 > /dev/null
python3 "$here/make_scan_cases.py" "$work/cases/clean.obj" "$work/cases" "$sizes"
run_segment clean
[ "$status" -eq 0 ] || { echo "FAIL: the clean figure: $output"; exit 1; }
cp "$work/out/clean.face.txt" "$work/clean.face.txt"
clean_kb="$peak_kb"
faces="$(wc -l < "$work/clean.face.txt")"

left_out="took the labels of the nearest point of the body surface"
if [ "$sizes" = all ]; then
  for n in 1 9 149 9999; do segments "debris_$n" "$n debris components? \\($n faces?.*$left_out" 0.99; done
  segments zero_area_debris_50 "50 debris components" 0.99
  for n in 1 1000 200000 1000000; do segments "stray_$n" "$n (vertex|vertices) in no face $left_out" 0.99; done
  # Memory linear in the input: a million stray points (about 24 MB of
  # coordinates, 80 MB of file) may add a few hundred MB, never gigabytes.
  [ "$peak_kb" -lt $((clean_kb + 700 * 1024)) ] ||
    fail "stray_1000000: peak ${peak_kb} KiB against ${clean_kb} KiB for the figure alone"
  segments debris_9_duplicated "9 debris components" 0.99
  for factor in 1e-06 1e+06 1e+30; do segments "scaled_$factor" "segmented" 0.995; done
  segments tetrahedron_1e308 "segmented" 0
  refuses extent_overflow "too large to measure"
  refuses zero_area_only "zero area"
fi
segments debris_149_stray_5000 "149 debris components \\(149 faces.* and 5000 vertices in no face $left_out" 0.99
segments tetrahedron_1e38 "segmented" 0
segments triangle_stray_1000 "1000 vertices in no face" 0
refuses forty_pieces "has no body: 40 components"

# Label 0 for what the body left out, when asked.
segments debris_149_stray_5000 "left unlabelled \\(label 0\\)" 0.99 --unlabelled-debris
python3 - "$work/out/debris_149_stray_5000" "$faces" <<'PY' || fail "--unlabelled-debris labelled debris"
import sys
out, faces = sys.argv[1], int(sys.argv[2])
face_labels = open(out + ".face.txt").read().split()
vertex_labels = open(out + ".vertex.txt").read().split()
assert len(face_labels) == faces + 149 and set(face_labels[faces:]) == {"0"}, "debris faces"
assert "0" not in face_labels[:faces], "body faces"
assert set(vertex_labels[-5000:]) == {"0"}, "stray vertices"
PY

[ "$failures" -eq 0 ] || { echo "$failures failures"; exit 1; }
echo "scan repair: pass"
