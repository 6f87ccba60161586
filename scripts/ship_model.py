#!/usr/bin/env python3
"""Installs a training run's model (RUN/model.psm) as the bundled default:
models/default.psm and models/default.json (its checksum, the commands that
made it, its training log and the terms of its data).

    scripts/ship_model.py RUN_DIR [--preprocess "COMMAND"]

The preprocess command defaults to the one the run's recorded inputs imply
(human_seg at ../shared/data, the run's m, normalization, clip, curvature
smoothing, feature set and flow angles); a run on several caches needs
--preprocess with the commands that made each."""

import argparse
import csv
import hashlib
import json
import os
import shutil

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LIMIT_BYTES = 20 * 2**20


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("run")
    ap.add_argument("--preprocess", help="the preprocess command (default: the one the run's inputs record)")
    a = ap.parse_args()
    with open(os.path.join(a.run, "run.json")) as f:
        run = json.load(f)
    with open(os.path.join(a.run, "best.json")) as f:
        best = json.load(f)
    with open(os.path.join(a.run, "log.csv")) as f:
        log = [{k: float(v) if v else None for k, v in row.items()} for row in csv.DictReader(f)]
    model = os.path.join(a.run, "model.psm")
    size = os.path.getsize(model)
    if size > LIMIT_BYTES:
        raise SystemExit(f"{model}: {size} bytes, over the 20 MiB a bundled model may take")
    with open(model, "rb") as f:
        sha = hashlib.sha256(f.read()).hexdigest()
    inputs = run["inputs"]["preprocess"]
    if isinstance(run["cache"], list) and not a.preprocess:
        raise SystemExit(f"{a.run} trained on {len(run['cache'])} caches: give --preprocess with the commands "
                         "that made them")
    preprocess = a.preprocess or (
        f"patchseg preprocess --dataset ../shared/data/human_seg --out CACHE --m {inputs['m']}"
        + (f" --normalization {inputs['normalization']}" if inputs.get("normalization", "minmax") != "minmax" else "")
        + (f" --clip {inputs['clip']}" if inputs.get("clip", 0.0) else "")
        + (f" --curvature-smoothing {inputs['curvature_smoothing']}" if inputs.get("curvature_smoothing") else "")
        + (f" --features {inputs['feature_set']}" if inputs.get("feature_set", "WCA") != "WCA" else "")
        # Always explicit: the default changed, and inputs made before the option have no entry (first-edge).
        + f" --flow-angles {inputs.get('flow_angles', 'first-edge')}")
    train, validation = run["train_meshes"], run["validation_meshes"]
    held_out = (f"{len(set(train))} training and {len(set(validation))} validation meshes" if validation else
                f"all {len(set(train))} training meshes, none held out")
    record = {
        "file": "default.psm",
        "bytes": size,
        "sha256": sha,
        "model": run["model"],
        "parameters": run["parameters"],
        "inputs": inputs,
        "preprocess_command": preprocess,
        "train_command": run["command"],
        "device": run["device"],
        "data": f"human_seg training split: {held_out}"
                + (f" ({len(train)} and {len(validation)} entries over {len(run['cache'])} caches)"
                   if isinstance(run["cache"], list) else "") + " (the test split was not read)",
        "terms": "Trained on meshes from FAUST (non-commercial research only), SCAPE, the MIT "
                 "animation data and Adobe Fuse; use the weights under the most restrictive of "
                 "their terms.",
        "epoch": best["epoch"] + 1,
        "selected_by": "best validation accuracy" if best["validated"] else "latest epoch (no validation meshes)",
        "validation_accuracy": best["validation_accuracy"] if best["validated"] else None,
        "epochs_trained": len(log),
        "epochs_planned": run["epochs"],
        "validation_meshes": run["validation_meshes"],
        "log": log,
    }
    os.makedirs(os.path.join(ROOT, "models"), exist_ok=True)
    shutil.copyfile(model, os.path.join(ROOT, "models", "default.psm.tmp"))
    os.replace(os.path.join(ROOT, "models", "default.psm.tmp"), os.path.join(ROOT, "models", "default.psm"))
    with open(os.path.join(ROOT, "models", "default.json.tmp"), "w") as f:
        json.dump(record, f, indent=1)
        f.write("\n")
    os.replace(os.path.join(ROOT, "models", "default.json.tmp"), os.path.join(ROOT, "models", "default.json"))
    scored = (f"validation accuracy {record['validation_accuracy']:.4f}" if best["validated"] else
              "no validation meshes")
    print(f"models/default.psm: {size} bytes, sha256 {sha}, epoch {record['epoch']} of "
          f"{record['epochs_trained']}, {scored}")


if __name__ == "__main__":
    main()
