#!/usr/bin/env python3
"""Tests of the kernel and tree-cache axes in analysis/ (octbench_results.py,
tables.py, thesis_tables.py) on synthetic octbench-bench JSON (standard library).

    /usr/bin/python3 tests/spec_tables_test.py -v

The rows are written as octbench-bench writes them (harness/bench/bench.cpp,
bench_case.h): the name with launchLabel's `/treecache` and the `/generic`
suffix, the label ending in `kernel_request=auto|generic kernel=NAME` with
`tree_cache=none|shared`, the counters `specialised` and `tree_cache` as
top-level keys, three repetitions and Google Benchmark's aggregates.
1. Parsing: new rows give kernel_request, kernel, specialised and
   tree_cache; rows of earlier results (no such fields) read as generic /
   generic / none, in both of octbench_results.py's views (load's rows,
   bench_axes' axes of the thesis records).
2. tables.py: auto/generic pairs give the specialised-vs-generic table with
   the right ratio, attributes and geomean; table 1 stays on the generic
   kernel; no pairs, no table; tree-cache rows are left out of table 1.
3. thesis_tables.py: tree_cache none/shared pairs fill table 6.5 (gain,
   depth 3, 73 nodes); the other tables stay on the generic kernel where
   there is one, take `auto` (with a note) where there is not.
"""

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
from thesis.data import Data  # noqa: E402

CONTEXT = {"date": "2026-12-14T10:00:00+00:00", "gpu": "Test GPU", "gpu_cc": "9.0", "gpu_sm_count": "132",
           "cuda_driver": "13.0", "octbench_git_sha": "0123456789abcdef", "octbench_git_dirty": "0",
           "octbench_protocol": "360 frames x 1 deg about y, 10 warm-up, 1 orbit(s) per iteration",
           "octbench_renderers": "dda,reference,fullstack,parentstore,skipstore,stackless,stackless-thesis,oracle"}

SPEC_D7 = "opaque-exact-d7-nocount"
SPEC_D7_TOP = "opaque-exact-d7-topcache-nocount"


def bench(renderer, dataset, fps, iso="80", levels=3, block="16x16", reg=0, placement="tex3d-tex2d",
          size="512x512", kernel_request="auto", kernel=SPEC_D7, tree_cache="none", registers=96.0,
          local_bytes=32.0, occupancy=0.25, smem=0.0, old_format=False, spread=0.01):
    """Three repetitions and the mean/median/stddev aggregates of one benchmark, as octbench-bench writes them
    (old_format: as the committed results, before --kernels and --tree-caches)."""
    bx, by = (int(v) for v in block.split("x"))
    w, h = (int(v) for v in size.split("x"))
    launch = "{}thr/{}x{}/reg{}".format(bx * by, bx, by, reg) + ("/treecache" if tree_cache == "shared" else "")
    base = "fps/{}/{}/L{}/iso{}/{}/{}/{}".format(renderer, dataset, levels, iso, launch, placement, size)
    label = ("renderer={} dataset={} iso={} levels={} threads={} block={} reg={} schedule=blocks".format(
        renderer, dataset, iso, levels, bx * by, block, reg))
    if old_format:
        label += " placement={} size={}".format(placement, size)
    else:
        base += "/generic" if kernel_request == "generic" else ""
        label += " tree_cache={} placement={} size={} kernel_request={} kernel={}".format(
            tree_cache, placement, size, kernel_request, kernel)
    name = base + "/iterations:1/manual_time"
    counters = {"fps": fps, "fps_min": fps * 0.9, "fps_max": fps * 1.1, "mrays_per_s": fps * w * h / 1e6,
                "registers": registers, "local_bytes": local_bytes, "static_smem_bytes": smem,
                "occupancy": occupancy, "active_warps_per_sm": 64 * occupancy, "stack_bytes": 0.0,
                "tree_depth": 7.0, "macro_levels": float(levels), "iso": float(iso), "block_x": float(bx),
                "block_y": float(by), "reg_cap": float(reg), "persistent": 0.0, "width": float(w),
                "height": float(h), "cells_stepped_per_ray": 10.0}
    if not old_format:
        counters.update({"tree_cache": 1.0 if tree_cache == "shared" else 0.0,
                         "specialised": 0.0 if kernel == "generic" else 1.0})
    out = []
    for i, f in enumerate((fps * (1 - spread), fps, fps * (1 + spread))):
        e = {"name": name, "family_index": 0, "per_family_instance_index": 0, "run_name": name,
             "run_type": "iteration", "repetitions": 3, "repetition_index": i, "threads": 1, "iterations": 1,
             "real_time": 360e3 / f, "cpu_time": 1.0, "time_unit": "ms", "label": label}
        e.update(counters, fps=f)
        out.append(e)
    for agg, f in (("mean", fps), ("median", fps), ("stddev", fps * spread)):
        e = {"name": name + "_" + agg, "family_index": 0, "per_family_instance_index": 0, "run_name": name,
             "run_type": "aggregate", "repetitions": 3, "threads": 1, "aggregate_name": agg,
             "aggregate_unit": "time", "iterations": 3, "real_time": 360e3 / f, "cpu_time": 1.0, "time_unit": "ms",
             "label": label}
        e.update(counters, fps=f)
        out.append(e)
    return out


def pair(renderer, dataset, fps_generic, fps_spec, iso="80", **kw):
    return (bench(renderer, dataset, fps_generic, iso, kernel_request="generic", kernel="generic", registers=96.0,
                  local_bytes=32.0, occupancy=0.25, **kw) +
            bench(renderer, dataset, fps_spec, iso, kernel_request="auto", kernel=SPEC_D7, registers=64.0,
                  local_bytes=0.0, occupancy=0.5, **kw))


def cache_pair(renderer, dataset, fps_off, fps_on, iso="80"):
    return (bench(renderer, dataset, fps_off, iso, kernel=SPEC_D7) +
            bench(renderer, dataset, fps_on, iso, kernel=SPEC_D7_TOP, tree_cache="shared", smem=146.0))


def write(folder, benchmarks, fname="bench.json"):
    os.makedirs(folder, exist_ok=True)
    path = os.path.join(folder, fname)
    with open(path, "w") as f:
        json.dump({"context": CONTEXT, "benchmarks": benchmarks}, f, indent=1)
    return path


def tables_py(*paths):
    p = subprocess.run([sys.executable, os.path.join(ROOT, "analysis", "tables.py")] + list(paths),
                       capture_output=True, text=True)
    if p.returncode != 0:
        raise AssertionError("tables.py failed: " + p.stdout + p.stderr)
    return p.stdout


class Temp(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="spec_tables_test.")

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)


class Parsing(Temp):
    def test_new_rows(self):
        path = write(self.dir, pair("dda", "engine", 100.0, 150.0) + cache_pair("stackless", "engine", 200.0, 220.0))
        rows, _ = obr.load(path)
        got = sorted({(r["renderer"], r["kernel_request"], r["kernel"], r["specialised"], r["tree_cache"])
                      for r in rows})
        self.assertEqual(got, [("dda", "auto", SPEC_D7, True, "none"), ("dda", "generic", "generic", False, "none"),
                               ("stackless", "auto", SPEC_D7, True, "none"),
                               ("stackless", "auto", SPEC_D7_TOP, True, "shared")])
        self.assertEqual(len(rows), 12)  # repetitions only, not the aggregates

    def test_old_rows_are_generic_without_cache(self):
        path = write(self.dir, bench("dda", "engine", 100.0, old_format=True, kernel="ignored"))
        rows, _ = obr.load(path)
        self.assertEqual({(r["kernel_request"], r["kernel"], r["specialised"], r["tree_cache"], r["schedule"])
                          for r in rows}, {("generic", "generic", False, "none", "blocks")})
        e = bench("dda", "engine", 100.0, old_format=True)[0]
        a = obr.bench_axes(e)
        self.assertEqual((a["kernel_request"], a["kernel"], a["precache"], a.get("precache_depth")),
                         ("generic", "generic", "off", None))

    def test_render_and_sweep_launch_labels(self):
        # gpu/launch_config.h launchLabel: the register cap and the schedule after it, the cache last.
        for launch, want in (("256thr/16x16/reg0", ("16x16", "reg0", "blocks")),
                             ("256thr/16x16/reg64/spread/treecache", ("16x16", "reg64", "spread")),
                             ("128thr/16x8/reg0/persistent", ("16x8", "reg0", "persistent")),
                             (None, ("-", "reg0", "blocks"))):
            f = obr._launch_fields(launch)
            self.assertEqual((f["block"], f["reg"], f["schedule"]), want, launch)

    def test_committed_results_read_as_generic(self):
        rows, _ = obr.load(os.path.join(ROOT, "results", "nvidia-h100-80gb-hbm3", "bench-L3.json"))
        self.assertTrue(rows)
        self.assertEqual({(r["kernel_request"], r["kernel"], r["tree_cache"]) for r in rows},
                         {("generic", "generic", "none")})

    def test_thesis_axes_of_new_rows(self):
        g, a = pair("dda", "engine@1024", 100.0, 150.0)[0], pair("dda", "engine@1024", 100.0, 150.0)[-1]
        ag, aa = obr.bench_axes(g), obr.bench_axes(a)
        self.assertEqual((ag["renderer"], ag["dataset"], ag["kernel_request"], ag["kernel"], ag["precache"]),
                         ("dda", "engine@1024", "generic", "generic", "off"))
        self.assertEqual((aa["kernel_request"], aa["kernel"]), ("auto", SPEC_D7))
        on = obr.bench_axes(cache_pair("stackless", "engine", 1.0, 2.0)[-1])
        self.assertEqual((on["precache"], on["precache_depth"], on["kernel"]), ("on", 3, SPEC_D7_TOP))
        # From the label alone, and from the counter alone.
        e = dict(cache_pair("stackless", "engine", 1.0, 2.0)[-1], name="fps/case1")
        del e["tree_cache"]
        self.assertEqual((obr.bench_axes(e)["precache"], obr.bench_axes(e)["precache_depth"]), ("on", 3))
        e = dict(cache_pair("stackless", "engine", 1.0, 2.0)[-1], name="fps/case1", label="renderer=x dataset=y")
        self.assertEqual((obr.bench_axes(e)["precache"], obr.bench_axes(e)["precache_depth"]), ("on", 3))
        e["tree_cache"] = 0.0
        self.assertEqual(obr.bench_axes(e)["precache"], "off")
        # From the name alone: the /generic and /treecache tokens, not a renderer or dataset.
        n = obr.bench_axes({"name": "fps/dda/engine/L3/iso80/256thr/16x16/reg0/treecache/tex3d-tex2d/512x512/generic"})
        self.assertEqual((n["renderer"], n["dataset"], n["kernel_request"], n["precache"], n["size"]),
                         ("dda", "engine", "generic", "on", "512x512"))


class Tables(Temp):
    def test_spec_table_ratio_and_geomean(self):
        b = (pair("dda", "engine", 100.0, 150.0) + pair("dda", "bucky", 200.0, 400.0, iso="128") +
             pair("stackless", "engine", 80.0, 60.0))
        out = tables_py(write(self.dir, b))
        self.assertIn("Specialised kernels (`--kernels auto`", out)
        self.assertIn("| engine iso 80 | dda | {} | 100 | 150 | 1.50x | 96 / 64 | 32 / 0 | 25% / 50% |".format(SPEC_D7),
                      out)
        self.assertIn("| bucky iso 128 | dda | {} | 200 | 400 | 2.00x |".format(SPEC_D7), out)
        self.assertIn("| engine iso 80 | stackless | {} | 80 | 60 | 0.75x |".format(SPEC_D7), out)
        # geomean(1.5, 2.0) = sqrt(3) = 1.73
        self.assertIn("| dda | 2 | 1.73x | 1.50x | 2.00x |", out)
        self.assertIn("| stackless | 1 | 0.75x | 0.75x | 0.75x |", out)
        # Table 1 is the generic kernel's (100, not 150) and says so.
        self.assertIn("Kernel: the generic one", out)
        self.assertIn("| dda | 96 | 32 | 0 | 25% | 200 | 100 | 1.00x |", out)

    def test_fallback_kernel_is_listed_but_not_in_the_geomean(self):
        b = pair("dda", "engine", 100.0, 150.0)
        b += bench("dda", "cranium", 50.0, "-142", kernel_request="generic", kernel="generic")
        b += bench("dda", "cranium", 51.0, "-142", kernel_request="auto", kernel="generic")
        out = tables_py(write(self.dir, b))
        self.assertIn("| cranium iso -142 | dda | generic | 50 | 51 | 1.02x |", out)
        self.assertIn("| dda | 1 | 1.50x | 1.50x | 1.50x |", out)

    def test_timeline_table_only_with_its_counters(self):
        b = bench("dda", "engine", 100.0)
        for e in b:
            e.update(sm_busy=0.7, tail_share=0.2, longest_share=0.3)
        b += bench("reference", "engine", 200.0)  # no timeline counters: no cell
        out = tables_py(write(self.dir, b))
        self.assertIn("Launch timeline of one frame", out)
        self.assertIn("| dda | 70% / 20% / 30% |", out)
        self.assertNotIn("| reference | -", out)
        self.assertNotIn("Launch timeline", tables_py(write(self.dir, bench("dda", "engine", 100.0), "none.json")))

    def test_no_pairs_no_table_and_old_files_unchanged(self):
        out = tables_py(write(self.dir, bench("dda", "engine", 100.0, old_format=True)))
        self.assertNotIn("Specialised kernels", out)
        self.assertNotIn("Kernel:", out)
        self.assertIn("| dda | 96 | 32 | 0 | 25% | 100 | 1.00x |", out)
        # auto only: table 1 from it, said so, and no spec table.
        out = tables_py(write(self.dir, bench("dda", "engine", 150.0), "auto.json"))
        self.assertIn("Kernel: `--kernels auto`", out)
        self.assertNotIn("Specialised kernels", out)
        self.assertIn("| dda | 96 | 32 | 0 | 25% | 150 | 1.00x |", out)

    def test_tree_cache_rows_left_out(self):
        for name, b in (("both.json", pair("dda", "engine", 100.0, 150.0) + cache_pair("dda", "engine", 150.0, 999.0)),
                        ("auto.json", cache_pair("dda", "engine", 150.0, 999.0))):  # the cached rows' own kernel
            out = tables_py(write(self.dir, b, name))
            self.assertNotIn("999", out, name)
            self.assertIn("Left out: 3 repetitions with the tree pre-cached", out)
        self.assertIn("| dda | 96 | 32 | 0 | 25% | 150 | 1.00x |", out)


class Thesis(Temp):
    def build(self, benchmarks):
        write(self.dir, benchmarks)
        data = Data(*obr.load_records(self.dir))
        tables = build_tables(data, occ.load_thesis_values())
        return {t.stem: t for t in tables}

    def test_tree_cache_pairs_fill_6_5(self):
        b = (pair("dda", "engine", 100.0, 150.0) + pair("stackless", "engine", 90.0, 120.0) +
             cache_pair("stackless", "engine", 120.0, 132.0) + cache_pair("stackless", "tooth", 50.0, 40.0, "160"))
        t = self.build(b)
        t65 = t["table_6_5_precache"]
        md = t65.markdown()
        self.assertNotIn("not measured yet", md)
        self.assertIn("| engine | stackless | {} → {} | 120 | 132 | 1.10× | 3 (73 nodes) | 146 | — |".format(
            SPEC_D7, SPEC_D7_TOP), md)
        self.assertIn("| tooth | stackless | {} → {} | 50.0 | 40.0 | 0.80× |".format(SPEC_D7, SPEC_D7_TOP), md)
        self.assertEqual([r[:9] for r in t65.csv_rows],
                         [["engine", "80", "stackless", "120.00", "132.00", "1.1000", 3, 73, "146"],
                          ["tooth", "160", "stackless", "50.00", "40.00", "0.8000", 3, 73, "146"]])
        self.assertIn("our copy of the thesis ends before table 6.5, p. 45", md)
        # dda has no cache pair: no row.
        self.assertNotIn("| engine | dda |", md)
        claims = {r[0]: r for r in t["claims"].csv_rows}
        self.assertIn("gain: 0.80–1.10× over 2 pairs (table 6.5)", claims["precache_depth3"][5])

    def test_6_5_not_measured_without_pairs(self):
        t = self.build(pair("dda", "engine", 100.0, 150.0))
        self.assertIn("not measured yet (needs: octbench-bench --tree-caches none,shared",
                      t["table_6_5_precache"].markdown())
        claims = {r[0]: r for r in t["claims"].csv_rows}
        self.assertIn("gain: not measured yet", claims["precache_depth3"][5])

    def test_other_tables_stay_generic_when_both_are_there(self):
        b = (pair("dda", "engine", 100.0, 150.0) + pair("stackless", "engine", 90.0, 300.0) +
             cache_pair("stackless", "engine", 300.0, 330.0))
        t = self.build(b)
        t66 = t["table_6_6_speedup"]
        self.assertEqual([r[:5] for r in t66.csv_rows if r[0] == "engine"],
                         [["engine", "80", "dda", "100.00", "1.0000"], ["engine", "80", "stackless", "90.00", "0.9000"]])
        self.assertTrue(any(n.startswith("Kernel: the generic one") for n in t66.notes), t66.notes)
        # sm90: the generic kernels' attributes only (96 registers), not the specialised ones (64).
        self.assertEqual({r[6] for r in t["occupancy_sm90"].csv_rows}, {96})

    def test_auto_only_tables_say_so(self):
        t = self.build(bench("dda", "engine", 100.0) + bench("stackless", "engine", 250.0))
        t66 = t["table_6_6_speedup"]
        self.assertEqual([r[4] for r in t66.csv_rows if r[0] == "engine"], ["1.0000", "2.5000"])
        note = [n for n in t66.notes if n.startswith("Kernel:")]
        self.assertEqual(len(note), 1)
        self.assertIn("`kernel_request=auto`", note[0])
        self.assertIn("`{}`".format(SPEC_D7), note[0])
        self.assertNotIn("Mixed", note[0])

    def test_auto_only_mixed_kernels_are_flagged(self):
        b = (bench("stackless", "engine", 100.0) +
             bench("stackless", "engine", 80.0, placement="tex3d-linear", kernel="generic"))
        t = self.build(b)
        note = [n for n in t["internal_index_2d_vs_linear"].notes if n.startswith("Kernel:")]
        self.assertEqual(len(note), 1)
        self.assertIn("Mixed", note[0])

    def test_old_rows_get_no_kernel_note(self):
        t = self.build(bench("dda", "engine", 100.0, old_format=True) +
                       bench("stackless", "engine", 50.0, old_format=True))
        for stem, table in t.items():
            self.assertFalse(any(n.startswith("Kernel:") for n in table.notes), stem)

    def test_generate_and_check_with_both_kernels(self):
        b = pair("dda", "engine", 100.0, 150.0) + cache_pair("stackless", "engine", 120.0, 132.0)
        write(self.dir, b)
        out = os.path.join(self.dir, "thesis")
        with redirect_stdout(io.StringIO()), redirect_stderr(io.StringIO()):
            generate(self.dir, out)
            self.assertEqual(check(self.dir, out), 0)
        with open(os.path.join(out, "README.md")) as f:
            self.assertIn("| Table 6.5: performance gain for tree pre-cached in shared memory | "
                          "`table_6_5_precache.md`, `table_6_5_precache.csv` | measured |", f.read())


if __name__ == "__main__":
    unittest.main()
