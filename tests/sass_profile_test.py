#!/usr/bin/env python3
"""Tests of analysis/sass_profile.py on synthetic Nsight Compute source pages (standard library only).

    /usr/bin/python3 tests/sass_profile_test.py -v

A page as `ncu --csv --page source --print-source sass` writes it: the kernel's
name row, the header (with columns the script ignores), then instructions:
  +0x00  LDC R1, c[0x0][0x28]        warp 10  thread 320  stalls 1
  +0x10  @!P0 BRA 0x...              warp 10  thread 160  stalls 4
  +0x20  ISETP.NE.AND P0, PT, R1     warp 10  thread 160  stalls 0
  +0x30  BSYNC B0                    warp 20  thread 320  stalls 3
  +0x40  TEX.LL RZ, R8, ...          warp 20  thread 640  stalls 2
  +0x50  LOP3.LUT R10, R8, 0xff      warp 20  thread 640  stalls 10
So warp 90, thread 2240 (24.9 lanes per warp instruction), 20 samples;
control flow (BRA, BSYNC) 30 of 90 warp instructions and 7 of 20 samples;
straight runs: [+0x00 x10: 3 instructions, 5 samples], [+0x30 x20: BSYNC, a
reconvergence point, opens a run: 3 instructions, 15 samples].
"""

import csv
import importlib.util
import io
import lzma
import os
import tempfile
import unittest
from contextlib import redirect_stderr, redirect_stdout

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
_spec = importlib.util.spec_from_file_location("sass_profile", os.path.join(ROOT, "analysis", "sass_profile.py"))
sp = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(sp)

HEADER = ["Address", "Source", "Warp Stall Sampling (All Samples)", "Warp Stall Sampling (Not-issued Samples)",
          "# Samples", "Instructions Executed", "Thread Instructions Executed", "stall_wait"]
ROWS = [("0x7f0000000000", "      LDC R1, c[0x0][0x28]", 1, 10, 320),
        ("0x7f0000000010", "@!P0  BRA 0x7f0000000040", 4, 10, 160),
        ("0x7f0000000020", "      ISETP.NE.AND P0, PT, R1, RZ, PT", 0, 10, 160),
        ("0x7f0000000030", "      BSYNC B0", 3, 20, 320),
        ("0x7f0000000040", "      TEX.LL RZ, R8, R8, R12, UR4, 0x0, 2D, 0x3", 2, 20, 640),
        ("0x7f0000000050", "      LOP3.LUT R10, R8, 0xff, RZ, 0xc0, !PT", 10, 20, 640)]


def page(rows=ROWS, first="Kernel Name"):
    out = io.StringIO()
    w = csv.writer(out, quoting=csv.QUOTE_ALL, lineterminator="\n")
    w.writerow([first, "void oct::gpu::renderKernelCapped<oct::FullStackTraversal, ...>(T2)"])
    w.writerow(HEADER)
    for a, src, ss, ie, te in rows:
        w.writerow([a, src, str(ss), str(ss), str(ss), "{:,}".format(ie), "{:,}".format(te), "0"])
    return out.getvalue()


class SassProfileTest(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp()
        self.path = os.path.join(self.dir, "sass-fullstack.csv")
        with open(self.path, "w") as f:
            f.write(page())

    def test_opcodes(self):
        self.assertEqual(sp.opcode("@!P0  BRA 0x10"), "BRA")
        self.assertEqual(sp.opcode("@UPT UIADD3 UR4, UR4"), "UIADD3")
        self.assertEqual(sp.opcode("      FSETP.GEU.AND P1, PT, R8"), "FSETP")
        self.assertEqual(sp.opcode("@P5   BREAK B2"), "BREAK")

    def test_summary_by_hand(self):
        kernel, instrs = sp.load(self.path)
        self.assertIn("FullStackTraversal", kernel)
        s = sp.summary(instrs)
        self.assertEqual((s["warp"], s["thread"], s["stalls"]), (90, 2240, 20))  # thousands separators read
        self.assertAlmostEqual(s["lanes"], 2240 / 90)
        self.assertAlmostEqual(s["control_warp"], 30 / 90)
        self.assertAlmostEqual(s["control_stalls"], 7 / 20)
        self.assertEqual(sp.top_opcodes(instrs, "stalls", 2), [("LOP3", 0.5), ("BRA", 0.2)])

    def test_runs_split_at_counts_and_bsync(self):
        _, instrs = sp.load(self.path)
        r = sp.runs(instrs)
        self.assertEqual([(x["n"], x["warp"], x["stalls"]) for x in r], [(3, 10, 5), (3, 20, 15)])
        self.assertEqual(r[1]["ops"], ["BSYNC", "TEX", "LOP3"])
        # A BSYNC opens a run even where the count goes on unchanged.
        _, same = sp.load(self.path)
        for i in same:
            i["warp"] = 7
        self.assertEqual([x["n"] for x in sp.runs(same)], [3, 3])

    def test_report_and_xz_and_out(self):
        xz = os.path.join(self.dir, "sass-esvo.csv.xz")
        with lzma.open(xz, "wt") as f:
            f.write(page())
        out = os.path.join(self.dir, "p.md")
        buf = io.StringIO()
        with redirect_stdout(buf):
            self.assertEqual(sp.main([self.path, xz, "--runs", "1", "--out", out]), 0)
        text = buf.getvalue()
        self.assertIn("| fullstack | 90 | 2240 | 24.9 | 20 | 33.3% | 35.0% |", text)
        self.assertIn("| esvo | 90 | 2240 | 24.9 | 20 | 33.3% | 35.0% |", text)
        self.assertIn("run +0x00030:   3 instructions x 20, 75.0% of the samples: BSYNC TEX LOP3", text)
        with open(out) as f:
            self.assertEqual(f.read(), text)

    def test_refusals(self):
        bad = os.path.join(self.dir, "sass-bad.csv")
        with open(bad, "w") as f:
            f.write(page(first="ID"))
        empty = os.path.join(self.dir, "sass-empty.csv")
        with open(empty, "w") as f:
            f.write(page(rows=[]))
        for path, why in ((bad, "not an Nsight Compute source page"), (empty, "no instruction rows"),
                          (os.path.join(self.dir, "missing.csv"), "No such file")):
            err = io.StringIO()
            with redirect_stderr(err), redirect_stdout(io.StringIO()):
                self.assertEqual(sp.main([path]), 1)
            self.assertIn(why, err.getvalue())


if __name__ == "__main__":
    unittest.main()
