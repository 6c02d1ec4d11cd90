#!/usr/bin/env python3
"""Every renderer side by side, masks off and on, beam off and on, from the benches of one call (issue 31's one table).

    analysis/renderer_table.py BENCH.json [BENCH.json ...] [--out table.md]

Reads octbench-bench JSON (octbench_results.py) and prints, per renderer,
occupancy-mask setting (cell_masks off / on; dda is always off, wide always
on) and beam tile (0: off; core/beam.h), one row with the median FPS of each (dataset, size, schedule) the files
hold, grouped as columns, and the longest warp of the launch timeline
(tile_max_us) at 512x512, and per renderer the speed-up over reference with
masks off and no beam on each column. Then, for the datasets whose benchmarks report a
mask build (mask_bytes > 0), the masks' bytes and build time. All files must
come from one card (the context's gpu): a ratio is measured on one card.
Standard library only.
"""
import statistics
from collections import defaultdict

from octbench_results import RENDERERS, load, markdown_cli


def columns_of(rows):
    """{(dataset, iso, size, schedule): {(renderer, masks, beam): [rows]}}"""
    cols = defaultdict(lambda: defaultdict(list))
    for r in rows:
        if r["fps"] is None or r["renderer"] == "auto":
            continue
        cols[(r["dataset"], r["iso"], r["size"], r["schedule"])][(r["renderer"], r["cell_masks"], r["beam"])].append(r)
    return cols


def table(paths):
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
    lines = [f"Card: **{gpu}**. Median FPS (longest warp in µs at 512x512); last column group: over reference "
             "with masks off and no beam, same column.", "",
             "| renderer | masks | beam | " + " | ".join(head) + " |", "|---|---|---|" + "---:|" * len(keys)]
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
        lines.append(f"| {c[0]} | {c[1]} | {c[2]} | " + " | ".join(cells) + " |")
    builds = {}
    for r in rows:
        if r["raw"].get("mask_bytes", 0) > 0:
            builds.setdefault((r["dataset"], r["iso"]), []).append(r["raw"])
    if builds:
        lines += ["", "| dataset | mask bytes (MiB, all levels) | mask build on the device (ms, median) |",
                  "|---|---:|---:|"]
        for (d, iso), raws in sorted(builds.items()):
            lines.append(f"| {d} iso {iso} | {raws[0]['mask_bytes'] / 2**20:.2f} | "
                         f"{statistics.median(x.get('mask_build_ms', 0) for x in raws):.2f} |")
    return "\n".join(lines) + "\n"


def main():
    markdown_cli(__doc__, table, "bench", "octbench-bench JSON of one card", nargs="+")


if __name__ == "__main__":
    main()
