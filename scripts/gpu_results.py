#!/usr/bin/env python3
"""The GPU section of docs/RESULTS.md from a scripts/gpu_check.sh output
folder (its gpu_check.jsonl): written into RESULTS, replacing the section
("## GPU" up to the next "## " heading) or appended where there is none."""

import argparse
import json
import pathlib

HEADING = "## GPU"


def section(lines):
    steps = {line["step"]: line for line in lines}
    driver = steps.get("driver", {})
    devices = steps.get("devices", {})
    out = [HEADING, "",
           f"`scripts/gpu_check.sh` ({'dry run, ' if driver.get('dry_run') else ''}"
           f"{steps.get('done', {}).get('seconds', 'cut short before the end, after')} s): "
           f"GPU {driver.get('gpu') or 'unknown'}, OpenCL driver: {driver.get('library', driver.get('status', '?'))}, "
           f"device {devices.get('device', devices.get('status', '?'))}.", ""]
    tests = [line for line in lines if line["step"].startswith("test:")]
    if tests:
        out += ["| test program | status | s | summary |", "| --- | --- | --- | --- |"]
        out += [f"| {t['step'][5:]} | {t['status']} | {t['seconds']} | {t.get('summary', '')} |" for t in tests]
        out.append("")
    bench = [b for b in steps.get("bench_vgg16", {}).get("lines", []) if "median_s" in b and "round" not in b
             or b.get("bench") == "vgg16_ratio"]
    if bench:
        out += ["| VGG16 | mode | width | median s | samples/s | OpenCL / PyTorch |",
                "| --- | --- | --- | --- | --- | --- |"]
        for b in bench:
            if b.get("bench") == "vgg16_ratio":
                out.append(f"| ratio | {b['mode']} | {b['width']} | | | {b['opencl_over_torch']:.2f} |")
            else:
                out.append(f"| {b.get('path')} | {b['mode']} | {b['width']} | {b['median_s']:.4f} | "
                           f"{b.get('samples_per_s', 0):.0f} | |")
        out.append("")
    raster = [b for b in steps.get("bench_raster", {}).get("lines", []) if b.get("mode") == "cells"]
    if raster:
        out.append("- grid cells of " + str(raster[0]["grids"]) + " patches and their interpolation: " +
                   ", ".join(f"{b['path']} {b['median_s']:.4f} s" for b in raster))
    for name, what in (("segment", "vertices"), ("segment_raster_device", "vertices"), ("preprocess", "meshes")):
        if name in steps:
            s = steps[name]
            raster = f", raster stage {s['raster_s']} s with --raster {s['raster']}" if "raster_s" in s else ""
            out.append(f"- `{name}` of {s.get(what)} {what}: {s['seconds']} s{raster} ({s['status']})")
    if "tune" in steps:
        out.append(f"- CLBlast tuning: {steps['tune']['status']} in {steps['tune']['seconds']} s, "
                   f"stores: {steps['tune'].get('stores') or 'none'}")
    return "\n".join(out).rstrip() + "\n"


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("folder", type=pathlib.Path, help="gpu_check.sh's output folder")
    parser.add_argument("results", type=pathlib.Path, help="docs/RESULTS.md")
    args = parser.parse_args()
    lines = [json.loads(l) for l in (args.folder / "gpu_check.jsonl").read_text().splitlines() if l.strip()]
    text = args.results.read_text() if args.results.exists() else ""
    start = text.find("\n" + HEADING + "\n")
    if start < 0:
        text = text.rstrip("\n") + "\n\n" + section(lines)
    else:
        end = text.find("\n## ", start + 1)
        text = text[:start + 1] + section(lines) + (text[end:] if end >= 0 else "")
    tmp = args.results.with_suffix(".md.tmp")
    tmp.write_text(text)
    tmp.replace(args.results)


if __name__ == "__main__":
    main()
