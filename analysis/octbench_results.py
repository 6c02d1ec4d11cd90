"""The one reader of octbench output: every kind as uniform rows, and bench JSON as one record per benchmark.
Standard library only.

    from octbench_results import load, load_bench, load_records
    rows, context = load(path)                    # one file of any kind: a row per repetition
    got = load_bench(path)                        # (rows, context) of a bench JSON file, None for any other
    records, files = load_records(results_dir)    # every bench JSON under a folder: a record per benchmark

Kinds (detected from the content):
  bench   octbench-bench Google Benchmark JSON (or merge_results.py output):
          one row per repetition (run_type "iteration", no error), with the
          benchmark's axes (bench_axes) under the rows' names: levels is
          macro_levels, reg "reg<reg_cap>", threads "<threads>thr",
          tree_cache "shared" where precache is on; coop and chosen_renderer
          from the label.
  render  `octbench render|run --stats` JSON: one row per renderer.
  sweep   `octbench sweep` JSON lines: one row per line.
Every row carries the axes renderer, dataset, iso (a string, as %g prints
it), levels, block, reg (as "reg0"), placement, size, schedule, kernel_request
("auto" | "generic": what --kernels asked for), kernel (the kernel that ran:
"generic" or a specialised one of core/spec.h, e.g. "opaque-exact-d7-nocount"),
specialised (bool), tree_cache ("none" | "shared": the top tree levels in
shared memory) and coop (the cooperative slow-ray budget, "-1": off); bench
rows also threads ("256thr"), and of renderer "auto" chosen_renderer, with
levels the chosen L. Results written before an axis existed get its value of
the time (DEFAULTS): schedule "blocks", kernel_request and kernel "generic",
tree_cache "none", coop "-1" (every earlier run used the generic kernel
without the cache). Plus "fps" (bench: the repetition's mean FPS; sweep:
fps_avg) where there is one, and "raw", the record as stored. context is the
bench context ({} where it is missing or no object), or the provenance block
of the first render/sweep record. load_bench is load for the bench JSON
among other files: None for a file of another kind or one it cannot read.

A benchmark's axes (bench_axes) come from its top-level keys (AXIS_KEYS:
renderer, dataset, iso, macro_levels, block, threads_per_block, reg_cap,
placement, size, precache or tree_cache, ...), else from `label` as
key=value pairs ("renderer=dda dataset=aneurism iso=80 levels=3 threads=256
block=16x16 reg=0 placement=tex3d-tex2d size=512x512 ..."), else from the
name, token by token by pattern (L3, iso80, 256thr, 16x16, reg0,
tex3d-tex2d, 512x512, precache/smem/treecache, generic; files written before
labels existed: fps/<renderer>/<dataset>/L3/iso80/256thr/16x16/reg0/
tex3d-tex2d/512x512), never by position; the first two tokens no pattern
claims are the renderer and the dataset.

load_records reads every Google Benchmark JSON under a folder (find_bench_files
says which folders are left out) into Records: of repeated runs the "median"
aggregate where there is one, else the median of the repetitions (a single run
as is); errored runs dropped; a benchmark in two files taken from the one with
the later context `date`.
"""

import json
import math
import os
import re
import statistics
import sys

# ---------------------------------------------------------------------------
# A benchmark's axes.

# The renderers in the registry's order (variants/variants.h Traversals; the bench's context names it too,
# octbench_renderers): the analysis' one list (tests/octbench_results_test.py holds it to the registry).
RENDERERS = ["dda", "reference", "fullstack", "parentstore", "skipstore", "stackless", "stackless-thesis", "wide",
             "esvo", "march", "oracle"]

# The axes added after the first results (or left out of a name or label at
# their default), and the value every result without them ran: under
# bench_axes' names, then under the rows' names (octbench-bench's label has
# them as "key=value").
AXIS_DEFAULTS = {"precache": "off", "kernel_request": "generic", "kernel": "generic", "reg_cap": 0,
                 "schedule": "blocks", "iso_test": "exact", "alpha": "1", "shading": "lit"}
STACKLESS_THESIS_THRESHOLD = "0.001"  # stackless-thesis' default threshold (octbench-bench --stackless-thresholds)
DEFAULTS = {"schedule": AXIS_DEFAULTS["schedule"], "kernel_request": AXIS_DEFAULTS["kernel_request"],
            "kernel": AXIS_DEFAULTS["kernel"], "tree_cache": "none", "coop": "-1", "cell_masks": "off", "beam": "0"}
# octbench-bench --tree-caches shared caches this many top levels (core/octree.h kCachedTopLevels);
# the JSON does not record it.
TREE_CACHE_LEVELS = 3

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
# A label's key=value pairs: separated by white space, or by , or ; before the next key; a value may hold
# commas (auto_ms=dda:3:0.33,reference:3:0.25).
LABEL_PAIR = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)=(\S+?)(?=[,;]?(?:\s|$)|[,;][A-Za-z_][A-Za-z0-9_]*=)")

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


def label_pairs(label):
    """{key: value} of a label's key=value pairs; {} for no label."""
    return dict(LABEL_PAIR.findall(label)) if isinstance(label, str) else {}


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
    """The benchmark's name without an aggregate's suffix (_median, ...)."""
    n = entry.get("run_name") or entry.get("name", "")
    if entry.get("run_type") == "aggregate" and n == entry.get("name"):
        n = AGG_SUFFIX.sub("", n)
    return n


def _wxh_kinds(tokens, wxh, thr_i, reg_i, place_i):
    """{token index: "block" | "size"} of the WxH tokens: a launch block sits between the thread count and the
    register cap; the image size comes after them (or after the placement)."""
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
    return kinds


def parse_name(name):
    """(axes, free tokens) of a benchmark name, each token by its pattern."""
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
    kinds = _wxh_kinds(tokens, wxh, thr_i, reg_i, place_i)
    for i in wxh:
        w, h = (int(x) for x in tokens[i].split("x"))
        k = kinds[i]
        if k == "block" and w * h > 1024:  # no CUDA block has more than 1024 threads
            k = "size"
        out.setdefault(k, "{}x{}".format(w, h))
    return out, free


def _field_axes(entry, pairs):
    """The axes named by top-level keys, else by label pairs."""
    axes = {}
    for axis, keys in AXIS_KEYS.items():
        for source in (entry, pairs):
            for k in keys:
                if k in source and not isinstance(source[k], (dict, list)):
                    v = _norm(axis, source[k])
                    if v is not None:
                        axes[axis] = v
                        break
            if axis in axes:
                break
    return axes


def bench_axes(entry):
    """Axes of one benchmark entry: top-level keys, then `label`, then the name; the defaults of AXIS_DEFAULTS
    where none names an axis."""
    label = entry.get("label") or ""
    axes = _field_axes(entry, label_pairs(label))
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
    axes.setdefault("precache", AXIS_DEFAULTS["precache"])
    if axes["precache"] == "on" and "precache_depth" not in axes and (
            "tree_cache" in entry or "tree_cache=" in label or "treecache" in base_name(entry).split("/")):
        axes["precache_depth"] = TREE_CACHE_LEVELS
    # Results written before octbench-bench labelled an axis (the kernel, the schedule, the quality knobs)
    # ran it at its default.
    for k, v in AXIS_DEFAULTS.items():
        axes.setdefault(k, v)
    if axes.get("renderer") == "stackless-thesis":
        axes.setdefault("stackless_threshold", STACKLESS_THESIS_THRESHOLD)
    axes.setdefault("iso", "")
    return axes


# ---------------------------------------------------------------------------
# Rows: one per repetition (bench), renderer (render) or line (sweep).

def _g(x):
    return f"{float(x):g}"


def _bench_row(b):
    """The row axes of one bench repetition, from bench_axes and the label's coop and chosen_renderer."""
    a = bench_axes(b)
    if "renderer" not in a or "dataset" not in a:
        raise ValueError(f"{b.get('name')}: no renderer and dataset in its keys, label or name")
    pairs = label_pairs(b.get("label"))
    row = {"renderer": a["renderer"], "dataset": a["dataset"], "iso": a["iso"], "levels": a.get("macro_levels"),
           "threads": "{}thr".format(a["threads"]) if "threads" in a else None, "block": a.get("block"),
           "reg": "reg{}".format(a["reg_cap"]), "placement": a.get("placement"), "size": a.get("size"),
           "schedule": a["schedule"], "kernel_request": a["kernel_request"], "kernel": a["kernel"],
           "tree_cache": "shared" if a["precache"] == "on" else DEFAULTS["tree_cache"],
           "coop": pairs.get("coop", DEFAULTS["coop"]),
           "cell_masks": pairs.get("cell_masks", DEFAULTS["cell_masks"]),  # occupancy masks (core/cell_mask.h)
           "beam": pairs.get("beam", DEFAULTS["beam"])}  # the beam's tile, "0": off (core/beam.h)
    if "chosen_renderer" in pairs:  # renderer=auto: what its calibration chose (levels: the chosen L)
        row["chosen_renderer"] = pairs["chosen_renderer"]
    return row


def _bench(j):
    rows = []
    for b in j.get("benchmarks", []):
        if b.get("run_type", "iteration") != "iteration" or b.get("error_occurred"):
            continue
        axes = _bench_row(b)
        # The counter where there is one (octbench-bench: 0/1), else the kernel's name.
        spec = b.get("specialised")
        axes["specialised"] = bool(spec) if isinstance(spec, (int, float)) else axes["kernel"] != "generic"
        rows.append(dict(axes, fps=b.get("fps"), raw=b))
    context = j.get("context")
    return rows, context if isinstance(context, dict) else {}


def _stem(path):
    if path.startswith("builtin:"):  # builtin:marschner-lobb[:N]
        return path.split(":")[1]
    return os.path.basename(path).split(".")[0]


def _kernel_fields(r):
    """render/sweep records: the kernel that ran (kernelChoiceJson's fields);
    they do not record the request or the cache, so a specialised kernel
    counts as asked for by `auto` and a generic one as `generic`."""
    kernel = r.get("kernel", DEFAULTS["kernel"])
    spec = bool(r.get("kernel_specialised", kernel != "generic"))
    return {"kernel": kernel, "specialised": spec,
            "kernel_request": r.get("kernel_request", "auto" if spec else "generic"),
            "tree_cache": r.get("tree_cache", DEFAULTS["tree_cache"])}


def _launch_fields(launch):
    """block, reg and schedule of a launch label ("256thr/16x16/reg0", then "/persistent" or "/spread",
    then "/treecache", then "/coopN": gpu/launch_config.h launchLabel); "-" where a CPU record has no launch."""
    parts = (launch or "-").split("/")
    reg = next((p for p in parts[2:] if p.startswith("reg")), "reg0")
    schedule = next((p for p in parts[3:] if p in ("persistent", "spread")), DEFAULTS["schedule"])
    coop = next((p[4:] for p in parts[3:] if p.startswith("coop")), DEFAULTS["coop"])  # "/coopN"
    return {"block": parts[1] if len(parts) > 1 else "-", "reg": reg, "schedule": schedule, "coop": coop}


def _axes(r):
    """A render/sweep row's axes: its "spec" (harness/record/results.h specJson) where it has one, the flat
    keys of files written before it otherwise; a CPU row has no placement ("cpu") and no launch ("-")."""
    a = dict(r.get("spec") or r)
    if r.get("device") == "cpu" or "spec" not in r and "placement" not in r:
        a["placement"], a["launch"] = "cpu", None
    a.setdefault("placement", r.get("placement", r.get("device", "cpu")))
    return a


def _row(r, dataset, fps):
    a = _axes(r)
    return {"renderer": a["renderer"], "dataset": _stem(dataset), "iso": _g(a["iso"]), "levels": a["macro_levels"],
            **_launch_fields(a.get("launch")), "placement": a["placement"], "size": f"{a['width']}x{a['height']}",
            **_kernel_fields({**r, **{k: a[k] for k in ("kernel_request", "tree_cache") if k in a}}), "fps": fps,
            "raw": r}


def _render(j):
    return [_row(r, j["volume"], None) for r in j["renderers"]], j.get("provenance", {})


def _sweep(lines):
    return [_row(r, r["volume"], r.get("fps_avg")) for r in lines], (lines[0].get("provenance", {}) if lines else {})


def _truncated_bench(text):
    """The complete benchmarks of a Google Benchmark JSON file cut short (its
    run killed by a timeout: the reporter writes each run as it ends and the
    closing brackets last), as parsed JSON; None when text is not one."""
    start = text.find('"benchmarks": [')
    if not text.lstrip().startswith("{") or start < 0:
        return None
    end = text.rfind("\n    }")  # the last closed benchmark record (records sit at indent 4)
    if end < start:
        return None
    try:
        return json.loads(text[:end + 6] + "\n  ]\n}")
    except json.JSONDecodeError:
        return None


def _parse(path, text):
    """The JSON of a file's text; a bench JSON file cut short is read up to its last complete benchmark, with a
    warning; json.JSONDecodeError where the text is neither (sweep JSON lines, anything else)."""
    try:
        return json.loads(text)
    except json.JSONDecodeError:
        j = _truncated_bench(text)
        if j is None:
            raise
        print(f"warning: {path} is cut short; read its {len(j['benchmarks'])} complete benchmark records",
              file=sys.stderr)
        return j


def markdown_cli(description, make, inputs, help, nargs=None):
    """The command line of an analysis that makes markdown of its input files: the positional `inputs` (nargs)
    and --out (write_text); make(inputs) gives the text."""
    import argparse
    ap = argparse.ArgumentParser(description=description, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument(inputs, nargs=nargs, help=help)
    ap.add_argument("--out", help="write the markdown here instead of stdout")
    args = ap.parse_args()
    write_text(make(getattr(args, inputs)), args.out)


def write_text(text, out=None):
    """Writes an analysis' text to the file `out`, or to stdout without one (every script's --out)."""
    if out:
        with open(out, "w") as f:
            f.write(text)
    else:
        sys.stdout.write(text)


def load(path):
    """(rows, context) of one octbench output file of any kind. A bench file
    cut short is read up to its last complete benchmark, with a warning."""
    with open(path) as f:
        text = f.read()
    try:
        j = _parse(path, text)
    except json.JSONDecodeError:
        return _sweep([json.loads(line) for line in text.splitlines() if line.strip()])
    if isinstance(j, dict) and "benchmarks" in j:
        return _bench(j)
    if isinstance(j, dict) and "renderers" in j:
        return _render(j)
    if isinstance(j, dict) and "key" in j:  # a one-row sweep log
        return _sweep([j])
    raise ValueError(f"{path}: not an octbench output (bench JSON, render --stats JSON or sweep JSON lines)")


def load_bench(path):
    """(rows, context) of one bench JSON file, as load reads it; None where the file cannot be read or is no
    bench JSON (render --stats JSON, sweep lines, other JSON), for the scripts that take every *.json of a
    folder and read the bench files among them."""
    try:
        with open(path) as f:
            j = _parse(path, f.read())
    except (OSError, ValueError):  # ValueError: not UTF-8, not JSON
        return None
    if not (isinstance(j, dict) and isinstance(j.get("benchmarks"), list)):
        return None
    return _bench(j)


def kind(path):
    """'bench', 'render' or 'sweep'."""
    with open(path) as f:
        text = f.read()
    try:
        j = json.loads(text)
    except json.JSONDecodeError:
        return "sweep"
    return "bench" if "benchmarks" in j else "render" if "renderers" in j else "sweep"


# ---------------------------------------------------------------------------
# Records: one per benchmark, from every bench JSON under a folder.

class Record:
    """One benchmark: its axes (bench_axes), the values used (median), the repetitions' count and noise
    (max/min - 1 of their fps; None for fewer than two), the file it came from (relative to the folder)."""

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
    """Every *.json under results_dir (sorted by relative path), but under skip_dir and the folders that do not
    describe the current kernels' tables."""
    found = []
    for root, dirs, files in os.walk(results_dir):
        # baseline/ holds earlier commits' runs kept for before/after ratios: the
        # tables describe the current kernels only. spec/ holds the kernel
        # specialisation study (issue 10: every renderer, specialised and
        # generic), which analysis/tables.py reports.
        # error/ holds issue 12's quality configurations (analysis/error_plot.py);
        # coop/ the cooperative slow-ray comparison (issue 26, compare_runs.py --axis coop);
        # masks/ the occupancy masks' (issue 31, compare_runs.py --axis cell_masks); wide/ the occupancy tree's
        # runs (issue 32, renderer_table.py; masks off and on side by side); beam/ the beam's (issue 32,
        # compare_runs.py --axis beam, renderer_table.py); esvo/ the sparse-voxel-octree traversal's
        # (issue 32, renderer_table.py); beyond/ the thesis' variants beside the new traversals (issue 32,
        # claims.md's last section: analysis/thesis/beyond.py); run-<commit>/ an earlier
        # run on the same card kept whole (results/README.md), read by pointing at it.
        dirs[:] = sorted(d for d in dirs if d not in ("baseline", "spec", "error", "coop", "masks", "wide", "beam", "esvo",
                                                   "beyond") and
                         not d.startswith("run-") and
                         not (skip_dir and os.path.abspath(os.path.join(root, d)) == skip_dir))
        for f in sorted(files):
            if f.endswith(".json"):
                found.append(os.path.join(root, f))
    return sorted(found, key=lambda p: os.path.relpath(p, results_dir))


def _median_of(entries):
    out = dict(entries[0])
    keys = sorted({k for e in entries for k, v in e.items() if isinstance(v, (int, float)) and not isinstance(v, bool)})
    for k in keys:
        vals = [e[k] for e in entries if isinstance(e.get(k), (int, float))]
        if vals:
            out[k] = statistics.median(vals)
    return out


def _benchmark_values(runs, median):
    """The values of one benchmark: its median aggregate (with the axis fields of its first run where the
    aggregate lacks them), else the median of its repetitions; None with neither."""
    if median is not None:
        values = dict(median)
        for k in ("label",) + tuple(k for ks in AXIS_KEYS.values() for k in ks):
            if k not in values and runs and k in runs[0]:
                values[k] = runs[0][k]
    elif runs:
        values = _median_of(runs) if len(runs) > 1 else dict(runs[0])
    else:
        return None
    if not (isinstance(values.get("fps"), (int, float)) and values["fps"] > 0):
        values.pop("fps", None)  # no frame was timed: no fps to divide by
    return values


def _file_records(data, rel):
    """The Records of one bench JSON's benchmarks, by name."""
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
    out = []
    for _name, g in sorted(groups.items()):
        runs = g["runs"]
        values = _benchmark_values(runs, g["median"])
        if values is None:
            continue
        axes = bench_axes(values)
        if "renderer" not in axes or "dataset" not in axes:
            continue
        fps = [r["fps"] for r in runs if isinstance(r.get("fps"), (int, float)) and r["fps"] > 0]
        spread = max(fps) / min(fps) - 1 if len(fps) > 1 else None
        reps = len(runs) if runs else int(values.get("repetitions", 1) or 1)
        out.append(Record(axes, values, reps, spread, rel))
    return out


def load_records(results_dir, skip_dir=None):
    """(records sorted by their axes, {relative path: context}) of every bench JSON under results_dir; other
    JSON (render --stats, agreement/) and unreadable files are skipped."""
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
        for rec in _file_records(data, rel):
            key = tuple(sorted((k, str(v)) for k, v in rec.axes.items()))
            old = records.get(key)
            # The same benchmark in two files: the later run (context date) wins.
            if old is None or (str(files[rel].get("date", "")), rel) >= (str(files[old.src].get("date", "")),
                                                                          old.src):
                records[key] = rec
    return [records[k] for k in sorted(records)], files
