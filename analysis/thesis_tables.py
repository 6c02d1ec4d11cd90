#!/usr/bin/env python3
"""The thesis comparison (issue #11): tables 6.1-6.6, the internal measurements,
the occupancy tables, plots and the claims table, from stored results alone.

    /usr/bin/python3 analysis/thesis_tables.py results/h100-80gb-hbm3 [--out DIR] [--check] [--require-plots]

Reads every Google Benchmark JSON file under RESULTS_DIR (octbench-bench
output or analysis/merge_results.py output; other JSON, such as agreement/,
is skipped) and analysis/thesis_values.json, and writes into --out (default
RESULTS_DIR/thesis) a fixed set of files: one markdown and one CSV per table,
SVG plots (matplotlib; skipped with a message when it is missing) and an
index, README.md. A table whose data is absent is still written, with a line
"not measured yet (needs: <bench flags>)", so the set of files never changes.

--check regenerates into a temporary folder and compares byte for byte with
--out; it exits 1 listing the files that differ, are missing or are extra.
Without matplotlib the plots are left out of the comparison, unless
--require-plots is given (then it fails).

Benchmarks (see parse_axes): the axes of a benchmark come from its top-level
keys (renderer, dataset, iso, macro_levels, block, threads_per_block,
reg_cap, placement, size, precache or tree_cache), else from `label` as
key=value pairs, else from the name, token by token by pattern (L3, iso80,
256thr, 16x16, reg0, tex3d-tex2d, 512x512, precache/smem/treecache, generic
...), never by position; the first two tokens no pattern claims are the
renderer and the dataset. The kernel: `kernel_request` (auto | generic,
octbench-bench --kernels) and `kernel` (the one that ran) from the label;
results without them ran the generic kernel (generic, generic). Of
repeated runs the "median" aggregate is used when present, else the median
of the repetitions (a single run as is).

Determinism: inputs are sorted, numbers formatted with fixed precision, no
dates or host names of this run are written, and plots use the Agg backend,
a fixed SVG hash salt, no metadata dates and text kept as text.
Tables need only the standard library.
"""

import argparse
import copy
import csv
import filecmp
import io
import json
import math
import os
import re
import shutil
import statistics
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import occupancy as occ  # noqa: E402

# ---------------------------------------------------------------------------
# Configuration.

# The launch every table holds fixed except on the axis it varies: the
# thesis' protocol (6.1) with our defaults (README "Measured on ...").
BASELINE = {
    "macro_levels": 3,
    "block": "16x16",
    "threads": 256,
    "reg_cap": 0,  # 0 = no cap
    "placement": "tex3d-tex2d",
    "size": "512x512",
    "precache": "off",
    "schedule": "blocks",  # one thread per pixel in blocks (the thesis' launch); "persistent": tile-pulling warps
    # Issue 12's quality knobs (octbench-bench --iso-tests, --stackless-thresholds, --compositing, --shadings):
    # the thesis' tables measure the exact test, opaque, lit, at the default threshold of stackless-thesis.
    "iso_test": "exact",
    "stackless_threshold": "0.001",
    "alpha": "1",
    "shading": "lit",
}

# Our stand-ins for the thesis' datasets (table 6.1). A dataset matches when
# its name is the key or starts with key + "@" (a resampled copy, engine@1024).
# Edit here when the stand-ins change; the note under each table prints it.
STANDINS = {
    "engine": ("Engine head", "the shared engine.nrrd (256x256x128 uint8, industrial CT); `engine@1004x525x439` "
                              "is it resampled trilinearly to the thesis' Engine head dims, `engine@N` to longest "
                              "side N"),
    "cranium": ("Abdominal", "the shared cranium.nrrd (256x256x108 int16 clinical CT, the shipped CT closest to "
                             "an abdominal scan); `cranium@512x512x174` is it resampled trilinearly to the "
                             "thesis' Abdominal dims"),
}

# The thesis' accelerated renderer (chapter 5, table 6.1, 6.6) in octbench.
THESIS_RENDERER = "stackless"
# The thesis variants (3.2.1) octbench implements.
VARIANT_OF = {"fullstack": "fullstack", "parentstore": "midplanes", "skipstore": "counteronly",
              "stackless": "stackless"}

# README renderer table, "stack bytes per ray (depth 10)": used only where the
# bench JSON has no `stack_bytes_depth10` counter and no depth-10 scene.
README_STACK_BYTES_DEPTH10 = {"dda": 0, "reference": 0, "fullstack": 108, "parentstore": 45, "skipstore": 5,
                              "stackless": 0, "stackless-thesis": 0, "oracle": 0}

# What octbench-bench must be run with to fill each table.
NEEDS = {
    "6.1": "octbench-bench --levels 2,3,4,5",
    "6.2": "octbench-bench --regs 0,128,96,64,48,40,32",
    "6.3": "octbench-bench --blocks 32x1,32x2,32x4,32x8,16x16,32x16,32x32",
    "6.4": "octbench-bench --blocks 32x2,16x4,8x8,4x16 (several shapes of one size)",
    "6.5": "octbench-bench --tree-caches none,shared (the specialised opaque exact kernels only: --kernels auto, "
           "default placement, no register cap)",
    "6.6": "octbench-bench --renderers all (dda among them)",
    "size": "octbench-bench --size 512x512, --size 1024x1024, --size 2048x2048",
    "voxels": "octbench-bench --levels 2,4 (counters on)",
    "single": "octbench-bench with an octree renderer (counters on)",
    "index": "octbench-bench --placements tex3d-tex2d,tex3d-linear",
    "sm90": "octbench-bench (registers and occupancy counters)",
}

FAMILY_ORDER_FIRST = ("dda", "reference")
FAMILY_ORDER_LAST = ("oracle",)

# ---------------------------------------------------------------------------
# Loading and axes.

GB_TOKEN = re.compile(r"^(?:(?:iterations|repeats|min_time|min_warmup_time|threads):.*|manual_time|real_time|"
                      r"process_time)$")
AGG_SUFFIX = re.compile(r"_(?:mean|median|stddev|cv|min|max)$")
RE_LEVELS = re.compile(r"^L(\d)$")
RE_THREADS = re.compile(r"^(\d+)thr$")
RE_REG = re.compile(r"^reg(\d+|none)$")
RE_ISO = re.compile(r"^iso(-?\d+(?:\.\d+)?(?:e-?\d+)?)$")
RE_WXH = re.compile(r"^(\d+)x(\d+)$")
RE_PLACEMENT = re.compile(r"^(?:tex3d|global|linear)-(?:tex2d|linear|tex1d|global)$")
RE_PRECACHE = re.compile(r"^(?:(no)?(?:precache|smem|pc)(?:[-_]?(\d+|on|off))?)$")
# octbench-bench's name tokens of the kernel and tree-cache axes (bench_case.h, launchLabel).
NAME_FLAGS = {"generic": ("kernel_request", "generic"), "treecache": ("precache", "on")}
# octbench-bench --tree-caches shared caches this many top levels (core/octree.h kCachedTopLevels);
# the JSON does not record it.
TREE_CACHE_LEVELS = 3

AXES = ("renderer", "dataset", "iso", "macro_levels", "threads", "block", "reg_cap", "placement", "size",
        "precache", "precache_depth", "schedule", "kernel_request", "kernel", "iso_test", "stackless_threshold",
        "alpha", "shading")
# Field names accepted for each axis, as top-level keys or label keys. Google
# Benchmark's own top-level `threads` (CPU threads) is deliberately absent.
AXIS_KEYS = {
    "renderer": ("renderer",),
    "dataset": ("dataset", "volume"),
    "iso": ("iso", "isovalue"),
    "macro_levels": ("macro_levels", "levels", "macro_cell_levels"),
    "threads": ("threads_per_block", "block_threads"),
    "block": ("block", "block_shape", "launch"),
    "reg_cap": ("reg_cap", "regs", "reg", "maxrregcount", "register_cap"),
    "placement": ("placement",),
    "size": ("size", "image", "image_size", "resolution"),
    "precache": ("precache", "smem", "shared_precache", "precache_on", "tree_cache"),
    "precache_depth": ("precache_depth",),
    "schedule": ("schedule",),
    "kernel_request": ("kernel_request",),
    "kernel": ("kernel",),
    "iso_test": ("iso_test",),
    "stackless_threshold": ("stackless_threshold",),
    "alpha": ("alpha",),
    "shading": ("shading",),
}
# What results written before an axis existed ran (every one: the generic kernel).
KERNEL_DEFAULTS = {"kernel_request": "generic", "kernel": "generic"}
LABEL_PAIR = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)=([^\s,;]+)")


def _norm(axis, v):
    """One canonical value per axis, or None when it cannot be read."""
    if v is None:
        return None
    s = str(v).strip()
    if s == "":
        return None
    try:
        if axis == "macro_levels":
            return int(float(s[1:] if s[:1] in "Ll" else s))
        if axis == "threads":
            return int(float(s[:-3] if s.endswith("thr") else s))
        if axis == "reg_cap":
            s = s[3:] if s.startswith("reg") else s
            return 0 if s in ("none", "0", "") else int(float(s))
        if axis == "iso":
            s = s[3:] if s.startswith("iso") else s
            return "{:g}".format(float(s))
        if axis in ("block", "size"):
            m = RE_WXH.match(s)
            if m:
                return "{}x{}".format(int(m.group(1)), int(m.group(2)))
            if axis == "size" and s.isdigit():
                return "{0}x{0}".format(int(s))
            return None
        if axis == "precache":
            low = s.lower()
            if low in ("0", "0.0", "off", "false", "no", "none"):
                return "off"
            return "on"  # also tree_cache=shared
        if axis == "kernel_request":
            return s if s in ("auto", "generic") else None
        if axis == "precache_depth":
            return int(float(s))
        if axis in ("stackless_threshold", "alpha"):
            return "{:g}".format(float(s))
    except ValueError:
        return None
    return s


def base_name(entry):
    n = entry.get("run_name") or entry.get("name", "")
    if entry.get("run_type") == "aggregate" and n == entry.get("name"):
        n = AGG_SUFFIX.sub("", n)
    return n


def parse_name(name):
    """Axes from a benchmark name, each token by its pattern."""
    tokens = [t for t in name.split("/") if t and not GB_TOKEN.match(t)]
    if len(tokens) > 1:
        tokens = tokens[1:]  # the family ("fps")
    out, free, wxh = {}, [], []
    thr_i = reg_i = place_i = None
    for i, t in enumerate(tokens):
        if RE_LEVELS.match(t):
            out["macro_levels"] = int(t[1:])
        elif RE_THREADS.match(t):
            out["threads"] = int(t[:-3])
            thr_i = i
        elif RE_REG.match(t):
            out["reg_cap"] = _norm("reg_cap", t)
            reg_i = i
        elif RE_ISO.match(t):
            out["iso"] = _norm("iso", t)
        elif RE_WXH.match(t):
            wxh.append(i)
        elif RE_PLACEMENT.match(t):
            out["placement"] = t
            place_i = i
        elif t in NAME_FLAGS:
            out[NAME_FLAGS[t][0]] = NAME_FLAGS[t][1]
        elif RE_PRECACHE.match(t):
            m = RE_PRECACHE.match(t)
            val = m.group(2)
            if m.group(1) or val in ("0", "off"):
                out["precache"] = "off"
            else:
                out["precache"] = "on"
                if val and val.isdigit():
                    out["precache_depth"] = int(val)
        else:
            free.append(t)
    # WxH: a launch block sits between the thread count and the register cap;
    # the image size comes after them (or after the placement).
    kinds = {}
    for i in wxh:
        if reg_i is not None:
            kinds[i] = "block" if i < reg_i else "size"
        elif thr_i is not None:
            kinds[i] = "block" if abs(i - thr_i) == 1 and "block" not in kinds.values() else (
                "size" if i > thr_i else "block")
        elif place_i is not None:
            kinds[i] = "block" if i < place_i else "size"
        else:
            w, h = (int(x) for x in tokens[i].split("x"))
            kinds[i] = "size" if w * h > 1024 else "block"
    for i in wxh:
        w, h = (int(x) for x in tokens[i].split("x"))
        k = kinds[i]
        if k == "block" and w * h > 1024:  # no CUDA block has more than 1024 threads
            k = "size"
        out.setdefault(k, "{}x{}".format(w, h))
    return out, free


def parse_axes(entry):
    """Axes of one benchmark entry: top-level keys, then `label`, then the name."""
    axes = {}
    label = entry.get("label") or ""
    pairs = dict(LABEL_PAIR.findall(label)) if isinstance(label, str) else {}
    for axis, keys in AXIS_KEYS.items():
        for k in keys:
            if k in entry and not isinstance(entry[k], (dict, list)):
                v = _norm(axis, entry[k])
                if v is not None:
                    axes[axis] = v
                    break
        if axis in axes:
            continue
        for k in keys:
            if k in pairs:
                v = _norm(axis, pairs[k])
                if v is not None:
                    axes[axis] = v
                    break
    from_name, free = parse_name(base_name(entry))
    for k, v in from_name.items():
        axes.setdefault(k, v)
    # The tokens no pattern claims are, in order, the renderer and the dataset.
    # Where fields already gave one of them, the rest fill the missing slots:
    # by count when it matches, else by their order among the free tokens.
    slots = ("renderer", "dataset")
    missing = [a for a in slots if a not in axes]
    rest = [t for t in free if t not in {axes.get(a) for a in slots}]
    if len(rest) == len(missing):
        axes.update(zip(missing, rest))
    else:
        for i, a in enumerate(slots):
            if a not in axes and i < len(free):
                axes[a] = free[i]
    if "block" in axes and "threads" not in axes:
        w, h = (int(x) for x in axes["block"].split("x"))
        axes["threads"] = w * h
    axes.setdefault("precache", BASELINE["precache"])
    if axes["precache"] == "on" and "precache_depth" not in axes and (
            "tree_cache" in entry or "tree_cache=" in label or "treecache" in base_name(entry).split("/")):
        axes["precache_depth"] = TREE_CACHE_LEVELS
    for k, v in KERNEL_DEFAULTS.items():
        axes.setdefault(k, v)
    axes.setdefault("reg_cap", BASELINE["reg_cap"])
    axes.setdefault("schedule", BASELINE["schedule"])
    # Results written before octbench-bench labelled the quality knobs ran them at their defaults.
    axes.setdefault("iso_test", BASELINE["iso_test"])
    axes.setdefault("alpha", BASELINE["alpha"])
    axes.setdefault("shading", BASELINE["shading"])
    if axes.get("renderer") == "stackless-thesis":
        axes.setdefault("stackless_threshold", BASELINE["stackless_threshold"])
    axes.setdefault("iso", "")
    return axes


def _median_of(entries):
    out = dict(entries[0])
    keys = sorted({k for e in entries for k, v in e.items() if isinstance(v, (int, float)) and not isinstance(v, bool)})
    for k in keys:
        vals = [e[k] for e in entries if isinstance(e.get(k), (int, float))]
        if vals:
            out[k] = statistics.median(vals)
    return out


class Record:
    """One benchmark: its axes, the values used (median), the repetitions' noise."""

    def __init__(self, axes, values, reps, spread, src):
        self.axes, self.values, self.reps, self.spread, self.src = axes, values, reps, spread, src

    def __getitem__(self, k):
        return self.axes.get(k)

    def get(self, k, default=None):
        v = self.values.get(k, default)
        return v if isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) else default


def is_bench_json(data):
    return isinstance(data, dict) and isinstance(data.get("benchmarks"), list) and isinstance(data.get("context"), dict)


def find_bench_files(results_dir, skip_dir=None):
    found = []
    for root, dirs, files in os.walk(results_dir):
        # baseline/ holds earlier commits' runs kept for before/after ratios: the
        # tables describe the current kernels only. spec/ holds the kernel
        # specialisation study (issue 10: every renderer, specialised and
        # generic), which analysis/tables.py reports.
        # error/ holds issue 12's quality configurations (analysis/error_plot.py).
        dirs[:] = sorted(d for d in dirs if d not in ("baseline", "spec", "error") and
                         not (skip_dir and os.path.abspath(os.path.join(root, d)) == skip_dir))
        for f in sorted(files):
            if f.endswith(".json"):
                found.append(os.path.join(root, f))
    return sorted(found, key=lambda p: os.path.relpath(p, results_dir))


def load_results(results_dir, skip_dir=None):
    """Records and per-file context from every bench JSON under results_dir."""
    files, records = {}, {}
    for path in find_bench_files(results_dir, skip_dir):
        try:
            with open(path) as f:
                data = json.load(f)
        except (OSError, ValueError):
            continue
        if not is_bench_json(data):
            continue
        rel = os.path.relpath(path, results_dir).replace(os.sep, "/")
        files[rel] = data["context"]
        groups = {}
        for b in data["benchmarks"]:
            if b.get("error_occurred") or "name" not in b:
                continue
            g = groups.setdefault(base_name(b), {"runs": [], "median": None})
            if b.get("run_type") == "aggregate":
                if b.get("aggregate_name") == "median":
                    g["median"] = b
            else:
                g["runs"].append(b)
        for _name, g in sorted(groups.items()):
            runs = g["runs"]
            if g["median"] is not None:
                values = dict(g["median"])
                for k in ("label",) + tuple(k for ks in AXIS_KEYS.values() for k in ks):
                    if k not in values and runs and k in runs[0]:
                        values[k] = runs[0][k]
            elif runs:
                values = _median_of(runs) if len(runs) > 1 else dict(runs[0])
            else:
                continue
            if not (isinstance(values.get("fps"), (int, float)) and values["fps"] > 0):
                values.pop("fps", None)  # no frame was timed: no fps to divide by
            axes = parse_axes(values)
            if "renderer" not in axes or "dataset" not in axes:
                continue
            fps = [r["fps"] for r in runs if isinstance(r.get("fps"), (int, float)) and r["fps"] > 0]
            spread = max(fps) / min(fps) - 1 if len(fps) > 1 else None
            reps = len(runs) if runs else int(values.get("repetitions", 1) or 1)
            rec = Record(axes, values, reps, spread, rel)
            key = tuple(sorted((k, str(v)) for k, v in axes.items()))
            old = records.get(key)
            # The same benchmark in two files: the later run (context date) wins.
            if old is None or (str(files[rel].get("date", "")), rel) >= (str(files[old.src].get("date", "")),
                                                                          old.src):
                records[key] = rec
    return [records[k] for k in sorted(records)], files


# ---------------------------------------------------------------------------
# Formatting.

def fnum(v, digits=0):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return "—"
    s = "{:.{}f}".format(v, digits)
    return "0" if re.fullmatch(r"-?0(\.0*)?", s) and digits == 0 else s.replace("-0.00", "0.00")


def ffps(v):
    if v is None:
        return "—"
    return fnum(v, 0 if v >= 100 else 1 if v >= 10 else 2)


def fcsv(v, digits=2):
    if v is None or (isinstance(v, float) and not math.isfinite(v)):
        return ""
    if isinstance(v, int):
        return str(v)
    return "{:.{}f}".format(v, digits)


def fpct(x, digits=1):
    return "—" if x is None else "{:.{}f}%".format(100 * x, digits)


def fx(x):
    return "—" if x is None else "{:.2f}×".format(x)


def noise_note(recs):
    """The measured noise every comparison of fps should be read against (STYLE: NVBench)."""
    spreads = sorted(r.spread for r in recs if r.spread is not None)
    if not spreads:
        return "Noise: not recorded (a single run per benchmark)."
    return "Noise: max/min − 1 of a benchmark's {} repetitions: median {}, worst {}; differences below it are " \
           "not differences.".format("/".join(str(n) for n in sorted({r.reps for r in recs if r.spread is not None})),
                                     fpct(statistics.median(spreads)), fpct(spreads[-1]))


def geomean(xs):
    xs = [x for x in xs if x and x > 0]
    return math.exp(math.fsum(math.log(x) for x in xs) / len(xs)) if xs else None


def renderer_order(names):
    names = sorted(set(names))
    first = [n for n in FAMILY_ORDER_FIRST if n in names]
    last = [n for n in FAMILY_ORDER_LAST if n in names]
    return first + [n for n in names if n not in first and n not in last] + last


def reg_label(c):
    return "none" if c == 0 else str(c)


def size_pixels(s):
    w, h = s.split("x")
    return int(w) * int(h)


class Data:
    """All records, with the orders and labels every table shares."""

    def __init__(self, records, files):
        self.records, self.files = records, files
        self.renderers = renderer_order(r["renderer"] for r in records)
        isos = {}
        for r in records:
            isos.setdefault(r["dataset"], set()).add(r["iso"])
        self.multi_iso = {d for d, s in isos.items() if len(s) > 1}
        self.datasets = sorted({(r["dataset"], r["iso"]) for r in records}, key=lambda d: (d[0], _isokey(d[1])))

    @property
    def requests(self):
        """The kernel requests (octbench-bench --kernels) of the records: {"generic"} for earlier results."""
        return {r["kernel_request"] for r in self.records}

    def only(self, request):
        """The records of one kernel request; orders and labels stay those of every record."""
        v = copy.copy(self)
        v.records = [r for r in self.records if r["kernel_request"] == request]
        v.kernel_request = request
        return v

    def dlabel(self, d):
        name, iso = d
        return "{} {}".format(name, iso) if name in self.multi_iso and iso != "" else name

    def select(self, vary=(), **fixed):
        """Records at the baseline on every axis but `vary`, and equal to `fixed`."""
        out = []
        for r in self.records:
            ok = True
            for axis, base in BASELINE.items():
                if axis in vary or axis in fixed:
                    continue
                v = r[axis]
                if v is not None and v != base:
                    ok = False
                    break
            if ok and all(r[k] == v for k, v in fixed.items()):
                out.append(r)
        return out

    def source_lines(self, recs):
        srcs = sorted({r.src for r in recs})
        lines = []
        for s in srcs:
            c = self.files.get(s, {})
            sha = str(c.get("octbench_git_sha", "?"))[:7]
            dirty = {"0": "clean", "1": "dirty"}.get(str(c.get("octbench_git_dirty")), "dirty flag unknown")
            reps = sorted({r.reps for r in recs if r.src == s})
            lines.append("Source: `{}` — {} (CC {}, {} SMs), driver {}, octbench commit {} ({}), {}; "
                         "{} repetition(s) per benchmark, median.".format(
                             s, c.get("gpu", "?"), c.get("gpu_cc", "?"), c.get("gpu_sm_count", "?"),
                             c.get("cuda_driver", "?"), sha, dirty, c.get("octbench_protocol", "protocol unknown"),
                             "/".join(str(x) for x in reps)))
        return lines


def _isokey(iso):
    try:
        return (0, float(iso))
    except ValueError:
        return (1, iso)


# ---------------------------------------------------------------------------
# Tables.

class Table:
    def __init__(self, stem, title, notes=(), columns=(), rows=(), csv_columns=None, csv_rows=(), needs=None,
                 sources=(), extra_md="", md_text=None, csv_text=None):
        self.stem, self.title, self.notes = stem, title, list(notes)
        self.md_text, self.csv_text = md_text, csv_text  # whole files, for tables made elsewhere
        self.searched = ""
        self.columns, self.rows = list(columns), [list(r) for r in rows]
        self.csv_columns = list(csv_columns) if csv_columns is not None else list(columns)
        self.csv_rows = [list(r) for r in csv_rows]
        self.needs, self.sources, self.extra_md = needs, list(sources), extra_md

    @property
    def measured(self):
        return bool(self.rows) or self.md_text is not None

    def markdown(self):
        if self.md_text is not None:
            return self.md_text
        out = ["# " + self.title, ""]
        for s in self.sources:
            out += [s, ""]
        if not self.rows and self.searched:
            out += [self.searched, ""]
        for n in self.notes:
            out.append(n)
            out.append("")
        if not self.rows:
            out.append("not measured yet (needs: {})".format(self.needs or "bench results"))
            out.append("")
        else:
            out.append("| " + " | ".join(self.columns) + " |")
            out.append("|" + "---|" * len(self.columns))
            for r in self.rows:
                out.append("| " + " | ".join(str(c) for c in r) + " |")
            out.append("")
        if self.extra_md:
            out.append(self.extra_md.rstrip("\n"))
            out.append("")
        return "\n".join(out).rstrip("\n") + "\n"

    def csv(self):
        if self.csv_text is not None:
            return self.csv_text
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(self.csv_columns)
        for r in self.csv_rows:
            w.writerow(r)
        return buf.getvalue()


def standin_note():
    return "Stand-ins for the thesis' datasets: " + "; ".join(
        "`{}` ↔ {} ({})".format(k, v[0], v[1]) for k, v in sorted(STANDINS.items())) + "."


def thesis_dataset(name):
    for k, v in STANDINS.items():
        if name == k or name.startswith(k + "@"):
            return v[0]
    return None


def thesis_6_1(values):
    out = {}
    for v in values["table_6_1"]["values"]:
        out.setdefault(v["dataset"], {})[v["macro_levels"]] = v["fps"]
    return out


def fps_grid(recs, axis):
    """{(dataset, renderer): {axis value: record}}."""
    g = {}
    for r in recs:
        if r.get("fps") is None:
            continue
        g.setdefault(((r["dataset"], r["iso"]), r["renderer"]), {})[r[axis]] = r
    return g


def grid_rows(data, grid, min_values=1):
    """The grid's (dataset, renderer) keys in table order; with min_values=2, only those measured at two or more
    values of the table's axis (a row at the baseline alone, e.g. from bench-L3.json, says nothing of the axis)."""
    keys = sorted((k for k in grid if len(grid[k]) >= min_values),
                  key=lambda k: (data.datasets.index(k[0]), data.renderers.index(k[1])))
    return keys


# The axes a table varies (Data.select's vary), for the kernels its rows ran;
# None: the table reads every record.
TABLE_VARY = {
    "table_6_1_macro_levels": ("macro_levels",), "table_6_2_register_caps": ("reg_cap",),
    "table_6_3_threads_per_block": ("block", "threads"), "table_6_4_block_shapes": ("block", "threads"),
    "table_6_5_precache": ("precache",), "table_6_6_speedup": (), "table_image_size": ("size",),
    "internal_voxels_macro_levels": ("macro_levels",), "internal_single_child": ("macro_levels",),
    "internal_index_2d_vs_linear": ("placement",), "internal_stack_bytes": None, "occupancy_sm90": None,
}
# The kernel request (octbench-bench --kernels) each table takes first: the
# generic kernel, so that the tables compare with every earlier result (all
# generic), except 6.5, whose pre-cache is built into the specialised kernels only.
KERNEL_PREFERENCE = {"table_6_5_precache": ("auto", "generic")}
DEFAULT_PREFERENCE = ("generic", "auto")


def kernel_note(view, stem, other):
    """The table's note on its kernel, for a folder with both requests (`other`: the request left out)."""
    vary = TABLE_VARY.get(stem)
    recs = view.records if vary is None else view.select(vary=vary)
    names = sorted({r["kernel"] for r in recs})
    if view.kernel_request == "generic":
        return ("Kernel: the generic one (`kernel_request=generic`, what every earlier result ran), so that these "
                "rows compare with them; this folder's `kernel_request=auto` rows (specialised kernels, core/spec.h) "
                "are left out (analysis/tables.py compares the two kernels).")
    note = ("Kernel: `kernel_request=auto` (the scene's specialised kernel, core/spec.h, where the curated set has "
            "one, else the generic one){}; kernels in these rows: {}.".format(
                "" if other is None else ", as no `kernel_request={}` rows measure this table".format(other),
                ", ".join("`{}`".format(n) for n in names) or "—"))
    if "generic" in names and len(names) > 1:
        note += (" Mixed: where the curated set has no kernel for the scene (another placement, a register cap, "
                 "the tree depth or voxel type; core/spec.h) the generic kernel ran, so a comparison across such "
                 "rows includes the kernels' difference.")
    return note


def on_kernel(data, stem, build):
    """build(view) for the view of the first request in the table's preference whose rows measure it (a table
    with rows and sources); else the first one. Where the folder has both requests, a note says which."""
    order = KERNEL_PREFERENCE.get(stem, DEFAULT_PREFERENCE)
    requests = data.requests
    first = None
    for req in order:
        view = data.only(req)
        out = build(view)
        t = out[0] if isinstance(out, tuple) else out
        if first is None:
            first = (view, out, t)
        if t.measured and t.sources:
            break
    else:
        view, out, t = first
    t.view = view
    if "auto" in requests and len(requests) > 1 or view.kernel_request == "auto" and view.records:
        # A request preferred to the one taken that the folder has (it measured nothing here).
        before = [q for q in order[:order.index(view.kernel_request)] if q in requests]
        t.notes.append(kernel_note(view, stem, before[0] if before else None))
    return out


def table_6_1(data, values):
    levels = [2, 3, 4, 5]
    recs = data.select(vary=("macro_levels",))
    recs = [r for r in recs if r["macro_levels"] in levels]
    grid = fps_grid(recs, "macro_levels")
    t61 = thesis_6_1(values)
    tl = sorted({l for d in t61.values() for l in d})
    cols = ["dataset", "renderer"] + ["L{}".format(l) for l in levels] + ["fastest"] + \
        ["thesis L{}".format(l) for l in tl] + ["thesis dataset"]
    rows, crows = [], []
    for k in grid_rows(data, grid, 2):
        d, rend = k
        g = grid[k]
        th = thesis_dataset(d[0]) if rend.startswith(THESIS_RENDERER) else None
        have = {l: g[l].get("fps") for l in levels if l in g}
        fastest = "L{}".format(max(have, key=lambda l: (have[l], -l))) if len(have) > 1 else "—"
        rows.append([data.dlabel(d), rend] + [ffps(have.get(l)) for l in levels] + [fastest] +
                    [str(t61[th][l]) if th and l in t61.get(th, {}) else "—" for l in tl] + [th or "—"])
        for l in levels:
            if l in g:
                crows.append([d[0], d[1], rend, l, fcsv(g[l].get("fps")), fcsv(g[l].get("cells_stepped_per_ray"), 4),
                              fcsv(g[l].get("macro_cells_entered_per_ray"), 4), th or ""])
        if th:
            for l in tl:
                crows.append([d[0], d[1], "thesis:" + THESIS_RENDERER, l, str(t61[th][l]), "", "", th])
    if len({r["macro_levels"] for r in recs}) < 2:
        rows, crows = [], []
    thesis_md = ["The thesis' table 6.1 (GTX 280, stackless, 512x512, 360 x 1 deg, average fps):", "",
                 "| thesis dataset | dims | " + " | ".join("L{}".format(l) for l in tl) + " | our stand-in |",
                 "|---|---|" + "---|" * len(tl) + "---|"]
    dims = {v["dataset"]: "x".join(map(str, v["dims"])) for v in values["table_6_1"]["values"]}
    for th in sorted(t61):
        ours = sorted(k for k, v in STANDINS.items() if v[0] == th)
        thesis_md.append("| {} | {} | ".format(th, dims.get(th, "?")) + " | ".join(
            str(t61[th].get(l, "—")) for l in tl) + " | {} |".format(", ".join("`{}`".format(o) for o in ours) or "—"))
    notes = [
        "FPS (median of the repetitions) against macro-cell levels; all other axes at the baseline "
        "({}, {} blocks, register cap {}, {}, precache {}).".format(
            BASELINE["size"], BASELINE["block"], reg_label(BASELINE["reg_cap"]), BASELINE["placement"],
            BASELINE["precache"]),
        "The thesis' table 6.1 (GTX 280, its stackless renderer, average fps) is beside our `{}*` rows for the "
        "matching stand-ins. {}".format(THESIS_RENDERER, standin_note()),
    ]
    if rows:
        notes.append(noise_note(recs))
    return Table("table_6_1_macro_levels", "Table 6.1: performance for various macro cell sizes", notes, cols, rows,
                 ["dataset", "iso", "renderer", "macro_levels", "fps", "cells_stepped_per_ray",
                  "macro_cells_entered_per_ray", "thesis_dataset"], crows, NEEDS["6.1"],
                 data.source_lines(recs) if rows else [], "\n".join(thesis_md))


def kernel_table_rows(data, recs, axis):
    """Per renderer and axis value: registers, local bytes, spill bytes, occupancy (kernel attributes)."""
    seen = {}
    for r in recs:
        key = (r["renderer"], r[axis])
        seen.setdefault(key, r)
    rows = []
    for (rend, a) in sorted(seen, key=lambda k: (data.renderers.index(k[0]), _sortval(k[1]))):
        r = seen[(rend, a)]
        rows.append((rend, a, r))
    return rows


def _sortval(v):
    return (0, v) if isinstance(v, (int, float)) else (1, str(v))


def reg_order(c):
    """32, 40, ..., 128, then none (the issue's order)."""
    return (1, 0) if c == 0 else (0, c)


def table_6_2(data):
    recs = data.select(vary=("reg_cap",))
    caps = sorted({r["reg_cap"] for r in recs}, key=reg_order)
    measured = len(caps) > 1
    grid = fps_grid(recs, "reg_cap")
    cols = ["dataset", "renderer"] + ["cap {}".format(reg_label(c)) for c in caps]
    rows, crows = [], []
    for k in grid_rows(data, grid, 2):
        g = grid[k]
        rows.append([data.dlabel(k[0]), k[1]] + [ffps(g[c].get("fps")) if c in g else "—" for c in caps])
        for c in caps:
            if c in g:
                r = g[c]
                crows.append([k[0][0], k[0][1], k[1], c, fcsv(r.get("fps")), fcsv(r.get("registers"), 0),
                              fcsv(r.get("local_bytes"), 0), fcsv(r.get("spill_bytes", r.get("spill_store_bytes")), 0),
                              fcsv(r.get("occupancy"), 4)])
    kr = kernel_table_rows(data, recs, "reg_cap")
    kmd = ["Kernel attributes per renderer and cap (CUDA runtime; the same for every dataset):", "",
           "| renderer | reg cap | registers | local B | spill B | occupancy |", "|---|---|---|---|---|---|"]
    for rend, c, r in sorted(kr, key=lambda x: (data.renderers.index(x[0]), reg_order(x[1]))):
        kmd.append("| {} | {} | {} | {} | {} | {} |".format(
            rend, reg_label(c), fnum(r.get("registers")), fnum(r.get("local_bytes")),
            fnum(r.get("spill_bytes", r.get("spill_store_bytes"))), fpct(r.get("occupancy"))))
    notes = ["FPS against the register cap (`--reg-cap`, `__launch_bounds__`/maxrregcount per kernel; none = "
             "uncapped), other axes at the baseline. Thesis 6.1.2 (table 6.2, not in our copy): capping spills to "
             "local memory and costs time."]
    if not measured:
        rows = []
    if rows:
        notes.append(noise_note(recs))
    return Table("table_6_2_register_caps", "Table 6.2: performance for various register usage limitations", notes,
                 cols, rows, ["dataset", "iso", "renderer", "reg_cap", "fps", "registers", "local_bytes",
                              "spill_bytes", "occupancy"], crows if measured else [], NEEDS["6.2"],
                 data.source_lines(recs) if measured else [], "\n".join(kmd) if measured else "")


def table_6_3(data):
    recs = data.select(vary=("block", "threads"))
    recs = [r for r in recs if r["threads"] is not None]
    counts = sorted({r["threads"] for r in recs})
    measured = len(counts) > 1
    g = {}
    for r in recs:
        if r.get("fps") is None:
            continue
        cell = g.setdefault(((r["dataset"], r["iso"]), r["renderer"]), {})
        best = cell.get(r["threads"])
        if best is None or (r.get("fps"), r["block"] or "") > (best.get("fps"), best["block"] or ""):
            cell[r["threads"]] = r
    cols = ["dataset", "renderer"] + ["{} thr".format(c) for c in counts] + ["best"]
    rows, crows = [], []
    for k in grid_rows(data, g, 2):
        cell = g[k]
        best = max(cell, key=lambda c: (cell[c].get("fps"), -c))
        rows.append([data.dlabel(k[0]), k[1]] + [ffps(cell[c].get("fps")) if c in cell else "—" for c in counts]
                    + ["{} ({})".format(best, cell[best]["block"] or "?")])
        for c in counts:
            if c in cell:
                r = cell[c]
                crows.append([k[0][0], k[0][1], k[1], c, r["block"] or "", fcsv(r.get("fps")),
                              fcsv(r.get("occupancy"), 4), fcsv(r.get("registers"), 0)])
    notes = ["FPS against threads per block; where several block shapes share a thread count, the fastest shape "
             "(CSV column `block`; table 6.4 has all shapes). Other axes at the baseline. Thesis 6.1.3."]
    if rows and measured:
        notes.append(noise_note(recs))
    return Table("table_6_3_threads_per_block", "Table 6.3: performance for various threads count per block",
                 notes, cols, rows if measured else [],
                 ["dataset", "iso", "renderer", "threads", "block", "fps", "occupancy", "registers"],
                 crows if measured else [], NEEDS["6.3"], data.source_lines(recs) if measured else [])


def table_6_4(data):
    recs = data.select(vary=("block", "threads"))
    recs = [r for r in recs if r["block"] is not None and r.get("fps") is not None]
    shapes_at = {}
    for r in recs:
        shapes_at.setdefault(r["threads"], set()).add(r["block"])
    groups = sorted(t for t, s in shapes_at.items() if len(s) > 1)
    rows, crows, used = [], [], []
    cols = ["dataset", "renderer", "threads", "shape fps (x fastest first)"]
    g = {}
    for r in recs:
        if r["threads"] in groups:
            g.setdefault(((r["dataset"], r["iso"]), r["renderer"], r["threads"]), {})[r["block"]] = r
            used.append(r)
    keys = sorted(g, key=lambda k: (data.datasets.index(k[0]), data.renderers.index(k[1]), k[2]))
    for k in keys:
        cell = g[k]
        shapes = sorted(cell, key=lambda b: (-int(b.split("x")[0]), b))
        best = max(shapes, key=lambda b: (cell[b].get("fps"), b))
        rows.append([data.dlabel(k[0]), k[1], k[2], ", ".join(
            "{} {}{}".format(b, ffps(cell[b].get("fps")), " (best)" if b == best else "") for b in shapes)])
        for b in shapes:
            crows.append([k[0][0], k[0][1], k[1], k[2], b, fcsv(cell[b].get("fps"))])
    notes = ["FPS for block shapes of equal thread count (x fastest; a warp is 32 consecutive x), other axes at "
             "the baseline. Thesis 6.1.3 (table 6.4, warp shapes)."]
    if rows:
        notes.append(noise_note(used))
    return Table("table_6_4_block_shapes", "Table 6.4: performance for various warp (block) shapes", notes, cols,
                 rows, ["dataset", "iso", "renderer", "threads", "block", "fps"], crows, NEEDS["6.4"],
                 data.source_lines(used) if rows else [])


def thesis_6_5(values):
    """{thesis dataset: {"fps_off", "fps_on", "gain"}} from thesis_values.json's `table_6_5` (absent: our copy of
    the thesis ends before table 6.5), and whether our copy has the table."""
    out = {}
    for v in values.get("table_6_5", {}).get("values", []):
        off, on = v.get("fps_off"), v.get("fps_on")
        out[v["dataset"]] = {"fps_off": off, "fps_on": on,
                             "gain": v.get("gain", on / off if off and on else None)}
    entry = [t for t in values.get("list_of_tables", []) if t.get("table") == "6.5"]
    return out, (entry[0] if entry else {})


def table_6_5(data, values):
    recs = data.select(vary=("precache",))
    grid = fps_grid(recs, "precache")
    t65, listed = thesis_6_5(values)
    rows, crows, used = [], [], []
    for k in grid_rows(data, grid):
        g = grid[k]
        if "off" in g and "on" in g:
            off, on = g["off"].get("fps"), g["on"].get("fps")
            depth = g["on"]["precache_depth"]
            tree_depth = g["on"].get("tree_depth")
            nodes = occ.tree_nodes(min(depth, int(tree_depth)) if tree_depth else depth) if depth is not None else None
            smem = g["on"].get("static_smem_bytes")
            if smem is not None:
                smem += g["on"].get("dynamic_smem_bytes", 0) or 0
            th_name = thesis_dataset(k[0][0]) if k[1].startswith(THESIS_RENDERER) else None
            th = t65.get(th_name) if th_name else None
            kernels = "{} → {}".format(g["off"]["kernel"], g["on"]["kernel"])
            rows.append([data.dlabel(k[0]), k[1], kernels, ffps(off), ffps(on), fx(on / off if off else None),
                         "{} ({} nodes)".format(depth, nodes) if depth is not None else "—",
                         fnum(smem), fx(th["gain"]) if th else "—"])
            crows.append([k[0][0], k[0][1], k[1], fcsv(off), fcsv(on), fcsv(on / off if off else None, 4),
                          depth if depth is not None else "", nodes if nodes is not None else "",
                          fcsv(smem, 0), g["off"]["kernel"], g["on"]["kernel"],
                          fcsv(th["fps_off"]) if th else "", fcsv(th["fps_on"]) if th else "",
                          fcsv(th["gain"], 4) if th else "", th_name if th else ""])
            used += [g["off"], g["on"]]
    notes = ["FPS with the top tree levels pre-cached in shared memory off and on (`octbench-bench --tree-caches "
             "none,shared`: each block copies the top {} levels, at most 73 nodes, into shared memory before its "
             "rays start; thesis 5.4.1: depth 3, 73 nodes, 584 B of float min/max, where ours keep the tree's own "
             "voxel type, so `shared B`, the timed kernel's static shared memory, is smaller for 8- and 16-bit "
             "data). The cache is built into the specialised opaque exact kernels only, so both rows of a pair are "
             "`kernel_request=auto` (kernel: off → on); other axes at the baseline. Depth: the JSON does not "
             "record it; {} is octbench's fixed value (core/octree.h kCachedTopLevels), nodes "
             "(8^d − 1)/7 of the scene's min(d, tree depth).".format(TREE_CACHE_LEVELS, TREE_CACHE_LEVELS),
             "The thesis' gain is beside our `{}*` rows for the stand-ins where analysis/thesis_values.json has "
             "it{}. {}".format(THESIS_RENDERER, "" if t65 or listed.get("in_our_copy", True) else
                               " (none: our copy of the thesis ends before table 6.5, p. {})".format(
                                   listed.get("table_page", "?")), standin_note())]
    if rows:
        notes.append(noise_note(used))
    return Table("table_6_5_precache", "Table 6.5: performance gain for tree pre-cached in shared memory", notes,
                 ["dataset", "renderer", "kernel", "off fps", "on fps", "gain", "depth", "shared B", "thesis gain"],
                 rows,
                 ["dataset", "iso", "renderer", "fps_off", "fps_on", "gain", "precache_depth", "precache_nodes",
                  "shared_bytes_on", "kernel_off", "kernel_on", "thesis_fps_off", "thesis_fps_on", "thesis_gain",
                  "thesis_dataset"], crows, NEEDS["6.5"],
                 data.source_lines(used) if rows else [])


def speedups(data):
    """{dataset: {renderer: (fps, speed-up over dda)}} at the baseline."""
    recs = data.select()
    by = {}
    for r in recs:
        if r.get("fps") is not None:
            by.setdefault((r["dataset"], r["iso"]), {})[r["renderer"]] = r
    out = {}
    for d, m in by.items():
        if "dda" in m:
            base = m["dda"].get("fps")
            out[d] = {rend: (r.get("fps"), r.get("fps") / base) for rend, r in m.items()}
    used = [r for d, m in by.items() if d in out for r in m.values()]
    return out, used


def table_6_6(data):
    sp, used = speedups(data)
    ds = [d for d in data.datasets if d in sp]
    rends = [r for r in data.renderers if any(r in sp[d] for d in ds)]
    cols = ["renderer"] + [data.dlabel(d) for d in ds] + ["geomean", "best"]
    rows, crows = [], []
    for rend in rends:
        xs = [sp[d][rend][1] for d in ds if rend in sp[d]]
        bestd = max((d for d in ds if rend in sp[d]), key=lambda d: (sp[d][rend][1], data.dlabel(d)))
        rows.append([rend] + ["{} ({})".format(fx(sp[d][rend][1]), ffps(sp[d][rend][0])) if rend in sp[d] else "—"
                              for d in ds] + [fx(geomean(xs)), "—" if rend == "dda" else "{} {}".format(
                                  fx(sp[bestd][rend][1]), data.dlabel(bestd))])
        for d in ds:
            if rend in sp[d]:
                crows.append([d[0], d[1], rend, fcsv(sp[d][rend][0]), fcsv(sp[d][rend][1], 4)])
        crows.append(["geomean", "", rend, "", fcsv(geomean(xs), 4)])
    notes = ["Speed-up of every renderer over `dda` per dataset at the baseline: fps ratio (our fps in "
             "parentheses). Thesis (abstract, table 6.6): up to 3.5× for its accelerated renderer over the "
             "DDA one."]
    if rows:
        notes.append(noise_note(used))
    return Table("table_6_6_speedup", "Table 6.6: performance gain of the accelerated isosurface renderers", notes,
                 cols, rows, ["dataset", "iso", "renderer", "fps", "speedup_over_dda"], crows, NEEDS["6.6"],
                 data.source_lines(used) if rows else [])


def table_image_size(data):
    recs = data.select(vary=("size",))
    sizes = sorted({r["size"] for r in recs if r["size"]}, key=size_pixels)
    measured = len(sizes) > 1
    grid = fps_grid(recs, "size")
    cols = ["dataset", "renderer"] + ["{} fps".format(s) for s in sizes] + ["{} Mrays/s".format(s) for s in sizes]
    rows, crows = [], []
    for k in grid_rows(data, grid, 2):
        g = grid[k]
        rows.append([data.dlabel(k[0]), k[1]] + [ffps(g[s].get("fps")) if s in g else "—" for s in sizes] +
                    [fnum(g[s].get("mrays_per_s")) if s in g else "—" for s in sizes])
        for s in sizes:
            if s in g:
                crows.append([k[0][0], k[0][1], k[1], s, fcsv(g[s].get("fps")), fcsv(g[s].get("mrays_per_s"))])
    notes = ["FPS and Mrays/s against the image size, other axes at the baseline: a 512² frame is about one wave "
             "of threads on 132 SMs, so larger frames show throughput rather than the slowest rays' latency."]
    if rows and measured:
        notes.append(noise_note(recs))
    return Table("table_image_size", "Image size scaling", notes, cols, rows if measured else [],
                 ["dataset", "iso", "renderer", "size", "fps", "mrays_per_s"], crows if measured else [],
                 NEEDS["size"], data.source_lines(recs) if measured else [])


def cell_renderer(data, recs):
    """The renderer whose cells_stepped counts the octree renderers' cell walk (they are all equal)."""
    have = {r["renderer"] for r in recs if r.get("cells_stepped_per_ray") is not None}
    for cand in ("reference", THESIS_RENDERER):
        if cand in have:
            return cand
    rest = [r for r in data.renderers if r in have and r != "dda"]
    return rest[0] if rest else None


def voxel_reduction(data):
    recs = data.select(vary=("macro_levels",))
    rend = cell_renderer(data, recs)
    out = {}
    for r in recs:
        if r["renderer"] == rend and r.get("cells_stepped_per_ray") is not None:
            out.setdefault((r["dataset"], r["iso"]), {})[r["macro_levels"]] = r
    return rend, out


def table_voxels(data):
    rend, out = voxel_reduction(data)
    levels = sorted({l for m in out.values() for l in m})
    rows, crows, used, reds = [], [], [], []
    for d in [d for d in data.datasets if d in out]:
        m = out[d]
        red = 1 - m[2].get("cells_stepped_per_ray") / m[4].get("cells_stepped_per_ray") \
            if 2 in m and 4 in m and m[4].get("cells_stepped_per_ray") else None
        if red is not None:
            reds.append(red)
        rows.append([data.dlabel(d)] + [fnum(m[l].get("cells_stepped_per_ray"), 2) if l in m else "—"
                                        for l in levels] + [fpct(red)])
        for l in levels:
            if l in m:
                crows.append([d[0], d[1], rend, l, fcsv(m[l].get("cells_stepped_per_ray"), 4),
                              fcsv(m[l].get("macro_cells_entered_per_ray"), 4)])
                used.append(m[l])
    if not reds:
        rows = []
    if rows:
        rows.append(["mean"] + ["" for _ in levels] + [fpct(statistics.fmean(reds))])
    notes = ["Trilinear cells stepped per ray (`cells_stepped_per_ray`, renderer `{}`: every octree renderer walks "
             "the same cells) against macro-cell levels, and the reduction from 4-level to 2-level macro cells. "
             "Thesis 6.1.1: about 70% fewer voxels on average.".format(rend or "—")]
    return Table("internal_voxels_macro_levels", "Voxels traversed: 4- vs 2-level macro cells", notes,
                 ["dataset"] + ["L{} cells/ray".format(l) for l in levels] + ["fewer at L2 than L4"], rows,
                 ["dataset", "iso", "renderer", "macro_levels", "cells_stepped_per_ray", "macro_cells_entered_per_ray"],
                 crows if rows else [], NEEDS["voxels"], data.source_lines(used) if rows else []), reds


def single_child(data):
    recs = data.select(vary=("macro_levels",))
    out = {}
    for r in recs:
        fe, sc = r.get("first_entries_per_ray"), r.get("single_child_nodes_per_ray")
        if fe and sc is not None:
            out.setdefault(r["renderer"], {})[((r["dataset"], r["iso"]), r["macro_levels"])] = (sc / fe, r)
    return out


def table_single_child(data):
    sc = single_child(data)
    rends = [r for r in data.renderers if r in sc]
    keys = sorted({k for m in sc.values() for k in m}, key=lambda k: (data.datasets.index(k[0]), k[1]))
    rows, crows, used = [], [], []
    for k in keys:
        rows.append([data.dlabel(k[0]), "L{}".format(k[1])] + [fpct(sc[r][k][0]) if k in sc[r] else "—"
                                                               for r in rends])
        for r in rends:
            if k in sc[r]:
                rec = sc[r][k][1]
                ne = rec.get("nodes_entered_per_ray")
                crows.append([k[0][0], k[0][1], k[1], r, fcsv(sc[r][k][0], 5),
                              fcsv(rec.get("single_child_nodes_per_ray"), 4), fcsv(rec.get("first_entries_per_ray"), 4),
                              fcsv(ne, 4), fcsv(rec.get("single_child_nodes_per_ray") / ne if ne else None, 5)])
                used.append(sc[r][k][1])
    if rows:
        rows.append(["mean", ""] + [fpct(statistics.fmean(v[0] for v in sc[r].values())) for r in rends])
        rows.append(["worst", ""] + [fpct(max(v[0] for v in sc[r].values())) for r in rends])
    notes = ["Share of inner nodes entered from above (`first_entries_per_ray`) where the ray crosses only one "
             "child (`single_child_nodes_per_ray`), per renderer that walks the tree; all other axes at the "
             "baseline. Thesis 4.4: at most 40% for some configurations, expected below 20% on average. The denominator is "
             "the node intersections (each node the ray enters from above, once); `nodes_entered_per_ray` also counts "
             "re-entries from a child, so the CSV's `share_of_nodes_entered` is lower."]
    return Table("internal_single_child", "Single-child share of node intersections", notes,
                 ["dataset", "levels"] + rends, rows,
                 ["dataset", "iso", "macro_levels", "renderer", "share", "single_child_nodes_per_ray",
                  "first_entries_per_ray", "nodes_entered_per_ray", "share_of_nodes_entered"], crows, NEEDS["single"], data.source_lines(used) if rows else [])


def index_pairs(data):
    """(dataset, renderer) -> (2D record, linear record) for the tree in a 2D texture vs linear memory."""
    recs = data.select(vary=("placement",))
    by = {}
    for r in recs:
        if r.get("fps") is not None and r["placement"]:
            by.setdefault(((r["dataset"], r["iso"]), r["renderer"]), {})[r["placement"]] = r
    out = {}
    for k, m in by.items():
        for vol in ("tex3d", "global"):
            a, b = m.get(vol + "-tex2d"), m.get(vol + "-linear")
            if a and b:
                out[(k[0], k[1], vol)] = (a, b)
    return out


def table_index(data):
    pairs = index_pairs(data)
    keys = sorted(pairs, key=lambda k: (k[2] != "tex3d", k[2], data.datasets.index(k[0]), data.renderers.index(k[1])))
    rows, crows, used = [], [], []
    for k in keys:
        a, b = pairs[k]
        ratio = a.get("fps") / b.get("fps")
        known = [x for x in (a.spread, b.spread) if x is not None]
        noise = max(known) if known else None
        rows.append([data.dlabel(k[0]), k[1], k[2], ffps(a.get("fps")), ffps(b.get("fps")), fx(ratio), fpct(noise)])
        crows.append([k[0][0], k[0][1], k[1], k[2], fcsv(a.get("fps")), fcsv(b.get("fps")), fcsv(ratio, 4),
                      fcsv(noise, 4)])
        used += [a, b]
    notes = ["FPS with the octree in a 2D CUDA-array texture (5.2.1's 2D index) against linear memory, same volume "
             "placement, other axes at the baseline; noise = the larger max/min − 1 of the two. Thesis 5.2.1: the "
             "2D index causes no performance penalty."]
    if rows:
        notes.append(noise_note(used))
    return Table("internal_index_2d_vs_linear", "2D vs linear octree index", notes,
                 ["dataset", "renderer", "volume", "2D fps", "linear fps", "2D / linear", "noise"], rows,
                 ["dataset", "iso", "renderer", "volume", "fps_tex2d", "fps_linear", "ratio", "noise"], crows,
                 NEEDS["index"], data.source_lines(used) if rows else [])


def stack_bytes_ours(data):
    """renderer -> (bytes at depth 10, where from)."""
    out = {}
    for r in data.records:
        rend = r["renderer"]
        if r.get("stack_bytes_depth10") is not None:
            out[rend] = (int(r.get("stack_bytes_depth10")), "counter stack_bytes_depth10")
        elif rend not in out and r.get("tree_depth") == 10 and r.get("stack_bytes") is not None:
            out[rend] = (int(r.get("stack_bytes")), "counter stack_bytes at depth 10")
    for rend in data.renderers:
        if rend not in out and rend in README_STACK_BYTES_DEPTH10:
            out[rend] = (README_STACK_BYTES_DEPTH10[rend], "README constant")
    return out


def table_stack_bytes(data, values):
    ours = stack_bytes_ours(data)
    by_variant = {v: r for r, v in VARIANT_OF.items()}
    scene = {}
    for r in data.records:
        if r.get("stack_bytes") is not None and r.get("tree_depth") is not None:
            scene.setdefault(r["renderer"], set()).add((int(r.get("tree_depth")), int(r.get("stack_bytes"))))
    rows, crows = [], []
    for v in values["stack_bytes_depth10"]["values"]:
        rend = by_variant.get(v["variant"]) or v.get("octbench_renderer")
        o = ours.get(rend) if rend else None
        sc = ", ".join("{} B @ depth {}".format(b, d) for d, b in sorted(scene.get(rend, ()))) if rend else ""
        rows.append([v["thesis_name"], v["bytes"], occ.stack_bytes(v["variant"], 10), rend or "— (not built)",
                     o[0] if o else "—", o[1] if o else "—", sc or "—"])
        crows.append([v["variant"], v["bytes"], occ.stack_bytes(v["variant"], 10), rend or "", o[0] if o else "",
                      o[1] if o else "", sc])
    for rend in data.renderers:
        if rend not in VARIANT_OF:
            o = ours.get(rend)
            sc = ", ".join("{} B @ depth {}".format(b, d) for d, b in sorted(scene.get(rend, ())))
            rows.append(["(octbench only)", "—", "—", rend, o[0] if o else "—", o[1] if o else "—", sc or "—"])
            crows.append(["", "", "", rend, o[0] if o else "", o[1] if o else "", sc])
    notes = ["Stack bytes per ray at the thesis' depth 10 (3.2.1): the thesis' figure, the record-layout model "
             "(analysis/occupancy.py), and ours: the bench counter `stack_bytes_depth10` where the JSON has it, else "
             "`stack_bytes` of a depth-10 scene, else the README's renderer table (marked \"README constant\"). "
             "The last column is what the measured scenes needed."]
    srcs = data.source_lines([r for r in data.records if r.get("stack_bytes") is not None])
    return Table("internal_stack_bytes", "Stack bytes per variant at depth 10", notes,
                 ["thesis variant", "thesis B", "model B", "octbench renderer", "ours B", "ours from",
                  "measured scenes"], rows,
                 ["variant", "thesis_bytes", "model_bytes", "renderer", "ours_bytes", "ours_from", "measured_scenes"],
                 crows, None, srcs)


def table_occupancy_cc13(values):
    title = "Occupancy on compute capability 1.3: chapter 3.2.2 and 5.4.1 reproduced"
    note = ("From analysis/occupancy.py (the CUDA Occupancy Calculator's rules, both CC 1.3 register rules; see "
            "analysis/README.md); no measurement involved. The CSV holds the 3.2.2 rows.")
    md = "# {}\n\n{}\n\n{}\n".format(title, note, occ.thesis_report(values=values).replace("## ", "### ").rstrip("\n"))
    return Table("occupancy_cc13", title, md_text=md, csv_text=occ.thesis_csv(values=values))


def sm90_rows(data):
    seen = {}
    for r in data.records:
        if r.get("registers") is None or r["threads"] is None:
            continue
        regs = int(r.get("registers"))
        smem = int(r.get("static_smem_bytes", 0) or 0) + int(r.get("dynamic_smem_bytes", 0) or 0)
        key = (r["renderer"], r["block"] or "", r["threads"], r["reg_cap"], r["placement"] or "", r["precache"], regs,
               int(r.get("local_bytes", 0) or 0), smem, r.get("occupancy"))
        seen.setdefault(key, r)
    cc = {str(c.get("gpu_cc")) for c in data.files.values()}
    dev = "sm_90" if cc <= {"9.0", "None"} else (occ.device_for_cc(sorted(cc)[0]) or "sm_90")
    rows = []
    for key in sorted(seen, key=lambda k: (data.renderers.index(k[0]), k[2], k[1], reg_order(k[3]), k[4], k[5],
                                           k[6], k[7], k[8], k[9] or 0)):
        rend, block, thr, cap, place, pre, regs, local, smem, rt = key
        o = occ.occupancy(dev, thr, regs, smem)
        rows.append({"renderer": rend, "block": block, "threads": thr, "reg_cap": cap, "placement": place,
                     "precache": pre, "registers": regs, "local_bytes": local, "shared_bytes": smem,
                     "model_blocks": o.active_blocks, "limiters": "+".join(o.limiters),
                     "model": o.occupancy, "runtime": rt, "src": seen[key]})
    return dev, rows


def table_occupancy_sm90(data):
    dev, rows = sm90_rows(data)
    md, crows = [], []
    for r in rows:
        agree = "—" if r["runtime"] is None else ("yes" if abs(r["runtime"] - r["model"]) < 1e-9 else "NO")
        md.append([r["renderer"], r["block"] or "—", r["threads"], reg_label(r["reg_cap"]), r["placement"] or "—",
                   r["precache"], r["registers"], r["local_bytes"], r["shared_bytes"], r["model_blocks"], r["limiters"],
                   fpct(r["model"]), fpct(r["runtime"]), agree])
        crows.append([r["renderer"], r["block"], r["threads"], r["reg_cap"], r["placement"], r["precache"],
                      r["registers"], r["local_bytes"], r["shared_bytes"], r["model_blocks"], r["limiters"],
                      fcsv(r["model"], 5), fcsv(r["runtime"], 5), agree])
    notes = ["Theoretical occupancy from analysis/occupancy.py ({}) beside the occupancy the CUDA runtime reported "
             "(`occupancy` counter, cudaOccupancyMaxActiveBlocksPerMultiprocessor), one row per distinct kernel "
             "launch. Local bytes do not limit occupancy; shared bytes are static (+ dynamic where recorded).".format(dev)]
    return Table("occupancy_sm90", "Occupancy of our kernels: model vs runtime", notes,
                 ["renderer", "block", "threads", "reg cap", "placement", "precache", "registers", "local B",
                  "shared B", "model blocks", "limit", "model", "runtime", "agrees"], md,
                 ["renderer", "block", "threads", "reg_cap", "placement", "precache", "registers", "local_bytes",
                  "shared_bytes", "model_blocks", "limiters", "model_occupancy", "runtime_occupancy", "agrees"], crows,
                 NEEDS["sm90"], data.source_lines([r["src"] for r in rows]) if rows else [])


# ---------------------------------------------------------------------------
# Claims: each claim of thesis_values.json, ours and a verdict by an explicit rule.

CONFIRMED, REFUTED, CHANGED, NOT_YET, NA = ("confirmed", "refuted", "changed on modern GPUs", "not measured yet",
                                            "not measurable here")
VOXEL_TOLERANCE_POINTS = 10  # "about 70 %": within ±10 percentage points
INDEX_PENALTY_FLOOR = 0.02  # "no penalty": 2D at most max(2 %, the noise) slower than linear
GAIN_TOLERANCE = 0.10  # "up to 3.5x": best speed-up at least 90 % of it


def _claim_voxels(c, data, ctx):
    reds = ctx["voxel_reds"]
    rule = "mean reduction within ±{} points of {}%; else refuted (counts do not depend on the GPU)".format(
        VOXEL_TOLERANCE_POINTS, c["value"])
    if not reds:
        return "—", NOT_YET, rule
    m = 100 * statistics.fmean(reds)
    ok = abs(m - c["value"]) <= VOXEL_TOLERANCE_POINTS
    return "{:.1f}% (mean of {} datasets, {:.1f}–{:.1f}%)".format(m, len(reds), 100 * min(reds), 100 * max(reds)), \
        CONFIRMED if ok else REFUTED, rule


def _level_order(m):
    have = sorted(m, key=lambda l: (-m[l], l))
    return " > ".join("L{}".format(l) for l in have)


def _claim_level_order(c, data, ctx):
    rule = ("our {} fps ordering over levels 2, 3, 4 equals the thesis' (L2 > L3 > L4) on every stand-in (every "
            "dataset when no stand-in is measured); else changed on modern GPUs").format(THESIS_RENDERER)
    recs = data.select(vary=("macro_levels",))
    by = {}
    for r in recs:
        if r["renderer"] == THESIS_RENDERER and r["macro_levels"] in (2, 3, 4) and r.get("fps") is not None:
            by.setdefault((r["dataset"], r["iso"]), {})[r["macro_levels"]] = r.get("fps")
    by = {d: m for d, m in by.items() if len(m) == 3}
    if not by:
        return "—", NOT_YET, rule
    mapped = {d: m for d, m in by.items() if thesis_dataset(d[0])}
    use = mapped or by
    thesis = "L2 > L3 > L4"
    same = [d for d, m in use.items() if _level_order(m) == thesis]
    ours = "; ".join("{}: {}".format(data.dlabel(d), _level_order(use[d])) for d in sorted(use, key=data.datasets.index))
    ours += " ({} of {} as the thesis)".format(len(same), len(use))
    return ours, CONFIRMED if len(same) == len(use) else CHANGED, rule


def _claim_macro_count(c, data, ctx):
    rule = "macro cells entered per ray rise as the levels fall (2 < 3 < 4 < 5 levels) on every dataset; else refuted"
    recs = data.select(vary=("macro_levels",))
    rend = cell_renderer(data, recs)
    by = {}
    for r in recs:
        if r["renderer"] == rend and r.get("macro_cells_entered_per_ray") is not None:
            by.setdefault((r["dataset"], r["iso"]), {})[r["macro_levels"]] = r.get("macro_cells_entered_per_ray")
    by = {d: m for d, m in by.items() if len(m) > 1}
    if not by:
        return "—", NOT_YET, rule
    ok = [d for d, m in by.items() if all(m[a] > m[b] for a, b in zip(sorted(m), sorted(m)[1:]))]
    return "{} of {} datasets".format(len(ok), len(by)), CONFIRMED if len(ok) == len(by) else REFUTED, rule


def _claim_single_child(c, data, ctx):
    rule = ("{}: mean share over the measured datasets ≤ {}% and worst ≤ {}%; else refuted (a count, not a "
            "timing)").format(THESIS_RENDERER, c["value"]["average_below"], c["value"]["worst"])
    sc = single_child(data).get(THESIS_RENDERER)
    if not sc:
        return "—", NOT_YET, rule
    vals = [v[0] for v in sc.values()]
    mean, worst = 100 * statistics.fmean(vals), 100 * max(vals)
    worst_k = max(sc, key=lambda k: (sc[k][0], data.dlabel(k[0])))
    ok = mean <= c["value"]["average_below"] and worst <= c["value"]["worst"]
    return "mean {:.1f}%, worst {:.1f}% ({} L{}), {} cases".format(mean, worst, data.dlabel(worst_k[0]), worst_k[1],
                                                                   len(vals)), CONFIRMED if ok else REFUTED, rule


def _claim_index(c, data, ctx):
    rule = ("geomean of 2D/linear fps ≥ 1 − max({:.0f}%, median noise) over every dataset × renderer; else changed on "
            "modern GPUs").format(100 * INDEX_PENALTY_FLOOR)
    pairs = index_pairs(data)
    if not pairs:
        return "—", NOT_YET, rule
    ratios = [a.get("fps") / b.get("fps") for a, b in pairs.values()]
    noise = [max(x for x in (a.spread, b.spread, 0.0) if x is not None) for a, b in pairs.values()]  # unknown: 0
    g = geomean(ratios)
    tol = max(INDEX_PENALTY_FLOOR, statistics.median(noise))
    return "2D/linear geomean {:.3f} ({:.3f}–{:.3f}, {} pairs)".format(g, min(ratios), max(ratios), len(ratios)), \
        CONFIRMED if g >= 1 - tol else CHANGED, rule


def _claim_gain(c, data, ctx):
    rule = ("best fps({0})/fps(dda) over the datasets ≥ {1:.0f}% of {2}×; else changed on modern GPUs").format(
        THESIS_RENDERER, 100 * (1 - GAIN_TOLERANCE), c["value"])
    sp, _ = speedups(data)
    xs = {d: m[THESIS_RENDERER][1] for d, m in sp.items() if THESIS_RENDERER in m}
    if not xs:
        return "—", NOT_YET, rule
    best = max(xs, key=lambda d: (xs[d], data.dlabel(d)))
    allbest = max(((m[r][1], r, data.dlabel(d)) for d, m in sp.items() for r in m if r != "dda"), default=None)
    ours = "{}: best {:.2f}× ({}), geomean {:.2f}×".format(THESIS_RENDERER, xs[best], data.dlabel(best),
                                                            geomean(list(xs.values())))
    if allbest:
        ours += "; best of any renderer {:.2f}× ({}, {})".format(*allbest)
    return ours, CONFIRMED if xs[best] >= (1 - GAIN_TOLERANCE) * c["value"] else CHANGED, rule


def _claim_stack_bytes(c, data, ctx):
    rule = "each built variant's depth-10 bytes (see internal_stack_bytes) equal the thesis'; model for the rest"
    ours = stack_bytes_ours(data)
    parts, ok = [], True
    for variant, tb in c["value"].items():
        rend = {v: r for r, v in VARIANT_OF.items()}.get(variant)
        if rend and rend in ours:
            b = ours[rend][0]
            parts.append("{} {}".format(rend, b))
        else:
            b = occ.stack_bytes(variant, 10)
            parts.append("{} {} (model)".format(variant, b))
        ok = ok and b == tb
    return " / ".join(parts), CONFIRMED if ok else REFUTED, rule


def _claim_occ_stacks(c, data, ctx):
    rule = "the CC 1.3 model at 64 threads, printed as the thesis prints (halves up), equals every figure"
    rows = {r["variant"]: r for r in occ.chapter3_rows()}
    got = {v: occ.thesis_round(rows[v]["occupancy"]) for v in c["value"]}
    ok = all(got[v] == c["value"][v] for v in c["value"])
    return " / ".join("{}".format(got[v]) for v in c["value"]) + " % (model)", CONFIRMED if ok else REFUTED, rule


def _claim_block_sizes(c, data, ctx):
    rule = ("the block sizes (multiples of 32 up to 512) at which the CC 1.3 model (R·ceil(T,32) rule, 32 registers) "
            "reaches ≥ 46.875% (the thesis' \"50 %\" rounds 96 threads' 46.9% up) are exactly {}; else refuted").format(
        ", ".join(map(str, c["value"])))
    found = [r["threads"] for r in occ.budget_rows() if r["sm_13-thesis"]["occupancy"] >= 0.46875 - 1e-12]
    extra = [t for t in found if t not in c["value"]]
    missing = [t for t in c["value"] if t not in found]
    ours = ", ".join(map(str, found)) + " (model)"
    return ours, CONFIRMED if not extra and not missing else REFUTED, rule


def _claim_precache(c, data, ctx):
    rule = "(8^d − 1)/7 nodes × 2 floats at d = 3 equals the thesis' nodes and bytes; the measured gain is table 6.5"
    d = c["value"]["depth"]
    n, b = occ.tree_nodes(d), occ.precache_bytes(d)
    ok = n == c["value"]["nodes"] and b == c["value"]["bytes"]
    gains = [float(r[5]) for r in ctx["t65"].csv_rows if r[5] != ""]
    if not gains:
        gain = "not measured yet"
    elif len(gains) == 1:
        gain = "{:.2f}× (1 pair, table 6.5)".format(gains[0])
    else:
        gain = "{:.2f}–{:.2f}× over {} pairs (table 6.5)".format(min(gains), max(gains), len(gains))
    ours = "{} nodes, {} B (arithmetic); gain: {}".format(n, b, gain)
    return ours, CONFIRMED if ok else REFUTED, rule


def _reg_diff(data, rend):
    recs = [r for r in data.select() if r.get("registers") is not None]
    regs = {}
    for r in recs:
        regs.setdefault(r["renderer"], set()).add(int(r.get("registers")))
    if rend not in regs or THESIS_RENDERER not in regs:
        return None, None
    return max(regs[rend]) - max(regs[THESIS_RENDERER]), (max(regs[rend]), max(regs[THESIS_RENDERER]))


def _claim_reg_extra(rend):
    def f(c, data, ctx):
        want = c["value"] if isinstance(c["value"], int) else c["value"]["extra"]
        rule = ("registers({}) − registers({}) at the baseline within ±1 of {}; else changed on modern GPUs (another "
                "ISA and compiler)").format(rend, THESIS_RENDERER, want)
        d, pair = _reg_diff(data, rend)
        if d is None:
            return "—", NOT_YET, rule
        return "{:+d} ({} − {})".format(d, pair[0], pair[1]), CONFIRMED if abs(d - want) <= 1 else CHANGED, rule
    return f


def _claim_reg_spills(c, data, ctx):
    rule = ("at the lowest measured cap, local bytes rise and fps falls against no cap for most renderer × dataset "
            "rows; else changed on modern GPUs")
    recs = data.select(vary=("reg_cap",))
    caps = sorted({r["reg_cap"] for r in recs if r["reg_cap"]})
    if not caps:
        return "—", NOT_YET, rule
    low = caps[0]
    by = {}
    for r in recs:
        if r["reg_cap"] in (0, low):
            by.setdefault(((r["dataset"], r["iso"]), r["renderer"]), {})[r["reg_cap"]] = r
    pairs = [(m[0], m[low]) for m in by.values() if 0 in m and low in m]
    if not pairs:
        return "—", NOT_YET, rule
    spill = sum(1 for a, b in pairs if (b.get("local_bytes") or 0) > (a.get("local_bytes") or 0))
    slower = sum(1 for a, b in pairs if (b.get("fps") or 0) < (a.get("fps") or 0))
    both = sum(1 for a, b in pairs if (b.get("local_bytes") or 0) > (a.get("local_bytes") or 0)
               and (b.get("fps") or 0) < (a.get("fps") or 0))
    ours = "cap {}: more local bytes in {}, slower in {}, both in {} of {} rows".format(low, spill, slower, both,
                                                                                      len(pairs))
    return ours, CONFIRMED if both * 2 > len(pairs) else CHANGED, rule


def _claim_footprint(c, data, ctx):
    rule = "5.2's formula 2 × (8^(11−L+1) − 1)/7 bytes for 8-bit 1024³ (11 levels): L = 3 exact, L = 2 within 5% of 290 MB"
    b3 = 2 * occ.tree_nodes(11 - 3 + 1)
    b2 = 2 * occ.tree_nodes(11 - 2 + 1)
    mb2 = b2 / 2 ** 20
    ok = b3 == c["value"]["levels3_bytes"] and abs(mb2 / c["value"]["levels2_mb_approx"] - 1) <= 0.05
    return "{} B; L2 {:.0f} MiB (arithmetic)".format(b3, mb2), CONFIRMED if ok else REFUTED, rule


def _claim_macro_size(c, data, ctx):
    rule = "side = 2^(levels − 1) voxels at 3 levels"
    return "{} voxels".format(2 ** (3 - 1)), CONFIRMED if 2 ** (3 - 1) == c["value"]["levels3_side"] else REFUTED, rule


CLAIM_RULES = {
    "voxels_4_vs_2_levels": (_claim_voxels, "internal_voxels_macro_levels.md"),
    "macro_level_order": (_claim_level_order, "table_6_1_macro_levels.md"),
    "macro_cell_count": (_claim_macro_count, "table_6_1_macro_levels.csv"),
    "single_child_share": (_claim_single_child, "internal_single_child.md"),
    "index_2d_vs_linear": (_claim_index, "internal_index_2d_vs_linear.md"),
    "accelerated_gain": (_claim_gain, "table_6_6_speedup.md"),
    "stack_bytes_depth10": (_claim_stack_bytes, "internal_stack_bytes.md"),
    "occupancy_stack_variants": (_claim_occ_stacks, "occupancy_cc13.md"),
    "block_sizes_50pct": (_claim_block_sizes, "occupancy_cc13.md"),
    "precache_depth3": (_claim_precache, "table_6_5_precache.md"),
    "registers_parentstore_extra": (_claim_reg_extra("parentstore"), "occupancy_sm90.md"),
    "registers_skipstore_extra": (_claim_reg_extra("skipstore"), "occupancy_sm90.md"),
    "register_cap_spills": (_claim_reg_spills, "table_6_2_register_caps.md"),
    "tree_footprint_1024": (_claim_footprint, "(arithmetic; tests/octree_test.cpp)"),
    "macro_cell_size": (_claim_macro_size, "(arithmetic; --macro-levels)"),
}
# Claims octbench cannot measure, and why.
NOT_MEASURABLE = {
    "registers_common_globals": "the registers of shared globals cannot be isolated in a whole kernel",
    "main_branches": "code structure, not a measurement",
    "max_dataset_side": "a design limit of the thesis' implementation",
    "linear_texture_levels": "a limit of the thesis' 1D texture layout, which octbench does not build",
    "texture_2d_levels": "a layout limit; octbench's 2D index is tested in tests/octree_test.cpp",
    "target_volume_sizes": "the thesis' scope; our stand-ins are listed under table 6.1",
    "baseline_dda": "a definition: our baseline renderer is `dda`",
    "octree_vs_kdtree_branching": "a property of the data structures",
}


def thesis_value_str(c):
    v = c["value"]
    if v is None:
        return "qualitative"
    if isinstance(v, dict):
        return ", ".join("{} {}".format(k, json.dumps(x) if not isinstance(x, (int, float)) else x)
                         for k, x in v.items())
    if isinstance(v, list):
        return ", ".join(map(str, v))
    return str(v)


def default_view(data):
    """The records of one kernel request: generic where there are any (every earlier result), else auto."""
    return data.only("generic" if "generic" in data.requests or not data.records else "auto")


def table_claims(data, values, ctx):
    rows, crows = [], []
    json_srcs = ", ".join("`{}`".format(s) for s in sorted(data.files)) or "—"
    for c in values["claims"]:
        cid = c["id"]
        if cid in CLAIM_RULES:
            fn, evidence = CLAIM_RULES[cid]
            # The rows of the table the claim cites (the same kernel), else the generic kernel's where there are any.
            view = ctx.get("views", {}).get(os.path.splitext(evidence)[0]) or default_view(data)
            ours, verdict, rule = fn(c, view, ctx)
        else:
            evidence = "—"
            ours, verdict, rule = "—", NA, NOT_MEASURABLE.get(cid, "no rule defined")
        ev = evidence if evidence.startswith("(") or evidence == "—" else "`{}`".format(evidence)
        rows.append([cid, "{} p. {}".format(c["section"], c["page"]), "{} ({})".format(thesis_value_str(c), c["unit"]),
                     ours, verdict, rule, ev])
        crows.append([cid, c["section"], c["page"], thesis_value_str(c), c["unit"], ours, verdict, rule, evidence])
    notes = ["Each claim of analysis/thesis_values.json (its quote, page and line are there), the thesis' value, "
             "ours from the results under this folder's parent ({}), and the verdict by the rule in the `rule` "
             "column (analysis/thesis_tables.py, CLAIM_RULES). Verdicts: confirmed; refuted (a count or arithmetic "
             "that does not hold); changed on modern GPUs (a timing or compiler outcome that differs on this card); "
             "not measured yet; not measurable here.".format(json_srcs)]
    return Table("claims", "Claims of the thesis: confirmed, refuted or changed", notes,
                 ["claim", "where", "thesis", "ours", "verdict", "rule", "evidence"], rows,
                 ["claim", "section", "page", "thesis_value", "unit", "ours", "verdict", "rule", "evidence"], crows)


# ---------------------------------------------------------------------------
# Plots (matplotlib, optional).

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
    s = {}
    for r in recs:
        if r.get("fps") is not None:
            s.setdefault((r["dataset"], r["iso"]), {}).setdefault(r["renderer"], []).append((r["macro_levels"],
                                                                                           r.get("fps")))
    xs = sorted({r["macro_levels"] for r in recs})
    _panels(plt, data, s, xs, ["L{}".format(x) for x in xs], "macro-cell levels", "fps",
            "fps vs macro-cell levels (baseline otherwise)", os.path.join(out, PLOTS[0]), NEEDS["6.1"])
    # fps vs register cap
    data = view("table_6_2_register_caps")
    recs = data.select(vary=("reg_cap",))
    s = {}
    for r in recs:
        if r.get("fps") is not None:
            s.setdefault((r["dataset"], r["iso"]), {}).setdefault(r["renderer"], []).append((r["reg_cap"],
                                                                                           r.get("fps")))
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


# ---------------------------------------------------------------------------
# Driver.

def build_tables(data, values):
    t61 = on_kernel(data, "table_6_1_macro_levels", lambda d: table_6_1(d, values))
    t65 = on_kernel(data, "table_6_5_precache", lambda d: table_6_5(d, values))
    tv, reds = on_kernel(data, "internal_voxels_macro_levels", table_voxels)
    tables = [t61, on_kernel(data, "table_6_2_register_caps", table_6_2),
              on_kernel(data, "table_6_3_threads_per_block", table_6_3),
              on_kernel(data, "table_6_4_block_shapes", table_6_4), t65,
              on_kernel(data, "table_6_6_speedup", table_6_6), on_kernel(data, "table_image_size", table_image_size),
              tv, on_kernel(data, "internal_single_child", table_single_child),
              on_kernel(data, "internal_index_2d_vs_linear", table_index),
              on_kernel(data, "internal_stack_bytes", lambda d: table_stack_bytes(d, values)),
              table_occupancy_cc13(values), on_kernel(data, "occupancy_sm90", table_occupancy_sm90)]
    views = {t.stem: t.view for t in tables if getattr(t, "view", None) is not None}
    tables.append(table_claims(data, values, {"voxel_reds": reds, "t65": t65, "views": views}))
    searched = "Searched: " + (", ".join("`{}` (commit {})".format(f, str(c.get("octbench_git_sha", "?"))[:7])
                                         for f, c in sorted(data.files.items())) or "no bench JSON") + \
        ": no benchmarks vary this axis."
    for t in tables:
        t.searched = searched
    return tables


def index_md(tables, plots_note, data):
    out = ["# The thesis, reproduced on this card", "",
           "Generated by `/usr/bin/python3 analysis/thesis_tables.py` from the bench JSON in the parent folder "
           "(`{}`) and analysis/thesis_values.json; do not edit by hand (CI: scripts/check_tables.sh).".format(
               "`, `".join(sorted(data.files)) if data.files else "none"), "",
           "| table | files | state |", "|---|---|---|"]
    for t in tables:
        out.append("| {} | `{}.md`, `{}.csv` | {} |".format(t.title, t.stem, t.stem,
                                                           "measured" if t.measured else
                                                           "not measured yet (needs: {})".format(t.needs)))
    out += ["", "Plots: " + ", ".join("`{}`".format(p) for p in PLOTS) + ". " + plots_note, ""]
    return "\n".join(out)


def generate(results_dir, out, values_path=occ.THESIS_VALUES, plots=True):
    """Write every file into `out`; returns (file names, plot message or None)."""
    results_dir = os.path.abspath(results_dir)
    records, files = load_results(results_dir, skip_dir=os.path.abspath(out))
    data = Data(records, files)
    values = occ.load_thesis_values(values_path)
    tables = build_tables(data, values)
    views = {t.stem: t.view for t in tables if getattr(t, "view", None) is not None}
    os.makedirs(out, exist_ok=True)
    written = []
    for t in tables:
        for ext, text in (("md", t.markdown()), ("csv", t.csv())):
            name = "{}.{}".format(t.stem, ext)
            with open(os.path.join(out, name), "w", encoding="utf-8", newline="\n") as f:
                f.write(text)
            written.append(name)
    msg = None
    if plots:
        got, err = write_plots(data, out, views)
        if got is None:
            msg = "matplotlib is missing ({}): plots skipped; install python3-matplotlib and run under " \
                  "/usr/bin/python3".format(err)
        else:
            written += got
    else:
        msg = "plots not requested"
    note = "SVG, matplotlib (Agg, fixed hash salt, no dates)."
    with open(os.path.join(out, "README.md"), "w", encoding="utf-8", newline="\n") as f:
        f.write(index_md(tables, note, data))
    written.append("README.md")
    return sorted(written), msg


def check(results_dir, out, require_plots=False, values_path=occ.THESIS_VALUES):
    tmp = tempfile.mkdtemp(prefix="thesis_tables.")
    try:
        written, msg = generate(results_dir, tmp, values_path)
        plots_ok = msg is None
        if msg:
            print("thesis_tables: " + msg, file=sys.stderr)
        committed = sorted(f for f in os.listdir(out)) if os.path.isdir(out) else []
        skip = set() if plots_ok else {f for f in committed if f.endswith((".svg", ".png"))}
        problems = []
        for f in written:
            if not os.path.exists(os.path.join(out, f)):
                problems.append("missing: " + f)
            elif not filecmp.cmp(os.path.join(tmp, f), os.path.join(out, f), shallow=False):
                problems.append("differs: " + f)
        for f in committed:
            if f not in written and f not in skip:
                problems.append("extra: " + f)
        if not plots_ok and require_plots:
            problems.append("plots required but not generated")
        for p in problems:
            print("thesis_tables: {}: {}".format(os.path.relpath(out), p), file=sys.stderr)
        if problems:
            print("thesis_tables: regenerate with: /usr/bin/python3 analysis/thesis_tables.py {}".format(
                os.path.relpath(results_dir)), file=sys.stderr)
            return 1
        print("thesis_tables: {} files in {} match a fresh regeneration{}".format(
            len(written), os.path.relpath(out),
            "" if plots_ok else " (plots not compared)"))
        return 0
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("results", metavar="RESULTS_DIR", help="a results/<card>/ folder")
    ap.add_argument("--out", help="output folder (default RESULTS_DIR/thesis)")
    ap.add_argument("--check", action="store_true", help="compare a fresh regeneration with --out; exit 1 on a difference")
    ap.add_argument("--require-plots", action="store_true", help="fail when matplotlib is missing")
    ap.add_argument("--no-plots", action="store_true", help="write the tables only")
    ap.add_argument("--values", default=occ.THESIS_VALUES, help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if not os.path.isdir(args.results):
        ap.error("{}: not a folder".format(args.results))
    out = args.out or os.path.join(args.results, "thesis")
    if args.check:
        return check(args.results, out, args.require_plots, args.values)
    written, msg = generate(args.results, out, args.values, plots=not args.no_plots)
    if msg and not args.no_plots:
        print("thesis_tables: " + msg, file=sys.stderr)
    print("thesis_tables: wrote {} files to {}".format(len(written), out))
    return 1 if (msg and args.require_plots) else 0


if __name__ == "__main__":
    sys.exit(main())
