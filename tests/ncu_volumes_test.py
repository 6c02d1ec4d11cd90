#!/usr/bin/env python3
"""Tests of analysis/ncu_volumes.py on synthetic Nsight Compute exports (standard library only).

    /usr/bin/python3 tests/ncu_volumes_test.py -v

The folder mimics scripts/device_sweeps.sh's stage `ncuvol`: five pairs
(engine:80, cranium:-142, headsq:500, headsq:1150, bonsai:40) x two kernel
requests, each raw page with a units row, quoted thousands separators and a
row per kernel, 1000 rays (40 x 25) per frame:
  engine 80       dda: 1,000,000 / 1,250,000 thread inst over nodes 2 +
                  macro 3 + cells 5 steps (100.00 / 125.00 per traversal
                  step, 200.00 / 250.00 per cell step), 90 us (usecond) /
                  0.12 msecond; stackless-thesis (oct:: namespaces) profiled
                  twice in auto (IDs 1 and 4: the second used), dda four
                  times in generic (as render launches it: the second used,
                  no note); oracle in the
                  stats but not in the auto profile (the log's ==ERROR==);
                  an oracleHintsKernel row (no traversal) in generic
  cranium -142    the auto run fell back to the generic kernel (the stats'
                  kernel_specialised false): out of the summary, listed
  headsq 500/1150 sorted by iso as a number; ratios 1.2 / 0.9 and 1.0 / 0.5
  bonsai 40       auto failed: empty raw csv, no stats, ==ERROR== in the log
1. The CSV's figures against hand-computed values (per-step formulas, unit
   conversion, SMs busy, zero counters empty), the row order.
2. Kernel names to renderers (every traversal, namespaces, mangled, none).
3. The per-renderer tables and the summary (geomean 0.965 and 0.711 over
   three pairs, not four; min, max), the missing section and the notes.
4. The GPU from the raw page, else the stats; two runs byte-identical (also
   into another --out); the error exits.
"""

import csv
import importlib.util
import json
import os
import shutil
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
_spec = importlib.util.spec_from_file_location("ncu_volumes", os.path.join(ROOT, "analysis", "ncu_volumes.py"))
nv = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(nv)
# The Nsight summary's test helpers: quiet (a main's rc and stderr) and read.
_tspec = importlib.util.spec_from_file_location("ncu_summary_test", os.path.join(ROOT, "tests", "ncu_summary_test.py"))
_nst = importlib.util.module_from_spec(_tspec)
_tspec.loader.exec_module(_nst)
quiet, read = _nst.quiet, _nst.read

IDENT = ["ID", "Process ID", "Process Name", "Host Name", "Kernel Name", "Context", "Stream", "Block Size",
         "Grid Size", "Device", "CC"]
METRIC_COLS = ["device__attribute_display_name", "gpu__time_duration.sum", "smsp__thread_inst_executed.sum",
               "smsp__inst_executed.sum", "sm__cycles_active.avg", "sm__cycles_elapsed.avg",
               "launch__registers_per_thread"]
SCENE_SPEC = "Scene<TexVolumeView<unsigned char>, TexOctreeView<unsigned char>, KernelSpec<1, 1, 7, 0, 0, 1>>"
SCENE_GEN = "Scene<TexVolumeView<unsigned char>, TexOctreeView<unsigned char>, KernelSpec<0, 0, 10, 1, 0, 0>>"
TRAV = {"dda": "DdaTraversal", "stackless-thesis": "StacklessThesisTraversal", "oracle": "OracleTraversal"}


def kname(renderer, specialised):
    ns = "oct::" if renderer == "stackless-thesis" else ""
    t = ns + TRAV[renderer]
    if specialised:
        return (f"void {ns + 'gpu::' if ns else ''}renderKernelCapped<{t}, {SCENE_SPEC}, 128>"
                "(T2, float4 *, unsigned long long *, TileTime *)")
    return f"void renderKernel<{t}, {SCENE_GEN}, 0>(T2, float4 *, unsigned long long *, TileTime *)"


def write_raw(path, rows, dur_unit="usecond", gpu="Test GPU X1 (0)"):
    """rows = [(ID, kernel name, duration, thread inst, warp inst, active, elapsed, registers)] as text."""
    cols = METRIC_COLS if gpu is not None else METRIC_COLS[1:]
    with open(path, "w", newline="") as f:
        w = csv.writer(f, quoting=csv.QUOTE_ALL, lineterminator="\n")
        w.writerow(IDENT + cols)
        units = ["", dur_unit, "inst", "inst", "cycle", "cycle", "register/thread"]
        w.writerow([""] * len(IDENT) + (units if gpu is not None else units[1:]))
        for kid, kernel, *vals in rows:
            ident = [kid, "4242", "octbench", "127.0.0.1", kernel, "1", "7", "(16, 16, 1)", "(3, 2, 1)", "0", "9.0"]
            w.writerow(ident + ([gpu] if gpu is not None else []) + list(vals))


def entry(renderer, specialised, per_ray):
    full = {k: 0.0 for k in ("cells_stepped", "iso_tests", "macro_cells_visited", "macro_cells_entered",
                             "nodes_entered", "samples")}
    full.update(per_ray)
    return {"renderer": renderer, "device": "gpu", "width": 40, "height": 25, "iso": 80.0, "angle": 0.0,
            "macro_levels": 3, "gpu": "Stats GPU", "kernel": "opaque-exact-d7-nocount" if specialised else "generic",
            "kernel_specialised": specialised, "per_ray": full}


def write_json(path, j):
    with open(path, "w") as f:
        json.dump(j, f, indent=2)


STEPS = {"cells_stepped": 5.0, "nodes_entered": 2.0, "macro_cells_visited": 3.0}  # 10 steps per ray
ORACLE_STEPS = {"cells_stepped": 0.0, "nodes_entered": 0.0, "macro_cells_visited": 2.0}
# (pair, request) -> dda (duration us, thread inst) as text; ratios auto / generic below.
# Auto in usecond, generic in msecond.
DDA = {("engine", "80"): (("90", "1,000,000"), ("0.12", "1,250,000")),          # 0.75, 0.8
       ("headsq", "500"): (("60", "1,800,000"), ("0.05", "2,000,000")),         # 1.2, 0.9
       ("headsq", "1150"): (("40", "500,000"), ("0.04", "1,000,000")),          # 1.0, 0.5
       ("cranium", "-142"): (("100", "3,000,000"), ("0.1", "3,000,000"))}       # fell back: left out


def build(d):
    for (name, iso), (auto, generic) in DDA.items():
        for k, (dur, ti) in (("auto", auto), ("generic", generic)):
            spec = k == "auto" and name != "cranium"
            stem = os.path.join(d, f"ncuvol-{name}-{iso}-{k}")
            act = "800" if k == "auto" else "700"
            rows = [("0", kname("dda", spec), dur, ti, "40,000", act, "1,000", "107" if spec else "96")]
            if name == "engine" and k == "generic":  # dda as render launches it: 4 times, the second used
                bogus = ("1", "9,999,999", "1", "1", "1,000", "1")
                rows = [("0", kname("dda", spec)) + bogus, ("3",) + rows[0][1:], ("5", kname("dda", spec)) + bogus,
                        ("7", kname("dda", spec)) + bogus]
            if name == "engine" and k == "auto":  # stackless-thesis twice (the second used); no oracle
                rows += [("1", kname("stackless-thesis", True), "99", "9,999,999", "1", "1", "1,000", "1"),
                         ("4", kname("stackless-thesis", True), "30", "600,000", "20,000", "500", "1,000", "120")]
            else:
                rows += [("1", kname("stackless-thesis", spec), "30" if k == "auto" else "0.03",
                          "600,000", "20,000", "500", "1,000", "120")]
                rows += [("2", kname("oracle", spec), "20" if k == "auto" else "0.02",
                          "400,000", "20,000", "900", "1,000", "80")]
            if name == "engine" and k == "generic":
                rows.append(("9", "oracleHintsKernel(Scene<TexVolumeView<unsigned char>>, unsigned int *)",
                             "1", "1", "1", "1", "1", "16"))
            write_raw(stem + "-raw.csv", rows, "usecond" if k == "auto" else "msecond")
            write_json(stem + "-stats.json", {
                "volume": f"/tmp/host/.device/data/{name}.nrrd", "provenance": {"gpu": "Stats GPU"},
                "renderers": [entry("dda", spec, STEPS), entry("stackless-thesis", spec, STEPS),
                              entry("oracle", spec, ORACLE_STEPS)]})
            with open(stem + ".log", "w") as f:
                f.write("==PROF== Connected to process 4242\n")
                if name == "engine" and k == "auto":
                    f.write("==ERROR== Failed to profile \"renderKernelCapped\" in process 4242\n"
                            "==ERROR== a second error\n")
    # bonsai 40: generic fine, auto failed.
    write_raw(os.path.join(d, "ncuvol-bonsai-40-generic-raw.csv"),
              [("0", kname("dda", False), "10", "100,000", "4,000", "500", "1,000", "96")])
    write_json(os.path.join(d, "ncuvol-bonsai-40-generic-stats.json"),
               {"renderers": [entry("dda", False, STEPS)]})
    open(os.path.join(d, "ncuvol-bonsai-40-auto-raw.csv"), "w").close()
    with open(os.path.join(d, "ncuvol-bonsai-40-auto.log"), "w") as f:
        f.write("==ERROR== The application returned an error code (1).\n")


class NcuVolumesTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="ncu_volumes_test.")
        cls.d = os.path.join(cls.tmp, "ncuvol")
        os.makedirs(cls.d)
        build(cls.d)
        cls.rc, _ = quiet(nv.main, [cls.d])
        with open(os.path.join(cls.d, "ncu_volumes.csv"), newline="") as f:
            cls.rows = list(csv.DictReader(f))
        cls.md = read(os.path.join(cls.d, "ncu_volumes.md"))
        cls.by = {(r["volume"], r["iso"], r["renderer"], r["kernel_request"]): r for r in cls.rows}

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def check(self, key, expected):
        row = self.by[key]
        for col, want in expected.items():
            self.assertEqual(row[col], want, f"{key} {col}")

    def test_order(self):
        self.assertEqual(self.rc, 0)
        with open(os.path.join(self.d, "ncu_volumes.csv"), newline="") as f:
            self.assertEqual(next(csv.reader(f)), nv.CSV_COLUMNS)
        pairs = list(dict.fromkeys((r["volume"], r["iso"]) for r in self.rows))
        self.assertEqual(pairs, [("bonsai", "40"), ("cranium", "-142"), ("engine", "80"), ("headsq", "500"),
                                 ("headsq", "1150")])
        self.assertEqual([(r["renderer"], r["kernel_request"]) for r in self.rows[:6]],
                         [("dda", "auto"), ("dda", "generic"), ("stackless-thesis", "auto"),
                          ("stackless-thesis", "generic"), ("oracle", "auto"), ("oracle", "generic")])
        self.assertEqual(len(self.rows), 5 * 3 * 2)

    def test_figures(self):
        # 1,000,000 / (1000 rays * (2 + 3 + 5)) = 100.00; / (1000 * 5) = 200.00; 800 / 1000 SMs busy.
        self.check(("engine", "80", "dda", "auto"), {
            "status": "ok", "octbench_kernel": "opaque-exact-d7-nocount", "kernel_specialised": "yes",
            "cuda_kernel": "renderKernelCapped", "kernel_id": "0", "duration_us": "90.00", "thread_inst": "1000000",
            "warp_inst": "40000", "active_threads_per_warp": "25.00", "registers_per_thread": "107",
            "sm_busy_share": "0.800", "rays": "1000", "cells_stepped_per_ray": "5.0000",
            "nodes_entered_per_ray": "2.0000", "macro_cells_visited_per_ray": "3.0000",
            "inst_per_cell_step": "200.00", "inst_per_traversal_step": "100.00", "notes": ""})
        # 0.12 msecond = 120 us; 1,250,000 / 10,000 = 125.00.
        self.check(("engine", "80", "dda", "generic"), {
            "status": "ok", "octbench_kernel": "generic", "kernel_specialised": "no", "cuda_kernel": "renderKernel",
            "duration_us": "120.00", "thread_inst": "1250000", "registers_per_thread": "96", "sm_busy_share": "0.700",
            "inst_per_cell_step": "250.00", "inst_per_traversal_step": "125.00", "notes": ""})
        # cells_stepped 0: no figure per cell step; 400,000 / (1000 * 2) = 200.00; 0.02 msecond = 20 us.
        self.check(("headsq", "1150", "oracle", "generic"), {
            "status": "ok", "duration_us": "20.00", "thread_inst": "400000", "sm_busy_share": "0.900",
            "inst_per_cell_step": "", "inst_per_traversal_step": "200.00"})

    def test_duplicate_and_fallback(self):
        self.check(("engine", "80", "dda", "generic"), {
            "status": "ok", "kernel_id": "3", "thread_inst": "1250000", "notes": ""})
        self.check(("engine", "80", "stackless-thesis", "auto"), {
            "status": "ok", "kernel_id": "4", "duration_us": "30.00", "thread_inst": "600000",
            "registers_per_thread": "120", "inst_per_traversal_step": "60.00", "inst_per_cell_step": "120.00",
            "notes": "2 kernels profiled (IDs 1, 4), the second used"})
        self.check(("cranium", "-142", "dda", "auto"), {
            "status": "ok", "octbench_kernel": "generic", "kernel_specialised": "no", "cuda_kernel": "renderKernel",
            "duration_us": "100.00", "inst_per_traversal_step": "300.00"})

    def test_missing(self):
        self.check(("engine", "80", "oracle", "auto"), {
            "status": "missing", "kernel_id": "", "duration_us": "", "thread_inst": "", "kernel_specialised": "yes",
            "inst_per_traversal_step": "",
            "notes": "not profiled; log: ==ERROR== Failed to profile \"renderKernelCapped\" in process 4242"})
        self.check(("bonsai", "40", "dda", "auto"), {
            "status": "missing", "octbench_kernel": "", "kernel_specialised": "",
            "notes": "raw csv empty; stats missing; log: ==ERROR== The application returned an error code (1)."})
        self.check(("bonsai", "40", "oracle", "generic"), {
            "status": "missing", "notes": "not profiled; stats hold no entry for oracle"})
        section = self.md.split("## Missing\n", 1)[1]
        self.assertIn("- engine 80 oracle auto: not profiled; log: ==ERROR== Failed to profile", section)
        self.assertIn("- bonsai 40 dda auto: raw csv empty; stats missing; log: ==ERROR== The application "
                      "returned an error code (1).\n", section)
        self.assertIn("- engine 80 stackless-thesis auto (ok): 2 kernels profiled (IDs 1, 4), the second used\n",
                      section)
        self.assertIn("- engine 80 generic: kernel oracleHintsKernel (ID 9) has no traversal, left out\n", section)
        self.assertNotIn("- engine 80 dda", section)

    def test_kernel_mapping(self):
        for trav, r in [("DdaTraversal", "dda"), ("ReferenceTraversal", "reference"),
                        ("FullStackTraversal", "fullstack"), ("ParentStoreTraversal", "parentstore"),
                        ("SkipStoreTraversal", "skipstore"), ("StacklessTraversal", "stackless"),
                        ("StacklessThesisTraversal", "stackless-thesis"), ("MarchTraversal", "march"),
                        ("OracleTraversal", "oracle")]:
            spec = f"void renderKernelCapped<{trav}, {SCENE_SPEC}, 128>(T2, float4 *, unsigned long long *)"
            gen = f"void oct::gpu::renderKernel<oct::{trav}, {SCENE_GEN}, 0>(T2, float4 *, unsigned long long *)"
            mangled = f"_ZN3oct3gpu18renderKernelCappedINS_{len(trav)}{trav}ENS0_5SceneIhEELi128EEEvT0_"
            for name in (spec, gen, mangled):
                self.assertEqual(nv.renderer_of(name), (r, trav), name)
        self.assertEqual(nv.renderer_of("void renderKernel<(anonymous namespace)::FooBarTraversal, S, 0>(T2)"),
                         ("foo-bar", "FooBarTraversal"))
        self.assertEqual(nv.renderer_of("oracleHintsKernel(Scene<TexVolumeView<unsigned char>>, unsigned int *)"),
                         (None, None))
        self.assertEqual(nv.renderer_of(""), (None, None))

    def test_renderer_table(self):
        self.assertIn("| engine | 80 | 125.00 | 100.00 | 0.800 | 250.00 | 200.00 | 120.00 | 90.00 | 0.750 | 96 | 107 "
                      "| 0.700 | 0.800 | yes |\n", self.md)
        self.assertIn("| headsq | 500 | 200.00 | 180.00 | 0.900 | 400.00 | 360.00 | 50.00 | 60.00 | 1.200 | 96 | 107 "
                      "| 0.700 | 0.800 | yes |\n", self.md)
        self.assertIn("| cranium | -142 | 300.00 | 300.00 | 1.000 | 600.00 | 600.00 | 100.00 | 100.00 | 1.000 | 96 | "
                      "96 | 0.700 | 0.800 | no |\n", self.md)
        self.assertIn("| bonsai | 40 | 10.00 | - | - | 20.00 | - | 10.00 | - | - | 96 | - | 0.500 | - | - |\n", self.md)
        dda = self.md.split("## dda\n", 1)[1].split("\n## ", 1)[0]
        order = [dda.index(f"| {n} | {i} |") for n, i in (("bonsai", "40"), ("cranium", "-142"), ("engine", "80"),
                                                           ("headsq", "500"), ("headsq", "1150"))]
        self.assertEqual(order, sorted(order))
        self.assertLess(self.md.index("## dda\n"), self.md.index("## stackless-thesis\n"))
        self.assertLess(self.md.index("## stackless-thesis\n"), self.md.index("## oracle\n"))
        self.assertIn("- inst / traversal step = thread_inst / (rays x (nodes_entered + macro_cells_visited + "
                      "cells_stepped))", self.md)

    def test_summary(self):
        s = self.md.split("## Summary: auto / generic over the pairs\n", 1)[1].split("\n## ", 1)[0]
        # duration 0.75, 1.2, 1.0: geomean 0.9^(1/3); thread inst 0.8, 0.9, 0.5: 0.36^(1/3). cranium left out.
        self.assertIn("| dda | 3 | 0.965 | 0.750 | 1.200 | 3 | 0.711 | 0.500 | 0.900 | cranium -142 |\n", s)
        # stackless-thesis: every ratio 1 (30 us, 0.03 ms; same inst); engine's auto row is the second of two.
        self.assertIn("| stackless-thesis | 3 | 1.000 | 1.000 | 1.000 | 3 | 1.000 | 1.000 | 1.000 | cranium -142 |\n",
                      s)
        # oracle: engine's auto missing, so headsq 500 and 1150 only.
        self.assertIn("| oracle | 2 | 1.000 | 1.000 | 1.000 | 2 | 1.000 | 1.000 | 1.000 | cranium -142 |\n", s)

    def test_gpu_and_paths(self):
        first = self.md.split("\n", 1)[0]
        self.assertTrue(first.startswith("Generated by `/usr/bin/python3 analysis/ncu_volumes.py`"))
        self.assertIn("GPU: Test GPU X1;", first)
        self.assertIn("do not edit", first)
        self.assertNotIn("Stats GPU", self.md)
        self.assertNotIn(self.tmp, self.md)
        self.assertIn("Frames: 40x25, L3, angle 0.", self.md)
        d = tempfile.mkdtemp(dir=self.tmp)  # no display name on the raw page: the stats' gpu
        write_raw(os.path.join(d, "ncuvol-tooth-160-auto-raw.csv"),
                  [("0", kname("dda", True), "5", "10,000", "400", "1", "2", "64")], gpu=None)
        write_json(os.path.join(d, "ncuvol-tooth-160-auto-stats.json"), {"renderers": [entry("dda", True, STEPS)]})
        rc, _ = quiet(nv.main, [d])
        self.assertEqual(rc, 0)
        md = read(os.path.join(d, "ncu_volumes.md"))
        self.assertIn("GPU: Stats GPU;", md.split("\n", 1)[0])
        self.assertIn("| tooth | 160 | - | 1.00 | - | - | 2.00 | - | 5.00 | - | - | 64 | - | 0.500 | yes |\n", md)
        self.assertIn("- tooth 160 dda generic: raw csv missing; stats missing\n", md)

    def test_deterministic(self):
        first = {n: read(os.path.join(self.d, n), "rb") for n in ("ncu_volumes.csv", "ncu_volumes.md")}
        rc, _ = quiet(nv.main, [self.d])
        self.assertEqual(rc, 0)
        other = os.path.join(self.tmp, "other")
        rc, _ = quiet(nv.main, [self.d, "--out", other])
        self.assertEqual(rc, 0)
        for n, data in first.items():
            self.assertEqual(read(os.path.join(self.d, n), "rb"), data, n)
            self.assertEqual(read(os.path.join(other, n), "rb"), data, n)

    def test_error_exits(self):
        rc, err = quiet(nv.main, [os.path.join(self.tmp, "no-such-dir")])
        self.assertEqual(rc, 1)
        self.assertIn("is not a directory", err)
        d = tempfile.mkdtemp(dir=self.tmp)
        rc, err = quiet(nv.main, [d])
        self.assertEqual(rc, 1)
        self.assertIn("no ncuvol-*-raw.csv", err)
        write_json(os.path.join(d, "ncuvol-engine-80-auto-stats.json"), {"renderers": [entry("dda", True, STEPS)]})
        rc, err = quiet(nv.main, [d])
        self.assertEqual(rc, 1)
        self.assertIn("no ncuvol-*-raw.csv", err)
        self.assertEqual(os.listdir(d), ["ncuvol-engine-80-auto-stats.json"])  # nothing written


if __name__ == "__main__":
    unittest.main()
