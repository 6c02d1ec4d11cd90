#!/usr/bin/env python3
"""Tests of analysis/tile_map.py on a hand-made tile-times CSV (standard library only).

Four 8x4 tiles of a 16x8 image, one four times slower than the others: the
map's pixels, the PNG's header and size, the summary's slowest record and the
refusal of a CSV without the pixel columns are checked; and a spread launch's
records painted by their lanes' pixels.
"""

import importlib.util
import os
import struct
import sys
import tempfile
import unittest
import zlib

HERE = os.path.dirname(os.path.abspath(__file__))
spec = importlib.util.spec_from_file_location("tile_map", os.path.join(HERE, "..", "analysis", "tile_map.py"))
tile_map = importlib.util.module_from_spec(spec)
spec.loader.exec_module(tile_map)

CSV = """record,sm,block,start_ns,end_ns,cycles,x0,y0,x1,y1
0,0,0,0,1000,2000,0,0,8,4
1,1,0,0,1000,2000,8,0,16,4
2,2,1,500,4500,8000,0,4,8,8
3,0,1,1000,2000,2000,8,4,16,8
"""


def read_png(path):
    with open(path, "rb") as f:
        data = f.read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    pos, chunks = 8, {}
    while pos < len(data):
        (n,) = struct.unpack(">I", data[pos:pos + 4])
        kind = data[pos + 4:pos + 8]
        chunks.setdefault(kind, b"")
        chunks[kind] += data[pos + 8:pos + 8 + n]
        pos += 12 + n
    w, h = struct.unpack(">II", chunks[b"IHDR"][:8])
    raw = zlib.decompress(chunks[b"IDAT"])
    rows = [raw[y * (w + 1) + 1:(y + 1) * (w + 1)] for y in range(h)]
    return w, h, rows


class TileMap(unittest.TestCase):
    def test_map_and_summary(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "tiles.csv")
            with open(path, "w") as f:
                f.write(CSV)
            rows = tile_map.load(path)
            w, h, gray = tile_map.render_map(rows, "duration")
            self.assertEqual((w, h), (16, 8))
            self.assertEqual(gray[5][3], 255)           # record 2, the slowest
            self.assertEqual(gray[0][0], round(255 / 4))
            self.assertEqual(gray[7][15], round(255 / 4))
            _, _, by_end = tile_map.render_map(rows, "end")
            self.assertEqual(by_end[6][2], 255)         # record 2 also ends last
            self.assertEqual(by_end[6][10], round(255 * 2000 / 4500))
            out = os.path.join(d, "map.png")
            self.assertEqual(tile_map.main([path, "--out", out, "--top", "2"]), 0)
            pw, ph, prow = read_png(out)
            self.assertEqual((pw, ph), (16, 8))
            self.assertEqual(prow[4][0], 255)
            text = tile_map.summary(rows, 1)
            self.assertIn("span 4.5 us", text)
            self.assertIn("(0,4)-(8,8)", text)
            self.assertIn("covers 25.0% of the pixels", text)

    def test_spread_records_paint_their_lanes(self):
        # A 16x8 spread launch: n = 4 warps, record k's lanes are raster pixels k, k + 4, ..., k + 124
        # (x = k, k + 4, k + 8, k + 12 in every row), its box (k, 0)-(k + 13, 8); record 2 is the slowest.
        spread = "record,sm,block,start_ns,end_ns,cycles,x0,y0,x1,y1\n" + "".join(
            f"{k},0,0,0,{4000 if k == 2 else 1000},0,{k},0,{k + 13},8\n" for k in range(4))
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "spread.csv")
            with open(path, "w") as f:
                f.write(spread)
            rows = tile_map.load(path)
            w, h, gray = tile_map.render_map(rows, "duration", spread=True)
            self.assertEqual((w, h), (16, 8))
            for x, y in ((2, 0), (6, 3), (14, 7)):
                self.assertEqual(gray[y][x], 255, (x, y))
            for x, y in ((3, 0), (5, 3), (0, 7)):
                self.assertEqual(gray[y][x], round(255 / 4), (x, y))
            self.assertIn("covers 25.0% of the pixels", tile_map.summary(rows, 1, spread=True))
            _, _, boxes = tile_map.render_map(rows, "duration")  # as boxes: later records paint over record 2
            self.assertEqual(boxes[0][6], round(255 / 4))
            self.assertEqual(tile_map.main([path, "--spread", "--out", os.path.join(d, "m.png")]), 0)

    def test_refuses_other_files(self):
        with tempfile.TemporaryDirectory() as d:
            old = os.path.join(d, "old.csv")
            with open(old, "w") as f:
                f.write("record,sm,block,start_ns,end_ns,cycles\n0,0,0,0,1,1\n")
            self.assertEqual(tile_map.main([old]), 2)
            self.assertEqual(tile_map.main([os.path.join(d, "missing.csv")]), 2)
            empty = os.path.join(d, "empty.csv")
            with open(empty, "w") as f:
                f.write(",".join(tile_map.COLUMNS) + "\n")
            with self.assertRaises(ValueError):
                tile_map.load(empty)


if __name__ == "__main__":
    unittest.main()
