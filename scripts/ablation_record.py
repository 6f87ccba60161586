#!/usr/bin/env python3
"""Writes one row of the ablation table of docs/RESULTS.md: a training run's
options, best epoch and scores (from scripts/record_ablation.sh's work folder)
as docs/ablations/RUN.json, which scripts/results_report.py renders. Records
stay in the repository, so the table keeps rows measured on earlier machines."""

import argparse
import datetime
import json
import os

import results_report
from results_report import command, machine

SCORES = ("area_accuracy", "face_accuracy", "vertex_accuracy", "mean_iou", "meshes")


def evaluation(path):
    with open(path) as f:
        return json.load(f)


def scores(evaluated):
    """The summary figures of one `patchseg evaluate --json` output."""
    return {k: evaluated["mean"][k] for k in SCORES}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--label", required=True)
    ap.add_argument("--run", required=True, help="the `patchseg train --out` folder")
    ap.add_argument("--work", required=True, help="folder with validation.{cmd,out} and test.{cmd,out}")
    ap.add_argument("--root", required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    results_report.ROOT = a.root  # the commands are recorded with paths relative to it
    with open(os.path.join(a.run, "run.json")) as f:
        run = json.load(f)
    with open(os.path.join(a.run, "best.json")) as f:
        best = json.load(f)
    p = run["inputs"]["preprocess"]
    features = p["feature_set"]
    if p.get("curvature_smoothing"):
        features += f", curvatures smoothed over {p['curvature_smoothing']:g}"
    caches = run["cache"] if isinstance(run["cache"], list) else [run["cache"]]
    validation = evaluation(os.path.join(a.work, "validation.out"))
    test = evaluation(os.path.join(a.work, "test.out"))

    record = {
        "label": a.label,
        "features": features,
        # Runs made before the normalization became an option used min-max (as the reader assumes).
        "normalization": p.get("normalization", "minmax") if p.get("normalize", True) else "none",
        "m": p["m"],
        "flow_angles": p.get("flow_angles", "first-edge"),
        "width": run["model"].split("width ")[1].split()[0],
        "caches": len(caches),
        # Share of the training samples mirrored (train --mirror); runs before the option: none.
        "mirror": run.get("mirror", 0),
        "best_epoch": best["epoch"] + 1,  # best.json counts from 0, the training log from 1
        "epochs": run["epochs"],
        "face_vote": test["face_vote"],
        "validation": scores(validation),
        "test": scores(test),
        # None for runs made before run.json recorded the command line.
        "train_command": run.get("command"),
        "recipe": run["recipe"],
        "cache": caches,
        "validation_command": command(a.work, "validation"),
        "test_command": command(a.work, "test"),
        "machine": machine(),
        "device": run.get("device"),
        "date": datetime.date.today().isoformat(),
    }
    tmp = a.out + ".tmp"
    with open(tmp, "w") as f:
        json.dump(record, f, indent=1)
        f.write("\n")
    os.replace(tmp, a.out)


if __name__ == "__main__":
    main()
