#!/usr/bin/env python3
"""Every renderer side by side, masks off and on, beam off and on, from the benches of one call (issue 31's one table).

    analysis/renderer_table.py BENCH.json [BENCH.json ...] [--ncu DIR] [--out table.md]

Reads octbench-bench JSON (octbench_results.py) and prints, per renderer,
occupancy-mask setting (cell_masks off / on; dda is always off, wide always
on) and beam tile (0: off; core/beam.h), one row with the median FPS of each (dataset, size, schedule) the files
hold, grouped as columns, and the longest warp of the launch timeline
(tile_max_us) at 512x512, and per renderer the speed-up over reference with
masks off and no beam on each column. With --ncu DIR (device_sweeps.sh's
ncu files, ncu-<renderer>-auto-*: analysis/ncu_summary.py), a column of each
renderer's thread instructions per traversal step (its timed kernel, masks off,
no beam, the profiled frame). Then per dataset its scene: the min/max tree's
bytes and build time (on the host), and where benchmarks report a mask build
(mask_bytes > 0) the masks' bytes and build time on the device. All files must
come from one card (the context's gpu): a ratio is measured on one card.
Standard library only.
"""
import argparse
import os
import statistics
from collections import defaultdict

from octbench_results import RENDERERS, load, write_text


def columns_of(rows):
    """{(dataset, iso, size, schedule): {(renderer, masks, beam): [rows]}}"""
    cols = defaultdict(lambda: defaultdict(list))
    for r in rows:
        if r["fps"] is None or r["renderer"] == "auto":
            continue
        cols[(r["dataset"], r["iso"], r["size"], r["schedule"])][(r["renderer"], r["cell_masks"], r["beam"])].append(r)
    return cols


def instructions_per_step(d, renderer):
    """The renderer's thread instructions per traversal step in ncu DIR d, or None where it has no profile."""
    if d is None or not os.path.exists(os.path.join(d, f"ncu-{renderer}-auto-raw.csv")):
        return None
    import ncu_summary
    return ncu_summary.summarise(d, renderer, "auto")["inst_per_step"]


def table(paths, ncu=None):
    rows, gpu = [], None
    for p in paths:
        rs, ctx = load(p)
        if gpu is not None and ctx.get("gpu") != gpu:
            raise SystemExit(f"renderer_table.py: {p} is from {ctx.get('gpu')}, not {gpu}: one card only")
        gpu = ctx.get("gpu")
        rows += rs
    cols = columns_of(rows)
    if not cols:
        raise SystemExit("renderer_table.py: no benchmark runs in " + " ".join(paths))
    keys = sorted(cols, key=lambda k: (k[2] != "512x512", k[2], k[3], k[0]))
    configs = sorted({c for col in cols.values() for c in col},
                     key=lambda c: (RENDERERS.index(c[0]) if c[0] in RENDERERS else len(RENDERERS), c[0], c[1], int(c[2])))
    med = lambda rs, f: statistics.median(r[f] if f == "fps" else r["raw"].get(f, 0) for r in rs)
    head = [f"{d} iso {iso} {s} {sc}" for d, iso, s, sc in keys]
    steps = {c[0]: instructions_per_step(ncu, c[0]) for c in configs}
    inst = ncu is not None
    lines = [f"Card: **{gpu}**. Median FPS (longest warp in µs at 512x512), then the ratio over reference "
             "with masks off and no beam, same column" + ("; instructions per traversal step from Nsight "
             f"({os.path.basename(os.path.normpath(ncu))}: the timed kernel, masks off, no beam)" if inst else "") + ".",
             "", "| renderer | masks | beam | " + " | ".join(head) + (" | inst/step" if inst else "") + " |",
             "|---|---|---|" + "---:|" * (len(keys) + inst)]
    for c in configs:
        cells = []
        for k in keys:
            rs = cols[k].get(c)
            if not rs:
                cells.append("–")
                continue
            fps = med(rs, "fps")
            ref = cols[k].get(("reference", "off", "0"))
            ratio = f", {fps / med(ref, 'fps'):.2f}×" if ref else ""
            warp = f" ({med(rs, 'tile_max_us'):.1f})" if k[2] == "512x512" else ""
            cells.append(f"{fps:,.0f}{warp}{ratio}")
        if inst:
            n = steps[c[0]] if c[1:] in (("off", "0"), ("on", "0")) and (c[1] == "off" or c[0] == "wide") else None
            cells.append("–" if n is None else f"{n:.0f}")
        lines.append(f"| {c[0]} | {c[1]} | {c[2]} | " + " | ".join(cells) + " |")
    scenes = defaultdict(list)
    for r in rows:
        scenes[(r["dataset"], r["iso"], r["levels"])].append(r["raw"])
    masked = any(x.get("mask_bytes", 0) > 0 for raws in scenes.values() for x in raws)
    lines += ["", "| dataset | L | tree (MiB) | tree build on the host (ms, median) |" +
              (" mask bytes (MiB, all levels) | mask build on the device (ms, median) |" if masked else ""),
              "|---|---:|---:|---:|" + ("---:|---:|" if masked else "")]
    for (d, iso, levels), raws in sorted(scenes.items()):
        line = (f"| {d} iso {iso} | {levels} | {raws[0].get('tree_bytes', 0) / 2**20:.2f} | "
                f"{statistics.median(x.get('tree_build_ms', 0) for x in raws):.1f} |")
        if masked:
            built = [x for x in raws if x.get("mask_bytes", 0) > 0]
            line += (f" {built[0]['mask_bytes'] / 2**20:.2f} | {statistics.median(x.get('mask_build_ms', 0) for x in built):.2f} |"
                     if built else " – | – |")
        lines.append(line)
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("bench", nargs="+", help="octbench-bench JSON of one card")
    ap.add_argument("--ncu", help="a folder of Nsight files (ncu-<renderer>-auto-*): instructions per step")
    ap.add_argument("--out", help="write the markdown here instead of stdout")
    a = ap.parse_args()
    write_text(table(a.bench, a.ncu), a.out)


if __name__ == "__main__":
    main()
