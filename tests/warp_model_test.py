#!/usr/bin/env python3
"""Tests of analysis/warp_model.py on a hand-made steps file (standard library only).

A 32x3 image, one warp per row (--tile 32x1): row 0 two lanes "mME" and "MNE",
row 1 no steps at all, row 2 one dda-like lane "EEN" (cells only). The costs
of both loop models are worked out by hand from the default costs; the root
search is charged at a hit ray's last N only; the spread schedule's warps;
malformed files and tiles are refused; the frame model's fetches, its
SM simulation and ratio errors (worked by hand on tiny launches).
"""

import importlib.util
import io
import os
import tempfile
import unittest
from contextlib import redirect_stdout, redirect_stderr

HERE = os.path.dirname(os.path.abspath(__file__))
spec = importlib.util.spec_from_file_location("warp_model", os.path.join(HERE, "..", "analysis", "warp_model.py"))
wm = importlib.util.module_from_spec(spec)
spec.loader.exec_module(wm)

C = wm.DEFAULT_COSTS


def steps_file(rows, hits=()):
    lines = ["# octbench steps: test", "# per pixel: x y hit steps"]
    for y, row in enumerate(rows):
        for x in range(32):
            lines.append("%d %d %d %s" % (x, y, 1 if (x, y) in hits else 0, row.get(x, "-")))
    f = tempfile.NamedTemporaryFile("w", suffix=".txt", delete=False)
    f.write("\n".join(lines) + "\n")
    f.close()
    return f.name


class WarpModel(unittest.TestCase):
    def setUp(self):
        self.path = steps_file([{0: "mME", 1: "MNE"}, {}, {0: "EEN"}])

    def tearDown(self):
        os.unlink(self.path)

    def as_reference(self):
        # The steps file's header as `octbench steps` writes it, naming its renderer (the probe's costs are per
        # renderer).
        lines = open(self.path).read().splitlines()
        lines[0] = "# octbench steps: /d/engine.nrrd iso 80 renderer reference L 3 size 32x3 angle 0"
        with open(self.path, "w") as f:
            f.write("\n".join(lines) + "\n")

    def test_costs_by_hand(self):
        rays, w, h = wm.load(self.path)
        self.assertEqual((w, h), (32, 3))
        row0 = ["mME", "MNE"] + [""] * 30
        leaf_enter = C["leaf"] + C["enter"]
        nonempty = C["cell"] + C["exact"]
        # flat: {m, M} | {M, N} | {E, E}
        flat = C["ray"] + leaf_enter + (leaf_enter + nonempty) + C["cell"]
        self.assertEqual(wm.flat(row0, C)[0], flat)
        # nested: {m, M} then M's cells N, E; then M and its cell E
        nested = C["ray"] + leaf_enter + nonempty + C["cell"] + leaf_enter + C["cell"]
        self.assertEqual(wm.nested(row0, C)[0], nested)
        self.assertEqual(wm.flat(row0, C)[1], dict(leaf=2, node=0, enter=2, cell=2, exact=1, search=0, share=0, skip=0))
        self.assertEqual(wm.flat([""] * 32, C)[0], C["idle"])
        dda = C["ray"] + 2 * C["cell"] + nonempty  # a cell loop alone: the same in both models
        self.assertEqual(wm.flat(["EEN"], C)[0], dda)
        self.assertEqual(wm.nested(["EEN"], C)[0], dda)
        s = wm.summary(rays, w, h, 32, 1, wm.nested, C)
        self.assertEqual((s["max"], s["tile"], s["warps"]), (nested, (0, 0), 3))
        self.assertEqual(s["sum"], nested + C["idle"] + dda)
        self.assertEqual(s["lanes_max"], C["ray"] + leaf_enter + nonempty + C["cell"])  # "MNE" alone
        self.assertEqual(s["lone"], s["lanes_max"])

    def test_merged_by_hand(self):
        # merged: one walker step for every grid, so {M, N} pays the dearer of leaf and cell, times 1 + mix.
        row0 = ["mME", "MNE"] + [""] * 30
        mixed = max(C["leaf"], C["cell"]) * (1 + C["mix"])
        want = C["ray"] + (C["leaf"] + C["enter"]) + (mixed + C["enter"] + C["exact"]) + C["cell"]
        self.assertAlmostEqual(wm.merged(row0, C)[0], want)
        self.assertEqual(wm.merged(row0, C)[1], wm.flat(row0, C)[1])  # the same iterations, kinds counted alike
        self.assertEqual(wm.merged(row0, dict(C, mix=0))[0], want - max(C["leaf"], C["cell"]) * C["mix"])
        self.assertEqual(wm.merged(["EEN"], C)[0], wm.flat(["EEN"], C)[0])  # one kind of step: as flat

    def test_lane_cost(self):
        # lane: per lane of an iteration that reads corners (E, N, the hit's cell), in both loop models.
        c = dict(C, lane=7)
        row0 = ["mME", "MNE"] + [""] * 30
        self.assertEqual(wm.flat(row0, c)[0], wm.flat(row0, C)[0] + 7 * 3)  # {m, M} | {M, N} | {E, E}
        self.assertEqual(wm.nested(row0, c)[0], wm.nested(row0, C)[0] + 7 * 3)
        self.assertEqual(wm.flat(["Mee"] + [""] * 31, c)[0], wm.flat(["Mee"] + [""] * 31, C)[0])  # masked: none

    def test_masked_cells(self):
        # e (a cell a mask steps over, --cell-masks on) costs `skip`, not a cell step, and waits on no fetch.
        masked = ["MeeN", "MNee"] + [""] * 30
        plain = ["MEEN", "MNEE"] + [""] * 30
        leaf_enter = C["leaf"] + C["enter"]
        nonempty = C["cell"] + C["exact"]
        # iterations {M, M} | {e, N} | {e, e} | {N, e}: a diverged pair pays both kinds, a shared kind once
        self.assertEqual(wm.flat(masked, C)[0], C["ray"] + leaf_enter + 2 * (C["skip"] + nonempty) + C["skip"])
        self.assertEqual(wm.flat(plain, C)[0], C["ray"] + leaf_enter + 2 * nonempty + C["cell"])
        self.assertEqual(wm.flat(masked, C)[1]["skip"], 3)
        self.assertEqual(wm.fetches(["Mee"] + [""] * 31, ahead=False), 1)  # the leaf step only
        self.assertEqual(wm.fetches(["MEE"] + [""] * 31, ahead=False), 3)

    def test_probe_costs(self):
        # --probe: the costs, in cycles, of the steps file's renderer from `octbench probe --json`, --costs on
        # top, idle = the ray's cost; the slowest warp is then also printed in microseconds.
        import json
        self.as_reference()
        probe = tempfile.NamedTemporaryFile("w", suffix=".json", delete=False)
        json.dump({"renderers": [{"renderer": "fullstack", "warp_model_costs": "leaf=1,cell=1"},
                                 {"renderer": "reference", "warp_model_costs":
                                  "leaf=700,enter=20,node=0,cell=650,exact=200,search=1500,skip=0,ray=3700"}]}, probe)
        probe.close()
        try:
            c = wm.probe_costs(probe.name, self.path, "skip=300")
            self.assertEqual((c["leaf"], c["enter"], c["cell"], c["search"], c["skip"], c["idle"]),
                             (700, 20, 650, 1500, 300, 3700))
            out = io.StringIO()
            with redirect_stdout(out):
                self.assertEqual(wm.main([self.path, "--tile", "32x1", "--probe", probe.name, "--clock", "2"]), 0)
            self.assertIn("cycles = ", out.getvalue())
            self.assertIn("us at 2.00 GHz (probe costs)", out.getvalue())
            # --measured: the probe's recorded longest warp of the frame against the model's slowest.
            with open(probe.name) as f:
                j = json.load(f)
            j["renderers"][1]["slowest_warps"] = [{"cycles": 5000.0}, {"cycles": 8000.0}]
            with open(probe.name, "w") as f:
                json.dump(j, f)
            c = wm.probe_costs(probe.name, self.path)
            slowest = max(wm.flat(lanes, c)[0] for _, lanes in wm.warps(wm.load(self.path)[0], 32, 3, 32, 1))
            out = io.StringIO()
            with redirect_stdout(out):
                self.assertEqual(wm.main([self.path, "--tile", "32x1", "--probe", probe.name, "--measured",
                                          probe.name]), 0)
            self.assertIn("the frame's longest warp 8000 cycles (%s): model / measured - 1 = %+.3f" %
                          (probe.name, slowest / 8000 - 1), out.getvalue())
            other = steps_file([{0: "ME"}])
            try:
                with self.assertRaises(ValueError):  # no renderer in its header: no probe of it
                    wm.probe_costs(probe.name, other)
            finally:
                os.unlink(other)
        finally:
            os.unlink(probe.name)

    def test_stamp_excess(self):
        # A probe with each slowest ray also unstamped: the stamps' excess per event (median over the warps of
        # (stamped - unstamped) / events) comes off every cost by the events it nets (STAMPS_PER_COST).
        import json
        self.as_reference()
        warps = [{"slowest_ray_alone_cycles": 1000 + 10 * n, "slowest_ray_unstamped_cycles": 1000,
                  "slowest_ray_events": n} for n in (10, 20, 40)]  # 10 cycles per event each
        warps[2]["slowest_ray_unstamped_cycles"] = 1400 - 400  # the same
        probe = tempfile.NamedTemporaryFile("w", suffix=".json", delete=False)
        json.dump({"renderers": [{"renderer": "reference", "slowest_warps": warps, "warp_model_costs":
                                  "leaf=700,enter=20,node=0,cell=650,exact=200,search=1500,skip=0,ray=3700"}]}, probe)
        probe.close()
        try:
            self.assertEqual(wm.stamp_excess(json.load(open(probe.name))["renderers"][0]), 10)
            c = wm.probe_costs(probe.name, self.path)
            self.assertEqual((c["leaf"], c["enter"], c["node"], c["cell"], c["exact"], c["search"], c["skip"],
                              c["ray"], c["idle"]), (690, 20, 0, 640, 190, 1500, 0, 3680, 3680))
        finally:
            os.unlink(probe.name)

    def test_together(self):
        # --together: per slowest warp of the probe, the frame's cycles, the warp alone, its slowest ray alone and
        # the model's flat union of the warp's lanes with the renderer's probe costs, and the ratios.
        import json
        self.as_reference()
        costs = "leaf=700,enter=20,node=0,cell=650,exact=200,search=1500,skip=0,ray=3700"
        c = wm.parse_costs(costs)
        c["idle"] = c["ray"]
        union = wm.flat(["mME", "MNE"] + [""] * 30, c)[0]  # row 0's warp
        rays = [{"x": x, "y": 0, "cycles": 1000 + x} for x in range(32)]
        probe = tempfile.NamedTemporaryFile("w", suffix=".json", delete=False)
        json.dump({"renderers": [{"renderer": "reference", "warp_model_costs": costs, "rays": rays,
                                  "slowest_warps": [{"cycles": 3 * union, "together_cycles": 1.5 * union,
                                                     "slowest_ray_alone_cycles": union / 2}]}]}, probe)
        probe.close()
        try:
            out = io.StringIO()
            with redirect_stdout(out):
                self.assertEqual(wm.main([self.path, "--together", probe.name]), 0)
            self.assertIn("reference     0 %10.0f %10.0f %10.0f %10.0f      1.50      2.00      3.00" %
                          (3 * union, 1.5 * union, union, union / 2), out.getvalue())
            self.assertIn("reference  median together / union 1.50, frame / together 2.00", out.getvalue())
            other = steps_file([{0: "ME"}])  # no renderer in its header: nothing to compare
            try:
                with redirect_stderr(io.StringIO()):
                    self.assertEqual(wm.main([other, "--together", probe.name]), 2)
            finally:
                os.unlink(other)
        finally:
            os.unlink(probe.name)

    def test_main_prints_both_models(self):
        out = io.StringIO()
        with redirect_stdout(out):
            self.assertEqual(wm.main([self.path, "--tile", "32x1", "--costs", "exact=0"]), 0)
        text = out.getvalue()
        self.assertIn("3 warps of 32x1", text)
        self.assertIn("exact=0", text)
        self.assertIn("flat / nested: slowest warp", text)
        self.assertIn("merged / nested: slowest warp", text)

    def test_timeline(self):
        # Measured durations proportional to the model's costs: both correlations 1;
        # a record of another shape is ignored.
        rays, w, h = wm.load(self.path)
        model = {t: wm.nested(l, C)[0] for t, l in wm.warps(rays, w, h, 32, 1)}
        rows = ["record,sm,block,start_ns,end_ns,cycles,x0,y0,x1,y1"]
        for i, ((x0, y0), cost) in enumerate(sorted(model.items())):
            rows.append("%d,0,0,100,%d,0,%d,%d,%d,%d" % (i, 100 + 2 * int(cost), x0, y0, x0 + 32, y0 + 1))
        rows.append("9,0,0,0,5,0,0,0,8,4")
        f = tempfile.NamedTemporaryFile("w", suffix=".csv", delete=False)
        f.write("\n".join(rows) + "\n")
        f.close()
        try:
            t = wm.load_timeline(f.name, 32, 1)
            self.assertEqual(sorted(t), sorted(model))
            self.assertAlmostEqual(t[(0, 0)], 2 * model[(0, 0)] / 1000.0)
            p, sp = wm.correlations([model[k] for k in sorted(t)], [t[k] for k in sorted(t)])
            self.assertAlmostEqual(p, 1.0)
            self.assertAlmostEqual(sp, 1.0)
            out = io.StringIO()
            with redirect_stdout(out):
                self.assertEqual(wm.main([self.path, "--tile", "32x1", "--timeline", f.name]), 0)
            self.assertIn("3 warps in both", out.getvalue())
            with redirect_stderr(io.StringIO()), redirect_stdout(io.StringIO()):  # no 8x4 record but the odd one
                self.assertEqual(wm.main([self.path, "--timeline", f.name]), 2)
        finally:
            os.unlink(f.name)
        self.assertAlmostEqual(wm.correlations([1, 2, 3], [3, 2, 1])[1], -1.0)
        self.assertAlmostEqual(wm.correlations([1, 1, 2], [5, 5, 9])[1], 1.0)  # ties share a rank

    def test_search_at_hits(self):
        # A hit ray ends at its hit cell, where the search runs: "mMNN" (a hit) shares row 0's warp with
        # "MNE" (no hit); row 1 holds a dda ray whose only step is its hit.
        path = steps_file([{0: "mMNN", 1: "MNE"}, {0: "N"}], hits={(0, 0), (0, 1)})
        try:
            rays, w, h = wm.load(path)
            self.assertEqual((rays[(0, 0)], rays[(1, 0)], rays[(0, 1)]), ("mMN" + wm.SEARCH, "MNE", wm.SEARCH))
            lanes = [rays[(0, 0)], rays[(1, 0)]]
            leaf_enter = C["leaf"] + C["enter"]
            nonempty = C["cell"] + C["exact"]
            # flat: {m, M} | {M, N} | {N, E} | {H}
            flat = C["ray"] + leaf_enter + (leaf_enter + nonempty) + nonempty + (nonempty + C["search"])
            self.assertEqual(wm.flat(lanes, C)[0], flat)
            self.assertEqual(wm.flat(lanes, C)[1], dict(leaf=2, node=0, enter=2, cell=3, exact=3, search=1, share=0, skip=0))
            # nested: {m, M}, then lane 1's cells N, E; lane 0's M, then its cells N, H
            nested = C["ray"] + leaf_enter + nonempty + C["cell"] + leaf_enter + nonempty + (nonempty + C["search"])
            self.assertEqual(wm.nested(lanes, C)[0], nested)
            self.assertEqual(wm.nested([rays[(0, 1)]], C)[0], C["ray"] + nonempty + C["search"])
            self.assertEqual(wm.nested([rays[(1, 0)]], C)[1]["search"], 0)  # no hit: no search
        finally:
            os.unlink(path)

    def test_spread_lanes(self):
        # 96 pixels, n = 3 warps: warp k's lanes are raster pixels k, k + 3, ..., k + 93, so (0, 0) "mME"
        # is warp 0's lane 0, (1, 0) "MNE" warp 1's lane 0 and (0, 2) "EEN" (pixel 64 = 1 + 3 * 21)
        # warp 1's lane 21; warp 2 has no steps.
        rays, w, h = wm.load(self.path)
        ws = dict(wm.warps(rays, w, h, 0, 0))
        self.assertEqual(sorted(ws), [(0, 0), (1, 0), (2, 0)])
        self.assertEqual([len(l) for _, l in sorted(ws.items())], [32, 32, 32])
        self.assertEqual([i for i, s in enumerate(ws[(1, 0)]) if s], [0, 21])
        self.assertEqual((ws[(0, 0)][0], ws[(1, 0)][0], ws[(1, 0)][21]), ("mME", "MNE", "EEN"))
        self.assertEqual(wm.nested(ws[(2, 0)], C)[0], C["idle"])
        # The boxes as harness/record/tile_times.cpp writes them: warp k's lanes have x = (k + 3 l) % 32
        # over all three rows, so every box is (0, 0)-(32, 3); record 3 (past n) is empty.
        rows = ["record,sm,block,start_ns,end_ns,cycles,x0,y0,x1,y1", "0,0,0,0,1000,0,0,0,32,3",
                "1,0,0,0,3000,0,0,0,32,3", "2,0,0,0,500,0,0,0,32,3", "3,0,0,0,9,0,32,3,32,3"]
        f = tempfile.NamedTemporaryFile("w", suffix=".csv", delete=False)
        f.write("\n".join(rows) + "\n")
        f.close()
        try:
            self.assertEqual(wm.load_timeline(f.name, 0, 0, w, h), {(0, 0): 1.0, (1, 0): 3.0, (2, 0): 0.5})
            out = io.StringIO()
            with redirect_stdout(out):
                self.assertEqual(wm.main([self.path, "--tile", "spread", "--timeline", f.name]), 0)
            self.assertIn("3 warps of spread lanes", out.getvalue())
            self.assertIn("3 warps in both", out.getvalue())
        finally:
            os.unlink(f.name)

    def test_coop(self):
        # One slow ray alone in its warp: three leaves, "E", "N" and the hit "H" (core/coop.h).
        path = steps_file([{0: "MEMNMN"}], hits={(0, 0)})
        try:
            rays, w, h = wm.load(path)
            ray = rays[(0, 0)]
            self.assertEqual(ray, "MEMNM" + wm.SEARCH)
            lanes = [ray] + [""] * 31
            self.assertEqual([wm.group_lanes(k) for k in (1, 2, 3, 5, 16, 17, 32)], [32, 16, 8, 4, 2, 1, 1])
            self.assertEqual(wm.alone_prefix(ray, 0), ("M", True))
            self.assertEqual(wm.alone_prefix(ray, 2), ("MEMNM", True))
            self.assertEqual(wm.alone_prefix(ray, 3), (ray, False))
            leaf_enter = C["leaf"] + C["enter"]
            hit_cell = C["cell"] + C["exact"] + C["search"]
            # Budget 0: alone, one leaf test; shared (32 lanes), batches of 2 then 4 leaves: E and N side
            # by side (one cell each), then H with 3 more leaves past the hit to fill its batch of 4.
            self.assertEqual(wm.coop(lanes, C, 0)[0], C["ray"] + leaf_enter + C["ray"] + 6 * leaf_enter +
                             2 * C["share"] + C["cell"] + C["exact"] + hit_cell)
            # Budget 2: alone up to the third leaf's test; shared, two skipped leaves, then the hit's
            # batch of 2: its leaf and 1 more.
            alone = wm.nested(["MEMNM"], C)[0]
            self.assertEqual(wm.coop(lanes, C, 2)[0], alone + C["ray"] + 4 * leaf_enter + C["share"] + hit_cell)
            self.assertEqual(wm.coop(lanes, C, 3), wm.nested(lanes, C))  # nothing deferred
            out = io.StringIO()
            with redirect_stdout(out):
                self.assertEqual(wm.main([path, "--tile", "32x1", "--coop", "0,3"]), 0)
            self.assertIn("coop 0: ", out.getvalue())
            self.assertIn("1 rays deferred", out.getvalue())
            with redirect_stderr(io.StringIO()), redirect_stdout(io.StringIO()):
                self.assertEqual(wm.main([path, "--coop", "-1"]), 2)
        finally:
            os.unlink(path)

    def test_fetches(self):
        # "MEE" and "MEN": M, then each walk's first cell, wait in full; the third iteration's cells follow
        # cells, fetched one iteration ahead behind iteration 1's work ({E, E}: one cell kind).
        self.assertEqual(wm.fetches(["MEE", "MEN"], ahead=False), 3)
        self.assertEqual(wm.fetches(["MEE", "MEN"], ahead=True), 1 + 1)
        self.assertEqual(wm.fetches(["MEE", "MEN"], True, C), (2, {C["cell"]: 1}))
        # "MEE" beside "mMEE": iteration 2 holds lane 1's first cell (a full wait), iteration 3 lane 1's
        # second cell behind iteration 2 ({E, E}).
        self.assertEqual(wm.fetches(["MEE", "mMEE"], True, C), (3, {C["cell"]: 1}))
        self.assertEqual(wm.fetches(["EEN"], True, C), (1, {C["cell"]: 2}))  # dda: one walk
        self.assertEqual(wm.fetches([""] * 32, True, C), (0, {}))

    def test_simulate_by_hand(self):
        # One SM, one block of two warps, issue 1, latency 100, hide 2. Both resident (r = 2): rate 1/2,
        # stall 50; warp 0 (400, 1 fetch) needs 850 cycles, warp 1 (800, none) 1600: warp 0 ends at 850,
        # warp 1 is 850/1600 done; alone (rate 1, stall 100) its 0.46875 takes 375 more: 1225.
        r = wm.simulate([[(400, 1), (800, 0)]], sms=1, warps_per_sm=2, issue=1, latency=100, hide=2)
        self.assertAlmostEqual(r["span"], 1225)
        self.assertAlmostEqual(r["longest"], 1225)
        self.assertAlmostEqual(r["sm_busy"], 1.0)
        # One slot: the second block starts when the first ends. Two SMs, one idle: sm_busy 1/2.
        r = wm.simulate([[(100, 0)], [(100, 0)]], sms=1, warps_per_sm=1, issue=1, latency=0, hide=1)
        self.assertEqual((r["span"], r["longest"]), (200, 100))
        r = wm.simulate([[(100, 0)]], sms=2, warps_per_sm=1, issue=1, latency=0, hide=1)
        self.assertAlmostEqual(r["sm_busy"], 0.5)
        # Read-ahead iterations wait the stall less the previous iteration's work: 100 + 2 * (50 - 20).
        r = wm.simulate([[(100, 0, {20: 2, 80: 1})]], sms=1, warps_per_sm=1, issue=1, latency=50, hide=1)
        self.assertAlmostEqual(r["span"], 160)
        # 16 warps resident, hide 15: the stall is hidden fully, each warp issues at 4/16 a cycle.
        r = wm.simulate([[(100, 5)] * 8, [(100, 5)] * 8], sms=1, warps_per_sm=16, issue=4, latency=1000, hide=15)
        self.assertAlmostEqual(r["span"], 400)

    def test_frame(self):
        # A 16x16 image with one hit-free cell "E" at (0, 0) and (0, 2): blocks warp 0 (rows 0-1) and warp 1
        # (rows 2-3) each one lane; spread (n = 8 warps): pixels 0 and 32 are both warp 0's lanes.
        lines = ["# octbench steps: /data/toy.nrrd iso 80 renderer dda L 3 size 16x16 angle 0 elevation 0"]
        lines += ["%d %d 0 %s" % (x, y, "E" if (x, y) in ((0, 0), (0, 2)) else "-") for y in range(16) for x in range(16)]
        path = self._write("\n".join(lines) + "\n", ".txt")
        rays, w, h = wm.load(path)
        one = (C["ray"] + C["cell"], 1, {})
        idle = (C["idle"], 0, {})
        self.assertEqual(wm.frame_blocks(rays, w, h, "blocks", C), [[one, one] + [idle] * 6])
        self.assertEqual(wm.frame_blocks(rays, w, h, "spread", C), [[one] + [idle] * 7])
        self.assertEqual(wm.steps_header(path), ("toy", "80", "dda"))
        # Errors: predicted / measured - 1 of both ratios.
        runs = [(("dda", "toy", "80"), {"blocks": dict(span=200.0), "spread": dict(span=100.0),
                                        "blocks-noahead": dict(span=300.0)})]
        ms = {("dda", "toy", "80", "blocks"): 100.0, ("dda", "toy", "80", "spread"): 50.0}
        errs = wm.frame_errors(runs, ms, {("dda", "toy", "80"): 1.2})
        self.assertEqual([e[1] for e in errs], ["spread/blocks", "read-ahead"])
        self.assertAlmostEqual(errs[0][2], 2.0)
        self.assertAlmostEqual(errs[0][4], 3.0)
        self.assertAlmostEqual(errs[1][2], 1.5)
        self.assertAlmostEqual(errs[1][4], 0.25)
        bench = self._write('{"benchmarks": [{"fps": 100, "label": "renderer=dda dataset=toy iso=80 schedule=blocks"},'
                            '{"fps": 50, "label": "renderer=dda dataset=toy iso=80 schedule=spread"}]}', ".json")
        md = self._write("| renderer | dataset | base FPS | new FPS | new / base |\n|---|---|---:|---:|---:|\n"
                         "| dda | toy iso 80 | 10 | 12 | 1.200 | 1 / 1 |\n", ".md")
        self.assertEqual(wm.bench_fps(bench)[("dda", "toy", "80", "spread")], 50)
        # Repetitions: their median; aggregates and errored runs are no repetitions.
        lab = '"label": "renderer=dda dataset=toy iso=80 schedule=blocks"'
        reps = self._write('{"benchmarks": [{"fps": 10, %s}, {"fps": 30, %s}, {"fps": 20, %s}, '
                           '{"fps": 1, "run_type": "aggregate", "aggregate_name": "cv", %s}, '
                           '{"fps": 99, "error_occurred": true, %s}]}' % ((lab,) * 5), ".json")
        self.assertEqual(wm.bench_fps(reps), {("dda", "toy", "80", "blocks"): 20})
        with self.assertRaises(ValueError):
            wm.bench_fps(md)  # no bench JSON
        self.assertEqual(wm.compare_ratios(md), {("dda", "toy", "80"): 1.2})
        out = io.StringIO()
        with redirect_stdout(out):
            self.assertEqual(wm.main([path, "--frame", "--sms", "1", "--bench", bench, "--readahead", md,
                                      "--fit", "0,100:1,8", "--fit-on", "toy"]), 0)
        text = out.getvalue()
        self.assertIn("fit on toy spread/blocks (1 renderers)", text)
        self.assertIn("in-sample", text)
        self.assertIn("read-ahead     dda        toy 80", text)
        with redirect_stderr(io.StringIO()), redirect_stdout(io.StringIO()):
            self.assertEqual(wm.main([path, path]), 2)  # several files only with --frame
            self.assertEqual(wm.main([path, "--frame", "--hide", "0"]), 2)
            self.assertEqual(wm.main([path, "--frame", "--fit", "1:1", "--fit-on", "nothing"]), 2)

    def _write(self, text, suffix):
        f = tempfile.NamedTemporaryFile("w", suffix=suffix, delete=False)
        f.write(text)
        f.close()
        self.addCleanup(os.unlink, f.name)
        return f.name

    def test_refusals(self):
        for args in ([self.path, "--tile", "8x8"], [self.path, "--costs", "bogus=1"], [self.path, "--costs", "cell="]):
            with redirect_stderr(io.StringIO()), redirect_stdout(io.StringIO()):
                self.assertEqual(wm.main(args), 2, args)
        for steps in ("mMX", "EmN"):  # an unknown kind; cells before the first traversal step
            bad = steps_file([{0: steps}])
            try:
                with self.assertRaises(ValueError):
                    wm.load(bad)
            finally:
                os.unlink(bad)


if __name__ == "__main__":
    unittest.main()
