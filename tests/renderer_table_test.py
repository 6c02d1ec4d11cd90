#!/usr/bin/env python3
"""Tests of analysis/renderer_table.py on synthetic octbench-bench JSON (standard library only).

One file holds dda, reference with masks off and on, and wide (always on) on
engine at 512x512 with their longest warps, and reference at 2048x2048 with a
mask build: the rows by renderer and mask setting, the ratios over reference
without masks, the longest warp only at 512x512, the masks' bytes and build
time and the tree's; with --ncu, each renderer's instructions per
traversal step beside its rows; a second file from another card is refused.
"""

import csv
import importlib.util
import json
import os
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "analysis"))
spec = importlib.util.spec_from_file_location("renderer_table", os.path.join(HERE, "..", "analysis", "renderer_table.py"))
renderer_table = importlib.util.module_from_spec(spec)
spec.loader.exec_module(renderer_table)


def bench(renderer, fps, masks="off", size="512x512", warp=100.0, mask_bytes=0, mask_ms=0.0, beam=0, tree_ms=40.0):
    label = (f"renderer={renderer} dataset=engine iso=80 levels=3 threads=256 block=16x16 reg=0 "
             f"placement=tex3d-tex2d size={size} schedule=blocks kernel_request=auto kernel=generic "
             f"iso_test=exact alpha=1 shading=lit cell_masks={masks} beam={beam}")
    return {"name": f"fps/{renderer}/engine/L3/iso80/{size}" + ("/masks" if masks == "on" else "") + (f"/beam{beam}" if beam else ""),
            "run_type": "iteration", "label": label, "fps": fps, "tile_max_us": warp, "mask_bytes": mask_bytes,
            "mask_build_ms": mask_ms, "tree_bytes": 3 * 2 ** 20, "tree_build_ms": tree_ms}


def write(d, name, gpu, benches):
    path = os.path.join(d, name)
    with open(path, "w") as f:
        json.dump({"context": {"gpu": gpu, "octbench_git_sha": "abc"}, "benchmarks": benches}, f)
    return path


class RendererTable(unittest.TestCase):
    def test_rows_ratios_and_builds(self):
        with tempfile.TemporaryDirectory() as d:
            a = write(d, "a.json", "H200", [bench("dda", 4000, warp=110), bench("reference", 5000, warp=140),
                                            bench("reference", 5500, "on", warp=130, mask_bytes=2 ** 20, mask_ms=0.05),
                                            bench("wide", 6000, "on", warp=90.5, mask_bytes=2 ** 20, mask_ms=0.05),
                                            bench("reference", 4500, warp=120, beam=8)])
            b = write(d, "b.json", "H200", [bench("reference", 1500, size="2048x2048")])
            text = renderer_table.table([a, b])
            self.assertIn("| dda | off | 0 | 4,000 (110.0), 0.80× | – |", text)
            self.assertIn("| reference | off | 0 | 5,000 (140.0), 1.00× | 1,500, 1.00× |", text)
            self.assertIn("| reference | off | 8 | 4,500 (120.0), 0.90× | – |", text)
            self.assertIn("| reference | on | 0 | 5,500 (130.0), 1.10× | – |", text)
            self.assertIn("| wide | on | 0 | 6,000 (90.5), 1.20× | – |", text)
            self.assertLess(text.index("| dda |"), text.index("| wide |"))  # the registry's order
            self.assertIn("| engine iso 80 | 3 | 3.00 | 40.0 | 1.00 | 0.05 |", text)
            c = write(d, "c.json", "H100", [bench("dda", 1)])
            with self.assertRaises(SystemExit):
                renderer_table.table([a, c])




    def test_instructions_per_step(self):
        # One renderer profiled (ncu_summary's files): 9e6 thread instructions over 100x50 rays of 3 + 2 + 1 steps.
        with tempfile.TemporaryDirectory() as d:
            a = write(d, "a.json", "H200", [bench("reference", 5000), bench("esvo", 3000),
                                            bench("reference", 5500, "on", mask_bytes=2 ** 20)])
            ncu = os.path.join(d, "ncu")
            os.mkdir(ncu)
            with open(os.path.join(ncu, "ncu-esvo-auto-raw.csv"), "w", newline="") as f:
                w = csv.writer(f, quoting=csv.QUOTE_ALL, lineterminator="\n")
                w.writerow(["ID", "Kernel Name", "smsp__thread_inst_executed.sum"])
                w.writerow(["", "", "inst"])
                w.writerow(["0", "renderKernelCapped<oct::EsvoTraversal>", "9,000,000"])
            with open(os.path.join(ncu, "ncu-esvo-auto-stats.json"), "w") as f:
                json.dump({"renderers": [{"renderer": "esvo", "width": 100, "height": 50, "cells_stepped_per_ray": 3,
                                          "nodes_entered_per_ray": 2, "macro_cells_visited_per_ray": 1}]}, f)
            text = renderer_table.table([a], ncu)
            self.assertIn("| inst/step |", text)
            self.assertIn("| esvo | off | 0 | 3,000 (100.0), 0.60× | 300 |", text)
            self.assertIn("| reference | off | 0 | 5,000 (100.0), 1.00× | – |", text)  # not profiled
            self.assertIn("| reference | on | 0 | 5,500 (100.0), 1.10× | – |", text)  # masks on: not the profile's


if __name__ == "__main__":
    unittest.main()
