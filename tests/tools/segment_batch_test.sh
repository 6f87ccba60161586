#!/usr/bin/env bash
# segment_batch_test.sh PATCHSEG WORKDIR: `segment` over files and folders
# with --out-dir (the bundled model): every mesh segmented past a malformed
# one, which is reported with its message and makes the exit code 3;
# summary.json lists each mesh; evaluate --pred-kind face reads the face
# files; the output folders are made; the OpenCL compiler's diagnostics stay
# out of the output (PoCL compiles afresh into an empty POCL_CACHE_DIR) and
# go to the build log, shown with --verbose; the picture has its legend.
set -euo pipefail
unset PATCHSEG_MODEL
patchseg="$1"
work="$2"
rm -rf "$work"
mkdir -p "$work/data/test" "$work/more/deeper"
fail() { echo "FAIL: $*"; exit 1; }
export XDG_CACHE_HOME="$work/cache"

"$patchseg" mannequin -o "$work/data/test/pose9.obj" --labels "$work/data/test/pose9.txt" --seed 9 \
  --cell-size 0.1 > /dev/null
"$patchseg" mannequin -o "$work/more/deeper/pose2.ply" --seed 2 --cell-size 0.1 > /dev/null
printf 'v 0 0 0\nv 1 0 0\nf 1 2 3\n' > "$work/more/broken.obj"

# A batch: one file and one folder (searched below), into a folder that does not exist yet.
status=0
POCL_CACHE_DIR="$work/pocl_batch" "$patchseg" segment "$work/data/test/pose9.obj" "$work/more" \
  --out-dir "$work/out/batch" > "$work/batch.out" 2> "$work/batch.err" || status=$?
[ "$status" -eq 3 ] || fail "a batch with a malformed mesh exited $status, not 3: $(cat "$work/batch.err")"
grep -q "error: $work/more/broken.obj: " "$work/batch.err" || fail "the malformed mesh was not reported: $(cat "$work/batch.err")"
grep -q "segment 3/3 (100%)" "$work/batch.err" || fail "no progress over the files: $(cat "$work/batch.err")"
grep -q "eta " "$work/batch.err" || fail "no time estimate: $(cat "$work/batch.err")"
grep -q "segmented 2 of 3 meshes" "$work/batch.out" || fail "no batch summary line: $(cat "$work/batch.out")"
grep -q "1 of 3 meshes could not be segmented (the first: $work/more/broken.obj: " "$work/batch.err" ||
  fail "no closing error naming the failure: $(cat "$work/batch.err")"
! grep -q "generated\." "$work/batch.out" "$work/batch.err" || fail "compiler diagnostics on the terminal"
grep -q "generated\." "$work/cache/patchseg/opencl_build.log" || fail "no compiler diagnostics in the build log"
for f in pose9.ply pose9.png pose9.vertex.txt pose9.face.txt pose9.confidence.txt deeper/pose2.ply deeper/pose2.png; do
  [ -s "$work/out/batch/$f" ] || fail "the batch wrote no $f"
done
python3 - "$work/out/batch/summary.json" "$work/more/broken.obj" <<'PY' || fail "summary.json"
import json, sys
summary = json.load(open(sys.argv[1]))
assert summary["meshes"] == 3 and summary["failed"] == 1, summary
by_path = {r["path"]: r for r in summary["results"]}
broken = by_path[sys.argv[2]]
assert broken["status"] == "failed" and sys.argv[2] in broken["error"], broken
for r in summary["results"]:
    if r["status"] != "segmented":
        continue
    assert r["vertices"] > 500 and r["faces"] > 1000 and r["seconds"] > 0, r
    shares = r["area_share"]
    assert list(shares)[:8] == ["head", "hand", "lower arm", "upper arm", "torso", "upper leg", "lower leg", "foot"], shares
    assert abs(sum(shares.values()) - 1) < 1e-6 and shares["torso"] > 0.15, shares
PY
# The picture: two square views above the legend of the parts.
python3 - "$work/out/batch/pose9.png" <<'PY' || fail "pose9.png has no legend below the views"
import struct, sys
width, height = struct.unpack(">II", open(sys.argv[1], "rb").read()[16:24])
assert width == 2 * 512 and height > 512 + 20, (width, height)
PY
# segment's face files are what evaluate --pred-kind face reads.
"$patchseg" evaluate --dataset "$work/data" --pred "$work/out/batch" --pred-kind face > "$work/face.out" 2>&1 ||
  fail "evaluate --pred-kind face: $(cat "$work/face.out")"
grep -q "accuracy (Eq. 5" "$work/face.out" || fail "evaluate --pred-kind face: $(cat "$work/face.out")"

# A folder of links to meshes elsewhere: the outputs go under --out-dir, none beside the targets.
mkdir -p "$work/links" "$work/targets"
cp "$work/data/test/pose9.obj" "$work/targets/linked.obj"
ln -s "$work/targets/linked.obj" "$work/links/linked.obj"
"$patchseg" segment "$work/links" --out-dir "$work/out/links" --no-png > "$work/links.out" 2>&1 ||
  fail "segment of a folder of links: $(cat "$work/links.out")"
[ -s "$work/out/links/linked.face.txt" ] || fail "a linked mesh's outputs are not under --out-dir: $(ls -R "$work/out/links")"
[ "$(ls "$work/targets")" = "linked.obj" ] || fail "outputs were written beside a link's target: $(ls "$work/targets")"

# One mesh with -o: as ever, into a folder made for it; --verbose shows the compiler's diagnostics.
POCL_CACHE_DIR="$work/pocl_single" "$patchseg" --verbose segment "$work/data/test/pose9.obj" \
  -o "$work/out/made/here/one.ply" > "$work/one.out" 2> "$work/one.err" || fail "segment -o: $(cat "$work/one.err")"
grep -q "segmented $work/data/test/pose9.obj: [0-9]* vertices" "$work/one.out" || fail "segment -o: $(cat "$work/one.out")"
grep -q "generated\." "$work/one.err" || fail "--verbose did not show the compiler's diagnostics"
cmp "$work/out/made/here/one.face.txt" "$work/out/batch/pose9.face.txt" || fail "a batch labels differently from -o"

# Usage: exit 2; a missing input: exit 3 before any work.
expect_exit() {  # CODE PATTERN ARGS...
  local code="$1" pattern="$2" status=0 output
  shift 2
  output="$("$patchseg" "$@" 2>&1)" || status=$?
  [ "$status" -eq "$code" ] || fail "exit $status, expected $code: patchseg $* -> $output"
  grep -Eq -- "$pattern" <<<"$output" || fail "no /$pattern/ in: $output"
}
expect_exit 2 "-o,--out or --out-dir" segment "$work/data/test/pose9.obj"
expect_exit 2 "takes one mesh" segment "$work/data/test/pose9.obj" "$work/more/deeper/pose2.ply" -o "$work/x.ply"
expect_exit 2 "excludes" segment "$work/data/test/pose9.obj" -o "$work/x.ply" --out-dir "$work/x"
expect_exit 3 "$work/nothing: no such file or folder" segment "$work/nothing" --out-dir "$work/out/none"
[ ! -e "$work/out/none" ] || fail "a refused batch made its folder"
echo "segment batch: pass"
