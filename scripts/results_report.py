#!/usr/bin/env python3
"""Writes docs/RESULTS.md (to stdout) from the files scripts/results.sh left
in its work folder: every number next to the command that produced it."""

import argparse
import datetime
import hashlib
import json
import os
import platform
import subprocess

PARTS = ["head", "hand", "lower arm", "upper arm", "torso", "upper leg", "lower leg", "foot"]


def read(work, name):
    with open(os.path.join(work, name)) as f:
        return f.read()


ROOT = ""


def command(work, name):
    """The command line, with paths relative to the repository root."""
    return read(work, name + ".cmd").strip().replace(ROOT + "/", "")


def pct(x):
    return "-" if x is None else f"{100.0 * x:.2f}"


def machine():
    cpu = platform.processor() or "unknown CPU"
    try:
        for line in subprocess.run(["lscpu"], capture_output=True, text=True).stdout.splitlines():
            if line.startswith("Model name:"):
                cpu = line.split(":", 1)[1].strip()
    except OSError:
        pass
    mem_gb = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 2**30
    return f"{cpu}, {os.cpu_count()} cores, {mem_gb:.0f} GiB, {platform.system()} {platform.release()}"


def test_split_ceiling(work, name):
    """The test split's area-weighted vertex-label ceiling, from `patchseg dataset --ceiling --json`."""
    return pct(json.loads(read(work, name + ".out"))["vertex_label_ceiling"]["area_accuracy_test"])


def accuracy_section(work, name, title):
    """name is an `evaluate_<set>` step; results.sh runs `ceiling_<set>` beside it."""
    ceiling_name = name.replace("evaluate_", "ceiling_", 1)
    e = json.loads(read(work, name + ".out"))
    m = e["mean"]
    area = m["confusion_area"]
    lines = [f"### {title}", "", f"`{command(work, name)}`; ceiling: `{command(work, ceiling_name)}`", "",
             "| meshes | area-weighted % (Eq. 5) | face % | vertex % | mean IoU % | ceiling % (area-weighted) | "
             "impossible islands % |",
             "| --- | --- | --- | --- | --- | --- | --- |",
             f"| {m['meshes']} | {pct(m['area_accuracy'])} | {pct(m['face_accuracy'])} | "
             f"{pct(m['vertex_accuracy'])} | {pct(m['mean_iou'])} | {test_split_ceiling(work, ceiling_name)} | "
             f"{pct(m['impossible_island_share'])} |", ""]
    paper_name = name + "_paper"
    if os.path.exists(os.path.join(work, paper_name + ".out")):
        p = json.loads(read(work, paper_name + ".out"))["mean"]
        lines += [f"The paper's pipeline (the majority vote of unsmoothed vertex labels, no stage after it; "
                  f"`{command(work, paper_name)}`): {pct(p['area_accuracy'])}% area-weighted, "
                  f"{pct(p['face_accuracy'])}% of the faces, impossible islands {pct(p['impossible_island_share'])}% "
                  "of the area.", ""]
    lines += ["| part | IoU % | recall % (area) |", "| --- | --- | --- |"]
    for c, part in enumerate(PARTS):
        row = sum(area[c])
        recall = area[c][c] / row if row > 0 else None
        lines.append(f"| {c + 1} {part} | {pct(m['iou'][c])} | {pct(recall)} |")
    lines.append("")
    return lines, m


def ablation_section(records_dir):
    """The rows scripts/record_ablation.sh wrote: options, best epoch, validation and test accuracy,
    best on the validation meshes first."""
    records = []
    for name in sorted(os.listdir(records_dir)) if os.path.isdir(records_dir) else []:
        if name.endswith(".json"):
            with open(os.path.join(records_dir, name)) as f:
                records.append(json.load(f))
    if not records:
        return []
    records.sort(key=lambda r: -r["validation"]["area_accuracy"])
    lines = ["## Ablations", "",
             "Each run trained with the cpu recipe unless its command says otherwise; its model (the epoch "
             "best on the validation subset) scored on the whole meshes the run held out for validation "
             "(`evaluate --held-out RUN`), on which options are chosen, and on the test split. Area-weighted %, "
             "best on the validation meshes first. Each row is a record in `docs/ablations/` "
             "(`scripts/record_ablation.sh LABEL RUN`), kept with the machine and date it was measured on, and "
             "with the face vote it was scored with (records older than the option were scored with the "
             "majority vote, then the only one; docs/METHOD.md, \"Face labels\").",
             "", "| run | features | normalization | m | flow angles | width | caches pooled | mirrored | "
             "best epoch | face vote | validation % | test % | test mean IoU % |",
             "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in records:
        val, test = r["validation"], r["test"]
        lines.append(f"| {r['label']} | {r['features']} | {r['normalization']} | {r['m']:g} | "
                     f"{r['flow_angles']} | {r['width']} | {r['caches']} | {r.get('mirror', 0):g} | {r['best_epoch']} of "
                     f"{r['epochs']} | {r.get('face_vote', 'majority')} | {pct(val['area_accuracy'])} "
                     f"({val['meshes']} meshes) | "
                     f"{pct(test['area_accuracy'])} | {pct(test['mean_iou'])} |")
    lines += ["", "The commands:", ""]
    for r in records:
        trained = (f"`{r['train_command']}`" if r["train_command"] else
                   f"recipe {r['recipe']} on {', '.join(r['cache'])} (its run.json predates the recorded command)")
        lines.append(f"- {r['label']}: {trained}; scored by `{r['validation_command']}` and "
                     f"`{r['test_command']}`; trained on {r['device'] or 'a device not recorded'}, scored "
                     f"{r['date']} on {r['machine']}" + (f"; carried from {r['source']}." if "source" in r else "."))
    lines.append("")
    return lines


RAW_SCAN_CASES = [
    ("debris", "150 debris triangles and 5000 stray vertices"),
    ("noise_0.2", "noise 0.2% of the diagonal"),
    ("noise_0.2_debris", "noise 0.2%, debris and stray vertices"),
    ("noise_0.5", "noise 0.5% of the diagonal"),
    ("noise_0.5_debris", "noise 0.5%, debris and stray vertices"),
    ("holes_5", "5% of the faces removed"),
    ("holes_5_debris", "5% of the faces removed, debris and stray vertices"),
    ("holes_20", "20% of the faces removed"),
    ("holes_20_debris", "20% of the faces removed, debris and stray vertices"),
]


def raw_scans_section(work):
    """The raw-scan copies of the test meshes: accuracy against the ground truth and agreement with
    the clean meshes' labels, both area-weighted over the body's faces (debris is labelled 0 in the
    copies, which no score counts)."""
    lines = ["## Raw scans", "",
             "The test meshes with the defects of raw scans (`patchseg perturb`; noise along the vertex "
             "normals, sigma a share of the bounding-box diagonal; holes: faces removed at random; debris: "
             "small triangles scattered in the bounding box; stray vertices in no face), segmented as a user "
             "would (`segment COPY -o OUT.ply`, the defaults: debris and stray vertices take the label of "
             "the nearest point of the body; docs/METHOD.md, \"The body of a raw mesh\" and \"Noise, holes "
             "and debris\"). Agreement is the area-weighted share of the body's faces labelled as on the "
             "clean mesh (the same copy made with `--labels-from` the clean mesh's face labels); accuracy "
             "is against the ground truth.", "",
             "| copy | command | agreement % | accuracy % (area-weighted) | face % |",
             "| --- | --- | --- | --- | --- |"]
    for name, title in RAW_SCAN_CASES:
        accuracy = json.loads(read(work, f"raw_{name}.out"))["mean"]
        agreement = json.loads(read(work, f"raw_{name}_agreement.out"))["mean"]
        lines.append(f"| {title} | `{command(work, f'raw_{name}_copy')}` | {pct(agreement['area_accuracy'])} | "
                     f"{pct(accuracy['area_accuracy'])} | {pct(accuracy['face_accuracy'])} |")
    lines += ["", f"Each copy segmented mesh by mesh and scored by `{command(work, 'raw_noise_0.5')}` "
              f"(agreement: `{command(work, 'raw_noise_0.5_agreement')}`), and so for every row; measured "
              f"{measured_on(work, 'raw_debris.out')}.", ""]
    return lines


def replace_section(document, heading, lines, before):
    """document with the section under heading (up to the next '## ') replaced by lines, or lines
    inserted before the heading named before where it has none."""
    rows = document.rstrip("\n").split("\n")
    if heading in rows:
        start = rows.index(heading)
        end = next((i for i in range(start + 1, len(rows)) if rows[i].startswith("## ")), len(rows))
    else:
        start = end = rows.index(before) if before in rows else len(rows)
    return "\n".join(rows[:start] + lines + rows[end:])


def measured_on(w, name):
    """The date a run's output file was written (ISO)."""
    return datetime.date.fromtimestamp(os.path.getmtime(os.path.join(w, name))).isoformat()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--work", required=True)
    ap.add_argument("--model", required=True)
    ap.add_argument("--data", required=True)
    ap.add_argument("--root", required=True)
    ap.add_argument("--replace-raw-scans", metavar="RESULTS_MD",
                    help="print RESULTS_MD with its raw-scan section measured again, the rest as it was")
    a = ap.parse_args()
    global ROOT
    ROOT = a.root
    w = a.work
    if a.replace_raw_scans:
        with open(a.replace_raw_scans) as f:
            print(replace_section(f.read(), "## Raw scans", raw_scans_section(w), "## Ablations"))
        return
    with open(a.model, "rb") as f:
        sha = hashlib.sha256(f.read()).hexdigest()
    size_mb = os.path.getsize(a.model) / 2**20
    out = ["# Results", "",
           "Generated by `scripts/results.sh` (do not edit by hand); "
           f"{datetime.date.today().isoformat()}, on {machine()}, OpenCL device: the PoCL CPU device. "
           f"Accuracy, resolution and end-to-end figures measured {measured_on(w, 'evaluate_test.out')}, "
           "throughput on the date its section gives.", "",
           f"Model: `{os.path.relpath(a.model, ROOT)}`, {size_mb:.1f} MiB, sha256 `{sha}`. "
           "How it was trained: `models/default.json` (the commands, the meshes held out, the training log).", "",
           "## Accuracy on human_seg (18 test meshes)", ""]
    first = json.loads(read(w, "evaluate_test.out"))
    out += [f"Every evaluation below classifies with `--prior-exponent {first['prior_exponent']:g}`, "
            f"`--smoothing {first['smoothing']}` and `--max-vertices {first['max_vertices']}` and labels faces "
            f"with `--face-vote {first['face_vote']} --face-smoothing {first['face_smoothing']}` (the defaults; "
            f"docs/METHOD.md, \"Class-prior adaptation\", \"Probability smoothing\", \"Face labels\" and "
            f"\"Large meshes\").", ""]
    out += ["The ceiling is the area-weighted accuracy of perfect vertex labels (the ground truth) "
            "voted back to faces by the paper's majority rule, the most any method that votes hard vertex "
            "labels can score on those triangles (docs/METHOD.md, \"Ceiling of per-vertex labels\").", ""]
    lines, _ = accuracy_section(w, "evaluate_test", "As given (752 vertices per mesh)")
    out += lines
    majority = json.loads(read(w, "evaluate_test_majority.out"))["mean"]
    out += [f"With the paper's majority vote of the vertex labels instead (`{command(w, 'evaluate_test_majority')}`): "
            f"{pct(majority['area_accuracy'])}% area-weighted, {pct(majority['face_accuracy'])}% of the faces, "
            f"mean IoU {pct(majority['mean_iou'])}%.", ""]
    out += ["## Resolution", "",
            "The same model on the test meshes after Loop subdivision; every new triangle keeps its "
            "parent's label (`patchseg subdivide`), so the ground truth is exact.", ""]
    for levels in (1, 2):
        lines, _ = accuracy_section(w, f"evaluate_subdivided_{levels}",
                                    f"{levels} subdivision{'s' if levels > 1 else ''} "
                                    f"(`{command(w, f'subdivide_{levels}')}`)")
        out += lines
    lines, _ = accuracy_section(w, "evaluate_remeshed",
                                f"Remeshed (`{command(w, 'remeshed')}`): subdivided once, then simplified back "
                                "to 752 vertices by quadric edge collapses, so the same surface with other, less "
                                "regular triangles; each face labelled by the nearest subdivided face")
    out += lines
    out += ["Above 5000 vertices (`--max-vertices`), `segment` and `evaluate --model` classify a quadric "
            "simplification of the mesh and carry the labels back along the collapses (docs/METHOD.md, "
            "\"Large meshes\"); the 12k-vertex meshes above went that way.", ""]

    out += raw_scans_section(w)
    out += ablation_section(os.path.join(ROOT, "docs", "ablations"))
    out += ["## Speed", ""]
    e2e = [json.loads(l) for l in read(w, "end_to_end.out").splitlines() if l.startswith("{")]
    for r in e2e:
        if r["bench"] == "segment":
            out.append(f"- End-to-end `segment` of a {r['vertices']}-vertex mesh (descriptors, patches, maps, "
                       f"grids, inference, vote, PLY/PNG): {r['wall_s']:.1f} s wall, peak RSS "
                       f"{r['peak_rss_mib']:.0f} MiB (`{command(w, 'end_to_end')}`).")
        elif r["bench"] == "preprocess":
            out.append(f"- Preprocessing the whole dataset ({r['meshes']} meshes, m = {r['m']}): "
                       f"{r['wall_s'] / 60:.1f} min wall, peak RSS {r['peak_rss_mib']:.0f} MiB, cache "
                       f"{r['cache_bytes'] / 2**30:.1f} GiB (`{command(w, 'end_to_end_preprocess')}`).")
    scale = [json.loads(l) for l in read(w, "scale.out").splitlines() if l.startswith("{")][0]
    out.append(f"- Scale: `segment` of a generated figure of {scale['vertices']} vertices "
               f"(`{command(w, 'scale_mannequin')}`, then `{command(w, 'scale_subdivide')}`): "
               f"{scale['wall_s']:.1f} s wall, peak RSS {scale['peak_rss_mib']:.0f} MiB, classified on a "
               f"5000-vertex simplification (`{command(w, 'scale')}`). Memory grows with the vertex count "
               "(the mesh, its validation and the simplification), not with the square of it.")
    rows = [json.loads(l) for l in read(w, "throughput.out").splitlines() if l.startswith("{")]
    # The medians over the rounds (the lines without a "round"), and the
    # median of the rounds' ratios.
    summary = sorted((r for r in rows if "rounds" in r and "mode" in r and r.get("bench") == "vgg16"),
                     key=lambda r: (r["width"], r["mode"] != "train"))
    torch_rows = {(r["mode"], r["width"]): r for r in summary if r.get("path") == "torch"}
    ratios = {(r["mode"], r["width"]): r for r in rows if r.get("bench") == "vgg16_ratio"}
    setup = [r for r in rows if r.get("kind") == "setup" and r.get("path") == "torch"]
    ours_setup = [r for r in rows if r.get("kind") == "setup" and "conv_algorithm" in r]
    rounds = ours_setup[0]["rounds"] if ours_setup else 1
    batch, grid = (ours_setup[0]["batch"], " x ".join(map(str, ours_setup[0]["input"]))) if ours_setup else ("?", "?")
    out += ["", f"Training and inference throughput, batch {batch} of {grid} grids, same network, measured "
            f"{measured_on(w, 'throughput.out')} (`{command(w, 'throughput')}`): {rounds} rounds, each timing OpenCL "
            "and then PyTorch at every width; samples/s are the medians over the rounds, the ratio the "
            "median of the rounds' ratios (a drift of the machine's speed slows both sides of a round).", "",
            "| width | mode | OpenCL samples/s | PyTorch samples/s | OpenCL / PyTorch |",
            "| --- | --- | --- | --- | --- |"]
    for r in summary:
        if r.get("path") != "opencl":
            continue
        t = torch_rows.get((r["mode"], r["width"]))
        ratio = ratios.get((r["mode"], r["width"]))
        theirs = f"{t['samples_per_s']:.1f}" if t else "not run"
        ratio_text = f"{ratio['opencl_over_torch']:.2f}" if ratio else "-"
        out.append(f"| {r['width']} | {r['mode']} | {r['samples_per_s']:.1f} | {theirs} | {ratio_text} |")
    if ours_setup:
        conv = ours_setup[0]["conv_algorithm"]
        # Every VGG16 layer on 32 x 32 grids has an even size: Winograd applies wherever chosen.
        conv_notes = {
            "winograd": " (Winograd on every layer, F(4x4, 3x3) in inference where the image size "
                        "is a multiple of 4, else F(2x2, 3x3))",
            "winograd2x2": " (Winograd F(2x2, 3x3) on every layer)",
            "auto": " (on a CPU device the direct kernel for layers of up to 64 x 64 channels, on one "
                    "with 8-float vectors only while channels x pixels stay below 2^20, and Winograd "
                    "F(2x2, 3x3) for the others, in inference F(4x4, 3x3) on images of at least 8 x 8 "
                    "where channels in x out reach 2048; on a GPU Winograd on every layer)",
        }
        conv_note = conv_notes.get(conv, "")
        out += ["", f"OpenCL on {ours_setup[0]['device']}: convolutions `{conv}`{conv_note}, GEMM backend "
                f"`{ours_setup[0]['gemm_backend']}` (docs/METHOD.md, \"Convolution\" and \"GEMM backend\")."]
    if setup:
        out += ["", f"PyTorch {setup[0]['torch']} on the CPU, {setup[0]['threads']} threads."]
    out.append("")
    print("\n".join(out))


if __name__ == "__main__":
    main()
