#!/usr/bin/env python3
"""Tests of analysis/thesis_tables.py (the package analysis/thesis/ over the records of
analysis/octbench_results.py) on small synthetic bench JSON (standard library;
the plot tests need matplotlib and skip without it).

    /usr/bin/python3 tests/thesis_tables_test.py -v

1. Axes: from benchmark names token by token (any order, block vs image size,
   negative isovalues, hyphenated renderers and datasets, register caps,
   placements, pre-cache), from `label` key=value pairs and from top-level
   keys (Google Benchmark's own `threads` ignored).
2. Values: the "median" aggregate when present, else the median of the
   repetitions, else the single run; errored runs dropped; renderer order.
3. Verdict rules of the claims table, each both ways.
4. Missing data: every table is written with "not measured yet"; the set of
   files does not depend on the data.
5. Determinism: two runs give identical files; --check passes on them and
   fails, naming the file, on a changed, missing or extra file; the
   committed results/*/thesis/ folders match a fresh regeneration.
"""

import copy
import io
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest
from contextlib import redirect_stderr, redirect_stdout

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "analysis"))
import occupancy as occ  # noqa: E402
import octbench_results as obr  # noqa: E402
from thesis.build import build_tables, check, generate  # noqa: E402
from thesis.claims import CLAIM_RULES, NOT_MEASURABLE  # noqa: E402
from thesis.config import CHANGED, CONFIRMED, NA, NOT_YET, REFUTED  # noqa: E402
from thesis.data import Data, renderer_order  # noqa: E402
from thesis.plots import PLOTS  # noqa: E402

try:
    import matplotlib  # noqa: F401
    HAVE_MPL = True
except ImportError:
    HAVE_MPL = False

CONTEXT = {"date": "2026-12-13T10:00:00+00:00", "gpu": "Test GPU", "gpu_cc": "9.0", "gpu_sm_count": "132",
           "cuda_driver": "13.0", "octbench_git_sha": "abcdef0123456789", "octbench_git_dirty": "0",
           "octbench_protocol": "360 frames x 1 deg about y"}


def name(renderer="dda", dataset="engine", levels=3, iso="80", block="16x16", reg=0, placement="tex3d-tex2d",
         size="512x512", extra=""):
    bx, by = (int(v) for v in block.split("x"))
    return "fps/{}/{}/L{}/iso{}/{}thr/{}/reg{}/{}/{}{}/iterations:1/manual_time".format(
        renderer, dataset, levels, iso, bx * by, block, reg, placement, size, extra)


def run(n, fps, rep=0, **counters):
    e = {"name": n, "run_name": n, "run_type": "iteration", "repetitions": 3, "repetition_index": rep,
         "threads": 1, "iterations": 1, "real_time": 1000.0 / fps, "time_unit": "ms", "fps": fps,
         "registers": 128.0, "local_bytes": 64.0, "static_smem_bytes": 0.0, "occupancy": 0.125}
    e.update(counters)
    return e


def median_agg(n, fps, **counters):
    e = run(n, fps, **counters)
    e.update({"name": n + "_median", "run_type": "aggregate", "aggregate_name": "median"})
    del e["repetition_index"]
    return e


def reps(n, values, **counters):
    """Three repetitions and Google Benchmark's mean/median/stddev aggregates."""
    out = [run(n, v, i, **counters) for i, v in enumerate(values)]
    mean = run(n, sum(values) / len(values), **counters)
    mean.update({"name": n + "_mean", "run_type": "aggregate", "aggregate_name": "mean"})
    out += [mean, median_agg(n, sorted(values)[len(values) // 2], **counters)]
    sd = run(n, 1.0)
    sd.update({"name": n + "_stddev", "run_type": "aggregate", "aggregate_name": "stddev"})
    return out + [sd]


def write_bench(folder, benchmarks, fname="bench.json", context=None):
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, fname), "w") as f:
        json.dump({"context": context or CONTEXT, "benchmarks": benchmarks}, f)


def quiet(fn, *a, **kw):
    with redirect_stdout(io.StringIO()), redirect_stderr(io.StringIO()):
        return fn(*a, **kw)


class Axes(unittest.TestCase):
    def axes(self, n, **entry):
        e = {"name": n}
        e.update(entry)
        return obr.bench_axes(e)

    def test_standard_name(self):
        a = self.axes(name())
        self.assertEqual((a["renderer"], a["dataset"], a["iso"], a["macro_levels"], a["threads"], a["block"],
                          a["reg_cap"], a["placement"], a["size"], a["precache"]),
                         ("dda", "engine", "80", 3, 256, "16x16", 0, "tex3d-tex2d", "512x512", "off"))

    def test_new_axis_values(self):
        a = self.axes(name("stackless-thesis", "engine@1024", 5, "-142", "32x32", 32, "global-linear", "2048x2048"))
        self.assertEqual((a["renderer"], a["dataset"], a["iso"], a["macro_levels"], a["threads"], a["block"],
                          a["reg_cap"], a["placement"], a["size"]),
                         ("stackless-thesis", "engine@1024", "-142", 5, 1024, "32x32", 32, "global-linear",
                          "2048x2048"))

    def test_block_and_size_by_position_not_index(self):
        # Tokens moved about: the block is next to the thread count / before reg, the size after.
        a = self.axes("fps/oracle/abdominal-standin/reg64/L2/1024x1024/iso300")
        self.assertEqual((a["renderer"], a["dataset"], a["reg_cap"], a["size"], a.get("block")),
                         ("oracle", "abdominal-standin", 64, "1024x1024", None))
        a = self.axes("fps/march/bucky/4x16/64thr/L4/512x512")
        self.assertEqual((a["block"], a["threads"], a["size"], a["macro_levels"]), ("4x16", 64, "512x512", 4))
        a = self.axes("fps/march/bucky/32x2/reg0/1024x1024")
        self.assertEqual((a["block"], a["size"]), ("32x2", "1024x1024"))
        a = self.axes("fps/march/bucky/8x8/tex3d-linear/2048x2048")
        self.assertEqual((a["block"], a["size"], a["placement"]), ("8x8", "2048x2048", "tex3d-linear"))
        a = self.axes("fps/march/bucky/16x4/1024x1024")  # no anchor: a block has at most 1024 threads
        self.assertEqual((a["block"], a["size"]), ("16x4", "1024x1024"))

    def test_precache_tokens(self):
        self.assertEqual(self.axes(name(extra="/precache3"))["precache"], "on")
        self.assertEqual(self.axes(name(extra="/precache3"))["precache_depth"], 3)
        self.assertEqual(self.axes(name(extra="/smem-off"))["precache"], "off")
        self.assertEqual(self.axes(name(extra="/noprecache"))["precache"], "off")
        self.assertEqual(self.axes(name(), label="precache=on")["precache"], "on")
        self.assertEqual(self.axes(name(), smem=1)["precache"], "on")

    def test_label_pairs(self):
        a = self.axes("fps/case7", label="renderer=skipstore dataset=engine@1024, macro_levels=4;block=8x8 "
                                         "reg_cap=64 placement=tex3d-linear size=1024x1024 iso=80")
        self.assertEqual((a["renderer"], a["dataset"], a["macro_levels"], a["block"], a["threads"], a["reg_cap"],
                          a["placement"], a["size"], a["iso"]),
                         ("skipstore", "engine@1024", 4, "8x8", 64, 64, "tex3d-linear", "1024x1024", "80"))

    def test_top_level_keys_win_and_gb_threads_is_ignored(self):
        a = self.axes(name(), renderer="reference", macro_levels=2.0, reg_cap="none", threads=1,
                      label="renderer=fullstack")
        self.assertEqual((a["renderer"], a["macro_levels"], a["reg_cap"], a["threads"], a["dataset"]),
                         ("reference", 2, 0, 256, "engine"))

    def test_renderer_order_from_the_data(self):
        self.assertEqual(renderer_order(["stackless", "oracle", "reference", "march", "dda", "fullstack"]),
                         ["dda", "reference", "fullstack", "march", "stackless", "oracle"])
        self.assertEqual(renderer_order(["b", "a"]), ["a", "b"])


class Values(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="tt_test.")

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def load(self, benchmarks, **kw):
        write_bench(self.dir, benchmarks, **kw)
        recs, files = obr.load_records(self.dir)
        return {(r["renderer"], r["dataset"]): r for r in recs}, files

    def test_median_aggregate_is_used(self):
        n = name()
        b = reps(n, [100.0, 300.0, 110.0])
        b[-2]["fps"] = 123.0  # the median aggregate, deliberately not the repetitions' median
        recs, _ = self.load(b)
        r = recs[("dda", "engine")]
        self.assertEqual(r.get("fps"), 123.0)
        self.assertEqual(r.reps, 3)
        self.assertAlmostEqual(r.spread, 2.0)

    def test_median_of_repetitions_without_aggregate(self):
        recs, _ = self.load([run(name(), v, i) for i, v in enumerate([100.0, 300.0, 110.0])])
        self.assertEqual(recs[("dda", "engine")].get("fps"), 110.0)

    def test_single_run_and_errors(self):
        bad = run(name("stackless"), 5.0)
        bad["error_occurred"] = True
        recs, _ = self.load([run(name(), 42.0), bad, {"name": "fps/x", "run_type": "aggregate",
                                                      "aggregate_name": "mean", "fps": 1.0}])
        self.assertEqual(list(recs), [("dda", "engine")])
        self.assertEqual(recs[("dda", "engine")].get("fps"), 42.0)

    def test_non_bench_json_is_skipped(self):
        os.makedirs(os.path.join(self.dir, "agreement"))
        with open(os.path.join(self.dir, "agreement", "x.json"), "w") as f:
            json.dump({"renderers": []}, f)
        recs, files = self.load([run(name(), 1.0)])
        self.assertEqual(sorted(files), ["bench.json"])

    def test_later_file_wins_for_the_same_benchmark(self):
        write_bench(self.dir, [run(name(), 10.0)], "a.json", dict(CONTEXT, date="2026-01-01"))
        write_bench(self.dir, [run(name(), 20.0)], "b.json", dict(CONTEXT, date="2025-01-01"))
        recs, _ = obr.load_records(self.dir)
        self.assertEqual([r.get("fps") for r in recs], [10.0])


def full_set(levels=(2, 3, 4), voxels=(30.0, 20.0, 10.0), stackless_fps=(100.0, 90.0, 80.0), placements=False,
             gain=0.5):
    """Two datasets, three renderers: cells stepped per level, stackless fps per level."""
    b = []
    for ds in ("engine", "tooth"):
        for i, lv in enumerate(levels):
            for rend, f in (("dda", 200.0), ("reference", 150.0), ("stackless", stackless_fps[i])):
                if lv == 3 and rend == "stackless":
                    f = 200.0 * gain
                b += reps(name(rend, ds, lv), [f, f * 1.001, f * 0.999], cells_stepped_per_ray=voxels[i],
                          macro_cells_entered_per_ray=10.0 / lv, first_entries_per_ray=10.0,
                          single_child_nodes_per_ray=1.5, nodes_entered_per_ray=12.0)
        if placements:
            for rend in ("reference", "stackless"):
                b += reps(name(rend, ds, placement="tex3d-linear"), [100.0] * 3)
    return b


class Verdicts(unittest.TestCase):
    def claims(self, benchmarks):
        d = tempfile.mkdtemp(prefix="tt_claims.")
        try:
            write_bench(d, benchmarks)
            data = Data(*obr.load_records(d))
            values = occ.load_thesis_values()
            tables = build_tables(data, values)
            rows = {r[0]: r for r in tables[-1].csv_rows}
            return rows, {t.stem: t for t in tables}
        finally:
            shutil.rmtree(d, ignore_errors=True)

    def verdict(self, benchmarks, claim):
        return self.claims(benchmarks)[0][claim][6]

    def test_voxels_within_ten_points(self):
        # L2 = 30 % of L4's cells: 70 % fewer -> confirmed; 61 % -> confirmed; 55 % -> refuted.
        self.assertEqual(self.verdict(full_set(voxels=(30.0, 50.0, 100.0)), "voxels_4_vs_2_levels"), CONFIRMED)
        self.assertEqual(self.verdict(full_set(voxels=(39.0, 50.0, 100.0)), "voxels_4_vs_2_levels"), CONFIRMED)
        self.assertEqual(self.verdict(full_set(voxels=(45.0, 50.0, 100.0)), "voxels_4_vs_2_levels"), REFUTED)

    def test_level_order(self):
        self.assertEqual(self.verdict(full_set(stackless_fps=(100.0, 90.0, 80.0), gain=0.45), "macro_level_order"),
                         CONFIRMED)
        self.assertEqual(self.verdict(full_set(stackless_fps=(80.0, 90.0, 100.0), gain=0.45), "macro_level_order"),
                         CHANGED)
        rows, _ = self.claims(full_set(stackless_fps=(80.0, 90.0, 100.0), gain=0.45))
        self.assertIn("engine: L4 > L3 > L2", rows["macro_level_order"][5])
        self.assertNotIn("tooth", rows["macro_level_order"][5])  # only the stand-in when one is measured

    def test_macro_cells_rise_as_levels_fall(self):
        self.assertEqual(self.verdict(full_set(), "macro_cell_count"), CONFIRMED)

    def test_single_child(self):
        self.assertEqual(self.verdict(full_set(), "single_child_share"), CONFIRMED)  # 15 %
        b = full_set()
        for e in b:
            e["single_child_nodes_per_ray"] = 2.5  # 25 % on average
        self.assertEqual(self.verdict(b, "single_child_share"), REFUTED)

    def test_gain(self):
        self.assertEqual(self.verdict(full_set(gain=3.3), "accelerated_gain"), CONFIRMED)
        self.assertEqual(self.verdict(full_set(gain=3.0), "accelerated_gain"), CHANGED)

    def test_index_penalty(self):
        b = full_set(placements=True)  # 2D: reference 150, stackless 100; linear: 100
        self.assertEqual(self.verdict(b, "index_2d_vs_linear"), CONFIRMED)
        for e in b:
            if "tex3d-linear" in e["name"]:
                e["fps"] = 200.0
        self.assertEqual(self.verdict(b, "index_2d_vs_linear"), CHANGED)

    def test_not_measured_and_analytic(self):
        rows, _ = self.claims([run(name(), 1.0)])
        self.assertEqual(rows["voxels_4_vs_2_levels"][6], NOT_YET)
        self.assertEqual(rows["register_cap_spills"][6], NOT_YET)
        self.assertEqual(rows["occupancy_stack_variants"][6], CONFIRMED)
        self.assertEqual(rows["stack_bytes_depth10"][6], CONFIRMED)
        self.assertEqual(rows["main_branches"][6], NA)
        values = occ.load_thesis_values()
        self.assertEqual(sorted(rows), sorted(c["id"] for c in values["claims"]))
        # Every claim has a rule or a reason it is not measurable.
        for c in values["claims"]:
            self.assertTrue(c["id"] in CLAIM_RULES or c["id"] in NOT_MEASURABLE, c["id"])

    def test_register_caps(self):
        b = full_set()
        for cap, fps, local in ((32, 50.0, 256.0), (64, 80.0, 128.0)):
            for rend in ("dda", "stackless"):
                b += reps(name(rend, "engine", reg=cap), [fps] * 3, local_bytes=local)
        rows, tables = self.claims(b)
        self.assertEqual(rows["register_cap_spills"][6], CONFIRMED)
        md = tables["table_6_2_register_caps"].markdown()
        self.assertIn("| engine | dda | 50.0 | 80.0 | 200 |", md)
        self.assertIn("cap 32 | cap 64 | cap none", md)


class Files(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="tt_files.")

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def gen(self, benchmarks, sub, plots=False):
        res = os.path.join(self.dir, sub)
        write_bench(res, benchmarks)
        out = os.path.join(res, "thesis")
        written, _ = quiet(generate, res, out, plots=plots)
        return res, out, written

    def test_missing_data_keeps_the_file_set(self):
        _, out1, w1 = self.gen([run(name(), 1.0)], "one")
        _, out2, w2 = self.gen(full_set(placements=True), "full")
        self.assertEqual(w1, w2)
        for stem in ("table_6_1_macro_levels", "table_6_2_register_caps", "table_6_3_threads_per_block",
                     "table_6_4_block_shapes", "table_6_5_precache", "table_image_size",
                     "internal_voxels_macro_levels", "internal_index_2d_vs_linear"):
            with open(os.path.join(out1, stem + ".md")) as f:
                self.assertIn("not measured yet (needs: octbench-bench", f.read(), stem)
        with open(os.path.join(out2, "table_6_1_macro_levels.md")) as f:
            text = f.read()
        self.assertNotIn("not measured yet", text)
        self.assertIn("| engine | stackless | 100 | 100 | 80.0 | — | L2 | 26 | 24 | 20 | Engine head |", text)
        self.assertIn("commit abcdef0 (clean)", text)

    def test_deterministic_and_check(self):
        res, out, written = self.gen(full_set(placements=True), "det", plots=HAVE_MPL)
        again = os.path.join(self.dir, "again")
        quiet(generate, res, again, plots=HAVE_MPL)
        for f in written:
            with open(os.path.join(out, f), "rb") as a, open(os.path.join(again, f), "rb") as b:
                self.assertEqual(a.read(), b.read(), f)
        self.assertEqual(quiet(check, res, out), 0)
        with open(os.path.join(out, "claims.csv"), "a") as f:
            f.write("x\n")
        os.remove(os.path.join(out, "table_6_6_speedup.md"))
        with open(os.path.join(out, "stray.md"), "w") as f:
            f.write("x")
        err = io.StringIO()
        with redirect_stdout(io.StringIO()), redirect_stderr(err):
            self.assertEqual(check(res, out), 1)
        self.assertIn("differs: claims.csv", err.getvalue())
        self.assertIn("missing: table_6_6_speedup.md", err.getvalue())
        self.assertIn("extra: stray.md", err.getvalue())

    @unittest.skipUnless(HAVE_MPL, "matplotlib missing (apt-get install python3-matplotlib)")
    def test_plots_are_byte_identical_svg(self):
        res, out, written = self.gen(full_set(), "plots", plots=True)
        for p in PLOTS:
            self.assertIn(p, written)
            with open(os.path.join(out, p)) as f:
                text = f.read()
            self.assertNotIn("<dc:date>", text)
        again = os.path.join(self.dir, "plots2")
        quiet(generate, res, again, plots=True)
        for p in PLOTS:
            with open(os.path.join(out, p), "rb") as a, open(os.path.join(again, p), "rb") as b:
                self.assertEqual(a.read(), b.read(), p)

    def test_cli_check_and_committed_outputs(self):
        # The committed tables match a fresh regeneration (plots too where matplotlib is here).
        results = os.path.join(ROOT, "results")
        cards = sorted(c for c in os.listdir(results) if os.path.isdir(os.path.join(results, c, "thesis")))
        self.assertTrue(cards, "no results/<card>/thesis folder")
        # An earlier run kept whole in results/<card>/run-<commit>/ (results/README.md) has its own thesis/.
        cards += sorted(os.path.join(c, r) for c in os.listdir(results) if os.path.isdir(os.path.join(results, c))
                        for r in os.listdir(os.path.join(results, c))
                        if r.startswith("run-") and os.path.isdir(os.path.join(results, c, r, "thesis")))
        for c in cards:
            p = subprocess.run([sys.executable, os.path.join(ROOT, "analysis", "thesis_tables.py"),
                                os.path.join(results, c), "--check"], capture_output=True, text=True)
            self.assertEqual(p.returncode, 0, p.stdout + p.stderr)


if __name__ == "__main__":
    unittest.main()
