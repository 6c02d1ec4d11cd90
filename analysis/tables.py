#!/usr/bin/env python3
"""Regenerate the README's result tables from stored octbench results.

    analysis/tables.py results/h100/bench.json [more.json ...] > results/h100/tables.md

Reads octbench-bench Google Benchmark JSON (or analysis/merge_results.py
output) and `octbench sweep` JSON lines through octbench_results.py (the axes
come from each run's label, or from the name's tokens in older files),
takes every repetition of each benchmark (a sweep row counts as one), and
prints markdown:
  1. per renderer: registers, local bytes, stack bytes, occupancy, median FPS
     per dataset (the thesis' 360-frame orbit) and the speed-up over dda;
  2. FPS against macro-cell size beside the thesis' Table 6.1;
  3. the noise: the spread (max/min - 1) of the repetitions of each row;
  4. where the runs have `auto` benchmarks (octbench-bench --renderers ...,auto):
     per dataset, auto's FPS and choice beside the best fixed renderer and L
     among its candidates measured in the same runs (skipped when none);
  5. where the runs have both kernels of a benchmark (octbench-bench
     --kernels auto,generic, issue 10): per dataset x renderer the generic and
     the specialised kernel's FPS, their ratio, registers, local bytes,
     occupancy and the kernel's name, and the geomean ratio per renderer
     (skipped when there are no such pairs);
  6. where the runs have the launch timeline counters (sm_busy, tail_share,
     longest_share; harness/record/tile_times.h): per renderer x dataset, their
     medians.
Tables 1-3 leave the auto rows out. They take one kernel: the generic one
(--kernels generic, what every earlier result ran) wherever the runs have it,
else `--kernels auto` (then a line says so); rows with the tree pre-cache on
(--tree-caches shared; thesis_tables.py's table 6.5) are left out.
Only the standard library; nothing but the result files is read.
"""

import argparse
import json
import os
import statistics
import sys
from collections import defaultdict

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from octbench_results import label_pairs, load as load_results  # noqa: E402

# Thesis Table 6.1 (GTX 280, stackless, exact test, 512x512): FPS per macro-cell levels.
THESIS_TABLE_6_1 = {
    "Abdominal 512x512x174": {2: 22, 3: 19, 4: 16},
    "Engine head 1004x525x439": {2: 26, 3: 24, 4: 20},
}


AXES = ("renderer", "dataset", "levels", "iso", "block", "reg", "placement", "size", "schedule", "kernel_request",
        "tree_cache")
# A benchmark's axes but the kernel: a specialised run and its generic twin share them.
PAIR_AXES = tuple(a for a in AXES if a != "kernel_request")


def march_key(r):
    """The march renderer's settings (label march_step=... ); () for the others."""
    kv = label_pairs(r["raw"].get("label"))
    return tuple(sorted((k, v) for k, v in kv.items() if k.startswith("march_")))


def load(paths):
    runs, context, renderers = [], None, []
    for p in paths:
        rows, ctx = load_results(p)
        context = context or ctx
        for r in rows:
            if r.get("fps") is None:
                continue
            runs.append(r)
            if r["renderer"] not in renderers:
                renderers.append(r["renderer"])  # the order the results list them (the registry's)
    context = context or {}
    if context.get("octbench_renderers"):
        order = context["octbench_renderers"].split(",")
        renderers = [r for r in order if r in renderers] + [r for r in renderers if r not in order]
    return runs, context, renderers


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("results", nargs="+")
    ap.add_argument("--levels", type=int, default=3, help="macro-cell levels of table 1 (default 3)")
    ap.add_argument("--schedule", default="blocks", choices=("blocks", "persistent", "spread"),
                    help="launch schedule of the rows (runs without the axis are blocks; default blocks)")
    ap.add_argument("--agreement", nargs="*", default=[],
                    help="octbench render --device gpu --stats JSON files: print the GPU-vs-CPU agreement table")
    args = ap.parse_args()
    if args.agreement:
        agreement(args.agreement)
    runs, ctx, all_renderers = load(args.results)
    # Cooperative slow rays (octbench-bench --coops) are a launch of their own, compared by
    # analysis/compare_runs.py --axis coop=-1,N: the tables hold the plain kernels.
    runs = [r for r in runs if r["schedule"] == args.schedule and r["coop"] == "-1"]
    cached = [r for r in runs if r["tree_cache"] != "none"]
    runs = [r for r in runs if r["tree_cache"] == "none"]
    auto_runs = [r for r in runs if r["renderer"] == "auto"]
    runs = [r for r in runs if r["renderer"] != "auto"]
    both_kernels = runs
    requests = {r["kernel_request"] for r in runs}
    kernel = "generic" if "generic" in requests or not requests else "auto"
    runs = [r for r in runs if r["kernel_request"] == kernel]
    # auto's own kernel as the fixed rows' where it has runs of it; else its other kernel's (matched below to
    # fixed rows of that kernel).
    auto_runs = [r for r in auto_runs if r["kernel_request"] == kernel] or auto_runs
    if not runs:
        sys.exit("tables.py: no benchmark runs in " + ", ".join(args.results))
    rows = defaultdict(list)
    for r in runs:
        k = {a: r[a] for a in AXES}
        rows[tuple(sorted(k.items()))].append(dict(r["raw"], fps=r["fps"]))

    def key(**kw):
        return [v for k, v in rows.items() if all(dict(k).get(a) == b for a, b in kw.items())]

    card = ctx.get("gpu", "?")
    print(f"Measured on **{card}** (driver {ctx.get('cuda_driver', '?')}, {ctx.get('gpu_sm_count', '?')} SMs, "
          f"commit {ctx.get('octbench_git_sha', '?')[:10]}{' dirty' if ctx.get('octbench_git_dirty') == '1' else ''}), "
          f"{ctx.get('octbench_protocol', '')}, {args.schedule} schedule.\n")
    if "auto" in requests:  # runs of one kernel only (every earlier result: generic) print nothing here
        if kernel == "generic":
            print("Kernel: the generic one (`--kernels generic`, as every earlier result); the specialised kernels "
                  "(`--kernels auto`) are left out here and compared with it below where a benchmark ran with "
                  "both.\n")
        else:
            print("Kernel: `--kernels auto` (these runs have no generic ones): the scene's specialised kernel "
                  "(core/spec.h) where the curated set has one, else the generic kernel; not comparable with "
                  "generic-kernel results, and a renderer's regs, local B and occupancy are one dataset's kernel "
                  "(they differ with its stack depth).\n")
    if cached:
        print(f"Left out: {len(cached)} repetitions with the tree pre-cached in shared memory (`tree_cache=shared`; "
              f"analysis/thesis_tables.py's table 6.5 compares them).\n")
    sel = {k: v for k, v in rows.items() if dict(k)["levels"] == args.levels}
    # Two figures beside each row's FPS (issue 26): the longest warp's share of a frame (is the renderer
    # bound by its tail or by its work?) and, where the inputs hold 2048x2048 runs, rays per second there
    # (the throughput regime). The table's own rows are one image size: 512x512 where there are such.
    sizes = sorted({dict(k)["size"] for k in sel})
    main_size = "512x512" if "512x512" in sizes else sizes[0] if sizes else ""
    big = {k: v for k, v in sel.items() if dict(k)["size"] == "2048x2048"} if main_size != "2048x2048" else {}
    sel = {k: v for k, v in sel.items() if dict(k)["size"] == main_size}
    datasets = sorted({dict(k)["dataset"] + ":" + dict(k)["iso"] for k in sel})
    renderers = [r for r in all_renderers if any(dict(k)["renderer"] == r for k in sel)]
    fps = {}
    info = {}
    for k, reps in sel.items():
        d = dict(k)
        fps[(d["renderer"], d["dataset"] + ":" + d["iso"])] = statistics.median(x["fps"] for x in reps)
        info[d["renderer"]] = reps[0]
    configs = sorted({(dict(k)["block"], dict(k)["reg"], dict(k)["placement"], dict(k)["size"]) for k in sel})
    if len(configs) != 1:
        sys.exit(f"tables.py: table 1 needs one launch configuration, found {configs}; filter the input")
    block, reg, placement, size = configs[0]
    print(f"Median FPS over the repetitions at {size}, {args.levels}-level macro cells, {block} blocks, "
          f"register cap {reg[3:] if reg != 'reg0' else 'none'}, placement {placement}:\n")
    print("| renderer | regs | local B | stack B | occupancy | " + " | ".join(d.replace(":", " iso ") for d in datasets)
          + " | speed-up over dda (geomean) | longest warp / frame (median) | 2048² G rays/s (geomean) |")
    print("|---" * (8 + len(datasets)) + "|")
    for r in renderers:
        i = info[r]
        cells = []
        ratios = []
        for d in datasets:
            v = fps.get((r, d))
            cells.append(f"{v:.0f}" if v else "-")
            if v and fps.get(("dda", d)):
                ratios.append(v / fps[("dda", d)])
        sp = statistics.geometric_mean(ratios) if ratios else float("nan")
        def num(key, scale=1.0, unit=""):
            return f"{scale * i[key]:.0f}{unit}" if isinstance(i.get(key), (int, float)) else "-"
        shares = [x["longest_share"] for k, reps in sel.items() if dict(k)["renderer"] == r for x in reps
                  if isinstance(x.get("longest_share"), (int, float))]
        rays = [statistics.median(x["mrays_per_s"] for x in reps) / 1e3 for k, reps in big.items()
                if dict(k)["renderer"] == r and all(isinstance(x.get("mrays_per_s"), (int, float)) for x in reps)]
        share = f"{100 * statistics.median(shares):.0f}%" if shares else "-"
        grays = f"{statistics.geometric_mean(rays):.2f}" if rays else "-"
        print(f"| {r} | {num('registers')} | {num('local_bytes')} | {num('stack_bytes')} | "
              f"{num('occupancy', 100, '%')} | " + " | ".join(cells) + f" | {sp:.2f}x | {share} | {grays} |")
    # Noise: spread of the repetitions.
    spreads = []
    for reps in sel.values():
        v = [x["fps"] for x in reps]
        if len(v) > 1:
            spreads.append(max(v) / min(v) - 1)
    if spreads:
        print(f"\nNoise: {len(next(iter(sel.values())))} repetitions per row; max/min - 1 of a row's FPS: median "
              f"{100 * statistics.median(spreads):.1f}%, worst {100 * max(spreads):.1f}%.")
    # Macro-cell size beside the thesis' Table 6.1 (stackless, as the thesis).
    levels = sorted({dict(k)["levels"] for k in rows})
    if len(levels) > 1:
        print("\nFPS against macro-cell levels (stackless), beside the thesis' Table 6.1 (GTX 280):\n")
        print("| dataset | " + " | ".join(f"L{l}" for l in levels) + " |")
        print("|---" * (1 + len(levels)) + "|")
        for name, t in THESIS_TABLE_6_1.items():
            print(f"| thesis: {name} | " + " | ".join(str(t.get(l, "-")) for l in levels) + " |")
        for d in sorted({dict(k)["dataset"] + ":" + dict(k)["iso"] for k in rows}):
            vals = []
            for l in levels:
                m = [statistics.median(x["fps"] for x in v) for k, v in rows.items()
                     if dict(k)["renderer"] == "stackless" and dict(k)["levels"] == l
                     and dict(k)["dataset"] + ":" + dict(k)["iso"] == d]
                vals.append(f"{m[0]:.0f}" if m else "-")
            print(f"| {d.replace(':', ' iso ')} | " + " | ".join(vals) + " |")
    if auto_runs:
        all_rows = defaultdict(list)
        for r in both_kernels:
            all_rows[tuple(sorted({a: r[a] for a in AXES}.items()))].append(dict(r["raw"], fps=r["fps"]))
        auto_table(auto_runs, all_rows, "auto" in requests)
    spec_table(both_kernels, all_renderers)
    timeline_table(sel, datasets, renderers)


def auto_table(auto_runs, rows, show_kernel=False):
    """Auto's FPS and choice against the best fixed (renderer, L) among its
    candidates (the auto_ms token of its label) at the same dataset, iso,
    launch configuration and kernel request (named in the launch column
    when show_kernel)."""
    print("\n`auto` (calibrated per dataset, then measured like the rest) against the best fixed renderer and L "
          "among its candidates, median FPS over the repetitions:\n")
    print("| dataset | launch | auto: chosen | auto FPS | best fixed | best FPS | auto / best |")
    print("|---|---|---|---|---|---|---|")
    groups = defaultdict(list)
    for r in auto_runs:
        groups[tuple(r[a] for a in ("dataset", "iso", "block", "reg", "placement", "size", "schedule",
                                    "kernel_request"))].append(r)
    for (ds, iso, block, reg, placement, size, sched, kreq), reps in sorted(groups.items()):
        kv = label_pairs(reps[0]["raw"].get("label"))
        # NAME[+masks]:L:MS per candidate; a fixed row is a candidate by renderer and L (rows of both mask
        # settings, where the run has them, share a key here).
        cands = {(t.split(":")[0].split("+")[0], int(t.split(":")[1]))
                 for t in kv.get("auto_ms", "").split(",") if t.count(":") == 2}
        auto_fps = statistics.median(r["fps"] for r in reps)
        best = None
        for k, v in rows.items():
            d = dict(k)
            if (d["dataset"], d["iso"], d["block"], d["reg"], d["placement"], d["size"], d["schedule"],
                    d["kernel_request"]) != (ds, iso, block, reg, placement, size, sched, kreq) or \
                    (d["renderer"], d["levels"]) not in cands:
                continue
            f = statistics.median(x["fps"] for x in v)
            if best is None or f > best[0]:
                best = (f, d["renderer"], d["levels"])
        masks = "+masks" if reps[0].get("cell_masks") == "on" else ""
        chosen = f"{reps[0].get('chosen_renderer', '?')}{masks} L{reps[0]['levels']}"
        launch = f"{block} {reg} {placement} {size}" + (f" kernels={kreq}" if show_kernel else "")
        if best:
            print(f"| {ds} iso {iso} | {launch} | {chosen} | {auto_fps:.0f} | {best[1]} L{best[2]} | {best[0]:.0f} "
                  f"| {auto_fps / best[0]:.2f} |")
        else:
            print(f"| {ds} iso {iso} | {launch} | {chosen} | {auto_fps:.0f} | - | - | - |")


def spec_pairs(runs):
    """{config: {(dataset:iso, renderer): {"auto": [runs], "generic": [runs]}}} of the benchmarks measured with
    both kernels; config = (levels, block, reg, placement, size, march settings)."""
    groups = defaultdict(lambda: {"auto": [], "generic": []})
    for r in runs:
        groups[tuple(r[a] for a in PAIR_AXES) + (march_key(r),)][r["kernel_request"]].append(r)
    out = defaultdict(dict)
    for k, g in groups.items():
        if not (g["auto"] and g["generic"]):
            continue
        d = dict(zip(PAIR_AXES, k))
        config = (d["levels"], d["block"], d["reg"], d["placement"], d["size"], k[-1])
        out[config][(d["dataset"] + ":" + d["iso"], d["renderer"])] = g
    return out


def spec_table(runs, renderers):
    """Specialised (--kernels auto) against generic (--kernels generic) per dataset x renderer (issue 10)."""
    pairs = spec_pairs(runs)
    if not pairs:
        return
    order = {r: i for i, r in enumerate(renderers)}
    print("\nSpecialised kernels (`--kernels auto`: compositing, iso test and stack depth fixed at compile time, no "
          "counters; core/spec.h) against the generic kernel (`--kernels generic`) of the same benchmark, median FPS "
          "over the repetitions; registers, local bytes and occupancy of each timed kernel (CUDA runtime), "
          "generic / specialised. `kernel` is what `auto` ran: `generic` where the curated set has no kernel for "
          "the scene (such rows are left out of the geomean).")
    for config in sorted(pairs):
        levels, block, reg, placement, size, march = config
        cell = pairs[config]
        print(f"\nAt {size}, {levels}-level macro cells, {block} blocks, register cap "
              f"{reg[3:] if reg != 'reg0' else 'none'}, placement {placement}"
              + (" (" + " ".join(f"{k}={v}" for k, v in march) + ")" if march else "") + ":\n")
        print("| dataset | renderer | kernel | generic FPS | specialised FPS | specialised / generic | regs | local B "
              "| occupancy |")
        print("|---|---|---|---|---|---|---|---|---|")
        ratios = defaultdict(list)

        def attr(g, key, scale=1.0, unit=""):
            v = g[0]["raw"].get(key)
            return f"{scale * v:.0f}{unit}" if isinstance(v, (int, float)) else "-"

        for (ds, rend) in sorted(cell, key=lambda k: (k[0], order.get(k[1], len(order)), k[1])):
            g = cell[(ds, rend)]
            fa = statistics.median(x["fps"] for x in g["auto"])
            fg = statistics.median(x["fps"] for x in g["generic"])
            name = g["auto"][0]["kernel"]
            spec = g["auto"][0]["specialised"]
            if spec and fg > 0:
                ratios[rend].append(fa / fg)
            print(f"| {ds.replace(':', ' iso ')} | {rend} | {name} | {fg:.0f} | {fa:.0f} | "
                  f"{fa / fg:.2f}x | {attr(g['generic'], 'registers')} / {attr(g['auto'], 'registers')} | "
                  f"{attr(g['generic'], 'local_bytes')} / {attr(g['auto'], 'local_bytes')} | "
                  f"{attr(g['generic'], 'occupancy', 100, '%')} / {attr(g['auto'], 'occupancy', 100, '%')} |")
        if ratios:
            print("\n| renderer | datasets | specialised / generic (geomean) | min | max |")
            print("|---|---|---|---|---|")
            for rend in sorted(ratios, key=lambda r: (order.get(r, len(order)), r)):
                x = ratios[rend]
                print(f"| {rend} | {len(x)} | {statistics.geometric_mean(x):.2f}x | {min(x):.2f}x | {max(x):.2f}x |")


def timeline_table(sel, datasets, renderers):
    """Table 6: the launch timeline counters (harness/record/tile_times.h) where the runs have them."""
    have = {k: v for k, v in sel.items() if all(isinstance(x.get("sm_busy"), (int, float)) for x in v)}
    if not have:
        return
    cell = {}
    for k, reps in have.items():
        d = dict(k)
        med = lambda key: statistics.median(x[key] for x in reps)
        cell[(d["renderer"], d["dataset"] + ":" + d["iso"])] = (med("sm_busy"), med("tail_share"),
                                                                 med("longest_share"))
    print("\nLaunch timeline of one frame at the orbit's first angle (harness/record/tile_times.h): SMs busy / part of the "
          "frame after 90% of the warps had finished / the longest warp over the frame, medians over the "
          "repetitions:\n")
    print("| renderer | " + " | ".join(d.replace(":", " iso ") for d in datasets) + " |")
    print("|---" * (1 + len(datasets)) + "|")
    for r in renderers:
        vals = [cell.get((r, d)) for d in datasets]
        if not any(vals):
            continue
        print(f"| {r} | " + " | ".join(f"{100 * v[0]:.0f}% / {100 * v[1]:.0f}% / {100 * v[2]:.0f}%" if v else "-"
                                       for v in vals) + " |")


def agreement(paths):
    """GPU images against the CPU image of the same renderer, and GPU variants
    against the GPU reference (octbench render --renderer all --device gpu)."""
    print("| dataset | pixels | GPU vs CPU: hit/miss differ (worst renderer) | colour > 1/255 | max colour diff "
          "| GPU variants vs GPU reference |")
    print("|---|---|---|---|---|---|")
    for p in paths:
        with open(p) as f:
            j = json.load(f)
        rs = j["renderers"]
        px = rs[0]["width"] * rs[0]["height"]
        hit = max(r["vs_cpu"]["hit_mismatches"] for r in rs)
        col = max(r["vs_cpu"]["colour_mismatches"] for r in rs)
        mx = max(r["vs_cpu"]["max_colour_diff"] for r in rs)
        diff = [f"{r['renderer']}: {r['vs_reference']['hit_mismatches']} hit, "
                f"{r['vs_reference']['colour_mismatches']} colour" for r in rs if "vs_reference" in r]
        same = [r["renderer"] for r in rs if "vs_reference" not in r and r["renderer"] != "reference"]
        print(f"| {j['volume'].split('/')[-1]} iso {rs[0]['iso']:g} | {px} | {hit} ({100 * (1 - hit / px):.4f}% agree) "
              f"| {col} | {mx:.2g} | bit-identical: {', '.join(same)}; " + "; ".join(diff) + " |")
    print()


if __name__ == "__main__":
    main()
