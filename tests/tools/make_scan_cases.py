#!/usr/bin/env python3
"""make_scan_cases.py BODY.obj OUT_DIR SIZES: raw-scan versions of a body.

Writes OUT_DIR/<case>.obj for every case below: the body plus debris
(tiny disconnected triangles scattered around it), plus vertices in no face,
at other units of length, and meshes with no body at all. SIZES is `all` or
`small` (no case above 10,000 debris triangles or 200,000 stray points).
Every draw comes from a fixed seed, so the files repeat.
"""
import random
import sys


def read_obj(path):
    vertices, faces = [], []
    with open(path) as f:
        for line in f:
            t = line.split()
            if not t:
                continue
            if t[0] == "v":
                vertices.append(tuple(float(x) for x in t[1:4]))
            elif t[0] == "f":
                faces.append(tuple(int(x.split("/")[0]) - 1 for x in t[1:]))
    return vertices, faces


def write_obj(path, vertices, faces):
    with open(path, "w") as f:
        f.writelines("v %.17g %.17g %.17g\n" % v for v in vertices)
        f.writelines("f " + " ".join(str(i + 1) for i in face) + "\n" for face in faces)


def scattered(rng, lo, hi):
    # Around the body: its box grown by a fifth on each side.
    return tuple(a + (b - a) * rng.uniform(-0.2, 1.2) for a, b in zip(lo, hi))


def with_debris(body, count, rng, zero_area=False):
    vertices, faces = list(body[0]), list(body[1])
    lo = [min(v[i] for v in body[0]) for i in range(3)]
    hi = [max(v[i] for v in body[0]) for i in range(3)]
    size = 0.003 * max(b - a for a, b in zip(lo, hi))
    for _ in range(count):
        centre = scattered(rng, lo, hi)
        first = len(vertices)
        if zero_area:  # three points on a line
            step = tuple(rng.uniform(-size, size) for _ in range(3))
            vertices += [tuple(c + k * s for c, s in zip(centre, step)) for k in range(3)]
        else:
            vertices += [tuple(c + rng.uniform(-size, size) for c in centre) for _ in range(3)]
        faces.append((first, first + 1, first + 2))
    return vertices, faces


def with_stray(body, count, rng):
    lo = [min(v[i] for v in body[0]) for i in range(3)]
    hi = [max(v[i] for v in body[0]) for i in range(3)]
    return list(body[0]) + [scattered(rng, lo, hi) for _ in range(count)], list(body[1])


def scaled(body, factor):
    return [tuple(factor * c for c in v) for v in body[0]], list(body[1])


def main():
    body_path, out, sizes = sys.argv[1:4]
    body = read_obj(body_path)
    rng = random.Random(7)
    cases = {}
    debris_counts = [1, 9, 149, 9999] if sizes == "all" else [1, 9, 149]
    for count in debris_counts:  # 2 to 10,000 components
        cases["debris_%d" % count] = with_debris(body, count, rng)
    cases["zero_area_debris_50"] = with_debris(body, 50, rng, zero_area=True)
    stray_counts = [1, 1000, 200000, 1000000] if sizes == "all" else [1, 1000]
    for count in stray_counts:
        cases["stray_%d" % count] = with_stray(body, count, rng)
    cases["debris_149_stray_5000"] = with_stray(with_debris(body, 149, rng), 5000, rng)
    debris = cases["debris_9"]
    cases["debris_9_duplicated"] = debris[0], debris[1] + debris[1][len(body[1]):]
    for factor in (1e-6, 1e6, 1e30):
        cases["scaled_%g" % factor] = scaled(body, factor)
    tetrahedron = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)], [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]
    cases["tetrahedron_1e38"] = scaled(tetrahedron, 1e38)
    cases["tetrahedron_1e308"] = scaled(tetrahedron, 1e308)
    cases["triangle_stray_1000"] = with_stray(([(0, 0, 0), (1, 0, 0), (0, 1, 0)], [(0, 1, 2)]), 1000, rng)
    # No body: the extent overflows the largest double, forty equal pieces,
    # only faces of zero area beside stray points.
    cases["extent_overflow"] = [(-1.7e308, 0, 0), (1.7e308, 0, 0), (0, 1.7e308, 0), (0, 0, 1.7e308)], tetrahedron[1]
    pieces = [], []
    for i in range(40):
        first = len(pieces[0])
        pieces[0].extend([(2.0 * i, 0, 0), (2.0 * i + 1, 0, 0), (2.0 * i, 1, 0)])
        pieces[1].append((first, first + 1, first + 2))
    cases["forty_pieces"] = pieces
    cases["zero_area_only"] = with_stray(([(0, 0, 0), (1, 0, 0), (2, 0, 0)], [(0, 1, 2)]), 100, rng)
    for name, (vertices, faces) in cases.items():
        write_obj("%s/%s.obj" % (out, name), vertices, faces)


if __name__ == "__main__":
    main()
