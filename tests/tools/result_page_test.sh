#!/usr/bin/env bash
# result_page_test.sh PATCHSEG WORKDIR: the result page end to end. Two
# generated figures are segmented (one with --html), `report` pages them with
# and without --dataset and from summary.json, and headless Chromium (software
# WebGL, SwiftShader) loads each page: it must set data-ready without an error,
# and a screenshot of the view without shading must show all eight part
# colours, none of them once coloured by confidence. A page with broken data
# must be caught, and missing three.js or results fail with exit 3.
set -euo pipefail
patchseg="$(realpath "$1")"
work="$2"
here="$(cd "$(dirname "$0")" && pwd)"
rm -rf "$work"
mkdir -p "$work/inputs" "$work/results" "$work/empty"
cd "$work"
fail() { echo "FAIL: $*"; exit 1; }
command -v chromium >/dev/null || fail "chromium is not installed (scripts/setup.sh installs it)"
# run CODE PATTERN COMMAND...: COMMAND exits with CODE and its output matches PATTERN.
run() {
  local code="$1" pattern="$2" status=0 output
  shift 2
  output="$("$@" 2>&1)" || status=$?
  [ "$status" -eq "$code" ] || fail "exit $status, expected $code: $* -> $output"
  grep -Eq -- "$pattern" <<<"$output" || fail "no /$pattern/ in: $output"
}
browser() {
  timeout 60 chromium --headless --no-sandbox --use-angle=swiftshader --enable-unsafe-swiftshader \
    --user-data-dir="$work/chromium" --virtual-time-budget=5000 --window-size=800,600 "$@"
}
# loads PAGE: the page renders its first frame without an error.
loads() {
  local dom
  dom="$(browser --enable-logging=stderr --v=0 --dump-dom "file://$work/$1" 2>"$work/console.log")"
  ! grep -E "Uncaught|ERROR:CONSOLE" "$work/console.log" || fail "$1: errors on the console"
  grep -q 'data-error=' <<<"$dom" && fail "$1: the page reports $(grep -o 'data-error="[^"]*"' <<<"$dom")"
  grep -q 'data-ready="1"' <<<"$dom" || fail "$1: no frame drawn: $(grep -o '<body[^>]*>' <<<"$dom")"
  printf '%s' "$dom" >"$work/$1.dom"
}
# shows PAGE FRAGMENT: a screenshot of PAGE#FRAGMENT; prints the part pixel
# counts in its view (where the page, loaded before, said the view is).
shows() {
  local box
  box="$(grep -o 'data-view="[0-9,]*"' "$work/$1.dom" | grep -o '[0-9,]*[0-9]')"
  browser --screenshot="$work/shot.png" "file://$work/$1#$2" 2>/dev/null >/dev/null
  python3 "$here/page_colors.py" "$work/$1" "$work/shot.png" "$box"
}

"$patchseg" mannequin -o inputs/a.ply --labels inputs/a.txt --cell-size 0.1 >/dev/null
"$patchseg" mannequin -o inputs/b.ply --labels inputs/b.txt --cell-size 0.1 --seed 3 >/dev/null
# segment --html: the page beside the outputs, scored against inputs/a.txt.
run 0 "wrote results/a.ply, results/a.html" "$patchseg" segment inputs/a.ply -o results/a.ply --html --no-png
run 0 "" "$patchseg" segment inputs/b.ply -o results/b.ply --no-png
grep -q '"score":{"area_accuracy"' results/a.html || fail "a.html: no score from the labels beside its input"
loads results/a.html

# Every part drawn in its legend colour, and the colours gone with --colour confidence.
parts="$(shows results/a.html "shading=off")"
echo "$parts"
awk '$1 > 0 && $3 < 20 { bad = 1; print "FAIL: part " $2 " has " $3 " pixels in the view" } END { exit bad }' \
  <<<"$parts" || fail "a part is missing from the view"
confidence="$(shows results/a.html "colour=confidence&shading=off")"
awk '$1 > 0 { sum += $3 } END { exit sum > 50 }' <<<"$confidence" ||
  fail "part colours remain when coloured by confidence: $confidence"

# report: a folder of results, with a dataset's ground truth, then from summary.json.
run 0 "wrote report.html: 2 meshes, [0-9]+ KiB, accuracy [0-9.]+% over 2 meshes" \
  "$patchseg" report results -o report.html --dataset inputs
loads report.html
grep -q '<option value="1">b</option>' report.html.dom || fail "report.html: no choice of mesh b"
cat >results/summary.json <<EOF
{"model": "default.psm", "seconds": 12.5,
 "meshes": [{"input": "$work/inputs/b.ply", "output": "b.ply", "vertices": 836}]}
EOF
run 0 "wrote summary.html: 2 meshes, .*accuracy [0-9.]+% over 1 mesh" "$patchseg" report results -o summary.html
loads summary.html
grep -q '<td>model</td><td>default.psm</td>' summary.html.dom || fail "summary.html: no run facts from summary.json"

# A page whose data is broken is caught.
sed 's/"positions":"/"positions":"%/' report.html >broken.html
if (loads broken.html) >/dev/null 2>&1; then fail "a page with broken data passed"; fi

# Missing three.js, results or ground truth: exit 3 naming the file, no page.
run 3 "nowhere/build/three.min.js: three.js not found .*libjs-three" \
  "$patchseg" report results -o never.html --three-js "$work/nowhere"
run 3 "empty: holds no segment output" "$patchseg" report empty -o never.html
head -5 results/a.face.txt >short.txt
mv short.txt results/a.face.txt
run 3 "results/a.face.txt: 5 labels, but the mesh has 1668 faces" "$patchseg" report results -o never.html
[ ! -e never.html ] || fail "a page was written after an error"
ls -l results/a.html report.html | awk '{ print $5, $9 }'
echo "result page: ok"
