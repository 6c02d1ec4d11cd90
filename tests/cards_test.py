#!/usr/bin/env python3
"""analysis/cards.py (issue 33 item 5): which benchmarks a card's columns take (the compared launch only,
auto kernels before generic, the study's own file first, the median of the repetitions), the errors, and
the committed results/cards.md against a fresh regeneration."""

import json
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CARDS = os.path.join(ROOT, "analysis", "cards.py")
LAUNCH = "levels=3 threads=256 block=16x16 reg=0 tree_cache=none coop=-1 placement=tex3d-tex2d iso_test=exact " \
         "alpha=1 shading=lit"


def bench(renderer, fps, size="512x512", schedule="blocks", kernel="auto", dataset="engine", iso=80, extra="",
          mrays=None):
    w, h = (int(x) for x in size.split("x"))
    b = {"name": f"fps/{renderer}/{dataset}/{size}", "run_type": "iteration", "fps": fps,
         "label": f"renderer={renderer} dataset={dataset} iso={iso} {LAUNCH} schedule={schedule} size={size} "
                  f"kernel_request={kernel}{extra}",
         "mrays_per_s": fps * w * h / 1e6 if mrays is None else mrays}
    return b


def run(*args):
    return subprocess.run([sys.executable, CARDS, *args], capture_output=True, text=True)


def table(text):
    """(header cells, {(volume, renderer): cells}) of cards.md's table."""
    lines = [l for l in text.splitlines() if l.startswith("| ")]
    head = [c.strip() for c in lines[0].strip("|").split("|")]
    rows = {}
    for l in lines[1:]:
        c = [x.strip() for x in l.strip("|").split("|")]
        rows[(c[0], c[1])] = c
    return head, rows


class Cards(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name
        self.results = os.path.join(self.dir, "results")
        os.makedirs(os.path.join(self.results, "cpu-1core"))

    def tearDown(self):
        self.tmp.cleanup()

    def write(self, folder, name, benchmarks, gpu="Test GPU", sha="abcdef0123", date="2026-01-01T00:00:00+00:00"):
        os.makedirs(folder, exist_ok=True)
        ctx = {"gpu": gpu, "octbench_git_sha": sha, "octbench_git_dirty": "0", "date": date,
               "octbench_protocol": "360 frames", "octbench_renderers": "dda,reference,march"}
        with open(os.path.join(folder, name), "w") as f:
            json.dump({"context": ctx, "benchmarks": benchmarks}, f)

    def test_help(self):
        p = run("--help")
        self.assertEqual(p.returncode, 0)
        self.assertIn("usage: cards.py", p.stdout)
        self.assertIn("--results", p.stdout)

    def test_errors(self):
        p = run(os.path.join(self.dir, "missing"), "--results", self.results)
        self.assertEqual(p.returncode, 2)
        self.assertIn("missing: no such folder", p.stderr)
        p = run("--results", os.path.join(self.dir, "none"))
        self.assertEqual(p.returncode, 2)
        p = run("--results", self.results, "--out", os.path.join(self.dir, "no", "cards.md"))
        self.assertEqual(p.returncode, 2)
        self.assertIn("its folder does not exist", p.stderr)
        # A card folder without bench JSON at the launch (a persistent row only, a broken file): exit 1.
        mine = os.path.join(self.dir, "mine")
        self.write(mine, "bench-fps.json", [bench("dda", 100, schedule="persistent")])
        with open(os.path.join(mine, "broken.json"), "w") as f:
            f.write("{not json")
        p = run(mine, "--results", self.results)
        self.assertEqual(p.returncode, 1)
        self.assertIn("no bench JSON with benchmarks at 512x512 or 2048x2048", p.stderr)
        # No card at all.
        p = run("--results", self.results)
        self.assertEqual(p.returncode, 1)
        self.assertIn("no card", p.stderr)

    def test_columns(self):
        mine = os.path.join(self.dir, "mine")
        self.write(mine, "bench-fps.json", [
            bench("dda", 100), bench("dda", 300), bench("dda", 250),          # median 250
            bench("dda", 9999, schedule="persistent"),                          # another launch
            bench("dda", 8888, kernel="generic"),                               # auto is taken before generic
            bench("dda", 7777, extra=" cell_masks=on"),
            bench("reference", 7000, extra=" coop=2"),                          # coop=2 overrides the launch's -1
            bench("march", 500, extra=" march_step=0.5 march_refine=4 march_skip_empty=0"),
            bench("march", 6666, dataset="bonsai", iso=40, extra=" march_step=0.25 march_refine=4"),
            bench("auto", 5555),                                                # a harness choice
        ], gpu="My GPU", sha="1234567890")
        self.write(mine, "bench-size2048.json", [bench("dda", 10, size="2048x2048", mrays=3456.0),
                                                 bench("dda", 10, size="2048x2048", mrays=3000.0)],
                   gpu="My GPU", sha="1234567890")
        # A bigger file with 512x512 rows: the study's own bench-fps.json still wins.
        self.write(mine, "bench-other.json", [bench(r, 1, dataset=d) for r in ("dda", "reference")
                                              for d in ("a", "b", "c")], gpu="My GPU", sha="ffffff0")
        # A committed card whose 512x512 comes from its biggest file, generic only; and an earlier run kept
        # in run-<commit>/ that is not read.
        other = os.path.join(self.results, "other-gpu")
        self.write(other, "bench-small.json", [bench("dda", 1, kernel="generic")], gpu="Other GPU", sha="aaaaaaa")
        self.write(other, "bench-L3.json", [bench("dda", 400, kernel="generic"),
                                            bench("reference", 500, kernel="generic")], gpu="Other GPU",
                   sha="bbbbbbb")
        self.write(os.path.join(other, "run-ccccccc"), "bench-fps.json",
                   [bench("dda", 1, dataset=d) for d in ("x", "y", "z")], gpu="Other GPU", sha="ccccccc")
        out = os.path.join(self.dir, "cards.md")
        p = run(mine, "--results", self.results, "--out", out)
        self.assertEqual(p.returncode, 0, p.stderr)
        with open(out) as f:
            text = f.read()
        head, rows = table(text)
        self.assertEqual(head, ["volume", "renderer", "this run: My GPU (1234567) 512² FPS",
                                "this run: My GPU (1234567) 2048² G rays/s", "Other GPU (bbbbbbb) 512² FPS",
                                "Other GPU (-) 2048² G rays/s"])
        self.assertEqual(rows[("engine 80", "dda")][2:], ["250", "3.23", "400", "-"])
        self.assertEqual(rows[("engine 80", "reference")][2:], ["-", "-", "500", "-"])
        self.assertEqual(rows[("engine 80", "march")][2:], ["500", "-", "-", "-"])
        self.assertEqual(set(rows), {("engine 80", "dda"), ("engine 80", "reference"), ("engine 80", "march")})
        self.assertIn("`bench-L3.json` (commit bbbbbbb, 2026-01-01, `--kernels generic`", text)
        self.assertIn("No bench JSON at this launch (not cards): `cpu-1core/`", text)
        self.assertTrue(text.startswith("<!-- Regenerated by: python3 analysis/cards.py "), text[:100])
        # A CARD_DIR inside --results is shown once, as this run.
        p = run(other, "--results", self.results)
        self.assertEqual(p.returncode, 0, p.stderr)
        head, _ = table(p.stdout)
        self.assertEqual(sum("Other GPU" in h for h in head), 2, head)
        self.assertTrue(head[2].startswith("this run: Other GPU"), head)

    def test_committed_cards_md_regenerates(self):
        # results/cards.md is what `python3 analysis/cards.py --out results/cards.md` writes now.
        p = run()
        self.assertEqual(p.returncode, 0, p.stderr)
        with open(os.path.join(ROOT, "results", "cards.md")) as f:
            committed = f.read()
        fresh = p.stdout.replace("python3 analysis/cards.py;", "python3 analysis/cards.py --out results/cards.md;", 1)
        self.assertEqual(committed, fresh, "regenerate: python3 analysis/cards.py --out results/cards.md")


if __name__ == "__main__":
    unittest.main()
