#!/usr/bin/env python3
"""Tests of analysis/compare_runs.py on synthetic octbench-bench JSON (standard library only).

Base and new share two benchmarks (dda and reference on engine), new has one
more (fullstack): the ratios, the per-renderer geomean, the one-side-only
listing, and the refusal of two different cards are checked; and one file
compared across its schedule axis.
"""

import importlib.util
import json
import os
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
spec = importlib.util.spec_from_file_location("compare_runs", os.path.join(HERE, "..", "analysis", "compare_runs.py"))
compare_runs = importlib.util.module_from_spec(spec)
sys.path.insert(0, os.path.join(HERE, "..", "analysis"))
spec.loader.exec_module(compare_runs)


def bench(renderer, fps, regs=100, schedule="blocks", extra=""):
    label = (f"renderer={renderer} dataset=engine iso=80 levels=3 threads=256 block=16x16 reg=0 "
             f"placement=tex3d-tex2d size=512x512 schedule={schedule} kernel_request=auto kernel=generic "
             f"iso_test=exact" + extra)
    return {"name": f"fps/{renderer}/engine/L3/iso80/256thr/16x16/reg0/tex3d-tex2d/512x512", "run_type": "iteration",
            "label": label, "fps": fps, "registers": regs, "local_bytes": 0}


def write(d, name, gpu, sha, benches):
    path = os.path.join(d, name)
    with open(path, "w") as f:
        json.dump({"context": {"gpu": gpu, "octbench_git_sha": sha, "gpu_sm_count": "132"}, "benchmarks": benches},
                  f)
    return path


class CompareRuns(unittest.TestCase):
    def test_ratios_and_one_sided(self):
        with tempfile.TemporaryDirectory() as d:
            base = write(d, "base.json", "H100", "aaaaaaaaaaaa", [bench("dda", 1000), bench("dda", 1200),
                                                               bench("reference", 2000)])
            new = write(d, "new.json", "H100", "bbbbbbbbbbbb", [bench("dda", 1100), bench("reference", 3000, 90),
                                                             bench("fullstack", 500)])
            text, ratios = compare_runs.compare(base, new)
            self.assertAlmostEqual(ratios["dda"][0], 1100 / 1100)  # median of 1000 and 1200 is 1100
            self.assertAlmostEqual(ratios["reference"][0], 1.5)
            self.assertNotIn("fullstack", ratios)
            self.assertIn("| reference | engine iso 80 | 2000 | 3000 | 1.500 | 100 / 90 |", text)
            self.assertIn("| reference | 1 | 1.500 | 1.500 | 1.500 |", text)
            self.assertIn("Only in new: fullstack engine 80", text)
            self.assertIn("Base commit aaaaaaaaaa, new commit bbbbbbbbbb", text)

    def test_within_one_file_across_an_axis(self):
        with tempfile.TemporaryDirectory() as d:
            run = write(d, "run.json", "H100", "cccccccccccc",
                        [bench("dda", 1000), bench("dda", 800, schedule="spread"), bench("reference", 2000),
                         bench("reference", 3000, schedule="spread"), bench("fullstack", 500, schedule="persistent")])
            text, ratios = compare_runs.compare(run, run, compare_runs.parse_axis("schedule=blocks,spread"))
            self.assertAlmostEqual(ratios["dda"][0], 0.8)
            self.assertAlmostEqual(ratios["reference"][0], 1.5)
            self.assertNotIn("fullstack", ratios)  # persistent: on neither side
            self.assertNotIn("Only in", text)
            self.assertIn("Base: schedule=blocks; new: schedule=spread.", text)
            with self.assertRaises(SystemExit):
                compare_runs.compare(run, run, compare_runs.parse_axis("schedule=blocks,nothing"))
            for bad in ("schedule=blocks", "schedule=a,b,c", "renderer=dda,reference", "kernel=a,b", "=a,b"):
                with self.assertRaises(SystemExit):
                    compare_runs.parse_axis(bad)
            with self.assertRaises(SystemExit):  # an axis no benchmark has
                compare_runs.compare(run, run, compare_runs.parse_axis("colour=a,b"))

    def test_an_axis_only_the_labels_name(self):
        # A bench axis declared after this script (e.g. a launch knob "beam"): read from the labels, it keeps
        # its values apart and can be compared across, with no line in compare_runs.py.
        with tempfile.TemporaryDirectory() as d:
            run = write(d, "run.json", "H100", "dddddddddddd",
                        [bench("dda", 1000, extra=" beam=0"), bench("dda", 1300, extra=" beam=8"),
                         bench("reference", 2000, extra=" beam=0"), bench("reference", 2200, extra=" beam=8")])
            text, ratios = compare_runs.compare(run, run, compare_runs.parse_axis("beam=0,8"))
            self.assertAlmostEqual(ratios["dda"][0], 1.3)
            self.assertAlmostEqual(ratios["reference"][0], 1.1)
            self.assertIn("Base: beam=0; new: beam=8.", text)
            _, same = compare_runs.compare(run, run)  # without the axis: each beam is its own benchmark
            self.assertEqual(sorted(same["dda"]), [1.0, 1.0])

    def test_reads_a_file_cut_short(self):
        # Google Benchmark's layout (records at indent 4), cut inside the third
        # record as a run killed by its timeout leaves it: the first two are read.
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "cut.json")
            text = json.dumps({"context": {"gpu": "H100", "octbench_git_sha": "d", "gpu_sm_count": "132"},
                               "benchmarks": [bench("dda", 1000), bench("reference", 2000), bench("fullstack", 500)]},
                              indent=2)
            with open(path, "w") as f:
                f.write(text[:text.find("fps/fullstack") + 20])
            rows, context = compare_runs.load(path)
            self.assertEqual([r["renderer"] for r in rows], ["dda", "reference"])
            self.assertEqual(context["gpu"], "H100")
            with open(path, "w") as f:  # cut before any record closed: not a bench file
                f.write(text[:text.find("fps/dda")])
            with self.assertRaises(json.JSONDecodeError):
                compare_runs.load(path)

    def test_refuses_two_cards(self):
        with tempfile.TemporaryDirectory() as d:
            base = write(d, "base.json", "H100", "a", [bench("dda", 1000)])
            new = write(d, "new.json", "H200", "b", [bench("dda", 1000)])
            with self.assertRaises(SystemExit):
                compare_runs.compare(base, new)


if __name__ == "__main__":
    unittest.main()
