#!/usr/bin/python3
"""Error against run time (issue #12) from stored results, by one command:

    /usr/bin/python3 analysis/error_plot.py RESULTS_DIR [--bench BENCH.json ...] [--out DIR]

Reads every error-<volume>-<iso>.csv under RESULTS_DIR (written by `octbench
error`) and, where given or found under RESULTS_DIR (the octbench-bench JSON
among the *.json), GPU frame times: every repetition's `frame_ms_median`,
errored runs left out, as analysis/octbench_results.py (the one reader of
bench JSON) reads them. Writes, into --out (default RESULTS_DIR):
  pareto-<volume>-<iso>.svg  per volume: error vs ms, log-log, one panel per
                             metric (hit/miss share, colour RMSE, median
                             depth error); CPU time, and GPU time where a
                             benchmark matches; the Pareto front of the CPU
                             points drawn as a line
  error_time-<volume>-<iso>.csv
                             per volume: every configuration's errors beside
                             its CPU and (where a benchmark matches) GPU ms
                             per frame, the table the plot draws
  error_summary.md           per configuration: its errors and time on every
                             volume, and what it buys and costs against the
                             float reference (geometric means over volumes),
                             with the GPU benchmarks' card, commit and size

A GPU benchmark matches a configuration when its renderer, dataset and iso
(octbench_results' axes) are the configuration's and every knob its label
names (octbench_results.label_pairs) equals the configuration's value
(renderer=march march_step=0.25 march_refine=4 march_skip_empty=1
iso_test=linear stackless_threshold=0.01 alpha=0.3 ert_alpha=0.9); a knob
the label does not name is taken at its default (RenderParams in
core/render.h). Double-precision rows have no GPU time.

Deterministic output (as analysis/thesis_tables.py): SVG with a fixed hash
salt, no dates, text kept as text; rows in the CSVs' order. Zero errors are
drawn at the panel's floor (a hollow marker) so that log axes can show them.
Plots need Debian's python3-matplotlib under /usr/bin/python3; without it
only the markdown is written (with a note).
"""

import argparse
import csv
import glob
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from octbench_results import label_pairs, load_bench  # noqa: E402

# RenderParams' defaults (core/render.h): what a label without a knob means.
DEFAULTS = {"iso_test": "exact", "stackless_threshold": "0.001", "march_step": "0.5", "march_refine": "4",
            "march_skip_empty": "0", "alpha": "1", "ert_alpha": "0.95",
            "shading": "lit"}
METRICS = [("hitmiss_share", "hit/miss differ (share of pixels)"), ("colour_rmse", "colour RMSE (hit pixels)"),
           ("depth_median_cells", "median hit-depth error (cells)")]
FLOOR = {"hitmiss_share": 1e-6, "colour_rmse": 1e-7, "depth_median_cells": 1e-9}


def g(x):
    return f"{float(x):g}"


def read_csvs(root):
    tables = []
    for path in sorted(glob.glob(os.path.join(root, "**", "error-*.csv"), recursive=True)):
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
        if rows:
            tables.append((path, rows))
    return tables


def config_knobs(row):
    """The knobs of a CSV row as label values (strings as %g prints them)."""
    k = {"iso_test": row["iso_test"], "alpha": g(row["alpha"])}
    if row["stackless_threshold"]:
        k["stackless_threshold"] = g(row["stackless_threshold"])
    if row["march_step"]:
        k["march_step"] = g(row["march_step"])
        k["march_refine"] = str(int(row["march_refine"]))
        k["march_skip_empty"] = row["march_skip_empty"]
    if row["ert_alpha"]:
        k["ert_alpha"] = g(row["ert_alpha"])
    return k


def read_bench(paths, sources=None):
    """[(row, label pairs, frame_ms_median)] of every benchmark repetition of the bench JSON among `paths` (rows
    and pairs as octbench_results reads them; other files are skipped); appends to `sources` one line per file
    that had any (its card, commit, protocol and image sizes)."""
    out = []
    for p in paths:
        got = load_bench(p)
        if got is None:
            continue
        rows, c = got
        sizes, n = set(), 0
        for r in rows:
            if "frame_ms_median" in r["raw"]:
                out.append((r, label_pairs(r["raw"].get("label")), float(r["raw"]["frame_ms_median"])))
                sizes.add(r["size"] or "?")
                n += 1
        if n and sources is not None:
            sources.append(f"`{os.path.basename(p)}`: {n} benchmarks, {c.get('gpu', 'GPU unknown')}, octbench commit "
                           f"{str(c.get('octbench_git_sha', '?'))[:7]}, {c.get('octbench_protocol', 'protocol unknown')}, "
                           f"image {', '.join(sorted(sizes))}; GPU ms = the median frame time")
    return out


def gpu_ms(bench, row):
    """Median over the matching benchmarks' median frame times, or None."""
    if row["precision"] != "float":
        return None
    want = config_knobs(row)
    hits = []
    for axes, kv, ms in bench:
        if axes["renderer"] != row["renderer"] or axes["dataset"] != row["volume"] or axes["iso"] != g(row["iso"]):
            continue
        ok = True
        for key, default in DEFAULTS.items():
            have = kv.get(key, default)
            value = want.get(key, default)
            try:
                same = float(have) == float(value)
            except ValueError:
                same = have == value
            if not same:
                ok = False
                break
        if ok:
            hits.append(ms)
    if not hits:
        return None
    hits.sort()
    n = len(hits)
    return hits[n // 2] if n % 2 else 0.5 * (hits[n // 2 - 1] + hits[n // 2])


def pareto(points):
    """The points (x, y) no other point beats in both, sorted by x."""
    front, best = [], math.inf
    for x, y in sorted(points):
        if y < best:
            front.append((x, y))
            best = y
    return front


def import_matplotlib():
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        return None, str(e)
    matplotlib.rcParams.update({"svg.hashsalt": "octbench", "svg.fonttype": "none", "font.family": "DejaVu Sans",
                                "font.size": 7, "path.simplify": False})
    return plt, None


GROUP_STYLE = {"exact": ("#1f77b4", "o"), "double": ("#9467bd", "D"), "linear": ("#8c564b", "s"),
               "thesis": ("#d62728", "v"), "march": ("#2ca02c", "^"), "ert": ("#ff7f0e", "P")}


def plot_volume(plt, rows, bench, title, path):
    fig, axes = plt.subplots(1, len(METRICS), figsize=(11, 3.6))
    for ax, (metric, label) in zip(axes, METRICS):
        pts = []
        for group, (colour, marker) in GROUP_STYLE.items():
            xs, ys, hollow_x, hollow_y = [], [], [], []
            for r in rows:
                if r["group"] != group:
                    continue
                x, y = float(r["cpu_ms_per_frame"]), float(r[metric])
                if r["group"] != "ert" and r["renderer"] != "oracle":  # the oracle's time omits its pre-pass
                    pts.append((x, max(y, FLOOR[metric])))
                (xs if y > 0 else hollow_x).append(x)
                (ys if y > 0 else hollow_y).append(max(y, FLOOR[metric]))
            if xs:
                ax.scatter(xs, ys, s=14, c=colour, marker=marker, label=f"{group} (CPU)", linewidths=0)
            if hollow_x:
                ax.scatter(hollow_x, hollow_y, s=14, facecolors="none", edgecolors=colour, marker=marker,
                           label=None if xs else f"{group} (CPU)")
            gx, gy = [], []
            for r in rows:
                if r["group"] == group:
                    ms = gpu_ms(bench, r)
                    if ms is not None:
                        gx.append(ms)
                        gy.append(max(float(r[metric]), FLOOR[metric]))
            if gx:
                ax.scatter(gx, gy, s=14, c="white", edgecolors=colour, marker=marker, label=f"{group} (GPU)")
        front = pareto(pts)
        if len(front) > 1:
            ax.plot([p[0] for p in front], [p[1] for p in front], color="#7f7f7f", linewidth=0.7, zorder=0,
                    label="Pareto front (CPU, opaque, oracle left out)")
        for r in rows:  # name the march points at the two ends of the step range
            if r["group"] == "march" and r["march_skip_empty"] == "1" and r["march_refine"] == "4" and \
                    r["march_step"] in ("2", "0.0625"):
                ax.annotate("h=" + r["march_step"], (float(r["cpu_ms_per_frame"]),
                                                     max(float(r[metric]), FLOOR[metric])), fontsize=6)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("ms per frame")
        ax.set_ylabel(label)
        ax.grid(True, which="major", linewidth=0.3)
    axes[0].legend(fontsize=5.5, loc="best")
    r0 = rows[0]
    fig.suptitle(f"{title}: error vs time, {r0['width']}x{r0['height']}, {r0['angles']} angle(s), "
                 f"CPU {r0['cpu_threads']} threads (hollow: zero error, drawn at the floor)")
    fig.tight_layout()
    fig.savefig(path, format="svg", metadata={"Date": None, "Creator": None}, dpi=100)
    plt.close(fig)


CSV_COLUMNS = ["config", "group", "renderer", "precision", "iso_test", "stackless_threshold", "march_step",
               "march_refine", "march_skip_empty", "alpha", "ert_alpha", "hitmiss_share", "colour_rmse",
               "colour_max", "depth_median_cells", "depth_max_cells", "cpu_ms_per_frame", "gpu_ms_per_frame"]


def write_time_csv(rows, bench, path):
    """One volume's configurations: errors, CPU ms and GPU ms (empty where no benchmark matches)."""
    with open(path, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(["volume", "iso"] + CSV_COLUMNS)
        for r in rows:
            ms = gpu_ms(bench, r)
            w.writerow([r["volume"], r["iso"]] + [r[c] for c in CSV_COLUMNS[:-1]] +
                       ["" if ms is None else f"{ms:.6g}"])


def geomean(xs):
    xs = [x for x in xs if x > 0]
    return math.exp(sum(math.log(x) for x in xs) / len(xs)) if xs else 0.0


def summary(tables, bench, sources=()):
    names, by = [], {}
    for path, rows in tables:
        for r in rows:
            if r["config"] not in by:
                names.append(r["config"])
                by[r["config"]] = []
            by[r["config"]].append(r)
    vols = [f"{rows[0]['volume']} {rows[0]['iso']}" for _, rows in tables]
    ref = {f"{r['volume']} {r['iso']}": float(r["cpu_ms_per_frame"]) for r in by.get("reference", [])}
    r0 = tables[0][1][0]
    out = [
        "# Error against run time (generated by analysis/error_plot.py; do not edit)",
        "",
        f"CPU ({r0['cpu_threads']} threads), {r0['width']}x{r0['height']}, {r0['angles']} angle(s) per volume; "
        "ground truth: the double reference (transparent rows: alpha 0.3, no early termination). "
        "Errors are over all angles' pixels; time is the mean CPU frame time.",
        "",
        "Columns per configuration: hit/miss = share of pixels whose hit/miss differs (mean over volumes, and "
        "the worst volume); colour = RMSE over the RGB of pixels both hit (mean); depth = median hit-depth error "
        "in cells (geometric mean over volumes) and the largest on any volume; time = CPU ms per frame as a "
        "ratio to the float reference (geometric mean over volumes); GPU ms = the geometric mean over volumes "
        "of the matching octbench-bench benchmarks' median frame times (a configuration's knobs equal; "
        "double-precision rows have none).",
        "",
    ]
    out += ["GPU source: " + s for s in sources] or ["GPU source: none (no octbench-bench results given)."]
    out += [
        "",
        "| config | hit/miss mean | hit/miss worst | colour RMSE | depth median (geo) | depth max | "
        "time / reference (CPU) | samples/ray | GPU ms |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for n in names:
        rs = by[n]
        hm = [float(r["hitmiss_share"]) for r in rs]
        col = [float(r["colour_rmse"]) for r in rs]
        dm = [float(r["depth_median_cells"]) for r in rs]
        dx = [float(r["depth_max_cells"]) for r in rs]
        ratio = [float(r["cpu_ms_per_frame"]) / ref[f"{r['volume']} {r['iso']}"] for r in rs
                 if ref.get(f"{r['volume']} {r['iso']}", 0) > 0]
        spr = [float(r["samples_per_ray"]) for r in rs]
        gms = [gpu_ms(bench, r) for r in rs]
        gms = [x for x in gms if x is not None]
        out.append(f"| {n} | {100 * sum(hm) / len(hm):.4f}% | {100 * max(hm):.4f}% | {sum(col) / len(col):.2e} | "
                   f"{geomean(dm):.2e} | {max(dx):.3g} | {geomean(ratio):.2f}x | "
                   f"{sum(spr) / len(spr):.1f} | {'%.3f' % geomean(gms) if gms else '-'} |")
    out += ["", "Volumes: " + ", ".join(vols) + ".", ""]
    # What the march buys: the smallest step at which it reaches the exact
    # test's hit/miss error on each volume.
    out += ["## march against the exact test, per volume", "",
            "The largest h (k = 4, skip-empty) whose hit/miss share is within 0.01 percentage points of the float "
            "reference's, and its CPU time against the reference's.", "",
            "| volume | reference hit/miss | reference ms | h | march hit/miss | march depth median | march ms | "
            "reference GPU ms | march GPU ms |",
            "|---|---|---|---|---|---|---|---|---|"]
    for path, rows in tables:
        ref_row = next((r for r in rows if r["config"] == "reference"), None)
        if ref_row is None:
            continue
        target = float(ref_row["hitmiss_share"]) + 1e-4
        cands = [r for r in rows if r["group"] == "march" and r["march_refine"] == "4" and r["march_skip_empty"] == "1"]
        cands.sort(key=lambda r: -float(r["march_step"]))
        hit = next((r for r in cands if float(r["hitmiss_share"]) <= target), None)
        vol = f"{rows[0]['volume']} {rows[0]['iso']}"
        ref_gpu = gpu_ms(bench, ref_row)
        ref_gpu = "-" if ref_gpu is None else f"{ref_gpu:.3f}"
        if hit is None:
            out.append(f"| {vol} | {100 * float(ref_row['hitmiss_share']):.4f}% | {float(ref_row['cpu_ms_per_frame']):.1f} | "
                       f"none down to {cands[-1]['march_step'] if cands else '-'} | - | - | - | {ref_gpu} | - |")
        else:
            hit_gpu = gpu_ms(bench, hit)
            out.append(f"| {vol} | {100 * float(ref_row['hitmiss_share']):.4f}% | {float(ref_row['cpu_ms_per_frame']):.1f} | "
                       f"{hit['march_step']} | {100 * float(hit['hitmiss_share']):.4f}% | "
                       f"{float(hit['depth_median_cells']):.2e} | {float(hit['cpu_ms_per_frame']):.1f} | {ref_gpu} | "
                       f"{'-' if hit_gpu is None else f'{hit_gpu:.3f}'} |")
    return "\n".join(out) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("results", help="directory holding error-*.csv (searched recursively)")
    ap.add_argument("--bench", nargs="*", default=None, help="octbench-bench JSON files with GPU times "
                    "(default: every *.json under RESULTS with a benchmarks list)")
    ap.add_argument("--out", default=None, help="output directory (default: RESULTS)")
    a = ap.parse_args(argv)
    tables = read_csvs(a.results)
    if not tables:
        print(f"error_plot.py: no error-*.csv under {a.results}", file=sys.stderr)
        return 1
    out = a.out or a.results
    os.makedirs(out, exist_ok=True)
    bench_paths = a.bench if a.bench is not None else sorted(glob.glob(os.path.join(a.results, "**", "*.json"),
                                                                       recursive=True))
    sources = []
    bench = read_bench(bench_paths, sources)
    plt, err = import_matplotlib()
    text = summary(tables, bench, sources)
    for path, rows in tables:
        stem = os.path.basename(path)[len("error-"):-len(".csv")]
        write_time_csv(rows, bench, os.path.join(out, f"error_time-{stem}.csv"))
    if plt is None:
        text += f"\n(plots skipped: matplotlib is missing: {err}; run under /usr/bin/python3 with python3-matplotlib)\n"
    else:
        for path, rows in tables:
            stem = os.path.basename(path)[len("error-"):-len(".csv")]
            plot_volume(plt, rows, bench, stem, os.path.join(out, f"pareto-{stem}.svg"))
    with open(os.path.join(out, "error_summary.md"), "w") as f:
        f.write(text)
    print(f"error_plot.py: {len(tables)} volume(s), {len(bench)} GPU benchmark row(s) -> {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
