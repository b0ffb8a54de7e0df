#!/usr/bin/env python3
"""Rasterise hand-drawn room polygons into the label image `placelearn places --truth` reads.

Usage, from the repository root:

    python3 tools/rasterise_rooms.py configs/maps/willow-full-rooms.toml

The TOML file names the map image (`map`, relative to the TOML file), the label image to write
(`labels`, a PNG, relative to the TOML file) and the free-pixel threshold (`free_min`: a pixel
is free when its grey value is at least this), then one `[[room]]` table per room, in label
order (label k = the k-th room):

    [[room]]
    name = "office-n1"
    rects = [[92, 40, 123, 80]]            # [col0, row0, col1, row1], pixel edges, any number
    polygons = [[[10, 20], [30, 20], [30, 40]]]   # vertices (col, row), pixel edges, any number

Coordinates are those of the map image: column from the left edge, row from the top edge,
pixel k spanning [k, k + 1). A pixel belongs to a shape when its centre lies inside it
(even-odd rule). Rooms are painted in file order, a later room over an earlier one, and only
on free pixels of the map: walls, clutter and unknown space stay 0 (no room), so shapes may be
drawn through walls.

Output: an 8-bit greyscale PNG of the map's size (the grey value is the label). With
`--overlay FILE.png` also an RGB image of the map with each room tinted, to check the drawing
by eye. Standard library only (tomllib needs Python 3.11).
"""

import argparse
import struct
import sys
import tomllib
import zlib
from pathlib import Path


def read_pgm(path):
    """(width, height, bytes) of a binary (P5) 8-bit PGM."""
    data = Path(path).read_bytes()
    fields = []
    i = 0
    while len(fields) < 4:
        while data[i : i + 1].isspace():
            i += 1
        if data[i : i + 1] == b"#":
            while data[i : i + 1] not in (b"\n", b""):
                i += 1
            continue
        j = i
        while not data[j : j + 1].isspace():
            j += 1
        fields.append(data[i:j])
        i = j
    if fields[0] != b"P5" or int(fields[3]) > 255:
        sys.exit(f"{path}: not an 8-bit binary PGM (P5)")
    w, h = int(fields[1]), int(fields[2])
    pixels = data[i + 1 : i + 1 + w * h]
    if len(pixels) != w * h:
        sys.exit(f"{path}: {len(pixels)} pixels for {w} x {h}")
    return w, h, pixels


def write_png(path, w, h, rows, colour):
    """Writes `rows` (bytes per row) as an 8-bit grey (colour False) or RGB PNG."""

    def chunk(kind, body):
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))

    raw = b"".join(b"\x00" + r for r in rows)
    header = struct.pack(">IIBBBBB", w, h, 8, 2 if colour else 0, 0, 0, 0)
    Path(path).write_bytes(
        b"\x89PNG\r\n\x1a\n"
        + chunk(b"IHDR", header)
        + chunk(b"IDAT", zlib.compress(raw, 9))
        + chunk(b"IEND", b"")
    )


def inside(poly, x, y):
    """Even-odd test of the point (x, y) against the polygon `poly`."""
    hit = False
    n = len(poly)
    for k in range(n):
        (x0, y0), (x1, y1) = poly[k], poly[(k + 1) % n]
        if (y0 > y) != (y1 > y) and x < x0 + (y - y0) * (x1 - x0) / (y1 - y0):
            hit = not hit
    return hit


def shapes(room):
    """The room's polygons, its rectangles as four-vertex polygons."""
    out = [list(map(tuple, p)) for p in room.get("polygons", [])]
    for c0, r0, c1, r1 in room.get("rects", []):
        if not (c0 < c1 and r0 < r1):
            sys.exit(f"room {room['name']}: rectangle {[c0, r0, c1, r1]} is empty")
        out.append([(c0, r0), (c1, r0), (c1, r1), (c0, r1)])
    if not out:
        sys.exit(f"room {room['name']}: no rects and no polygons")
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("rooms", help="the rooms' TOML file")
    ap.add_argument("--overlay", help="also write the map with the rooms tinted (PNG)")
    args = ap.parse_args()
    spec_path = Path(args.rooms)
    spec = tomllib.loads(spec_path.read_text())
    base = spec_path.parent
    w, h, grey = read_pgm(base / spec["map"])
    free_min = spec["free_min"]
    rooms = spec["room"]
    if len(rooms) > 255:
        sys.exit(f"{len(rooms)} rooms: an 8-bit label image holds at most 255")
    names = [r["name"] for r in rooms]
    if len(set(names)) != len(names):
        sys.exit("room names must be distinct")
    labels = bytearray(w * h)
    for k, room in enumerate(rooms, start=1):
        for poly in shapes(room):
            cols = [p[0] for p in poly]
            rows = [p[1] for p in poly]
            for r in range(max(0, int(min(rows))), min(h, int(max(rows)) + 1)):
                for c in range(max(0, int(min(cols))), min(w, int(max(cols)) + 1)):
                    if grey[r * w + c] >= free_min and inside(poly, c + 0.5, r + 0.5):
                        labels[r * w + c] = k
    for k, name in enumerate(names, start=1):
        if k not in labels:
            sys.exit(f"room {name} covers no free pixel (or is painted over entirely)")
    out = base / spec["labels"]
    write_png(out, w, h, [bytes(labels[r * w : (r + 1) * w]) for r in range(h)], False)
    print(f"{out}: {len(rooms)} rooms, {sum(1 for v in labels if v)} labelled pixels")
    if args.overlay:
        rows = []
        for r in range(h):
            row = bytearray()
            for c in range(w):
                k = labels[r * w + c]
                g = grey[r * w + c]
                if k:
                    # A colour per label from a fixed hash; the map's grey darkens it.
                    hue = (k * 2654435761) & 0xFFFFFF
                    rgb = [(hue >> s) & 0xFF for s in (16, 8, 0)]
                    row += bytes(min(255, 80 + v * 175 // 255) for v in rgb)
                else:
                    row += bytes((g, g, g))
            rows.append(bytes(row))
        write_png(args.overlay, w, h, rows, True)
        print(f"{args.overlay}: overlay")


if __name__ == "__main__":
    main()
