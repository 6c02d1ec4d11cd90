#!/usr/bin/env python3
"""The section of claims.md beyond the thesis (analysis/thesis/beyond.py): ratios over the best thesis variant
of each benchmark, the beam's ratio, issue 32's targets with their verdicts, and the section read from a card's
beyond/ folder of bench JSON (and its absence said as such)."""

import json
import os
import shutil
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "analysis"))

from thesis import beyond  # noqa: E402


def bench_name(renderer, dataset, size, beam):
    return "fps/{}/{}/L3/iso80/256thr/16x16/reg0/{}tex3d-tex2d/{}/iterations:1/manual_time".format(
        renderer, dataset, "beam{}/".format(beam) if beam else "", size)


def entry(renderer, dataset, size, beam, fps):
    n = bench_name(renderer, dataset, size, beam)
    return {"name": n, "run_name": n, "run_type": "iteration", "repetitions": 1, "repetition_index": 0,
            "threads": 1, "iterations": 1, "real_time": 1000.0 / fps, "time_unit": "ms", "fps": fps,
            "beam": float(beam), "label": "renderer={} dataset={} beam={} size={}".format(renderer, dataset, beam, size)}


# fps[(renderer, dataset, size, beam)]: two shipped pairs at 512^2, the two 2048^3-class volumes at 2048^2.
FPS = {
    ("dda", "engine", "512x512", 0): 4000, ("dda", "bucky", "512x512", 0): 18000,
    ("fullstack", "engine", "512x512", 0): 3000, ("fullstack", "bucky", "512x512", 0): 9000,
    ("stackless", "engine", "512x512", 0): 2700, ("stackless", "bucky", "512x512", 0): 9500,
    ("wide", "engine", "512x512", 0): 4400, ("wide", "bucky", "512x512", 0): 9900,
    ("wide", "engine", "512x512", 8): 4000, ("wide", "bucky", "512x512", 8): 9800,
    ("fullstack", "engine@2048x2048x1024", "2048x2048", 0): 440,
    ("fullstack", "aneurism@2048", "2048x2048", 0): 530,
    ("parentstore", "aneurism@2048", "2048x2048", 0): 560,
    ("wide", "engine@2048x2048x1024", "2048x2048", 0): 790,
    ("wide", "aneurism@2048", "2048x2048", 0): 780,
    ("wide", "engine@2048x2048x1024", "2048x2048", 8): 800,
    ("wide", "aneurism@2048", "2048x2048", 8): 810,
    ("reference", "engine@2048x2048x1024", "512x512", 0): 1500,
}


def as_keys(fps):
    return {(r, d, "80", s, b): f for (r, d, s, b), f in fps.items()}


class Ratios(unittest.TestCase):
    def test_over_the_best_thesis_variant_of_each_benchmark(self):
        fps = as_keys(FPS)
        over, beam = beyond.ratios(fps, "wide", False, "512x512")
        # engine: best thesis fullstack 3000; bucky: stackless 9500.
        self.assertEqual(sorted(round(x, 4) for x in over), sorted([round(4400 / 3000, 4), round(9900 / 9500, 4)]))
        self.assertEqual(sorted(round(x, 4) for x in beam), sorted([round(4000 / 4400, 4), round(9800 / 9900, 4)]))
        # aneurism@2048: parentstore (560) is the best thesis variant there.
        over, _ = beyond.ratios(fps, "wide", True, "2048x2048")
        self.assertIn(round(780 / 560, 4), [round(x, 4) for x in over])

    def test_targets_and_their_verdicts(self):
        rows = {t[0]: t for t in beyond.targets(as_keys(FPS), "NVIDIA H200")}
        wide = rows["wide ≥ 1.5× the best thesis variant, 2048², 2048³ class"]
        self.assertEqual(wide[2], beyond.NOT_MET)  # aneurism 780 / 560 = 1.39
        self.assertIn("aneurism@2048 1.39×", wide[1])
        # wide >= dda but bucky: engine 4400 >= 4000 (bucky left out although below).
        self.assertEqual(rows["wide ≥ dda at 512², every shipped pair but bucky"][2], beyond.MET)
        self.assertEqual(rows["--beam 8 never below 0.97×, shipped volumes, 512²"][2], beyond.NOT_MET)  # 0.91
        self.assertEqual(rows["--beam 8 ≥ 1.3×, every exact traversal, 2048², 2048³ class"][2], beyond.NOT_MET)
        # engine 2048x2048x1024: 2048^2 wide beam 8 800 FPS = 1.92x NanoVDB's 417 on an H200; 512^2 1500 / 951.
        nano = rows["best ≥ 3× NanoVDB, engine 2048×2048×1024, 2048×2048"]
        self.assertEqual(nano[2], beyond.NOT_MET)
        self.assertIn("wide beam 8: 800 FPS = 1.92×", nano[1])
        fast = dict(FPS)
        fast[("wide", "engine@2048x2048x1024", "2048x2048", 8)] = 1300
        fast[("wide", "aneurism@2048", "2048x2048", 0)] = 900
        rows = {t[0]: t for t in beyond.targets(as_keys(fast), "NVIDIA H200")}
        self.assertEqual(rows["best ≥ 3× NanoVDB, engine 2048×2048×1024, 2048×2048"][2], beyond.MET)
        self.assertEqual(rows["wide ≥ 1.5× the best thesis variant, 2048², 2048³ class"][2], beyond.MET)
        # Another card has no peer figure; no data is not measured.
        rows = {t[0]: t for t in beyond.targets(as_keys(FPS), "NVIDIA H100 80GB HBM3")}
        self.assertEqual(rows["best ≥ 3× NanoVDB, engine 2048×2048×1024, 512×512"][2], beyond.NOT_YET)
        self.assertTrue(all(t[2] == beyond.NOT_YET for t in beyond.targets({}, "NVIDIA H200")))


class Section(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="beyond_test.")

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def test_absent_folder_is_not_measured(self):
        self.assertIn("not measured yet", beyond.section(self.dir))

    def test_section_from_the_folder(self):
        os.makedirs(os.path.join(self.dir, "beyond"))
        with open(os.path.join(self.dir, "beyond", "bench-beyond.json"), "w") as f:
            json.dump({"context": {"gpu": "NVIDIA H200", "octbench_git_sha": "abc"},
                       "benchmarks": [entry(r, d, s, b, v) for (r, d, s, b), v in FPS.items()]}, f)
        md = beyond.section(self.dir)
        self.assertIn("`bench-beyond.json`; NVIDIA H200", md)
        self.assertIn("| wide | 1.24 (1.04–1.47) | 0.95 (0.91–0.99) |", md)
        self.assertIn("| fullstack | 0.97 (0.95–1.00) |", md)
        self.assertNotIn("| esvo |", md)  # no benchmark of it: no row
        self.assertIn("| wide ≥ 1.5× the best thesis variant, 2048², 2048³ class |", md)


if __name__ == "__main__":
    unittest.main()
