"""The plots (matplotlib, optional): fps against macro-cell levels, register cap and threads per block, and the
speed-up over dda; deterministic SVG."""

import os

from .config import NEEDS
from .fmt import reg_label, reg_order
from .kernels import default_view
from .table_6_6 import speedups

PLOTS = ("fps_vs_macro_levels.svg", "fps_vs_reg_cap.svg", "fps_vs_threads.svg", "speedup_over_dda.svg")


def import_matplotlib():
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:
        return None, str(e)
    matplotlib.rcParams.update({
        "svg.hashsalt": "octbench", "svg.fonttype": "none", "font.family": "DejaVu Sans", "font.size": 8,
        "axes.prop_cycle": matplotlib.cycler(color=["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                                    "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"]),
        "path.simplify": False,
    })
    return plt, None


def _save(plt, fig, path):
    fig.savefig(path, format="svg", metadata={"Date": None, "Creator": None}, dpi=100)
    plt.close(fig)


def _placeholder(plt, path, title, needs):
    fig = plt.figure(figsize=(6, 2.5), dpi=100)
    fig.text(0.5, 0.6, title, ha="center", va="center", fontsize=10)
    fig.text(0.5, 0.4, "not measured yet (needs: {})".format(needs), ha="center", va="center", fontsize=8)
    _save(plt, fig, path)


def _panels(plt, data, series, xs, xticklabels, xlabel, ylabel, title, path, needs):
    """Small multiples: one panel per dataset, one line per renderer."""
    if not series or len(xs) < 2:  # one value is no curve: the same rule as the tables
        return _placeholder(plt, path, title, needs)
    ds = [d for d in data.datasets if d in series]
    n = len(ds)
    cols = min(4, n)
    nrows = -(-n // cols)
    height = 2.4 * nrows + 0.8
    fig, axs = plt.subplots(nrows, cols, figsize=(3.0 * cols, height), dpi=100, squeeze=False)
    colors = {r: "C{}".format(i % 10) for i, r in enumerate(data.renderers)}
    for i, d in enumerate(ds):
        ax = axs[i // cols][i % cols]
        for rend in [r for r in data.renderers if r in series[d]]:
            pts = sorted(series[d][rend])
            ax.plot([xs.index(p[0]) for p in pts], [p[1] for p in pts], marker="o", ms=3, lw=1,
                    color=colors[rend], label=rend)
        ax.set_title(data.dlabel(d))
        ax.set_xticks(range(len(xs)))
        ax.set_xticklabels(xticklabels)
        ax.set_ylim(bottom=0)
        ax.grid(True, lw=0.3)
        if i % cols == 0:
            ax.set_ylabel(ylabel)
        if i // cols == nrows - 1:
            ax.set_xlabel(xlabel)
    for j in range(n, nrows * cols):
        axs[j // cols][j % cols].set_visible(False)
    handles = [plt.Line2D([], [], color=colors[r], marker="o", ms=3, lw=1) for r in data.renderers]
    fig.legend(handles, data.renderers, loc="lower center", ncol=min(8, len(data.renderers)), frameon=False)
    fig.suptitle(title, fontsize=9)
    fig.tight_layout(rect=(0, 0.4 / height, 1, 1 - 0.3 / height))
    _save(plt, fig, path)


def _fps_series(recs, axis):
    """{(dataset, iso): {renderer: [(axis value, fps)]}} of the records that have an fps."""
    s = {}
    for r in recs:
        if r.get("fps") is not None:
            s.setdefault((r["dataset"], r["iso"]), {}).setdefault(r["renderer"], []).append((r[axis], r.get("fps")))
    return s


def write_plots(data, out, views=None):
    """The plots, each from the records (kernel request) of its table (`views`: stem -> Data, build_tables')."""
    plt, err = import_matplotlib()
    if plt is None:
        return None, err
    views = views or {}
    full = data

    def view(stem):
        return views.get(stem) or default_view(full)

    # fps vs macro-cell level
    data = view("table_6_1_macro_levels")
    recs = data.select(vary=("macro_levels",))
    s = _fps_series(recs, "macro_levels")
    xs = sorted({r["macro_levels"] for r in recs})
    _panels(plt, data, s, xs, ["L{}".format(x) for x in xs], "macro-cell levels", "fps",
            "fps vs macro-cell levels (baseline otherwise)", os.path.join(out, PLOTS[0]), NEEDS["6.1"])
    # fps vs register cap
    data = view("table_6_2_register_caps")
    recs = data.select(vary=("reg_cap",))
    s = _fps_series(recs, "reg_cap")
    xs = sorted({r["reg_cap"] for r in recs}, key=reg_order)
    s2 = {d: {rend: [(x, y) for x, y in sorted(p, key=lambda q: reg_order(q[0]))] for rend, p in m.items()}
          for d, m in s.items()}
    # plot positions follow xs' order; _panels sorts points by x value, so map to ranks first
    rank = {x: i for i, x in enumerate(xs)}
    s3 = {d: {rend: [(rank[x], y) for x, y in p] for rend, p in m.items()} for d, m in s2.items()}
    _panels(plt, data, s3, list(range(len(xs))), [reg_label(x) for x in xs], "register cap", "fps",
            "fps vs register cap (baseline otherwise)", os.path.join(out, PLOTS[1]), NEEDS["6.2"])
    # fps vs threads per block (fastest shape per count)
    data = view("table_6_3_threads_per_block")
    recs = data.select(vary=("block", "threads"))
    best = {}
    for r in recs:
        if r.get("fps") is not None and r["threads"]:
            k = ((r["dataset"], r["iso"]), r["renderer"], r["threads"])
            if k not in best or r.get("fps") > best[k]:
                best[k] = r.get("fps")
    s = {}
    for (d, rend, t), v in sorted(best.items()):
        s.setdefault(d, {}).setdefault(rend, []).append((t, v))
    xs = sorted({k[2] for k in best})
    _panels(plt, data, s, xs, [str(x) for x in xs], "threads per block", "fps",
            "fps vs threads per block (fastest shape; baseline otherwise)", os.path.join(out, PLOTS[2]), NEEDS["6.3"])
    # speed-up bars
    data = view("table_6_6_speedup")
    sp, _ = speedups(data)
    path = os.path.join(out, PLOTS[3])
    ds = [d for d in data.datasets if d in sp]
    rends = [r for r in data.renderers if r != "dda" and any(r in sp[d] for d in ds)]
    if not ds or not rends:
        _placeholder(plt, path, "speed-up over dda", NEEDS["6.6"])
    else:
        colors = {r: "C{}".format(i % 10) for i, r in enumerate(data.renderers)}
        fig, ax = plt.subplots(figsize=(max(6.0, 0.9 * len(ds) + 1.5), 3.6), dpi=100)
        w = 0.8 / len(rends)
        for j, rend in enumerate(rends):
            xs_ = [i + (j - (len(rends) - 1) / 2) * w for i, d in enumerate(ds) if rend in sp[d]]
            ys = [sp[d][rend][1] for d in ds if rend in sp[d]]
            ax.bar(xs_, ys, width=w, color=colors[rend], label=rend)
        ax.axhline(1.0, color="black", lw=0.8)
        ax.axhline(3.5, color="grey", lw=0.8, ls="--", label="thesis: up to 3.5×")
        ax.set_xticks(range(len(ds)))
        ax.set_xticklabels([data.dlabel(d) for d in ds], rotation=30, ha="right")
        ax.set_ylabel("fps / fps(dda)")
        ax.set_title("speed-up over dda (baseline launch)")
        ax.grid(True, axis="y", lw=0.3)
        ax.legend(ncol=4, fontsize=7, frameon=False)
        fig.tight_layout()
        _save(plt, fig, path)
    return list(PLOTS), None
