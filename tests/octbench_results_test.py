#!/usr/bin/env python3
"""Tests of analysis/octbench_results.py, the one reader of octbench-bench JSON (standard library).

    /usr/bin/python3 tests/octbench_results_test.py -v

1. bench_axes: the axes of representative benchmarks (names of files written
   before labels, labels before and after the kernel fields, a quality-knob
   run, renderer=auto, median aggregates, a label with , and ; separators)
   are fixed below as whole dicts: the thesis tables are built from them, so
   a change to the reader that moves one axis of one benchmark shows here.
2. load: the rows (per repetition) of the same benchmarks, also whole.
3. load_records: the median aggregate, else the repetitions' median; the
   repetitions' count and spread; errored runs and skipped folders left out.
4. label_pairs: values holding commas (auto_ms), , and ; as separators.
5. The two views agree on the committed results: every record's axes are
   those of a row of its file.
6. load_bench: a bench JSON file's rows and context as load reads them
   (context {} where it has none), a file cut short up to its last complete
   benchmark; None for render --stats JSON, sweep lines, other JSON, text
   that is no JSON, a file not UTF-8 and a missing file; every committed
   bench JSON as load reads it, every other committed JSON None.
"""

import io
import json
import os
import re
import shutil
import sys
import tempfile
import unittest
from contextlib import redirect_stderr

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "analysis"))
import octbench_results as obr  # noqa: E402

# The axes of a benchmark at octbench-bench's defaults (thesis BASELINE, generic kernel); the cases say how
# theirs differ.
AT_DEFAULTS = {"alpha": "1", "block": "16x16", "iso_test": "exact", "kernel": "generic", "kernel_request": "generic",
               "macro_levels": 3, "placement": "tex3d-tex2d", "precache": "off", "reg_cap": 0, "schedule": "blocks",
               "shading": "lit", "size": "512x512", "threads": 256}
ROW_DEFAULTS = {"block": "16x16", "coop": "-1", "cell_masks": "off", "beam": "0", "kernel": "generic", "kernel_request": "generic", "levels": 3,
                "placement": "tex3d-tex2d", "reg": "reg0", "schedule": "blocks", "size": "512x512",
                "specialised": False, "threads": "256thr", "tree_cache": "none"}

GB = "/iterations:1/manual_time"
N_NAME_ONLY = "fps/dda/bucky/L3/iso128/256thr/16x16/reg0/tex3d-tex2d/512x512" + GB
N_NAME_ONLY_2 = "fps/stackless-thesis/cranium/L4/iso-142/64thr/8x8/reg64/tex3d-linear/1024x1024/repeats:3/manual_time"
N_OLD = "fps/dda/cranium/L3/iso-142/256thr/16x16/reg0/tex3d-tex2d/512x512" + GB
L_OLD = "renderer=dda dataset=cranium iso=-142 levels=3 threads=256 block=16x16 reg=0 schedule=blocks " \
        "placement=tex3d-tex2d size=512x512"
N_NEW = "fps/stackless/engine@1024/L4/iso80/128thr/16x8/reg64/spread/treecache/coop2/tex3d-linear/1024x1024" + GB
L_NEW = "renderer=stackless dataset=engine@1024 iso=80 levels=4 threads=128 block=16x8 reg=64 schedule=spread " \
        "tree_cache=shared coop=2 placement=tex3d-linear size=1024x1024 iso_test=exact alpha=1 shading=lit " \
        "cell_masks=on beam=8 kernel_request=auto kernel=opaque-exact-d7-topcache-nocount"
N_KNOBS = "fps/stackless-thesis/engine/L3/iso80/256thr/16x16/reg0/tex3d-tex2d/512x512/linear/thr0.01/a0.3/generic" + GB
L_KNOBS = "renderer=stackless-thesis dataset=engine iso=80 levels=3 threads=256 block=16x16 reg=0 schedule=blocks " \
          "tree_cache=none coop=-1 placement=tex3d-tex2d size=512x512 iso_test=linear stackless_threshold=0.01 " \
          "alpha=0.3 shading=lit kernel_request=generic kernel=generic"
N_AUTO = "fps/auto/stent/Lauto/iso300/256thr/16x16/reg0/tex3d-tex2d/512x512" + GB
L_AUTO = "renderer=auto chosen_renderer=reference dataset=stent iso=300 levels=3 threads=256 block=16x16 reg=0 " \
         "schedule=blocks tree_cache=none coop=-1 placement=tex3d-tex2d size=512x512 iso_test=exact alpha=1 " \
         "shading=lit kernel_request=auto kernel=opaque-exact-d7-nocount auto_frames=8 " \
         "auto_ms=dda:3:0.3267,reference:3:0.2461"
N_AGG = "fps/oracle/tooth/L2/iso160/256thr/16x16/reg0/tex3d-tex2d/512x512" + GB
COUNTERS = {"macro_levels": 3.0, "reg_cap": 0.0, "tree_cache": 0.0}

# (what, entry, its axes, its row: None where it is no repetition or has no row).
CASES = [
    ("name only (before labels)",
     {"name": N_NAME_ONLY, "run_name": N_NAME_ONLY, "run_type": "iteration", "fps": 5000.0},
     dict(AT_DEFAULTS, renderer="dda", dataset="bucky", iso="128"),
     dict(ROW_DEFAULTS, renderer="dda", dataset="bucky", iso="128")),
    ("name only: a hyphenated renderer, negative iso, register cap, linear tree",
     {"name": N_NAME_ONLY_2, "run_type": "iteration", "fps": 700.0},
     dict(AT_DEFAULTS, renderer="stackless-thesis", dataset="cranium", iso="-142", macro_levels=4, block="8x8",
          threads=64, reg_cap=64, placement="tex3d-linear", size="1024x1024", stackless_threshold="0.001"),
     dict(ROW_DEFAULTS, renderer="stackless-thesis", dataset="cranium", iso="-142", levels=4, block="8x8",
          threads="64thr", reg="reg64", placement="tex3d-linear", size="1024x1024")),
    ("label before the kernel fields",
     {"name": N_OLD, "run_name": N_OLD, "run_type": "iteration", "label": L_OLD, "fps": 4000.0, "macro_levels": 3.0,
      "iso": -142.0, "reg_cap": 0.0},
     dict(AT_DEFAULTS, renderer="dda", dataset="cranium", iso="-142"),
     dict(ROW_DEFAULTS, renderer="dda", dataset="cranium", iso="-142")),
    ("label of today: tree cache, spread, coop, cell masks, auto kernel",
     {"name": N_NEW, "run_name": N_NEW, "run_type": "iteration", "label": L_NEW, "fps": 900.0, "macro_levels": 4.0,
      "iso": 80.0, "reg_cap": 64.0, "tree_cache": 1.0, "specialised": 1.0, "block_x": 16.0, "block_y": 8.0,
      "threads": 1},
     dict(AT_DEFAULTS, renderer="stackless", dataset="engine@1024", iso="80", macro_levels=4, block="16x8",
          threads=128, reg_cap=64, placement="tex3d-linear", size="1024x1024", schedule="spread", precache="on",
          precache_depth=3, kernel_request="auto", kernel="opaque-exact-d7-topcache-nocount"),
     dict(ROW_DEFAULTS, renderer="stackless", dataset="engine@1024", iso="80", levels=4, block="16x8",
          threads="128thr", reg="reg64", placement="tex3d-linear", size="1024x1024", schedule="spread",
          tree_cache="shared", coop="2", cell_masks="on", beam="8", kernel_request="auto",
          kernel="opaque-exact-d7-topcache-nocount", specialised=True)),
    ("label of a quality-knob run",
     dict(COUNTERS, name=N_KNOBS, run_name=N_KNOBS, run_type="iteration", label=L_KNOBS, fps=3000.0, iso=80.0,
          specialised=0.0),
     dict(AT_DEFAULTS, renderer="stackless-thesis", dataset="engine", iso="80", iso_test="linear",
          stackless_threshold="0.01", alpha="0.3"),
     dict(ROW_DEFAULTS, renderer="stackless-thesis", dataset="engine", iso="80")),
    ("renderer=auto: chosen_renderer, auto_ms with commas, Lauto in the name",
     dict(COUNTERS, name=N_AUTO, run_name=N_AUTO, run_type="iteration", label=L_AUTO, fps=6000.0, iso=300.0),
     dict(AT_DEFAULTS, renderer="auto", dataset="stent", iso="300", kernel_request="auto",
          kernel="opaque-exact-d7-nocount"),
     dict(ROW_DEFAULTS, renderer="auto", chosen_renderer="reference", dataset="stent", iso="300",
          kernel_request="auto", kernel="opaque-exact-d7-nocount", specialised=True)),
    ("median aggregate of a name-only benchmark",
     {"name": N_AGG + "_median", "run_name": N_AGG, "run_type": "aggregate", "aggregate_name": "median",
      "fps": 9000.0},
     dict(AT_DEFAULTS, renderer="oracle", dataset="tooth", iso="160", macro_levels=2), None),
    ("median aggregate without run_name",
     {"name": "fps/oracle/tooth/L2/iso160/256thr/16x16/reg0/tex3d-tex2d/512x512_median", "run_type": "aggregate",
      "aggregate_name": "median", "fps": 9000.0},
     dict(AT_DEFAULTS, renderer="oracle", dataset="tooth", iso="160", macro_levels=2), None),
    ("label with , and ; separators",
     {"name": "fps/case7", "run_type": "iteration",
      "label": "renderer=skipstore dataset=engine@1024, macro_levels=4;block=8x8 reg_cap=64 placement=tex3d-linear "
               "size=1024x1024 iso=80"},
     dict(AT_DEFAULTS, renderer="skipstore", dataset="engine@1024", iso="80", macro_levels=4, block="8x8", threads=64,
          reg_cap=64, placement="tex3d-linear", size="1024x1024"), None),
]


class Axes(unittest.TestCase):
    def test_bench_axes(self):
        for what, entry, axes, _ in CASES:
            self.assertEqual(obr.bench_axes(entry), axes, what)

    def test_rows(self):
        for what, entry, _, row in CASES:
            if row is None:
                continue
            rows, _ = obr._bench({"benchmarks": [entry]})
            self.assertEqual(len(rows), 1, what)
            self.assertEqual({k: v for k, v in rows[0].items() if k not in ("fps", "raw")}, row, what)
            self.assertEqual((rows[0]["fps"], rows[0]["raw"]), (entry["fps"], entry), what)

    def test_aggregates_are_no_rows(self):
        rows, _ = obr._bench({"benchmarks": [c[1] for c in CASES if c[3] is None and c[1]["run_type"] == "aggregate"]})
        self.assertEqual(rows, [])

    def test_label_pairs(self):
        self.assertEqual(obr.label_pairs(L_AUTO)["auto_ms"], "dda:3:0.3267,reference:3:0.2461")
        self.assertEqual(obr.label_pairs("renderer=a dataset=b@2, levels=4;block=8x8"),
                         {"renderer": "a", "dataset": "b@2", "levels": "4", "block": "8x8"})
        self.assertEqual(obr.label_pairs(""), {})
        self.assertEqual(obr.label_pairs(None), {})
        # The label as octbench-bench writes it: white-space separated pairs, read as str.split reads them.
        for _, entry, _, _ in CASES[:6]:
            label = entry.get("label", "")
            self.assertEqual(obr.label_pairs(label), dict(i.split("=", 1) for i in label.split() if "=" in i))


def entry(name, fps, run_type="iteration", **kw):
    e = {"name": name, "run_name": name, "run_type": run_type, "repetitions": 3, "fps": fps}
    e.update(kw)
    return e


def aggregate(name, agg, fps, **kw):
    return dict(entry(name, fps, "aggregate", **kw), name=name + "_" + agg, aggregate_name=agg)


LABEL = ("renderer=stackless dataset=engine iso=80 levels=3 threads=256 block=16x16 reg=0 schedule=blocks "
         "tree_cache=none coop=-1 placement=tex3d-tex2d size=512x512 kernel_request=generic kernel=generic")
N1 = "fps/stackless/engine/L3/iso80/256thr/16x16/reg0/tex3d-tex2d/512x512/generic" + GB
N2 = "fps/dda/engine/L2/iso80/256thr/16x16/reg0/tex3d-tex2d/512x512" + GB
N3 = "fps/oracle/tooth/L3/iso160/256thr/16x16/reg0/tex3d-tex2d/512x512" + GB
N4 = "fps/reference/bucky/L3/iso128/256thr/16x16/reg0/tex3d-tex2d/512x512" + GB
BENCH = ([entry(N1, f, label=LABEL, registers=r) for f, r in ((100.0, 96), (300.0, 96), (110.0, 97))] +
         [aggregate(N1, "mean", 200.0, label=LABEL, registers=96), aggregate(N1, "median", 123.0, label=LABEL),
          aggregate(N1, "stddev", 9.0, label=LABEL)] +
         [entry(N2, f, registers=r) for f, r in ((100.0, 90), (300.0, 92), (110.0, 94))] +
         [aggregate(N3, "median", 50.0, repetitions=5)] +
         [entry(N4, 40.0), entry(N4, 0.0, error_occurred=True, error_message="out of memory")])


class Records(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="octbench_results_test.")

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def write(self, rel, j):
        path = os.path.join(self.dir, rel)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "w") as f:
            json.dump(j, f)

    def test_medians_counts_and_spreads(self):
        self.write("bench.json", {"context": {"date": "1"}, "benchmarks": BENCH})
        self.write("baseline/old.json", {"context": {"date": "2"}, "benchmarks": BENCH})  # left out: earlier commits
        self.write("agreement/render.json", {"renderers": []})  # not bench JSON
        recs, files = obr.load_records(self.dir)
        self.assertEqual(sorted(files), ["bench.json"])
        got = [(r["renderer"], r["dataset"], r["macro_levels"], r.get("fps"), r.reps, r.spread, r.src,
                r.get("registers")) for r in recs]
        self.assertEqual(got, [
            ("reference", "bucky", 3, 40.0, 1, None, "bench.json", None),  # the errored repetition dropped
            ("dda", "engine", 2, 110.0, 3, 2.0, "bench.json", 92),  # no aggregate: the repetitions' median
            ("stackless", "engine", 3, 123.0, 3, 2.0, "bench.json", None),  # the median aggregate, as it is
            ("oracle", "tooth", 3, 50.0, 5, None, "bench.json", None),  # an aggregate alone: its repetitions
        ])
        self.assertEqual(recs[2]["kernel_request"], "generic")  # /generic in the name, kernel_request in the label


class LoadBench(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="octbench_results_test.")

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def write(self, name, text, mode="w"):
        path = os.path.join(self.dir, name)
        with open(path, mode) as f:
            f.write(text)
        return path

    def test_bench_json_as_load_reads_it(self):
        path = self.write("bench.json", json.dumps({"context": {"gpu": "H999"}, "benchmarks": BENCH}))
        rows, context = obr.load_bench(path)
        self.assertEqual((rows, context), obr.load(path))
        self.assertEqual(context, {"gpu": "H999"})
        # The repetitions: aggregates and the errored run are no rows.
        self.assertEqual([(r["renderer"], r["fps"]) for r in rows],
                         [("stackless", 100.0), ("stackless", 300.0), ("stackless", 110.0), ("dda", 100.0),
                          ("dda", 300.0), ("dda", 110.0), ("reference", 40.0)])

    def test_context_missing_or_no_object(self):
        entry = {"fps": 50.0, "label": "renderer=dda dataset=toy iso=80 schedule=spread"}
        for j in ({"benchmarks": [entry]}, {"context": None, "benchmarks": [entry]},
                  {"context": [1], "benchmarks": [entry]}):
            rows, context = obr.load_bench(self.write("bench.json", json.dumps(j)))
            self.assertEqual(context, {}, j)
            self.assertEqual([(r["renderer"], r["dataset"], r["iso"], r["schedule"], r["fps"]) for r in rows],
                             [("dda", "toy", "80", "spread", 50.0)], j)

    def test_cut_short(self):
        text = json.dumps({"context": {"date": "1"}, "benchmarks": BENCH[:3]}, indent=2)
        cut = text[:text.rindex('"fps"')]  # inside the third benchmark record
        path = self.write("cut.json", cut)
        err = io.StringIO()
        with redirect_stderr(err):
            rows, context = obr.load_bench(path)
        self.assertEqual([r["fps"] for r in rows], [100.0, 300.0])
        self.assertEqual(context, {"date": "1"})
        self.assertIn("cut short; read its 2 complete benchmark records", err.getvalue())

    def test_other_files_are_none(self):
        sweep = json.dumps({"key": "k", "renderer": "dda", "volume": "a.nrrd", "iso": 80, "macro_levels": 3,
                            "width": 8, "height": 8})
        others = {
            "render.json": json.dumps({"volume": "a.nrrd", "renderers": []}),
            "sweep.json": sweep + "\n" + sweep + "\n",
            "one-line-sweep.json": sweep,
            "provenance.json": json.dumps({"provenance": {"git_sha": "x"}, "volume": "engine"}),
            "list.json": json.dumps([{"benchmarks": []}]),
            "no-list.json": json.dumps({"context": {}, "benchmarks": {"name": "x"}}),
            "text.json": "not json\n",
            "empty.json": "",
        }
        for name, text in others.items():
            self.assertIsNone(obr.load_bench(self.write(name, text)), name)
        self.assertIsNone(obr.load_bench(self.write("binary.json", b'\xff\xfe{"benchmarks": []}', "wb")))
        self.assertIsNone(obr.load_bench(os.path.join(self.dir, "missing.json")))
        self.assertIsNone(obr.load_bench(self.dir))  # a folder
        # load reads the render and sweep files as their kinds (load_bench only leaves them out).
        self.assertEqual(len(obr.load(os.path.join(self.dir, "sweep.json"))[0]), 2)

    def test_renderers_are_the_registry(self):
        # variants/variants.h: Traversals in order, each variant's kName in its header.
        root = ROOT
        with open(os.path.join(root, "variants", "variants.h")) as f:
            text = f.read()
        names = re.search(r"using Traversals = TypeList<([^>]*)>;", text).group(1).replace("\n", " ").split(",")
        kname = {}
        for d in os.listdir(os.path.join(root, "variants")):
            h = os.path.join(root, "variants", d, d + ".h")
            if os.path.isfile(h):
                with open(h) as f:
                    src = f.read()
                for struct, name in re.findall(r"struct (\w+Traversal)\b[^{]*\{[^}]*?kName = \"([^\"]+)\"", src, re.S):
                    kname[struct] = name
        self.assertEqual(obr.RENDERERS, [kname[n.strip()] for n in names])

    def test_rows_take_their_axes_from_the_spec(self):
        # harness/record/results.h runRow: the axes in "spec"; the top level's numbers need not name them.
        spec = {"renderer": "fullstack", "macro_levels": 4, "iso": 0.5, "width": 16, "height": 8,
                "placement": "global-linear", "launch": "64thr/8x8/reg0/spread", "kernel_request": "generic"}
        gpu = {"spec": spec, "device": "gpu", "renderer": "fullstack", "kernel": "generic", "fps_avg": 12.5,
               "volume": "dir/engine.nrrd"}
        cpu = dict(gpu, device="cpu")
        rows, _ = obr.load(self.write("render-spec.json", json.dumps({"volume": "dir/engine.nrrd",
                                                                       "renderers": [gpu, cpu]})))
        self.assertEqual([(r["renderer"], r["levels"], r["block"], r["schedule"], r["placement"], r["size"],
                           r["kernel_request"], r["fps"]) for r in rows],
                         [("fullstack", 4, "8x8", "spread", "global-linear", "16x8", "generic", None),
                          ("fullstack", 4, "-", obr.DEFAULTS["schedule"], "cpu", "16x8", "generic", None)])
        rows, _ = obr.load(self.write("sweep-spec.json", json.dumps(gpu) + "\n" + json.dumps(cpu) + "\n"))
        self.assertEqual([(r["dataset"], r["fps"], r["placement"]) for r in rows],
                         [("engine", 12.5, "global-linear"), ("engine", 12.5, "cpu")])

    def test_committed_bench_files_as_load_reads_them(self):
        results = os.path.join(ROOT, "results")
        n = 0
        for root, _, names in sorted(os.walk(results)):
            for name in sorted(names):
                if not name.endswith(".json"):
                    continue
                path = os.path.join(root, name)
                got = obr.load_bench(path)
                if obr.kind(path) == "bench":
                    self.assertEqual(got, obr.load(path), path)
                    n += 1
                else:
                    self.assertIsNone(got, path)
        self.assertTrue(n)


class CommittedResults(unittest.TestCase):
    AXES = (("renderer", "renderer"), ("dataset", "dataset"), ("iso", "iso"), ("macro_levels", "levels"),
            ("block", "block"), ("placement", "placement"), ("size", "size"), ("schedule", "schedule"),
            ("kernel_request", "kernel_request"), ("kernel", "kernel"))

    def test_records_are_rows(self):
        results = os.path.join(ROOT, "results")
        cards = sorted(c for c in os.listdir(results) if os.path.isdir(os.path.join(results, c, "thesis")))
        self.assertTrue(cards)
        for card in cards:
            folder = os.path.join(results, card)
            recs, files = obr.load_records(folder)
            self.assertTrue(recs, card)
            seen = {}
            for rel in files:
                rows, _ = obr.load(os.path.join(folder, rel))
                seen[rel] = {tuple(r[b] for _, b in self.AXES) + (r["reg"], r["tree_cache"]) for r in rows}
            for r in recs:
                key = tuple(r[a] for a, _ in self.AXES) + ("reg{}".format(r["reg_cap"]),
                                                         "shared" if r["precache"] == "on" else "none")
                self.assertIn(key, seen[r.src], (card, r.src))


if __name__ == "__main__":
    unittest.main()
