#!/usr/bin/env python3
"""Frame time against volume size (issue 9): a shipped volume beside its
resamplings (engine, engine@512, engine@1024; scripts/device_sweeps.sh scaled).

    analysis/scaling.py RUN.json [--out scaling.md]

RUN.json is octbench-bench JSON (octbench_results.py reads it). The rows are
grouped by the volume they were resampled from (the dataset's name before
"@") and every other axis of the benchmark (iso, levels, launch, schedule,
kernel, ...); in each group the sizes are ordered by their volume bytes. Per
group two tables:
  - per renderer the median FPS at each size and the growth of its frame time
    from the smallest to the largest size (issue 9's target: at most 1.3x for
    every octree variant from 256 to 1024 on the longest side);
  - per size the dda, the fastest octree variant (every renderer but dda,
    oracle, march and auto) and its FPS over the dda's (target: at least 5x at
    1024 for engine and aneurism), and its frame time over the oracle's
    (target: at most 1.5x).
Standard library only.
"""

import os
import statistics
import sys
from collections import defaultdict

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from octbench_results import load, markdown_cli  # noqa: E402

GROUP_AXES = ("iso", "levels", "block", "reg", "placement", "size", "schedule", "kernel_request", "tree_cache")
NOT_OCTREE = ("dda", "oracle", "march", "auto")


def groups(rows):
    """{(base volume, axes...): {dataset: {renderer: median fps}}} and {dataset: volume bytes}."""
    runs = defaultdict(lambda: defaultdict(lambda: defaultdict(list)))
    nbytes = {}
    for r in rows:
        if r["fps"] is None or r["renderer"] == "auto":
            continue
        key = (r["dataset"].split("@")[0],) + tuple(str(r[a]) for a in GROUP_AXES)
        runs[key][r["dataset"]][r["renderer"]].append(r["fps"])
        nbytes[r["dataset"]] = r["raw"].get("volume_bytes", 0)
    return ({k: {d: {rn: statistics.median(v) for rn, v in per.items()} for d, per in g.items()}
             for k, g in runs.items()}, nbytes)


def group_tables(key, sizes, fps, nbytes):
    """The markdown of one group (sizes ordered by volume bytes)."""
    base = key[0]
    title = f"### {base}, " + ", ".join(f"{a} {v}" for a, v in zip(GROUP_AXES, key[1:]))
    out = [title, ""]
    head = "| renderer | " + " | ".join(f"{d} ({nbytes[d] / 2**20:.0f} MiB)" for d in sizes)
    out += [head + f" | frame time {sizes[-1]} / {sizes[0]} |", "|---|" + "---:|" * (len(sizes) + 1)]
    renderers = sorted({rn for d in sizes for rn in fps[d]})
    for rn in renderers:
        cells = [f"{fps[d][rn]:.0f}" if rn in fps[d] else "–" for d in sizes]
        growth = (f"{fps[sizes[0]][rn] / fps[sizes[-1]][rn]:.2f}x"
                  if rn in fps[sizes[0]] and rn in fps[sizes[-1]] else "–")
        out.append(f"| {rn} | " + " | ".join(cells) + f" | {growth} |")
    out += ["", "| size | dda FPS | fastest octree variant | its FPS | over dda | its frame time over the oracle's |",
            "|---|---:|---|---:|---:|---:|"]
    for d in sizes:
        octree = {rn: f for rn, f in fps[d].items() if rn not in NOT_OCTREE}
        if not octree:
            continue
        best = max(octree, key=lambda rn: (octree[rn], rn))
        dda, oracle = fps[d].get("dda"), fps[d].get("oracle")
        out.append(f"| {d} | {f'{dda:.0f}' if dda else '–'} | {best} | {octree[best]:.0f} | "
                   f"{f'{octree[best] / dda:.2f}x' if dda else '–'} | "
                   f"{f'{oracle / octree[best]:.2f}x' if oracle else '–'} |")
    return "\n".join(out + [""])


def report(path):
    rows, ctx = load(path)
    g, nbytes = groups(rows)
    parts = [f"Frame time against volume size, {ctx.get('gpu', '?')}, commit "
             f"{str(ctx.get('octbench_git_sha', '?'))[:10]} (analysis/scaling.py {os.path.basename(path)}).", ""]
    for key in sorted(g):
        sizes = sorted(g[key], key=lambda d: (nbytes[d], d))
        if len(sizes) < 2:
            continue  # a volume without resamplings says nothing about growth
        parts.append(group_tables(key, sizes, g[key], nbytes))
    if len(parts) == 2:
        raise SystemExit(f"scaling.py: {path} holds no volume at two sizes (e.g. engine and engine@1024)")
    return "\n".join(parts)


def main():
    markdown_cli(__doc__.split("\n\n")[0], report, "run", "octbench-bench JSON with a volume and its resamplings")


if __name__ == "__main__":
    main()
