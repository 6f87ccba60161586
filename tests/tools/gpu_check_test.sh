#!/usr/bin/env bash
# gpu_check_test.sh BUILD WORKDIR: scripts/gpu_check.sh --dry-run on this
# machine's device with the build's programs, so the script works the first
# time it meets a GPU: every step reports (the driver's absence included), the
# test programs pass, bench_vgg16 times the OpenCL path, segment (with the
# grid cells on the host and on the device, the same face labels) and
# preprocess succeed, and scripts/gpu_results.py renders the folder.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
build="$1"
work="$2"
rm -rf "$work"
mkdir -p "$work"
"$root/scripts/gpu_check.sh" --dry-run --build "$build" --out "$work/out"
python3 - "$work/out/gpu_check.jsonl" <<'PY'
import json, sys
lines = [json.loads(l) for l in open(sys.argv[1])]
steps = {l["step"]: l for l in lines}
problems = []
for step in ("driver", "devices", "bench_vgg16", "segment", "segment_raster_device", "preprocess", "tune", "done"):
    if step not in steps:
        problems.append(f"no {step} line")
for step in ("devices", "bench_vgg16", "segment", "segment_raster_device", "preprocess"):
    if steps.get(step, {}).get("status") != "ok":
        problems.append(f"{step}: {steps.get(step, {}).get('status')}")
for step in ("segment", "segment_raster_device"):
    if not isinstance(steps.get(step, {}).get("raster_s"), (int, float)):
        problems.append(f"{step}: no raster stage seconds")
if steps.get("segment_raster_device", {}).get("same_labels") is not True:
    problems.append("segment --raster device labelled the faces otherwise than --raster host")
tests = [l for l in lines if l["step"].startswith("test:")]
if len(tests) < 7:
    problems.append(f"{len(tests)} test programs ran, expected 7")
problems += [f"{t['step']}: {t['status']} ({t.get('summary')})" for t in tests if t["status"] != "passed"]
if not any(b.get("path") == "opencl" and "median_s" in b for b in steps.get("bench_vgg16", {}).get("lines", [])):
    problems.append("bench_vgg16 timed no OpenCL step")
if problems:
    sys.exit("FAIL: " + "; ".join(problems))
print(f"gpu_check --dry-run: {len(lines)} steps in {steps['done']['seconds']} s")
PY
printf '# Results\n\n## Speed\n\nkept\n' > "$work/RESULTS.md"
python3 "$root/scripts/gpu_results.py" "$work/out" "$work/RESULTS.md"
grep -q '^## GPU' "$work/RESULTS.md" && grep -q '^kept' "$work/RESULTS.md" ||
  { echo "FAIL: gpu_results.py wrote no GPU section beside the others"; cat "$work/RESULTS.md"; exit 1; }
