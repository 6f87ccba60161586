#!/usr/bin/env python3
"""How much the normalized descriptors of a mesh change when the same surface
is meshed differently or perturbed: for each mesh of ORIGINAL/<split> also found in
CHANGED/<split> (e.g. made by `patchseg subdivide --remesh` or `patchseg perturb`), every vertex of
the changed mesh is compared with the nearest vertex of the original, and the
mean absolute difference is reported per descriptor kind (WKS, curvatures,
AGD), averaged over the meshes.

  scripts/descriptor_stability.py --patchseg build/tools/patchseg \
      --original DATASET --changed REMESHED [--split train] [--meshes 4] \
      [--curvature-smoothing 0 0.05] [--curvature-taubin 0 5] [--normalization robust]

Prints one JSON line per curvature smoothing length and Taubin step count.
"""
import argparse
import json
import os
import struct
import subprocess
import sys
import tempfile


def read_obj_vertices(path):
    with open(path) as f:
        return [tuple(float(x) for x in line.split()[1:4]) for line in f if line.startswith("v ")]


def read_npy_float32(path):
    """#V x C float32 row-major matrix written by `patchseg features`."""
    with open(path, "rb") as f:
        if f.read(6) != b"\x93NUMPY":
            sys.exit(f"{path}: not a .npy file")
        major = f.read(2)[0]
        header_len = struct.unpack("<H" if major == 1 else "<I", f.read(2 if major == 1 else 4))[0]
        header = f.read(header_len).decode("latin1")
        shape = tuple(int(x) for x in header.split("'shape': (")[1].split(")")[0].split(",") if x.strip())
        values = struct.unpack(f"<{shape[0] * shape[1]}f", f.read(4 * shape[0] * shape[1]))
    return [values[r * shape[1]:(r + 1) * shape[1]] for r in range(shape[0])]


def features(patchseg, mesh, out, smoothing, taubin, normalization):
    run = subprocess.run([patchseg, "features", mesh, "--out", out, "--normalization", normalization,
                          "--curvature-smoothing", str(smoothing), "--curvature-taubin", str(taubin)],
                         stdout=subprocess.DEVNULL,
                         stderr=subprocess.PIPE, text=True)
    if run.returncode != 0:
        sys.exit(run.stderr.strip() or f"patchseg features {mesh} failed ({run.returncode})")
    return read_npy_float32(out)


def nearest(points, targets):
    def closest(p):
        return min(range(len(targets)), key=lambda i: sum((p[k] - targets[i][k]) ** 2 for k in range(3)))
    return [closest(p) for p in points]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--patchseg", required=True)
    ap.add_argument("--original", required=True)
    ap.add_argument("--changed", required=True)
    ap.add_argument("--split", default="train")
    ap.add_argument("--meshes", type=int, default=4, help="first N common meshes, by name")
    ap.add_argument("--curvature-smoothing", type=float, nargs="+", default=[0.0])
    ap.add_argument("--curvature-taubin", type=int, nargs="+", default=[0])
    ap.add_argument("--normalization", default="robust")
    a = ap.parse_args()
    names = sorted(n[:-4] for n in os.listdir(os.path.join(a.changed, a.split)) if n.endswith(".obj")
                   and os.path.exists(os.path.join(a.original, a.split, n)))[:a.meshes]
    if not names:
        sys.exit(f"no mesh of {a.changed}/{a.split} is also in {a.original}/{a.split}")
    matches = {}
    for name in names:
        before = read_obj_vertices(os.path.join(a.original, a.split, name + ".obj"))
        after = read_obj_vertices(os.path.join(a.changed, a.split, name + ".obj"))
        matches[name] = nearest(after, before)
    with tempfile.TemporaryDirectory() as tmp:
        for smoothing, taubin in [(s, t) for s in a.curvature_smoothing for t in a.curvature_taubin]:
            kinds = {"wks": [], "curvature": [], "agd": []}
            for name in names:
                x0 = features(a.patchseg, os.path.join(a.original, a.split, name + ".obj"),
                              os.path.join(tmp, "a.npy"), smoothing, taubin, a.normalization)
                x1 = features(a.patchseg, os.path.join(a.changed, a.split, name + ".obj"),
                              os.path.join(tmp, "b.npy"), smoothing, taubin, a.normalization)
                diff = [[abs(r1[c] - x0[j][c]) for c in range(len(r1))] for r1, j in zip(x1, matches[name])]
                column = [sum(d[c] for d in diff) / len(diff) for c in range(len(diff[0]))]
                kinds["wks"].append(sum(column[:26]) / 26)  # WCA columns: 26 WKS, 4 curvatures, AGD
                kinds["curvature"].append(sum(column[26:30]) / 4)
                kinds["agd"].append(column[30])
            print(json.dumps({"curvature_smoothing": smoothing, "curvature_taubin": taubin, "meshes": names,
                              **{k: round(sum(v) / len(v), 4) for k, v in kinds.items()}}), flush=True)


if __name__ == "__main__":
    main()
