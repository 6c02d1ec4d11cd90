#!/usr/bin/env python3
"""Tests of analysis/occupancy.py and analysis/thesis_values.json (standard library only).

    python3 tests/occupancy_test.py -v

1. The thesis' analytic figures from the model: 3.2.2's occupancy of the
   stack variants on CC 1.3 (13 / 25 / 31 / 50 / 50 %), 3.2.1's stack bytes,
   5.4.1's block sizes and shared-memory budgets and its pre-cached tree.
2. sm_90 cases worked by hand from the occupancy calculator's rules, and the
   model against every occupancy the CUDA runtime reported in the committed
   H100 results.
3. Every quote in thesis_values.json is found in the thesis text at the line
   and page it names (skipped when ../shared/thesis is absent).
"""

import importlib.util
import json
import os
import re
import subprocess
import sys
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "analysis"))
import occupancy as occ  # noqa: E402
import octbench_results as obr  # noqa: E402

VALUES = occ.load_thesis_values()
BENCH = os.path.join(ROOT, "results", "nvidia-h100-80gb-hbm3", "bench-L3.json")
THESIS_TEXT = os.path.normpath(os.path.join(ROOT, VALUES["text_file"]))
STACKS = {v["variant"]: v for v in VALUES["stack_bytes_depth10"]["values"]}
CC13_RULES = ("sm_13", "sm_13-thesis")


class StackBytes(unittest.TestCase):
    def test_depth10_from_record_layouts(self):
        # 3.2.1: 108 / 54 / 45 / 18 / 9 / 5 / 0 B, computed from the bits per record.
        for variant, v in STACKS.items():
            self.assertEqual(occ.stack_bytes(variant, 10), v["bytes"], variant)

    def test_depth10_is_the_thesis_limit(self):
        # 1024 voxels per side -> 11 levels down to voxels; macro cells of >= 2 levels save one.
        side = VALUES["claims"][[c["id"] for c in VALUES["claims"]].index("max_dataset_side")]["value"]
        self.assertEqual(side.bit_length() - 1 + 1 - (2 - 1), VALUES["stack_bytes_depth10"]["depth"]["value"])

    def test_octbench_renderers_keep_the_thesis_bytes(self):
        # The variants octbench implements, and what they map to (README table).
        mapped = {v["octbench_renderer"]: v["bytes"] for v in STACKS.values() if v["octbench_renderer"]}
        self.assertEqual(mapped, {"fullstack": 108, "parentstore": 45, "skipstore": 5, "stackless": 0})


class Thesis322(unittest.TestCase):
    """Stacks in shared memory, 32 registers (3.2.2: "We expect to have 32
    registers available"); shared memory per block = stack bytes x threads
    (+ 16 B system + the kernel's parameters, CC 1.x)."""

    def test_64_threads_both_rules_every_param_size(self):
        # The thesis does not list its kernel's parameters (at most 256 B on 1.x).
        # Every figure holds for 0..176 B of them, under either register rule.
        for dev in CC13_RULES:
            for params in range(0, 177, 4):
                for variant, v in STACKS.items():
                    o = occ.occupancy(dev, 64, 32, occ.stack_bytes(variant) * 64, params)
                    self.assertEqual(occ.thesis_round(o.occupancy), v["occupancy_pct"], (dev, params, variant))

    def test_mid_planes_needs_small_parameter_lists(self):
        # Past 176 B of parameters the mid-planes block needs 3584 B: 4 blocks, 25%.
        o = occ.occupancy("sm_13", 64, 32, 45 * 64, 180)
        self.assertEqual((o.shared_per_block, o.active_blocks, o.occupancy), (3584, 4, 0.25))

    def test_exact_fractions_and_limits_at_64_threads(self):
        expect = {  # variant: (allocated shared B, blocks, occupancy, limiter)
            "fullstack": (7168, 2, 0.125, ("shared memory",)),
            "children": (3584, 4, 0.25, ("shared memory",)),
            "midplanes": (3072, 5, 0.3125, ("shared memory",)),
            "skipfull": (1536, 8, 0.5, ("warps/blocks", "registers")),
            "countermask": (1024, 8, 0.5, ("warps/blocks", "registers")),
            "counteronly": (512, 8, 0.5, ("warps/blocks", "registers")),
            "stackless": (512, 8, 0.5, ("warps/blocks", "registers")),
        }
        for variant, (smem, blocks, frac, lim) in expect.items():
            o = occ.occupancy("sm_13", 64, 32, occ.stack_bytes(variant) * 64)
            self.assertEqual((o.shared_per_block, o.active_blocks, o.occupancy, o.limiters),
                             (smem, blocks, frac, lim), variant)

    def test_best_over_power_of_two_block_sizes(self):
        # "cannot beat the 13 % occupancy level at any reasonable configuration":
        # over 32..512 in powers of two the best is the thesis' figure.
        for dev in CC13_RULES:
            rows = {r["variant"]: r for r in occ.chapter3_rows(device=dev)}
            for variant, v in STACKS.items():
                self.assertEqual(occ.thesis_round(rows[variant]["best_pow2"]), v["occupancy_pct"], (dev, variant))

    def test_odd_block_sizes_would_beat_the_thesis(self):
        # Not every multiple of 32 was "reasonable" to the thesis: 288 threads give
        # children-storing 9 warps (28%), 352 give mid-planes 11 warps (34%).
        self.assertEqual(occ.occupancy("sm_13", 288, 32, 54 * 288).active_warps, 9)
        self.assertEqual(occ.occupancy("sm_13", 352, 32, 45 * 352).active_warps, 11)
        self.assertEqual(occ.occupancy("sm_13", 128, 32, 108 * 128).active_warps, 4)  # full stack: never more

    def test_4_4_repeats_the_figures(self):
        for c in VALUES["stack_bytes_depth10"]["comparison_4_4"]:
            self.assertEqual(c["occupancy_pct"], STACKS[c["variant"]]["occupancy_pct"])


class Thesis541(unittest.TestCase):
    """5.4.1: 32 registers, 64 / 96 / 128 threads, budgets 2048 / 3072 / 4096 B."""

    def test_budgets_under_the_guide_rule(self):
        pc = VALUES["precache_shared_budget"]
        for b in pc["budgets"]:
            ask, alloc = occ.shared_budget("sm_13-thesis", b["threads"], pc["registers"])
            self.assertEqual(alloc, b["bytes"], b)
            self.assertEqual(ask, b["bytes"] - 16)  # 16 B of every block are the system's

    def test_occupancy_of_the_named_sizes(self):
        got = {t: occ.occupancy("sm_13-thesis", t, 32).occupancy for t in (64, 96, 128)}
        self.assertEqual(got, {64: 0.5, 96: 15 / 32, 128: 0.5})  # 96: 5 blocks of 3 warps, "(50 %)" approximately

    def test_calculator_rule_gives_96_threads_another_budget(self):
        # With the warp count rounded up to 2 (G_W = 2), 96 threads take 4096
        # registers per block: 4 blocks, 37.5%, budget 4096 B, not the thesis' 3072.
        o = occ.occupancy("sm_13", 96, 32)
        self.assertEqual((o.registers_per_block, o.active_blocks, o.occupancy), (4096, 4, 0.375))
        self.assertEqual(occ.shared_budget("sm_13", 96, 32)[1], 4096)
        for t in (64, 128):
            self.assertEqual(occ.shared_budget("sm_13", t, 32), occ.shared_budget("sm_13-thesis", t, 32))

    def test_printed_4069_is_4096(self):
        pc = VALUES["precache_shared_budget"]
        self.assertEqual(pc["printed_budgets"], [2048, 3072, 4069])
        self.assertEqual(occ.shared_budget("sm_13-thesis", 128, 32)[1], 16384 // 4)

    def test_precached_tree(self):
        pc = VALUES["precache_shared_budget"]
        self.assertEqual(occ.tree_nodes(pc["precache_depth"]), pc["precache_nodes"])
        self.assertEqual(occ.precache_bytes(pc["precache_depth"]), pc["precache_bytes"])
        for b in pc["budgets"]:
            # depth 3 fits every budget and costs no occupancy; depth 4 fits none.
            self.assertLessEqual(pc["precache_bytes"] + 16, b["bytes"])
            self.assertEqual(occ.occupancy("sm_13-thesis", b["threads"], 32, pc["precache_bytes"]).active_blocks,
                             occ.occupancy("sm_13-thesis", b["threads"], 32).active_blocks)
            self.assertGreater(occ.precache_bytes(pc["precache_depth"] + 1), b["bytes"])

    def test_tree_footprint_example(self):
        # 5.2: 8-bit 1024^3, 3-level macro cells -> 9 levels: 38347922 B; one level more ~290 MB.
        c = {x["id"]: x for x in VALUES["claims"]}["tree_footprint_1024"]["value"]
        self.assertEqual(2 * occ.tree_nodes(11 - 3 + 1) * 1, c["levels3_bytes"])
        self.assertAlmostEqual(2 * occ.tree_nodes(10) / 2 ** 20, c["levels2_mb_approx"], delta=5)


class Sm90(unittest.TestCase):
    """Worked from the calculator's sm_90 rules: 256 registers per warp unit,
    4 sub-partitions of 16384 registers, 64 warps, 32 blocks, 1 KB reserved."""

    def blocks(self, t, r, s=0):
        o = occ.occupancy("sm_90", t, r, s)
        return o.active_blocks, o.occupancy

    def test_register_steps_at_256_threads(self):
        self.assertEqual(self.blocks(256, 32), (8, 1.0))
        self.assertEqual(self.blocks(256, 64), (4, 0.5))
        self.assertEqual(self.blocks(256, 122), (2, 0.25))  # 122 x 32 -> 4096 per warp: 16 warps
        self.assertEqual(self.blocks(256, 127), (2, 0.25))
        self.assertEqual(self.blocks(256, 128), (2, 0.25))
        for r in range(129, 169):  # 4352..5376 per warp: 3 warps per sub-partition, 12 < 2 blocks
            self.assertEqual(self.blocks(256, r), (1, 0.125), r)
        self.assertEqual(self.blocks(256, 255), (1, 0.125))
        self.assertEqual(self.blocks(256, 256), (0, 0.0))  # over 255 registers per thread

    def test_warp_granularity_of_4(self):
        # 1024 threads at 64 registers: 2048 per warp, 32 warps, 1 block; at 65
        # registers 2304 per warp leaves 7 per sub-partition (28 < 32): no launch.
        self.assertEqual(self.blocks(1024, 64), (1, 0.5))
        self.assertEqual(self.blocks(1024, 65), (0, 0.0))

    def test_block_slots(self):
        self.assertEqual(self.blocks(32, 16), (32, 0.5))
        self.assertEqual(self.blocks(64, 32), (32, 1.0))

    def test_shared_memory(self):
        self.assertEqual(self.blocks(256, 32, 48 * 1024), (4, 0.5))  # 49152 + 1024 -> 4 per 228 KB
        self.assertEqual(self.blocks(128, 32, 227 * 1024), (1, 0.0625))
        self.assertEqual(self.blocks(128, 32, 227 * 1024 + 1), (0, 0.0))
        o = occ.occupancy("sm_90", 128, 32, 1000)
        self.assertEqual(o.shared_per_block, 2048)  # 1000 + 1024 in 128 B units

    def test_runtime_reported_occupancy_of_our_kernels(self):
        # results/nvidia-h100-80gb-hbm3/bench-L3.json: cudaOccupancyMaxActiveBlocksPerMultiprocessor
        # per kernel (25% at 122 and 127 registers, 12.5% at 129..153).
        if not os.path.exists(BENCH):
            self.skipTest(BENCH + " absent")
        with open(BENCH) as f:
            runs = [b for b in json.load(f)["benchmarks"] if b.get("run_type") == "iteration" and "registers" in b]
        self.assertTrue(runs)
        for b in runs:
            o = occ.occupancy("sm_90", obr.bench_axes(b)["threads"], int(b["registers"]), int(b["static_smem_bytes"]))
            self.assertAlmostEqual(o.occupancy, b["occupancy"], places=9, msg=b["name"])
            self.assertEqual(o.active_warps, int(b["active_warps_per_sm"]), b["name"])
        dev, _, rows = occ.bench_rows(BENCH)
        self.assertEqual(dev, "sm_90")
        self.assertTrue(all(r["agrees"] for r in rows))
        # The launch axes as the labels name them: a persistent run's placement, not its name's schedule token.
        self.assertEqual({(r["renderer"], r["placement"]) for r in rows},
                         {(obr.label_pairs(b["label"])["renderer"], obr.label_pairs(b["label"])["placement"])
                          for b in runs})


def squash(s):
    return re.sub(r"[^0-9a-z]", "", s.lower())


def quoted(node, path="values"):
    """Every dict of thesis_values.json that quotes the text."""
    if isinstance(node, dict):
        if "quote" in node:
            yield path, node
        for k, v in node.items():
            yield from quoted(v, path + "." + k)
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from quoted(v, "{}[{}]".format(path, i))


class ThesisValues(unittest.TestCase):
    def test_every_quote_is_in_the_text_at_its_line_and_page(self):
        if not os.path.exists(THESIS_TEXT):
            self.skipTest(THESIS_TEXT + " absent")
        with open(THESIS_TEXT) as f:
            lines = f.read().split("\n")
        footers, pos = [], 0  # printed page numbers: bare 1, 2, ... lines, in order
        for p in range(1, 100):
            for j in range(pos, len(lines)):
                if lines[j].strip() == str(p):
                    footers.append((j + 1, p))
                    pos = j + 1
                    break
        n = 0
        for path, q in quoted(VALUES):
            # letters and digits only: the text breaks words and formulas across lines
            here = squash(" ".join(lines[q["line"] - 1:q["line"] + 40]))
            self.assertIn(squash(q["quote"]), here, path)
            self.assertNotIn(squash(q["quote"]), squash(" ".join(lines[q["line"]:q["line"] + 40])),
                             path + ": quote starts on another line")
            self.assertEqual(q["page"], next(p for fl, p in footers if fl >= q["line"]), path)
            n += 1
        self.assertGreater(n, 50)

    def test_table_6_1(self):
        t = {(v["dataset"], v["macro_levels"]): v["fps"] for v in VALUES["table_6_1"]["values"]}
        self.assertEqual(t, {("Abdominal", 2): 22, ("Abdominal", 3): 19, ("Abdominal", 4): 16,
                             ("Engine head", 2): 26, ("Engine head", 3): 24, ("Engine head", 4): 20})
        # analysis/tables.py prints the same table beside ours.
        spec = importlib.util.spec_from_file_location("tables", os.path.join(ROOT, "analysis", "tables.py"))
        tables = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(tables)
        mine = {}
        for v in VALUES["table_6_1"]["values"]:
            mine.setdefault("{} {}".format(v["dataset"], "x".join(map(str, v["dims"]))), {})[v["macro_levels"]] = v["fps"]
        self.assertEqual(mine, tables.THESIS_TABLE_6_1)

    def test_list_of_tables(self):
        self.assertEqual([t["table"] for t in VALUES["list_of_tables"]], ["6.1", "6.2", "6.3", "6.4", "6.5", "6.6"])

    def test_claims_are_complete(self):
        ids = [c["id"] for c in VALUES["claims"]]
        self.assertEqual(len(ids), len(set(ids)))
        for c in VALUES["claims"]:
            for k in ("section", "page", "line", "quote", "value", "unit", "octbench"):
                self.assertIn(k, c, c["id"])
        for need in ("voxels_4_vs_2_levels", "single_child_share", "index_2d_vs_linear", "accelerated_gain",
                     "macro_level_order", "stack_bytes_depth10", "occupancy_stack_variants", "precache_depth3"):
            self.assertIn(need, ids)


class Cli(unittest.TestCase):
    def run_cli(self, *args):
        return subprocess.run([sys.executable, os.path.join(ROOT, "analysis", "occupancy.py"), *args],
                              capture_output=True, text=True, check=True).stdout

    def test_help_and_single_launch(self):
        self.assertIn("--bench", self.run_cli("--help"))
        out = self.run_cli("--device", "sm_90", "--threads", "256", "--regs", "122")
        self.assertIn("2 blocks, 16 warps", out)
        self.assertIn("25% (limited by registers)", out)

    def test_thesis_tables_agree(self):
        out = self.run_cli("--thesis")
        self.assertIn("| yes |", out)
        self.assertNotIn("| NO |", out)

    def test_bench_table_is_deterministic(self):
        if not os.path.exists(BENCH):
            self.skipTest(BENCH + " absent")
        a, b = self.run_cli("--bench", BENCH), self.run_cli("--bench", BENCH)
        self.assertEqual(a, b)
        self.assertNotIn("| NO |", a)


if __name__ == "__main__":
    unittest.main()
