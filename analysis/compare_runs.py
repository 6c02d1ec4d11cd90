#!/usr/bin/env python3
"""A change against its base, measured in one call (scripts/device_sweeps.sh compare).

    analysis/compare_runs.py BASE.json NEW.json [--out compare.md]
    analysis/compare_runs.py RUN.json --axis schedule=blocks,spread [--out compare.md]

Both are octbench-bench JSON (octbench_results.py reads them). Benchmarks are
matched by their axes (renderer, dataset, iso, levels, launch, placement,
size, schedule, kernel request, tree cache, and the label's knob settings);
per pair the median FPS of each side, their ratio new/base, and the kernels'
registers and local bytes. Per renderer the geometric mean, minimum and
maximum ratio. A benchmark on one side only is listed, never dropped
silently. The two files must come from the same card (the context's gpu);
the commits are printed. With --axis AXIS=BASE,NEW (one of the axes above
but renderer, dataset and iso, e.g. schedule=blocks,spread or
kernel_request=generic,auto, coop=-1,2: cooperative slow rays' budget, or cell_masks=off,on: occupancy
masks) the two sides
are the benchmarks whose AXIS is BASE and NEW, from one file (or from each
of two), matched by every other axis. Standard library only.
"""

import argparse
import os
import statistics
import sys
from collections import defaultdict

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from octbench_results import label_pairs, load, write_text  # noqa: E402

AXES = ("renderer", "dataset", "iso", "levels", "block", "reg", "placement", "size", "schedule", "kernel_request",
        "tree_cache", "coop", "cell_masks", "beam")
# Label items that are settings of a benchmark (not its results).
KNOBS = ("iso_test", "stackless_threshold", "alpha", "ert_alpha", "shading", "march_step", "march_refine",
         "march_skip_empty")


# Label items the rows above already read (under their row names), and the results a label carries
# (what ran, not what was asked): every other label item is an axis read from the data, so a bench axis
# declared after this script (harness/launch_axes.cpp) needs no line here.
READ = {"renderer", "dataset", "iso", "levels", "threads", "block", "reg", "placement", "size", "schedule",
        "kernel_request", "tree_cache", "coop", "cell_masks", "beam"} | set(KNOBS)
RESULTS = {"kernel", "chosen_renderer", "chosen_macro_levels", "auto_frames", "auto_ms"}


def other_axes(row):
    """{key: value} of the label's items that are neither read above nor results."""
    return {k: v for k, v in label_pairs(row["raw"].get("label")).items() if k not in READ | RESULTS}


def key_of(row, axis=None):
    """The benchmark's axes and knobs (the rows' AXES, the label's KNOBS, then its other axes by key);
    `axis` (compared across) left out as "*"."""
    kv = label_pairs(row["raw"].get("label"))
    return (tuple("*" if a == axis else row[a] for a in AXES) + tuple(kv.get(k, "") for k in KNOBS) +
            tuple(sorted((k, "*" if k == axis else v) for k, v in other_axes(row).items())))


def axis_value(row, axis):
    """The row's value on `axis`: a row column, else the label's item (None where it has neither)."""
    return row[axis] if axis in AXES else other_axes(row).get(axis)


def side(path, axis=None, value=None):
    """{key: runs} of the file's benchmarks (those whose `axis` is `value`, if given)."""
    rows, ctx = load(path)
    runs = defaultdict(list)
    for r in rows:
        if r["fps"] is not None and r["renderer"] != "auto" and (axis is None or str(axis_value(r, axis)) == value):
            runs[key_of(r, axis)].append(r)
    return runs, ctx


def parse_axis(text):
    """"schedule=blocks,spread" -> ("schedule", "blocks", "spread"); SystemExit if malformed."""
    name, _, values = (text or "").partition("=")
    base, _, new = values.partition(",")
    named = AXES[:3]  # renderer, dataset and iso name the table's rows
    if not name or name in named or name in RESULTS or not base or not new or "," in new:
        raise SystemExit(f"compare_runs.py: --axis expects AXIS=BASE,NEW with AXIS one of {', '.join(AXES[3:])} "
                         f"or another item of the benchmarks' labels (not {', '.join(named + tuple(sorted(RESULTS)))}), "
                         f"got '{text}'")
    return name, base, new


def compare(base_path, new_path, axis=None):
    """The markdown and {renderer: [new / base]}; axis = (name, base value, new value) or None."""
    name, bv, nv = axis if axis else (None, None, None)
    base, bctx = side(base_path, name, bv)
    new, nctx = side(new_path, name, nv)
    if not base or not new:
        what = f" with {name}={bv if not base else nv}" if name else ""
        raise SystemExit("compare_runs.py: no benchmark runs in " + (base_path if not base else new_path) + what)
    if bctx.get("gpu") != nctx.get("gpu"):
        raise SystemExit(f"compare_runs.py: different cards ({bctx.get('gpu')} vs {nctx.get('gpu')}): "
                         "a ratio is measured on one card")
    lines = [f"Card: **{nctx.get('gpu', '?')}** ({nctx.get('gpu_sm_count', '?')} SMs, driver "
             f"{nctx.get('cuda_driver', '?')}). Base commit {bctx.get('octbench_git_sha', '?')[:10]}, new commit "
             f"{nctx.get('octbench_git_sha', '?')[:10]}; {nctx.get('octbench_protocol', '')}." +
             (f" Base: {name}={bv}; new: {name}={nv}." if name else ""), "",
             "| renderer | dataset | base FPS | new FPS | new / base | regs base / new | local B base / new |",
             "|---|---|---:|---:|---:|---|---|"]
    ratios = defaultdict(list)
    for k in sorted(set(base) & set(new)):
        b = statistics.median(r["fps"] for r in base[k])
        n = statistics.median(r["fps"] for r in new[k])
        rb, rn = base[k][0]["raw"], new[k][0]["raw"]
        renderer, dataset, iso = k[0], k[1], k[2]
        ratios[renderer].append(n / b)
        lines.append(f"| {renderer} | {dataset} iso {iso} | {b:.0f} | {n:.0f} | {n / b:.3f} | "
                     f"{rb.get('registers', 0):.0f} / {rn.get('registers', 0):.0f} | "
                     f"{rb.get('local_bytes', 0):.0f} / {rn.get('local_bytes', 0):.0f} |")
    lines += ["", "| renderer | benchmarks | geomean new / base | min | max |", "|---|---:|---:|---:|---:|"]
    order = list(dict.fromkeys(k[0] for k in sorted(base)))
    for r in order:
        v = ratios.get(r)
        if v:
            lines.append(f"| {r} | {len(v)} | {statistics.geometric_mean(v):.3f} | {min(v):.3f} | {max(v):.3f} |")
    for name, only in (("base", set(base) - set(new)), ("new", set(new) - set(base))):
        for k in sorted(only):
            lines.append(f"\nOnly in {name}: {' '.join(map(str, k[:3]))} ({k})")
    return "\n".join(lines) + "\n", ratios


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("base")
    ap.add_argument("new", nargs="?", help="default: BASE itself (with --axis)")
    ap.add_argument("--axis", help="AXIS=BASE,NEW: compare the benchmarks whose AXIS has these values")
    ap.add_argument("--out", help="write the markdown here instead of stdout")
    args = ap.parse_args()
    if args.new is None and not args.axis:
        ap.error("one file needs --axis AXIS=BASE,NEW")
    text, _ = compare(args.base, args.new or args.base, parse_axis(args.axis) if args.axis else None)
    write_text(text, args.out)


if __name__ == "__main__":
    main()
