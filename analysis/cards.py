#!/usr/bin/env python3
"""Every card beside the others (issue 33 item 5): one markdown table of the median FPS at 512x512 and the
G rays/s at 2048x2048 per renderer and volume, a pair of columns per card, each column naming the card and
the commit it measured.

    analysis/cards.py [CARD_DIR ...] [--results DIR] [--out FILE]

CARD_DIR: folders of bench JSON to show first, as "this run" (scripts/study.sh passes its output folder);
none: only the committed cards. --results DIR (default: the results/ folder of this repository): every
subfolder that holds bench JSON at the launch below is a card (results/README.md says how they are named);
one that is also a CARD_DIR is shown once, as this run; folders with none (cpu-2core/) are named in a line.
--out FILE (default: standard output). The first line of the output is the command that regenerates it.

What is compared: the thesis' launch, octbench-bench's defaults: 3-level macro cells, 16x16 blocks, no
register cap, placement tex3d-tex2d, blocks schedule, no tree cache, no cooperative slow rays, no occupancy
masks, opaque, lit, exact iso test, stackless-thesis' threshold 0.001 and march's step 0.5, 4 bisections,
no empty-cell skipping; renderer "auto" (a harness choice, not a traversal) is left out. A card's column at
one size comes from one bench file of its folder, read by analysis/octbench_results.py (find_bench_files:
so baseline/, spec/, error/, coop/, masks/ and run-<commit>/ are not read; load_bench: a row per repetition):
the study's own file (bench-fps.json for 512x512, bench-size2048.json for 2048x2048) where it has rows at
that launch and size, else the file with the most renderer-volume pairs there (ties: the later context date,
then the path). Of the file's kernels, `--kernels auto` (the default, what the study runs) where it has
them, else generic; the line above the table names each column's file, commit, date, kernel and protocol.
A cell is the median over its repetitions of the fps (512x512) and of mrays_per_s / 1000 (2048x2048; where
absent, fps x pixels); "-" where the card's file has no such benchmark.

Exit status: 0 written; 1 nothing to compare (a CARD_DIR without such bench JSON, or no card at all);
2 a bad argument (a folder that does not exist). Standard library only.
"""

import argparse
import os
import shlex
import statistics
import sys
import textwrap

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from octbench_results import bench_axes, find_bench_files, label_pairs, load_bench, write_text  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SIZES = (("512x512", "bench-fps.json", "512² FPS"), ("2048x2048", "bench-size2048.json", "2048² G rays/s"))
# The launch every card is compared at (octbench-bench's defaults, harness/bench/bench_options.cpp): row
# fields of octbench_results' rows, then the knobs of bench_axes and of the label (missing: the default).
LAUNCH = {"levels": 3, "block": "16x16", "reg": "reg0", "placement": "tex3d-tex2d", "schedule": "blocks",
          "tree_cache": "none", "coop": "-1", "cell_masks": "off", "beam": "0"}
AXIS_KNOBS = {"iso_test": "exact", "alpha": "1", "shading": "lit"}
LABEL_KNOBS = {"march_step": 0.5, "march_refine": 4.0, "march_skip_empty": 0.0, "stackless_threshold": 0.001}
KERNELS = ("auto", "generic")  # preferred first


def fail(msg, code=1):
    print(f"cards.py: {msg}", file=sys.stderr)
    sys.exit(code)


def at_launch(row):
    """Whether a bench row ran the compared launch."""
    if row["renderer"] == "auto" or row["fps"] is None or any(row.get(k) != v for k, v in LAUNCH.items()):
        return False
    axes = bench_axes(row["raw"])
    if any(str(axes.get(k, v)) != v for k, v in AXIS_KNOBS.items()):
        return False
    kv = label_pairs(row["raw"].get("label"))
    if "ert_alpha" in kv:  # transparent compositing
        return False
    for k, default in LABEL_KNOBS.items():
        v = kv.get(k, axes.get(k))
        try:
            if v is not None and float(v) != default:
                return False
        except ValueError:
            return False
    return True


def card_files(folder):
    """{size: (path, rows at the launch and size, context)} of a folder's bench files, one file per size (the
    module docstring's rule)."""
    by_size = {size: [] for size, _, _ in SIZES}
    for path in find_bench_files(folder):
        got = load_bench(path)
        if got is None:
            continue
        rows, ctx = got
        for size, _, _ in SIZES:
            sel = [r for r in rows if r["size"] == size and at_launch(r)]
            if sel:
                by_size[size].append((path, sel, ctx))
    out = {}
    for size, own, _ in SIZES:
        cands = by_size[size]
        if not cands:
            continue
        mine = [c for c in cands if os.path.relpath(c[0], folder) == own]
        if mine:
            out[size] = mine[0]
            continue
        pairs = lambda c: len({(r["renderer"], r["dataset"], r["iso"]) for r in c[1]})  # noqa: E731
        # max keeps the first of equal candidates: the first path (find_bench_files sorts them).
        out[size] = max(cands, key=lambda c: (pairs(c), str(c[2].get("date", ""))))
    return out


def column(size, entry):
    """{(dataset, iso, renderer): value} and the column's facts of one card's file at one size."""
    path, rows, ctx = entry
    kernel = next(k for k in KERNELS + (rows[0]["kernel_request"],) if any(r["kernel_request"] == k for r in rows))
    rows = [r for r in rows if r["kernel_request"] == kernel]
    reps = {}
    for r in rows:
        reps.setdefault((r["dataset"], r["iso"], r["renderer"]), []).append(r)
    w, h = (int(x) for x in size.split("x"))
    cells = {}
    for k, rs in reps.items():
        if size == "512x512":
            cells[k] = statistics.median(r["fps"] for r in rs)
        else:
            cells[k] = statistics.median(r["raw"]["mrays_per_s"] / 1e3 if isinstance(r["raw"].get("mrays_per_s"),
                                         (int, float)) else r["fps"] * w * h / 1e9 for r in rs)
    sha = str(ctx.get("octbench_git_sha") or "unknown")[:7]
    dirty = " (dirty)" if str(ctx.get("octbench_git_dirty")) in ("1", "true") else ""
    facts = {"file": path, "commit": sha + dirty, "date": str(ctx.get("date", "?"))[:10], "kernel": kernel,
             "protocol": ctx.get("octbench_protocol", "?"), "gpu": ctx.get("gpu"),
             "order": [x for x in str(ctx.get("octbench_renderers", "")).split(",") if x]}
    return cells, facts


def card(folder, label, this_run):
    """A card: its name, folder label, and per size (cells, facts); None where the folder has no such rows."""
    files = card_files(folder)
    if not files:
        return None
    cols = {size: column(size, e) for size, e in files.items()}
    gpu = next((f["gpu"] for _, f in cols.values() if f["gpu"]), None) or os.path.basename(folder.rstrip("/"))
    return {"gpu": gpu, "folder": folder, "label": label, "this_run": this_run, "cols": cols}


def iso_key(iso):
    try:
        return (0, float(iso), iso)
    except ValueError:
        return (1, 0.0, iso)


def render(cards, empty, command):
    wrap = lambda text, indent="": textwrap.fill(text, 110, subsequent_indent=indent,  # noqa: E731
                                                 break_long_words=False, break_on_hyphens=False)
    out = [f"<!-- Regenerated by: {command}; do not edit by hand -->", "",
           "# Every card beside the others", "",
           wrap("Median FPS at 512² and G rays/s at 2048² per volume and renderer, at the thesis' launch (L3, 16×16 "
           "blocks, no register cap, tex3d-tex2d, blocks schedule, opaque exact test, no tree cache, cooperative "
           "rays or masks): one pair of columns per card, each named with the commit it measured. "
           "`analysis/cards.py --help` says how a column's file is chosen. Figures of different commits, "
           "kernels and protocols (below) compare cards only roughly."), ""]
    for c in cards:
        parts = []
        for size, _, title in SIZES:
            if size in c["cols"]:
                f = c["cols"][size][1]
                rel = os.path.relpath(f["file"], c["folder"])
                parts.append(f"{title.split()[0]} `{rel}` (commit {f['commit']}, {f['date']}, `--kernels "
                             f"{f['kernel']}`, {f['protocol']})")
            else:
                parts.append(f"{title.split()[0]}: no benchmark at this launch")
        who = "this run, " if c["this_run"] else ""
        out.append(wrap(f"- **{c['gpu']}** ({who}`{c['label']}`): " + "; ".join(parts) + ".", "  "))
    if empty:
        out.append(wrap("- No bench JSON at this launch (not cards): " + ", ".join(f"`{e}`" for e in empty) + ".",
                        "  "))
    out.append("")
    order = []  # the renderers' registry order: the longest list of a context first
    for o in sorted((f["order"] for c in cards for _, f in c["cols"].values()), key=len, reverse=True):
        order += [r for r in o if r not in order]
    keys = sorted({k for c in cards for cells, _ in c["cols"].values() for k in cells},
                  key=lambda k: (k[0], iso_key(k[1]), order.index(k[2]) if k[2] in order else len(order), k[2]))
    head = ["volume", "renderer"]
    for c in cards:
        name = ("this run: " if c["this_run"] else "") + c["gpu"]
        for size, _, title in SIZES:
            commit = c["cols"][size][1]["commit"] if size in c["cols"] else "-"
            head.append(f"{name} ({commit}) {title}")
    out.append("| " + " | ".join(head) + " |")
    out.append("|---|---|" + "---:|" * (len(head) - 2))
    for ds, iso, rend in keys:
        cells = []
        for c in cards:
            for size, _, _ in SIZES:
                v = c["cols"].get(size, ({}, None))[0].get((ds, iso, rend))
                cells.append("-" if v is None else f"{v:.0f}" if size == "512x512" else f"{v:.2f}")
        out.append(f"| {ds} {iso} | {rend} | " + " | ".join(cells) + " |")
    return "\n".join(out) + "\n"


def shown(path):
    """A path as the regenerating command shows it: relative to the repository where it lies inside."""
    a = os.path.abspath(path)
    return os.path.relpath(a, ROOT) if a == ROOT or a.startswith(ROOT + os.sep) else a


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("cards", nargs="*", metavar="CARD_DIR", help="folders shown first, as this run (default: none)")
    ap.add_argument("--results", default=os.path.join(ROOT, "results"),
                    help="the committed cards' folder, one subfolder per card (default: this repository's results/)")
    ap.add_argument("--out", help="the markdown file to write (default: standard output)")
    a = ap.parse_args()
    for d in a.cards + [a.results]:
        if not os.path.isdir(d):
            fail(f"{d}: no such folder", 2)
    if a.out and not os.path.isdir(os.path.dirname(os.path.abspath(a.out))):
        fail(f"--out {a.out}: its folder does not exist", 2)
    cards, seen, empty = [], set(), []
    for d in a.cards:
        c = card(d, shown(d), True)
        if c is None:
            fail(f"{d}: no bench JSON with benchmarks at 512x512 or 2048x2048 at the compared launch (see --help)")
        cards.append(c)
        seen.add(os.path.realpath(d))
    for name in sorted(os.listdir(a.results)):
        d = os.path.join(a.results, name)
        if not os.path.isdir(d) or os.path.realpath(d) in seen:
            continue
        c = card(d, name + "/", False)
        if c is None:
            empty.append(name + "/")
        else:
            cards.append(c)
    if not cards:
        fail(f"no card: no CARD_DIR given and no subfolder of {a.results} holds bench JSON at the compared launch")
    cmd = " ".join(["python3", "analysis/cards.py"] + [shlex.quote(shown(d)) for d in a.cards] +
                   ([] if os.path.realpath(a.results) == os.path.realpath(os.path.join(ROOT, "results"))
                    else ["--results", shlex.quote(shown(a.results))]) +
                   (["--out", shlex.quote(shown(a.out))] if a.out else []))
    write_text(render(cards, empty, cmd), a.out)


if __name__ == "__main__":
    main()
