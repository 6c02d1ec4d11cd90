#!/usr/bin/env python3
"""Tests of analysis/ncu_summary.py on synthetic Nsight Compute exports (standard library only).

    /usr/bin/python3 tests/ncu_summary_test.py -v

The folder mimics scripts/device_sweeps.sh's stage `ncu` for two renderers
(stackless-thesis, whose name has a hyphen, and oracle, which the fixed
order puts after it though it sorts before) x two kernel requests:
  stackless-thesis auto     raw page (units row, quoted thousands separators,
                            duration in usecond) and details page (duration
                            rounded, in msecond: the raw value must win);
                            stats as {"renderers": [...]}; stall family
                            *_per_warp_active.pct beside pcsamp (ignored)
  stackless-thesis generic  raw page only (duration in msecond, only the
                            pcsamp stall family with larger _not_issued
                            variants); stats as a bare list
  oracle auto               details page only (nsecond duration, "Memory
                            Throughput" of Memory Workload Analysis in
                            Gbyte/second ahead of Speed Of Light's %, a
                            second kernel, a rule row); stats as one entry
                            with cells_stepped 0 (inst / cell step empty)
  oracle generic            a failed profile: empty csvs, no stats, an
                            ==ERROR== line in the log
1. Every figure of the CSV is checked against hand-computed values
   (rays = 100 x 50 = 5000; instructions per cell and traversal step).
2. Order: renderer order (stackless-thesis before oracle), auto before generic.
3. The pairing table's ratios auto / generic (0.823, 0.750, 0.833).
4. The missing run: status, notes (files, log line), its markdown rows.
5. The GPU name from the raw page (details "Device" is an index; the stats'
   name is not used), or from details "Device" where it holds a name; a
   non-% "Memory Throughput" alone is no memory %; another renderer's stats
   entry is not used; helpers: short kernel names, device names, numbers.
6. Two runs write byte-identical files (also into another --out); a folder
   without any raw/details csv exits 1.
"""

import csv
import importlib.util
import io
import json
import os
import shutil
import tempfile
import unittest
from contextlib import redirect_stderr, redirect_stdout

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
_spec = importlib.util.spec_from_file_location("ncu_summary", os.path.join(ROOT, "analysis", "ncu_summary.py"))
ns = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(ns)

IDENT = ["ID", "Process ID", "Process Name", "Host Name", "Kernel Name", "Context", "Stream", "Block Size",
         "Grid Size", "Device", "CC"]
K_CAPPED = ("void oct::gpu::renderKernelCapped<oct::StacklessThesis, oct::gpu::SceneT<oct::Spec<(bool)1, 7>>, 128>"
            "(T2, float4 *, unsigned long long *)")
K_GENERIC = ("void oct::gpu::renderKernel<oct::StacklessThesis, oct::gpu::DeviceScene, 0>"
             "(T2, float4 *, unsigned long long *)")
K_ORACLE = ("void (anonymous namespace)::renderKernelPersistentSpec<oct::Oracle, "
            "oct::gpu::SceneT<oct::Spec<(bool)1, 7>>>(T2, float4 *, unsigned int *)")


def ident(kernel, kid="0"):
    return [kid, "4242", "octbench", "127.0.0.1", kernel, "1", "7", "(16, 16, 1)", "(7, 4, 1)", "0", "9.0"]


def write_raw(path, kernel, metrics):
    """Raw page: names, units, one kernel row; metrics = [(name, unit, value text)]."""
    with open(path, "w", newline="") as f:
        w = csv.writer(f, quoting=csv.QUOTE_ALL, lineterminator="\n")
        w.writerow(IDENT + [m[0] for m in metrics])
        w.writerow([""] * len(IDENT) + [m[1] for m in metrics])
        w.writerow(ident(kernel) + [m[2] for m in metrics])


DET_HEAD = IDENT + ["Section Name", "Metric Name", "Metric Unit", "Metric Value", "Rule Name", "Rule Type",
                    "Rule Description"]


def write_details(path, kernel, rows, kid="0", mode="w"):
    """Details page: rows = [(section, name, unit, value text)]."""
    with open(path, mode, newline="") as f:
        w = csv.writer(f, quoting=csv.QUOTE_ALL, lineterminator="\n")
        if mode == "w":
            w.writerow(DET_HEAD)
        for sec, name, unit, value in rows:
            w.writerow(ident(kernel, kid) + [sec, name, unit, value, "", "", ""])


def stats_entry(renderer, kernel, specialised, per_ray):
    full = {k: 0.0 for k in ("cells_stepped", "iso_tests", "macro_cells_visited", "macro_cells_entered",
                             "nodes_entered", "up_moves", "mid_plane_tests", "stack_pushes", "stack_pops",
                             "max_stack_depth", "first_entries", "single_child_nodes", "samples")}
    full.update(per_ray, deepest_stack=0, cap_hits=0)
    return {"renderer": renderer, "device": "gpu", "width": 100, "height": 50, "iso": 80.0, "iso_test": "exact",
            "angle": 0.0, "elevation": 0.0, "macro_levels": 3, "tree_depth": 7, "milliseconds": 0.5,
            "gpu": "Stats GPU", "registers": 120, "local_bytes": 0, "occupancy": 0.25, "kernel": kernel,
            "kernel_specialised": specialised, "kernel_left_out": [], "kernel_reason": "test", "per_ray": full}


def write_json(path, j):
    with open(path, "w") as f:
        json.dump(j, f, indent=2)


def pct_family(reason, v):
    return (f"smsp__warp_issue_stalled_{reason}_per_warp_active.pct", "%", v)


def pcsamp(reason, v):
    return (f"smsp__pcsamp_warps_issue_stalled_{reason}", "", v)


def build(d):
    # stackless-thesis auto: raw (usecond) + details (rounded msecond), stats {"renderers": [...]}.
    write_raw(os.path.join(d, "ncu-stackless-thesis-auto-raw.csv"), K_CAPPED, [
        ("device__attribute_display_name", "", "Test GPU X1 (0)"),
        ("gpu__time_duration.sum", "usecond", "1,234.5"),
        ("launch__registers_per_thread", "register/thread", "127"),
        ("sm__throughput.avg.pct_of_peak_sustained_elapsed", "%", "61.25"),
        ("gpu__compute_memory_throughput.avg.pct_of_peak_sustained_elapsed", "%", "33.5"),
        ("sm__warps_active.avg.pct_of_peak_sustained_active", "%", "24.75"),
        ("sm__maximum_warps_per_active_cycle_pct", "%", "25"),
        ("sm__cycles_active.avg", "cycle", "800,000"),
        ("sm__cycles_elapsed.avg", "cycle", "1,000,000"),
        ("smsp__thread_inst_executed.sum", "inst", "9,000,000"),
        ("smsp__inst_executed.sum", "inst", "300,000"),
        pct_family("barrier", "1"), pct_family("long_scoreboard", "40.5"), pct_family("wait", "12.25"),
        pct_family("no_instruction", "30"),
        pcsamp("math_pipe_throttle", "99,999"),  # another family: ignored while *_per_warp_active.pct is there
    ])
    write_details(os.path.join(d, "ncu-stackless-thesis-auto-details.csv"), K_CAPPED, [
        ("GPU Speed Of Light Throughput", "Duration", "msecond", "1.23"),
        ("GPU Speed Of Light Throughput", "Compute (SM) Throughput", "%", "61.2"),
    ])
    write_json(os.path.join(d, "ncu-stackless-thesis-auto-stats.json"), {
        "volume": "/tmp/host/.device/data/engine.nrrd", "provenance": {"git_sha": "x"},
        "renderers": [stats_entry("stackless-thesis", "opaque-exact-d7-nocount", True,
                                  {"cells_stepped": 2.5, "nodes_entered": 1.0, "macro_cells_visited": 5.5})]})
    with open(os.path.join(d, "ncu-stackless-thesis-auto.log"), "w") as f:
        f.write("==PROF== Connected to process 4242\n==PROF== Disconnected from process 4242\n")

    # stackless-thesis generic: raw only (msecond; pcsamp stalls with larger _not_issued variants), stats a list.
    write_raw(os.path.join(d, "ncu-stackless-thesis-generic-raw.csv"), K_GENERIC, [
        ("gpu__time_duration.sum", "msecond", "1.5"),
        ("launch__registers_per_thread", "register/thread", "124"),
        ("sm__throughput.avg.pct_of_peak_sustained_elapsed", "%", "55"),
        ("gpu__compute_memory_throughput.avg.pct_of_peak_sustained_elapsed", "%", "30"),
        ("sm__warps_active.avg.pct_of_peak_sustained_active", "%", "24.5"),
        ("sm__maximum_warps_per_active_cycle_pct", "%", "25"),
        ("sm__cycles_active.avg", "cycle", "900,000"),
        ("sm__cycles_elapsed.avg", "cycle", "1,200,000"),
        ("smsp__thread_inst_executed.sum", "inst", "12,000,000"),
        ("smsp__inst_executed.sum", "inst", "480,000"),
        pcsamp("long_scoreboard", "5,000"), pcsamp("long_scoreboard_not_issued", "80,000"),
        pcsamp("wait", "7,000"), pcsamp("wait_not_issued", "90,000"), pcsamp("short_scoreboard", "3,000"),
        pcsamp("branch_resolving", "100"),
    ])
    write_json(os.path.join(d, "ncu-stackless-thesis-generic-stats.json"), [
        stats_entry("stackless-thesis", "generic", False,
                    {"cells_stepped": 2.5, "nodes_entered": 1.0, "macro_cells_visited": 6.5})])

    # oracle auto: details only (nsecond), a Memory Throughput in Gbyte/second ahead of the % one,
    # a rule row, a second kernel; stats one entry, cells_stepped 0.
    det = os.path.join(d, "ncu-oracle-auto-details.csv")
    write_details(det, K_ORACLE, [
        ("Memory Workload Analysis", "Memory Throughput", "Gbyte/second", "500"),
        ("GPU Speed Of Light Throughput", "Duration", "nsecond", "250,000"),
        ("GPU Speed Of Light Throughput", "Compute (SM) Throughput", "%", "45.5"),
        ("GPU Speed Of Light Throughput", "Memory Throughput", "%", "20.25"),
        ("Launch Statistics", "Registers Per Thread", "register/thread", "96"),
        ("Occupancy", "Theoretical Occupancy", "%", "37.5"),
        ("Occupancy", "Achieved Occupancy", "%", "30.1"),
        ("Command line profiler metrics", "smsp__thread_inst_executed.sum", "inst", "4,000,000"),
        ("Command line profiler metrics", "smsp__inst_executed.sum", "inst", "160,000"),
        ("Command line profiler metrics", "sm__cycles_active.avg", "cycle", "450,000"),
        ("Command line profiler metrics", "sm__cycles_elapsed.avg", "cycle", "600,000"),
    ])
    with open(det, "a", newline="") as f:  # a rule row: no metric
        csv.writer(f, quoting=csv.QUOTE_ALL, lineterminator="\n").writerow(
            ident(K_ORACLE) + ["Occupancy", "", "", "", "AchievedOccupancy", "OPT", "text, with a comma"])
    write_details(det, "void oct::gpu::renderKernel<...>(...)", [
        ("GPU Speed Of Light Throughput", "Duration", "usecond", "9,999")], kid="1", mode="a")
    write_json(os.path.join(d, "ncu-oracle-auto-stats.json"),
               stats_entry("oracle", "opaque-exact-d7-nocount", True,
                           {"cells_stepped": 0.0, "nodes_entered": 0.0, "macro_cells_visited": 2.0}))

    # oracle generic: the profile failed.
    for suffix in ("-raw.csv", "-details.csv"):
        open(os.path.join(d, "ncu-oracle-generic" + suffix), "w").close()
    with open(os.path.join(d, "ncu-oracle-generic.log"), "w") as f:
        f.write("==PROF== Connected to process 99\n==ERROR== The application returned an error code (1).\n"
                "==ERROR== second line\n")


def quiet(fn, *a, **kw):
    with redirect_stdout(io.StringIO()), redirect_stderr(io.StringIO()) as err:
        rc = fn(*a, **kw)
    return rc, err.getvalue()


def read(path, mode="r"):
    with open(path, mode) as f:
        return f.read()


class NcuSummaryTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="ncu_summary_test.")
        cls.d = os.path.join(cls.tmp, "ncu")
        os.makedirs(cls.d)
        build(cls.d)
        cls.rc, _ = quiet(ns.main, [cls.d])
        with open(os.path.join(cls.d, "ncu_summary.csv"), newline="") as f:
            cls.rows = list(csv.DictReader(f))
        cls.md = read(os.path.join(cls.d, "ncu_summary.md"))
        cls.by = {(r["renderer"], r["kernel_request"]): r for r in cls.rows}

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp)

    def test_order(self):
        self.assertEqual(self.rc, 0)
        self.assertEqual([(r["renderer"], r["kernel_request"]) for r in self.rows],
                         [("stackless-thesis", "auto"), ("stackless-thesis", "generic"), ("oracle", "auto"),
                          ("oracle", "generic")])
        self.assertEqual(list(self.rows[0].keys()), ns.CSV_COLUMNS)

    def check(self, key, expected):
        row = self.by[key]
        for col, want in expected.items():
            self.assertEqual(row[col], want, f"{key} {col}")

    def test_raw_usecond_with_details(self):
        # The raw page wins over the details' rounded 1.23 msecond; stalls of the preferred family.
        self.check(("stackless-thesis", "auto"), {
            "status": "ok", "octbench_kernel": "opaque-exact-d7-nocount", "kernel_specialised": "yes",
            "cuda_kernel": "renderKernelCapped", "duration_us": "1234.50", "thread_inst": "9000000",
            "warp_inst": "300000", "active_threads_per_warp": "30.00", "sm_throughput_pct": "61.25",
            "memory_throughput_pct": "33.50", "achieved_occupancy_pct": "24.75",
            "theoretical_occupancy_pct": "25.00", "registers_per_thread": "127", "sm_busy_share": "0.800",
            "stall_1": "long_scoreboard 40.50", "stall_2": "no_instruction 30.00", "stall_3": "wait 12.25",
            "stall_metric": "smsp__warp_issue_stalled_*_per_warp_active.pct", "rays": "5000",
            "cells_stepped_per_ray": "2.5000", "nodes_entered_per_ray": "1.0000",
            "macro_cells_visited_per_ray": "5.5000",
            # 9e6 / (5000 * 2.5) and 9e6 / (5000 * (1 + 5.5 + 2.5))
            "inst_per_cell_step": "720.00", "inst_per_traversal_step": "200.00", "notes": ""})

    def test_raw_msecond_pcsamp(self):
        self.check(("stackless-thesis", "generic"), {
            "status": "ok", "octbench_kernel": "generic", "kernel_specialised": "no", "cuda_kernel": "renderKernel",
            "duration_us": "1500.00", "thread_inst": "12000000", "warp_inst": "480000",
            "active_threads_per_warp": "25.00", "sm_throughput_pct": "55.00", "memory_throughput_pct": "30.00",
            "achieved_occupancy_pct": "24.50", "registers_per_thread": "124", "sm_busy_share": "0.750",
            # the _not_issued variants (90,000, 80,000) are left out
            "stall_1": "wait 7000", "stall_2": "long_scoreboard 5000", "stall_3": "short_scoreboard 3000",
            "stall_metric": "smsp__pcsamp_warps_issue_stalled_*",
            "inst_per_cell_step": "960.00", "inst_per_traversal_step": "240.00", "notes": "details csv missing"})

    def test_details_only_nsecond(self):
        # Speed Of Light's "Memory Throughput" (%), not Memory Workload Analysis' Gbyte/second; kernel ID 0 only.
        self.check(("oracle", "auto"), {
            "status": "ok", "cuda_kernel": "renderKernelPersistentSpec", "duration_us": "250.00",
            "thread_inst": "4000000", "warp_inst": "160000", "active_threads_per_warp": "25.00",
            "sm_throughput_pct": "45.50", "memory_throughput_pct": "20.25", "achieved_occupancy_pct": "30.10",
            "theoretical_occupancy_pct": "37.50", "registers_per_thread": "96", "sm_busy_share": "0.750",
            "stall_1": "", "stall_metric": "",
            # cells_stepped 0: no figure per cell step; 4e6 / (5000 * 2)
            "inst_per_cell_step": "", "inst_per_traversal_step": "400.00",
            "notes": "details csv: 2 kernels profiled, the first used; raw csv missing"})

    def test_missing_run(self):
        self.check(("oracle", "generic"), {
            "status": "missing", "octbench_kernel": "", "cuda_kernel": "", "duration_us": "", "thread_inst": "",
            "inst_per_traversal_step": "",
            "notes": "details csv empty; raw csv empty; stats missing; "
                     "log: ==ERROR== The application returned an error code (1)."})
        self.assertIn("| oracle | generic | - | missing |" + " - |" * 13 + "\n", self.md)
        section = self.md.split("## Missing runs\n", 1)[1].split("\n## ", 1)[0]
        self.assertIn("- oracle generic: details csv empty; raw csv empty; stats missing; log: ==ERROR== The "
                      "application returned an error code (1).\n", section)
        self.assertNotIn("stackless-thesis auto", section)
        self.assertIn("- stackless-thesis generic (ok): details csv missing\n", section)

    def test_markdown_table(self):
        self.assertTrue(self.md.startswith("Generated by `/usr/bin/python3 analysis/ncu_summary.py`"))
        self.assertEqual(self.md.split("\n", 1)[1][:1], "\n")  # the notice is one line
        self.assertIn("| stackless-thesis | auto | opaque-exact-d7-nocount | renderKernelCapped | 1234.50 | "
                      "9,000,000 | 300,000 | 30.00 | 61.25 | 33.50 | 24.75 | 25.00 | 127 | 0.800 | "
                      "long_scoreboard 40.50, no_instruction 30.00, wait 12.25 | 720.00 | 200.00 |\n", self.md)
        self.assertIn("| oracle | auto | opaque-exact-d7-nocount | renderKernelPersistentSpec | 250.00 | "
                      "4,000,000 | 160,000 | 25.00 | 45.50 | 20.25 | 30.10 | 37.50 | 96 | 0.750 | - | - | "
                      "400.00 |\n", self.md)
        self.assertLess(self.md.index("| stackless-thesis | auto |"), self.md.index("| stackless-thesis | generic |"))
        self.assertLess(self.md.index("| stackless-thesis | generic |"), self.md.index("| oracle | auto |"))
        self.assertIn("- inst / cell step = thread_inst / (rays x cells_stepped)", self.md)
        self.assertIn("- inst / traversal step = thread_inst / (rays x (nodes_entered + macro_cells_visited + "
                      "cells_stepped))", self.md)
        self.assertIn("ray setup and the shading of hit pixels", self.md)

    def test_pairing(self):
        pairs = self.md.split("## Specialised (auto) against generic\n", 1)[1].split("\n## ", 1)[0]
        # 1234.5 / 1500, 9e6 / 12e6, 200 / 240
        self.assertIn("| stackless-thesis | opaque-exact-d7-nocount | generic | 0.823 | 0.750 | 0.833 |\n", pairs)
        self.assertIn("| oracle | opaque-exact-d7-nocount | - | - | - | - |\n", pairs)
        self.assertLess(pairs.index("| stackless-thesis |"), pairs.index("| oracle |"))

    def test_gpu_frame_sources(self):
        self.assertIn("GPU: Test GPU X1 (CC 9.0). Frame: engine.nrrd, iso 80, 100x50, L3, angle 0.", self.md)
        self.assertNotIn("Stats GPU", self.md)
        self.assertNotIn(self.tmp, self.md)  # names only, no paths
        self.assertIn("- stackless-thesis auto: ncu-stackless-thesis-auto-details.csv, "
                      "ncu-stackless-thesis-auto-raw.csv, ncu-stackless-thesis-auto-stats.json\n", self.md)
        self.assertIn("- oracle generic: none\n", self.md)

    def test_helpers(self):
        self.assertEqual(ns.short_kernel(K_CAPPED), "renderKernelCapped")
        self.assertEqual(ns.short_kernel(K_ORACLE), "renderKernelPersistentSpec")
        self.assertEqual(ns.short_kernel("_ZN3oct3gpu12renderKernelINS_9ReferenceEEEvT_"), "renderKernel")
        self.assertEqual(ns.short_kernel("_Z18renderKernelCappedIiEvv"), "renderKernelCapped")
        self.assertEqual(ns.device_name("NVIDIA H100 80GB HBM3 (0)"), "NVIDIA H100 80GB HBM3")
        self.assertIsNone(ns.device_name("0"))
        self.assertEqual(ns.number('1,234,567.5'), 1234567.5)
        self.assertIsNone(ns.number("n/a"))

    def test_per_step_reads_rows_and_older_nested_counters(self):
        # A row (harness/record/results.h runRow) has the counters flat; older files nest them.
        flat = {"width": 10, "height": 10, "cells_stepped_per_ray": 2.0, "nodes_entered_per_ray": 1.0,
                "macro_cells_visited_per_ray": 1.0}
        nested = {"width": 10, "height": 10,
                  "per_ray": {"cells_stepped": 2.0, "nodes_entered": 1.0, "macro_cells_visited": 1.0}}
        for stats in (flat, nested):
            rays, c, per_cell, per_traversal = ns.per_step(800.0, stats)
            self.assertEqual(rays, 100)
            self.assertEqual(per_cell, 4.0)
            self.assertEqual(per_traversal, 2.0)
        self.assertIsNone(ns.per_step(800.0, {"width": 10, "height": 10})[2])

    def test_gpu_from_details_device_name(self):
        d = tempfile.mkdtemp(dir=self.tmp)
        write_details(os.path.join(d, "ncu-dda-auto-details.csv"), "renderKernel", [
            ("GPU Speed Of Light Throughput", "Duration", "usecond", "10"),
            ("Memory Workload Analysis", "Memory Throughput", "Gbyte/second", "500")])  # not a %: left out
        write_json(os.path.join(d, "ncu-dda-auto-stats.json"),  # another renderer's stats: not used
                   {"renderers": [stats_entry("reference", "generic", False, {"cells_stepped": 1.0})]})
        with open(os.path.join(d, "ncu-dda-auto-details.csv")) as f:
            text = f.read().replace('"(7, 4, 1)","0","9.0"', '"(7, 4, 1)","NVIDIA H100 80GB HBM3","9.0"')
        with open(os.path.join(d, "ncu-dda-auto-details.csv"), "w") as f:
            f.write(text)
        rc, _ = quiet(ns.main, [d])
        self.assertEqual(rc, 0)
        md = read(os.path.join(d, "ncu_summary.md"))
        self.assertIn("GPU: NVIDIA H100 80GB HBM3 (CC 9.0). Frame: unknown (no stats).", md)
        self.assertIn("| dda | auto | - | renderKernel | 10.00 | - | - | - | - | - |", md)
        self.assertIn("- dda auto (no stats): raw csv missing; stats hold no entry for dda\n", md)
        self.assertIn("- dda generic: details csv missing; raw csv missing; stats missing\n", md)

    def test_deterministic(self):
        first = {n: read(os.path.join(self.d, n), "rb") for n in ("ncu_summary.csv", "ncu_summary.md")}
        rc, _ = quiet(ns.main, [self.d])
        self.assertEqual(rc, 0)
        other = os.path.join(self.tmp, "other")
        rc, _ = quiet(ns.main, [self.d, "--out", other])
        self.assertEqual(rc, 0)
        for n, data in first.items():
            self.assertEqual(read(os.path.join(self.d, n), "rb"), data, n)
            self.assertEqual(read(os.path.join(other, n), "rb"), data, n)

    def test_no_csv_exits_1(self):
        d = tempfile.mkdtemp(dir=self.tmp)
        rc, err = quiet(ns.main, [d])
        self.assertEqual(rc, 1)
        self.assertIn("no ncu-*-raw.csv or ncu-*-details.csv", err)
        write_json(os.path.join(d, "ncu-dda-auto-stats.json"), [])
        rc, err = quiet(ns.main, [d])
        self.assertEqual(rc, 1)
        self.assertEqual(sorted(os.listdir(d)), ["ncu-dda-auto-stats.json"])  # nothing written


if __name__ == "__main__":
    unittest.main()
