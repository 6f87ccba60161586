#!/usr/bin/env python3
"""page_colors.py PAGE.html SHOT.png LEFT,TOP,WIDTH,HEIGHT: counts, in that
box of a screenshot of a result page (the 3D view, as the page's data-view
attribute gives it), the pixels of each part colour that the page's data
lists, within 3 per channel. Prints one line per part, "label name pixels"."""

import argparse
import json
import re
import struct
import sys
import zlib


def read_png(path):
    """Width, height, channels and rows of an 8-bit RGB or RGBA PNG."""
    with open(path, "rb") as f:
        data = f.read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        sys.exit(f"{path}: not a PNG")
    at, idat = 8, b""
    while at < len(data):
        length, kind = struct.unpack(">I4s", data[at:at + 8])
        body = data[at + 8:at + 8 + length]
        if kind == b"IHDR":
            width, height, depth, color, _, _, interlace = struct.unpack(">IIBBBBB", body)
            if depth != 8 or color not in (2, 6) or interlace:
                sys.exit(f"{path}: not an 8-bit RGB(A) non-interlaced PNG")
        elif kind == b"IDAT":
            idat += body
        at += 12 + length
    channels = 3 if color == 2 else 4
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, previous = [], bytearray(stride)
    for y in range(height):
        start = y * (stride + 1)
        kind, line = raw[start], bytearray(raw[start + 1:start + 1 + stride])
        for i in range(stride):
            left = line[i - channels] if i >= channels else 0
            up = previous[i]
            corner = previous[i - channels] if i >= channels else 0
            if kind == 1:
                line[i] = (line[i] + left) & 255
            elif kind == 2:
                line[i] = (line[i] + up) & 255
            elif kind == 3:
                line[i] = (line[i] + (left + up) // 2) & 255
            elif kind == 4:
                p = left + up - corner
                pa, pb, pc = abs(p - left), abs(p - up), abs(p - corner)
                line[i] = (line[i] + (left if pa <= pb and pa <= pc else up if pb <= pc else corner)) & 255
        rows.append(line)
        previous = line
    return width, height, channels, rows


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("page")
    parser.add_argument("shot")
    parser.add_argument("box")
    args = parser.parse_args()
    with open(args.page, encoding="utf-8") as f:
        match = re.search(r'<script type="application/json" id="patchseg-data">(.*?)</script>', f.read(), re.S)
    if not match:
        sys.exit(f"{args.page}: no patchseg-data element")
    parts = json.loads(match.group(1))["parts"]
    width, height, channels, rows = read_png(args.shot)
    left, top, box_width, box_height = (int(v) for v in args.box.split(","))
    counts = [0] * len(parts)
    for row in rows[top:min(top + box_height, height)]:
        for x in range(left, min(left + box_width, width)):
            pixel = row[x * channels:x * channels + 3]
            for k, part in enumerate(parts):
                if all(abs(pixel[c] - part["color"][c]) <= 3 for c in range(3)):
                    counts[k] += 1
                    break
    for part, count in zip(parts, counts):
        print(part["label"], part["name"].replace(" ", "_"), count)


if __name__ == "__main__":
    main()
