#!/usr/bin/env python3
"""Tests of analysis/scaling.py on synthetic octbench-bench JSON (standard library only).

engine at two sizes with dda, reference, fullstack and oracle, blocks
schedule, plus a persistent-schedule group and a volume at one size only: the
growth column, the fastest octree variant and its ratios, the grouping by
schedule, and the refusal of a file with no volume at two sizes are checked.
"""

import importlib.util
import json
import os
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "analysis"))
spec = importlib.util.spec_from_file_location("scaling", os.path.join(HERE, "..", "analysis", "scaling.py"))
scaling = importlib.util.module_from_spec(spec)
spec.loader.exec_module(scaling)


def bench(renderer, dataset, fps, mib, schedule="blocks"):
    label = (f"renderer={renderer} dataset={dataset} iso=80 levels=3 threads=256 block=16x16 reg=0 "
             f"schedule={schedule} tree_cache=none placement=tex3d-tex2d size=512x512 kernel_request=auto kernel=k")
    return {"name": f"fps/{renderer}/{dataset}", "run_type": "iteration", "label": label, "fps": fps,
            "volume_bytes": mib * 2**20}


def write(d, benches):
    path = os.path.join(d, "run.json")
    with open(path, "w") as f:
        json.dump({"context": {"gpu": "H100", "octbench_git_sha": "abcdef0123456"}, "benchmarks": benches}, f)
    return path


class Scaling(unittest.TestCase):
    def test_tables(self):
        with tempfile.TemporaryDirectory() as d:
            run = write(d, [
                bench("dda", "engine@1024", 500, 512), bench("dda", "engine", 4000, 8),
                bench("reference", "engine", 5000, 8), bench("reference", "engine@1024", 2500, 512),
                bench("reference", "engine@1024", 3500, 512),  # two repetitions: median 3000
                bench("fullstack", "engine", 3000, 8), bench("fullstack", "engine@1024", 2000, 512),
                bench("oracle", "engine", 25000, 8), bench("oracle", "engine@1024", 24000, 512),
                bench("dda", "engine", 4400, 8, "persistent"), bench("dda", "engine@1024", 550, 512, "persistent"),
                bench("dda", "bucky", 16000, 0.03)])
            text = scaling.report(run)
            self.assertIn("H100, commit abcdef0123", text)
            self.assertIn("| renderer | engine (8 MiB) | engine@1024 (512 MiB) | frame time engine@1024 / engine |",
                          text)
            self.assertIn("| dda | 4000 | 500 | 8.00x |", text)
            self.assertIn("| reference | 5000 | 3000 | 1.67x |", text)
            self.assertIn("| fullstack | 3000 | 2000 | 1.50x |", text)
            # at 1024 the reference is fastest: 6x the dda, 8x the oracle's frame time
            self.assertIn("| engine@1024 | 500 | reference | 3000 | 6.00x | 8.00x |", text)
            self.assertIn("| engine | 4000 | reference | 5000 | 1.25x | 5.00x |", text)
            self.assertIn("schedule persistent", text)
            self.assertIn("| dda | 4400 | 550 | 8.00x |", text)
            self.assertNotIn("bucky", text)  # one size only

    def test_refuses_a_run_without_resamplings(self):
        with tempfile.TemporaryDirectory() as d:
            run = write(d, [bench("dda", "engine", 4000, 8), bench("dda", "bucky", 16000, 0.03)])
            with self.assertRaises(SystemExit):
                scaling.report(run)


if __name__ == "__main__":
    unittest.main()
