#!/usr/bin/env python3
"""Where on the screen a launch spends its time: a map of the launch timeline.

    analysis/tile_map.py TILES.csv [--out map.png] [--metric duration|end] [--top 10] [--spread]

TILES.csv is what `octbench render --device gpu --tile-times` writes: one row
per warp (blocks schedule) or 8x4 tile (persistent schedule) with its SM,
start and end (ns from the launch's first start) and its pixels x0, y0, x1,
y1 (harness/record/tile_times.h). The map paints every record's pixels by its
duration (default) or by when it ended (`end`: what the frame waits for),
black = 0, white = the largest; the image is as large as the records cover.
Printed: the span, the slowest records with their pixels and SM, and how much
of the image the slowest tenth of the records cover. A warp's pixels are its
bounding box: with a block width that neither divides 32 nor is a multiple
of it (e.g. 24), neighbouring warps' boxes overlap, later rows paint over
earlier ones and the coverage counts the shared pixels twice. With --spread
(a `--schedule spread` launch, whose records' boxes only bound 32 scattered
pixels) each record k paints its own pixels instead: raster pixels k + l * n,
l < 32, n = ceil(width * height / 32) (gpu/launch_config.h spreadPixel), the
image being as large as the boxes cover. Standard library only (the PNG is
written with zlib).
"""

import argparse
import csv
import struct
import sys
import zlib

COLUMNS = ("record", "sm", "block", "start_ns", "end_ns", "cycles", "x0", "y0", "x1", "y1")


def load(path):
    """The records as dicts of ints; raises ValueError on a file of another layout."""
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        missing = [c for c in COLUMNS if c not in (reader.fieldnames or [])]
        if missing:
            raise ValueError(f"{path}: not an octbench tile-times CSV (missing {', '.join(missing)}); "
                             "files written before the pixel columns existed cannot be mapped")
        rows = [{c: int(r[c]) for c in COLUMNS} for r in reader]
    if not rows:
        raise ValueError(f"{path}: no records")
    for r in rows:
        if r["end_ns"] < r["start_ns"]:
            raise ValueError(f"{path}: record {r['record']} ends before it starts")
        r["duration_ns"] = r["end_ns"] - r["start_ns"]
    return rows


def png(path, width, height, gray):
    """An 8-bit grayscale PNG of gray[y][x] (0..255)."""
    raw = b"".join(b"\0" + bytes(row) for row in gray)

    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xffffffff)

    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n")
        f.write(chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)))
        f.write(chunk(b"IDAT", zlib.compress(raw, 9)))
        f.write(chunk(b"IEND", b""))


def image_size(rows):
    return max(r["x1"] for r in rows), max(r["y1"] for r in rows)


def pixels(r, spread=None):
    """The (x, y) a record stands for: its box, or with spread = (width, height) its lanes' pixels."""
    if spread is None:
        return [(x, y) for y in range(r["y0"], r["y1"]) for x in range(r["x0"], r["x1"])]
    w, h = spread
    n = (w * h + 31) // 32
    k = r["record"]
    return [(p % w, p // w) for p in range(k, w * h, n)][:32] if k < n else []


def render_map(rows, metric, spread=False):
    """gray[y][x] for the records' pixels; pixels no record covers stay 0."""
    width, height = image_size(rows)
    key = "duration_ns" if metric == "duration" else "end_ns"
    top = max(r[key] for r in rows) or 1
    gray = [[0] * width for _ in range(height)]
    for r in rows:
        v = min(255, round(255 * r[key] / top))
        for x, y in pixels(r, (width, height) if spread else None):
            gray[y][x] = v
    return width, height, gray


def summary(rows, top, spread=False):
    span = max(r["end_ns"] for r in rows) - min(r["start_ns"] for r in rows)
    size = image_size(rows) if spread else None
    area = sum(len(pixels(r, size)) for r in rows) or 1
    slow = sorted(rows, key=lambda r: -r["duration_ns"])
    tenth = slow[:max(1, len(slow) // 10)]
    tenth_area = sum(len(pixels(r, size)) for r in tenth)
    lines = [f"{len(rows)} records, span {span / 1000:.1f} us; the slowest tenth ({len(tenth)} records) "
             f"covers {100 * tenth_area / area:.1f}% of the pixels and takes "
             f"{100 * sum(r['duration_ns'] for r in tenth) / max(1, sum(r['duration_ns'] for r in rows)):.1f}% "
             "of the records' summed time",
             "record  pixels (x0,y0)-(x1,y1)   sm  duration us  share of span"]
    for r in slow[:top]:
        lines.append(f"{r['record']:6d}  ({r['x0']},{r['y0']})-({r['x1']},{r['y1']})".ljust(33) +
                     f"{r['sm']:4d}  {r['duration_ns'] / 1000:11.1f}  {r['duration_ns'] / max(1, span):13.2f}")
    return "\n".join(lines)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("csv", help="tile-times CSV from octbench render --tile-times")
    ap.add_argument("--out", help="PNG map to write (default: none, the summary only)")
    ap.add_argument("--metric", choices=("duration", "end"), default="duration",
                    help="what the map's brightness shows (default duration)")
    ap.add_argument("--top", type=int, default=10, help="slowest records to list (default 10)")
    ap.add_argument("--spread", action="store_true",
                    help="the CSV is of a --schedule spread launch: paint each record's 32 pixels, not its box")
    a = ap.parse_args(argv)
    try:
        rows = load(a.csv)
    except (OSError, ValueError) as e:
        print(f"tile_map: {e}", file=sys.stderr)
        return 2
    print(summary(rows, a.top, a.spread))
    if a.out:
        width, height, gray = render_map(rows, a.metric, a.spread)
        png(a.out, width, height, gray)
        print(f"wrote {a.out} ({width}x{height}, {a.metric})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
