#!/usr/bin/env python3
"""Tests of analysis/error_plot.py on a small error CSV and synthetic octbench-bench JSON (standard library;
the plots are drawn where matplotlib is installed and left out where it is not, either way passes).

    /usr/bin/python3 tests/error_plot_test.py -v

The CSV rows are copied from results/cpu-2core/error/error-engine-80.csv
(octbench error); the benchmark labels are written as octbench-bench writes
them (harness/bench/bench_case.h caseLabel + qualityLabel, bench.cpp's
` kernel=NAME`).
1. Matching: each configuration's gpu_ms_per_frame in error_time-*.csv is
   the median of the benchmarks whose renderer, dataset, iso and knobs
   equal its own (two matching reference runs: the median of two is their
   mean, one of them without a shading key as older results are); decoys
   differing in one knob (iso_test, stackless_threshold, march_skip_empty,
   ert_alpha, alpha, shading), dataset, iso or run_type do not match;
   the double-precision row has no GPU time.
2. Summary: error_summary.md names the JSON file and its GPU on a
   "GPU source:" line, and the GPU ms column follows the matches.
3. Without --bench, the bench JSON among RESULTS' *.json is found
   (octbench_results.load_bench) and the other JSON left out.
4. Determinism: two runs give byte-identical error_time CSV and summary
   (and SVG where matplotlib is here); without matplotlib (simulated) the
   CSV is the same and the summary says the plots were skipped.
"""

import csv
import importlib.util
import io
import json
import os
import shutil
import sys
import tempfile
import unittest
from contextlib import redirect_stderr, redirect_stdout

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
_spec = importlib.util.spec_from_file_location("error_plot", os.path.join(ROOT, "analysis", "error_plot.py"))
ep = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(ep)

try:
    import matplotlib  # noqa: F401
    HAVE_MPL = True
except ImportError:
    HAVE_MPL = False

# The header and rows of results/cpu-2core/error/error-engine-80.csv (octbench error).
HEADER = ("volume,iso,config,group,renderer,precision,iso_test,stackless_threshold,march_step,march_refine,"
          "march_skip_empty,alpha,ert_alpha,width,height,angles,pixels,truth_hits,hits,hitmiss_differ,"
          "hitmiss_share,colour_rmse,colour_max,depth_mean_cells,depth_median_cells,depth_max_cells,"
          "cpu_ms_per_frame,cpu_threads,samples_per_ray,cells_per_ray,cap_hits")
ROWS = [
    "engine,80,reference,exact,reference,float,exact,,,,,1,,256,256,2,131072,15133,15133,0,0,5.69089283e-06,"
    "0.000543758273,1.9771613e-05,1.54784578e-05,0.00168083849,15.06096,2,0,0.879173279,0",
    "engine,80,reference-double,double,reference,double,exact,,,,,1,,256,256,2,131072,15133,15133,0,0,0,0,0,0,0,"
    "12.648183,2,0,0.879165649,0",
    "engine,80,reference-linear,linear,reference,float,linear,,,,,1,,256,256,2,131072,15133,15131,2,"
    "1.52587891e-05,0.00365069283,0.439492807,0.00137677307,1.54784578e-05,16.4256859,14.7256755,2,0,"
    "0.879394531,0",
    "engine,80,stackless-thesis-0.01,thesis,stackless-thesis,float,exact,0.01,,,,1,,256,256,2,131072,15133,15132,"
    "1,7.62939453e-06,0.00598598616,0.513492584,0.0122638002,1.54885223e-05,73.1500944,17.311537,2,0,0.87815094,0",
    "engine,80,march-h0.5-k4-skip,march,march,float,exact,,0.5,4,1,1,,256,256,2,131072,15133,15128,5,"
    "3.81469727e-05,0.00676312895,0.885860175,0.00257078779,2.58613941e-05,21.3564424,19.96453,2,1.89337158,0,0",
    "engine,80,ert-0.9,ert,reference,float,exact,,,,,0.3,0.9,256,256,2,131072,15133,15133,0,0,0.00540760574,"
    "0.0746861696,1.9771613e-05,1.54784578e-05,0.00168083849,33.99033,2,0,6.0275116,0",
]

CONTEXT = {"date": "2026-12-15T10:00:00+00:00", "gpu": "Test GPU H999", "gpu_cc": "9.0", "gpu_sm_count": "132",
           "cuda_driver": "13.0", "octbench_git_sha": "fedcba9876543210", "octbench_git_dirty": "0",
           "octbench_protocol": "360 frames x 1 deg about y, 10 warm-up, 1 orbit(s) per iteration"}
BENCH_NAME = "bench-error-test.json"


def label(renderer, dataset="engine", iso="80", march=None, iso_test="exact", threshold=None, alpha="1",
          ert_alpha=None, shading="lit", kernel="opaque-exact-d7-nocount"):
    """A label as octbench-bench writes it: caseLabel (marchSuffix, qualityLabel) + " kernel=NAME"
    (shading=None: as written before --shadings, no shading key)."""
    s = ("renderer={} dataset={} iso={} levels=3 threads=256 block=16x16 reg=0 schedule=blocks tree_cache=none "
         "placement=tex3d-tex2d size=256x256".format(renderer, dataset, iso))
    if march is not None:
        s += " march_step={} march_refine={} march_skip_empty={}".format(*march)
    s += " iso_test=" + iso_test
    if threshold is not None:
        s += " stackless_threshold=" + threshold
    s += " alpha=" + alpha
    if ert_alpha is not None:
        s += " ert_alpha=" + ert_alpha
    if shading is not None:
        s += " shading=" + shading
    return s + " kernel_request=auto kernel=" + kernel


def run(lbl, ms, run_type="iteration", rep=0):
    name = "fps/" + "/".join(kv.split("=", 1)[1] for kv in lbl.split()) + "/iterations:1/manual_time"
    e = {"name": name, "run_name": name, "run_type": run_type, "repetitions": 1, "threads": 1, "iterations": 1,
         "real_time": 360 * ms, "time_unit": "ms", "fps": 1000.0 / ms, "frame_ms_median": ms, "label": lbl}
    if run_type == "iteration":
        e["repetition_index"] = rep
    else:
        e["aggregate_name"] = "median"
    return e


BENCHMARKS = [
    # reference, exact, alpha 1, lit: two matches, median of two = their mean 2.5 (not 3, the upper one);
    # one label as written before --shadings (no shading key: lit by default).
    run(label("reference"), 2.0, rep=0),
    run(label("reference", shading=None), 3.0, rep=1),
    # Flat shading: not the CSV's (lit) reference.
    run(label("reference", shading="flat", kernel="opaque-exact-d7-flat-nocount"), 300.0),
    # An aggregate row: not an iteration, ignored (would move the reference's median).
    run(label("reference"), 1000.0, run_type="aggregate"),
    # reference with the linear test: reference-linear's only, not reference's.
    run(label("reference", iso_test="linear"), 7.0),
    # Another dataset, another iso: match nothing.
    run(label("reference", dataset="tooth"), 100.0),
    run(label("reference", iso="40"), 200.0),
    # stackless-thesis at 0.01 matches; 0.1 does not.
    run(label("stackless-thesis", threshold="0.01"), 4.0),
    run(label("stackless-thesis", threshold="0.1"), 40.0),
    # march h 0.5 k 4 with skip-empty matches; without does not.
    run(label("march", march=("0.5", "4", "1"), kernel="generic"), 5.0),
    run(label("march", march=("0.5", "4", "0"), kernel="generic"), 50.0),
    # Transparent alpha 0.3: ert_alpha 0.9 matches ert-0.9; 0.95 does not (nor does either match reference).
    run(label("reference", alpha="0.3", ert_alpha="0.9", kernel="transparent-d7-nocount"), 6.0),
    run(label("reference", alpha="0.3", ert_alpha="0.95", kernel="transparent-d7-nocount"), 60.0),
]
N_ITERATIONS = sum(1 for b in BENCHMARKS if b["run_type"] == "iteration")

EXPECTED_GPU_MS = {"reference": "2.5", "reference-double": "", "reference-linear": "7", "stackless-thesis-0.01": "4",
                   "march-h0.5-k4-skip": "5", "ert-0.9": "6"}


def quiet(fn, *a, **kw):
    with redirect_stdout(io.StringIO()), redirect_stderr(io.StringIO()):
        return fn(*a, **kw)


def read(path, mode="r"):
    with open(path, mode) as f:
        return f.read()


class ErrorPlot(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="error_plot_test.")
        self.results = os.path.join(self.dir, "results")
        os.makedirs(self.results)
        with open(os.path.join(self.results, "error-engine-80.csv"), "w") as f:
            f.write(HEADER + "\n" + "\n".join(ROWS) + "\n")
        bench_dir = os.path.join(self.dir, "bench")
        os.makedirs(bench_dir)
        self.json = os.path.join(bench_dir, BENCH_NAME)
        with open(self.json, "w") as f:
            json.dump({"context": CONTEXT, "benchmarks": BENCHMARKS}, f, indent=1)

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def generate(self, sub):
        out = os.path.join(self.dir, sub)
        rc = quiet(ep.main, [self.results, "--bench", self.json, "--out", out])
        self.assertEqual(rc, 0)
        return out

    def time_rows(self, out):
        with open(os.path.join(out, "error_time-engine-80.csv"), newline="") as f:
            return list(csv.DictReader(f))

    def test_fixture_header_is_the_committed_one(self):
        committed = os.path.join(ROOT, "results", "cpu-2core", "error", "error-engine-80.csv")
        if not os.path.exists(committed):
            self.skipTest("no committed " + committed)
        with open(committed) as f:
            self.assertEqual(f.readline().rstrip("\n"), HEADER)

    def test_gpu_ms_per_frame_matches(self):
        rows = self.time_rows(self.generate("out"))
        self.assertEqual([r["config"] for r in rows], list(EXPECTED_GPU_MS))
        for r in rows:
            self.assertEqual(r["gpu_ms_per_frame"], EXPECTED_GPU_MS[r["config"]], r["config"])
            self.assertEqual((r["volume"], r["iso"]), ("engine", "80"))
        by = {r["config"]: r for r in rows}
        self.assertEqual(by["reference"]["cpu_ms_per_frame"], "15.06096")
        self.assertEqual(by["march-h0.5-k4-skip"]["march_skip_empty"], "1")

    def test_bench_found_under_results(self):
        # Without --bench: the bench JSON among RESULTS' *.json; octbench error's own JSON (provenance, a label)
        # and text that is no JSON are no bench files.
        with open(os.path.join(self.results, "error-engine-80.json"), "w") as f:
            json.dump({"angles": 2, "iso": 80, "label": "renderer=reference", "provenance": {}}, f)
        with open(os.path.join(self.results, "notes.json"), "w") as f:
            f.write("not json\n")
        shutil.copy(self.json, os.path.join(self.results, BENCH_NAME))
        out = os.path.join(self.dir, "found")
        self.assertEqual(quiet(ep.main, [self.results, "--out", out]), 0)
        for r in self.time_rows(out):
            self.assertEqual(r["gpu_ms_per_frame"], EXPECTED_GPU_MS[r["config"]], r["config"])
        src = [ln for ln in read(os.path.join(out, "error_summary.md")).splitlines() if ln.startswith("GPU source:")]
        self.assertEqual(len(src), 1, src)
        self.assertIn("`" + BENCH_NAME + "`", src[0])

    def test_summary_names_the_gpu_source(self):
        text = read(os.path.join(self.generate("out"), "error_summary.md"))
        src = [ln for ln in text.splitlines() if ln.startswith("GPU source:")]
        self.assertEqual(len(src), 1, text)
        self.assertIn("`" + BENCH_NAME + "`", src[0])
        self.assertIn(CONTEXT["gpu"], src[0])
        self.assertIn("{} benchmarks".format(N_ITERATIONS), src[0])
        self.assertIn("octbench commit fedcba9", src[0])
        self.assertIn("image 256x256", src[0])
        self.assertNotIn("none (no octbench-bench results given)", text)
        table = {ln.split(" | ")[0][2:]: ln for ln in text.splitlines() if ln.startswith("| ")}
        self.assertTrue(table["reference"].endswith("| 2.500 |"), table["reference"])
        self.assertTrue(table["reference-double"].endswith("| - |"), table["reference-double"])
        self.assertTrue(table["ert-0.9"].endswith("| 6.000 |"), table["ert-0.9"])

    def test_two_runs_are_byte_identical(self):
        a, b = self.generate("out1"), self.generate("out2")
        files = ["error_time-engine-80.csv", "error_summary.md"]
        if HAVE_MPL:
            files.append("pareto-engine-80.svg")
        for f in files:
            self.assertEqual(read(os.path.join(a, f), "rb"), read(os.path.join(b, f), "rb"), f)
        self.assertEqual(os.path.exists(os.path.join(a, "pareto-engine-80.svg")), HAVE_MPL)

    def test_without_matplotlib(self):
        with_plots = self.generate("out")
        saved = ep.import_matplotlib
        ep.import_matplotlib = lambda: (None, "No module named 'matplotlib' (simulated)")
        try:
            out = self.generate("noplot")
        finally:
            ep.import_matplotlib = saved
        self.assertEqual(read(os.path.join(out, "error_time-engine-80.csv"), "rb"),
                         read(os.path.join(with_plots, "error_time-engine-80.csv"), "rb"))
        self.assertFalse(os.path.exists(os.path.join(out, "pareto-engine-80.svg")))
        self.assertIn("(plots skipped: matplotlib is missing", read(os.path.join(out, "error_summary.md")))


if __name__ == "__main__":
    unittest.main()
