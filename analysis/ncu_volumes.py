#!/usr/bin/python3
"""Nsight Compute on every shared volume: instructions per step, specialised against generic (issue 10), by one command:

    /usr/bin/python3 analysis/ncu_volumes.py DIR [--out OUTDIR]

Reads what scripts/device_sweeps.sh's stage `ncuvol` writes into one folder,
for each shared pair <name>:<iso> (e.g. engine:80, cranium:-142) and kernel
request k (auto, generic), one ncu process over `octbench render <name>.nrrd
--iso <iso> --renderer all --device gpu --size 512x512 --kernel k`:
  ncuvol-<name>-<iso>-<k>-raw.csv     `ncu -i ... --csv --page raw`: a header
                                      row of metric names (first cell "ID"),
                                      a row of units (empty ID), then a row
                                      per profiled kernel, one per renderer
  ncuvol-<name>-<iso>-<k>-stats.json  `render --stats` of the same frames:
                                      {"renderers": [{"renderer", "width",
                                      "height", "kernel", "kernel_specialised",
                                      "gpu", "per_ray" {...}}, ...], "volume"}
  ncuvol-<name>-<iso>-<k>.log         ncu's output, read only to say why a
                                      run is missing
The iso may be negative (ncuvol-cranium--142-generic-raw.csv); names are
parsed as ^ncuvol-<name [A-Za-z0-9_]+>-<iso -?[0-9.]+>-<auto|generic><suffix>$.

Each kernel row is given to a renderer by its first template argument, the
traversal (namespaces dropped; mangled names too): DdaTraversal dda,
ReferenceTraversal reference, FullStackTraversal fullstack,
ParentStoreTraversal parentstore, SkipStoreTraversal skipstore,
StacklessTraversal stackless, StacklessThesisTraversal stackless-thesis,
WideTraversal wide, MarchTraversal march, OracleTraversal oracle; another <Name>Traversal becomes
<name> in lower case, hyphenated at its capitals. A kernel without a
traversal is left out (noted). `render` launches each renderer's timed
kernel LAUNCHES_PER_RENDERER = 4 times (warm-up and timed frame, then the
same for the tile-times record, harness/gpu/gpu_render.cpp): of several rows
of one renderer the second (by ID) is used, the timed frame; another count
than 1 or 4 is noted. A renderer of the stats
(or of the other request's profile, or of another pair) with no kernel row
is reported missing, with the log's first ==ERROR== line if there is one.

Writes into --out (default DIR):
  ncu_volumes.csv  one row per pair x renderer x request (pairs by name, then
                   iso as a number; renderers in the order dda reference
                   fullstack parentstore skipstore stackless stackless-thesis
                   wide march oracle, others after, sorted; auto before generic):
                   the octbench kernel, whether it is specialised, the CUDA
                   kernel and its ID, duration (us), thread and warp
                   instructions, active threads per warp, registers per
                   thread, the SMs' busy share, rays, the per-ray counters,
                   instructions per cell step and per traversal step, notes
  ncu_volumes.md   a line saying it is generated (do not edit) with the GPU;
                   per renderer a table of the pairs: instructions per
                   traversal step generic, auto and auto / generic,
                   instructions per cell step both, duration both and auto /
                   generic, registers both, SMs busy both; a summary per
                   renderer: geomean, min and max over the pairs of auto /
                   generic for duration and for thread instructions; the
                   missing runs and the notes

Figures (the raw page's metrics, numbers with or without thousands
separators; durations in any of ns/nsecond, us/usecond, ms/msecond,
s/second converted to microseconds):
  duration       gpu__time_duration.sum
  thread inst    smsp__thread_inst_executed.sum
  warp inst      smsp__inst_executed.sum; threads/warp = thread / warp inst
  registers      launch__registers_per_thread
  SMs busy       sm__cycles_active.avg / sm__cycles_elapsed.avg
With rays = width * height of that renderer's stats entry and the per-ray
means of its counters (core/render.h OCT_RAY_COUNTERS):
  instructions per cell step      = thread_inst / (rays * cells_stepped)
  instructions per traversal step = thread_inst / (rays * (nodes_entered
                                     + macro_cells_visited + cells_stepped))
thread_inst counts the whole kernel, so both include ray setup and the
shading of hit pixels (issue 9's definition, as analysis/ncu_summary.py). A
figure whose counter is missing or zero is left empty.

Summary: the ratios auto / generic (duration, thread instructions) of the
pairs where both figures exist; pairs whose auto run was not specialised
(the stats' kernel_specialised false: auto fell back to the generic kernel)
or is not known to be (no stats) are listed and left out. geomean =
exp(mean(log ratio)) over the positive ratios.

The GPU: the raw page's device__attribute_display_name, else the stats'
"gpu" (of an entry, else of "provenance").

Exits 1 if DIR is not a folder or holds no ncuvol-*-raw.csv. Deterministic
output: no dates or paths, fixed orders, numbers at fixed precision.
Standard library only; the reading helpers are analysis/ncu_summary.py's.
"""

import importlib.util
import json
import math
import os
import re
import sys

_HERE = os.path.dirname(os.path.abspath(__file__))
_spec = importlib.util.spec_from_file_location("ncu_summary", os.path.join(_HERE, "ncu_summary.py"))
ncu_summary = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(ncu_summary)
number, short_kernel, read_kernels = ncu_summary.number, ncu_summary.short_kernel, ncu_summary.read_raw_kernels
device_name, first_error, ratio = ncu_summary.device_name, ncu_summary.first_error, ncu_summary.ratio
to_microseconds, per_step, write_outputs = ncu_summary.to_microseconds, ncu_summary.per_step, ncu_summary.write_outputs
f, md_cell, METRICS, COUNTERS = ncu_summary.f, ncu_summary.md_cell, ncu_summary.METRICS, ncu_summary.COUNTERS

RENDERERS = ncu_summary.RENDERERS  # octbench_results' one list, the registry's order
KERNELS = ["auto", "generic"]
# Timed-kernel launches per renderer in one `render` (warm-up and timed frame, twice: the frame and its tile times).
LAUNCHES_PER_RENDERER = 4
# A kernel's traversal struct to its renderer, from the one list: the struct's name without "Traversal",
# lower-cased, is the renderer's name without hyphens (FullStackTraversal: fullstack; StacklessThesisTraversal:
# stackless-thesis; variants/variants.h).
TRAVERSALS = {t: r for r in RENDERERS for t in [r.replace("-", "") + "traversal"]}
FILE_RE = re.compile(r"^ncuvol-(?P<name>[A-Za-z0-9_]+)-(?P<iso>-?[0-9.]+)-(?P<k>auto|generic)"
                     r"(?P<suffix>-raw\.csv|-stats\.json|\.log|\.ncu-rep)$")
FIGURES = ["duration", "thread_inst", "warp_inst", "registers", "sm_active", "sm_elapsed"]

CSV_COLUMNS = ["volume", "iso", "renderer", "kernel_request", "status", "octbench_kernel", "kernel_specialised",
               "cuda_kernel", "kernel_id", "duration_us", "thread_inst", "warp_inst", "active_threads_per_warp",
               "registers_per_thread", "sm_busy_share", "rays", "cells_stepped_per_ray", "nodes_entered_per_ray",
               "macro_cells_visited_per_ray", "inst_per_cell_step", "inst_per_traversal_step", "notes"]


# ---------------------------------------------------------------------------
# Reading.

def _mangled_traversal(name):
    """The first length-prefixed source name ending in "Traversal" of a mangled name."""
    i = 0
    while i < len(name):
        if name[i].isdigit() and (i == 0 or not name[i - 1].isdigit()):
            j = i
            while j < len(name) and name[j].isdigit():
                j += 1
            ident = name[j:j + int(name[i:j])]
            if ident.endswith("Traversal") and re.fullmatch(r"[A-Za-z_]\w*", ident):
                return ident
            i = j
        else:
            i += 1
    return None


def traversal_of(kernel):
    """The traversal struct of a kernel name: its first template argument, without namespaces; None if none."""
    s = (kernel or "").strip()
    if s.startswith("_Z"):
        return _mangled_traversal(s)
    s = s.replace("(anonymous namespace)::", "").replace("{anonymous}::", "")
    lt, par = s.find("<"), s.find("(")
    if lt < 0 or 0 <= par < lt:  # not a template, or the '<' is in the parameters
        return None
    arg = re.split(r"[,<>]", s[lt + 1:], maxsplit=1)[0]
    arg = re.sub(r"\b(const|volatile|struct|class)\b", "", arg).strip().split("::")[-1].strip()
    return arg if re.fullmatch(r"[A-Za-z_]\w*", arg) else None


def renderer_of(kernel):
    """(renderer, traversal) of a kernel name; renderer None where the kernel has no traversal."""
    t = traversal_of(kernel)
    if not t:
        return None, t
    if t.lower() in TRAVERSALS:
        return TRAVERSALS[t.lower()], t
    if t.endswith("Traversal") and len(t) > len("Traversal"):
        base = t[:-len("Traversal")]
        return re.sub(r"(?<=[a-z0-9])(?=[A-Z])", "-", base).lower(), t
    return None, t


def load_stats(path):
    """({renderer: entry}, GPU of the provenance or None, why not or None)."""
    try:
        with open(path, encoding="utf-8") as fh:
            text = fh.read()
    except OSError:
        return {}, None, "stats missing"
    if not text.strip():
        return {}, None, "stats empty"
    try:
        j = json.loads(text)
    except ValueError:
        return {}, None, "stats not JSON"
    entries = ncu_summary.stats_entries(j)
    if entries is None:
        return {}, None, "stats hold no renderer entry"
    by = {}
    for e in entries:
        if isinstance(e, dict) and e.get("renderer") and str(e["renderer"]) not in by:
            by[str(e["renderer"])] = e
    prov = j.get("provenance") if isinstance(j, dict) else None
    gpu = prov.get("gpu") if isinstance(prov, dict) else None
    return by, (str(gpu) if gpu else None), (None if by else "stats hold no renderer entry")


def read_run(d, name, iso, kernel):
    """One ncu process: {renderer: (kernel ID, metrics)}, stats by renderer, file notes, log error, GPU names."""
    stem = os.path.join(d, f"ncuvol-{name}-{iso}-{kernel}")
    run = {"profiled": {}, "notes": [], "renderer_notes": {}, "gpu_raw": set(), "gpu_stats": set()}
    raw_path = stem + "-raw.csv"
    kernels = read_kernels(raw_path)
    if not os.path.exists(raw_path):
        run["raw_note"] = "raw csv missing"
    elif not kernels:
        run["raw_note"] = "raw csv " + ("empty" if os.path.getsize(raw_path) == 0 else "holds no kernel")
    else:
        run["raw_note"] = None
    seen = {}
    for kid, m in kernels:
        kname = m.get("Kernel Name", (None, "", ""))[2]
        g = device_name(m.get("device__attribute_display_name", (None, "", ""))[2])
        if g:
            run["gpu_raw"].add(g)
        r, t = renderer_of(kname)
        if r is None:
            run["notes"].append(f"kernel {short_kernel(kname) or '?'} (ID {kid}) has no traversal, left out")
            continue
        seen.setdefault(r, []).append(kid)
        if len(seen[r]) <= 2:  # the second of several: the timed frame after the warm-up
            run["profiled"][r] = (kid, kname, m)
    for r, ids in seen.items():
        if len(ids) not in (1, LAUNCHES_PER_RENDERER):
            run["renderer_notes"][r] = (f"{len(ids)} kernels profiled (IDs {', '.join(ids)}), the "
                                        f"{'second' if len(ids) > 1 else 'first'} used")
    run["stats"], gpu, run["stats_note"] = load_stats(stem + "-stats.json")
    for e in run["stats"].values():
        g = device_name(str(e.get("gpu") or ""))
        if g:
            run["gpu_stats"].add(g)
    if gpu and device_name(gpu):
        run["gpu_stats"].add(device_name(gpu))
    run["error"] = first_error(stem + ".log")
    return run


# ---------------------------------------------------------------------------
# One row.

def figure(m, key):
    """(value, unit) of a raw-page figure (analysis/ncu_summary.py's METRICS names)."""
    for n in METRICS[key][0]:
        v = m.get(n)
        if v and v[0] is not None:
            return v[0], v[1]
    return None, ""


def nonzero(v):
    return v if v else None


def summarise(name, iso, renderer, kernel, run):
    r = {"volume": name, "iso": iso, "renderer": renderer, "kernel_request": kernel, "notes": []}
    prof = run["profiled"].get(renderer)
    stats = run["stats"].get(renderer)
    if prof is None:
        r["status"] = "missing"
        r["notes"].append(run["raw_note"] or "not profiled")
        if stats is None:
            r["notes"].append(run["stats_note"] or f"stats hold no entry for {renderer}")
        if run["error"]:
            r["notes"].append("log: " + run["error"])
    else:
        r["status"] = "ok" if stats is not None else "no stats"
        if renderer in run["renderer_notes"]:
            r["notes"].append(run["renderer_notes"][renderer])
        if stats is None:
            r["notes"].append(run["stats_note"] or f"stats hold no entry for {renderer}")
    kid, kname, m = prof if prof else ("", "", {})
    r["kernel_id"], r["cuda_kernel"] = kid, short_kernel(kname)
    r["octbench_kernel"] = str(stats.get("kernel", "")) if stats else ""
    spec = stats.get("kernel_specialised") if stats else None
    r["specialised"] = None if spec is None else bool(spec)
    v = {k: figure(m, k) for k in FIGURES}
    d, note = to_microseconds(*v["duration"])
    if note:
        r["notes"].append(note)
    r["duration_us"] = nonzero(d)
    r["thread_inst"], r["warp_inst"] = nonzero(v["thread_inst"][0]), nonzero(v["warp_inst"][0])
    r["registers"] = nonzero(v["registers"][0])
    r["threads_per_warp"] = ratio(r["thread_inst"], r["warp_inst"])
    r["sm_busy"] = ratio(v["sm_active"][0], v["sm_elapsed"][0])
    r["rays"], r["counters"], r["inst_per_cell"], r["inst_per_step"] = per_step(r["thread_inst"], stats)
    r["frame"] = None
    if stats:
        lv, angle = number(stats.get("macro_levels")), number(stats.get("angle"))
        parts = [f"{stats['width']}x{stats['height']}"] if r["rays"] else []
        parts += ([] if lv is None else [f"L{lv:g}"]) + ([] if angle is None else [f"angle {angle:g}"])
        r["frame"] = ", ".join(parts) or None
    return r


def iso_key(iso):
    v = number(iso)
    return (v is None, v if v is not None else 0.0, iso)


def collect(d):
    """(rows, GPU line, frame line, file notes), or None when DIR holds no ncuvol-*-raw.csv."""
    pairs, any_raw = set(), False
    for fn in os.listdir(d):
        m = FILE_RE.match(fn)
        if m:
            pairs.add((m.group("name"), m.group("iso")))
            any_raw = any_raw or m.group("suffix") == "-raw.csv"
    if not any_raw:
        return None
    pairs = sorted(pairs, key=lambda p: (p[0], iso_key(p[1])))
    runs = {(n, i, k): read_run(d, n, i, k) for n, i in pairs for k in KERNELS}
    found = set()
    for run in runs.values():
        found |= set(run["profiled"]) | set(run["stats"])
    order = [r for r in RENDERERS if r in found] + sorted(found - set(RENDERERS))
    rows = [summarise(n, i, r, k, runs[(n, i, k)]) for n, i in pairs for r in order for k in KERNELS]
    gpu_raw = set().union(*(run["gpu_raw"] for run in runs.values()))
    gpu_stats = set().union(*(run["gpu_stats"] for run in runs.values()))
    gpu = ", ".join(sorted(gpu_raw or gpu_stats)) or "unknown"
    frames = sorted({r["frame"] for r in rows if r["frame"]})
    file_notes = [f"{n} {i} {k}: {note}" for (n, i, k), run in sorted(
        runs.items(), key=lambda kv: (kv[0][0], iso_key(kv[0][1]), KERNELS.index(kv[0][2]))) for note in run["notes"]]
    return rows, order, gpu, "; ".join(frames) or "unknown (no stats)", file_notes


# ---------------------------------------------------------------------------
# Writing.

def spec_text(s):
    return "" if s is None else ("yes" if s else "no")


def csv_row(r):
    c = r["counters"]
    return [r["volume"], r["iso"], r["renderer"], r["kernel_request"], r["status"], r["octbench_kernel"],
            spec_text(r["specialised"]), r["cuda_kernel"], r["kernel_id"], f(r["duration_us"], "{:.2f}"),
            f(r["thread_inst"], "{:.0f}"), f(r["warp_inst"], "{:.0f}"), f(r["threads_per_warp"], "{:.2f}"),
            f(r["registers"], "{:.0f}"), f(r["sm_busy"], "{:.3f}"), f(r["rays"], "{:.0f}"),
            f(c["cells_stepped"], "{:.4f}"), f(c["nodes_entered"], "{:.4f}"), f(c["macro_cells_visited"], "{:.4f}"),
            f(r["inst_per_cell"], "{:.2f}"), f(r["inst_per_step"], "{:.2f}"), "; ".join(r["notes"])]


def geomean(xs):
    xs = [x for x in xs if x and x > 0]
    return math.exp(sum(math.log(x) for x in xs) / len(xs)) if xs else None


def markdown(rows, order, gpu, frames, file_notes):
    by = {(r["volume"], r["iso"], r["renderer"], r["kernel_request"]): r for r in rows}
    pairs = list(dict.fromkeys((r["volume"], r["iso"]) for r in rows))
    out = ["Generated by `/usr/bin/python3 analysis/ncu_volumes.py` from the Nsight Compute raw pages and "
           f"`render --stats` files in this folder (scripts/device_sweeps.sh ncuvol); GPU: {gpu}; do not edit.",
           "",
           "# Nsight Compute on every shared volume: specialised (auto) against generic",
           "",
           f"Frames: {frames}. One ncu process per pair and kernel request over `render --renderer all`, every "
           "timed kernel profiled (the counting kernel is not).",
           "",
           "- inst / cell step = thread_inst / (rays x cells_stepped)",
           "- inst / traversal step = thread_inst / (rays x (nodes_entered + macro_cells_visited + cells_stepped))",
           "",
           "thread_inst is smsp__thread_inst_executed.sum of the whole kernel (ray setup and the shading of hit "
           "pixels included); rays = width x height and the per-ray means of the counters are the stats' "
           "(core/render.h). Duration: gpu__time_duration.sum in us. Registers: launch__registers_per_thread. "
           "SMs busy = sm__cycles_active.avg / sm__cycles_elapsed.avg. Ratios are auto / generic (below 1: the "
           "specialised kernel is faster or executes fewer instructions). Empty (-) where a counter is missing "
           "or zero; \"spec.\" says whether the auto run was specialised (no: it fell back to the generic kernel)."]
    for name in order:
        out += ["", f"## {name}", "",
                "| volume | iso | inst / trav. step generic | auto | auto / generic | inst / cell step generic | "
                "auto | duration us generic | auto | auto / generic | registers generic | auto | SMs busy generic | "
                "auto | spec. |",
                "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|"]
        for n, i in pairs:
            g, a = by[(n, i, name, "generic")], by[(n, i, name, "auto")]
            out.append(f"| {n} | {i} | {md_cell(g['inst_per_step'], '{:.2f}')} | "
                       f"{md_cell(a['inst_per_step'], '{:.2f}')} | "
                       f"{md_cell(ratio(a['inst_per_step'], g['inst_per_step']), '{:.3f}')} | "
                       f"{md_cell(g['inst_per_cell'], '{:.2f}')} | {md_cell(a['inst_per_cell'], '{:.2f}')} | "
                       f"{md_cell(g['duration_us'], '{:.2f}')} | {md_cell(a['duration_us'], '{:.2f}')} | "
                       f"{md_cell(ratio(a['duration_us'], g['duration_us']), '{:.3f}')} | "
                       f"{md_cell(g['registers'], '{:.0f}')} | {md_cell(a['registers'], '{:.0f}')} | "
                       f"{md_cell(g['sm_busy'], '{:.3f}')} | {md_cell(a['sm_busy'], '{:.3f}')} | "
                       f"{spec_text(a['specialised']) or '-'} |")
    out += ["", "## Summary: auto / generic over the pairs", "",
            "Pairs whose auto run was not specialised (or is not known to be: no stats) are left out of the "
            "figures and listed. geomean = exp(mean(log ratio)).",
            "",
            "| renderer | pairs (duration) | duration geomean | min | max | pairs (thread inst) | thread inst "
            "geomean | min | max | auto not specialised |",
            "|---|---:|---:|---:|---:|---:|---:|---:|---:|---|"]
    for name in order:
        dur, inst, unspec = [], [], []
        for n, i in pairs:
            g, a = by[(n, i, name, "generic")], by[(n, i, name, "auto")]
            if a["status"] == "missing":
                continue
            if a["specialised"] is not True:
                unspec.append(f"{n} {i}" + (" (unknown)" if a["specialised"] is None else ""))
                continue
            x, y = ratio(a["duration_us"], g["duration_us"]), ratio(a["thread_inst"], g["thread_inst"])
            if x:
                dur.append(x)
            if y:
                inst.append(y)

        def stat(xs):
            return (f"{len(xs)} | {md_cell(geomean(xs), '{:.3f}')} | {md_cell(min(xs) if xs else None, '{:.3f}')} | "
                    f"{md_cell(max(xs) if xs else None, '{:.3f}')}")

        out.append(f"| {name} | {stat(dur)} | {stat(inst)} | {', '.join(unspec) or '-'} |")
    missing = [r for r in rows if r["status"] == "missing"]
    partial = [r for r in rows if r["status"] != "missing" and r["notes"]]
    out += ["", "## Missing", ""]
    out += [f"- {r['volume']} {r['iso']} {r['renderer']} {r['kernel_request']}: {'; '.join(r['notes'])}"
            for r in missing] or ["none"]
    if partial or file_notes:
        out += ["", "Notes on the other runs:", ""]
        out += [f"- {r['volume']} {r['iso']} {r['renderer']} {r['kernel_request']} ({r['status']}): "
                f"{'; '.join(r['notes'])}" for r in partial]
        out += [f"- {x}" for x in file_notes]
    return "\n".join(out) + "\n"


def main(argv=None):
    a = ncu_summary.folder_args(argv, __doc__, "ncu_volumes.py", "ncuvol-<name>-<iso>-<kernel>-raw.csv, -stats.json and .log")
    if a is None:
        return 1
    got = collect(a.dir)
    if got is None:
        print(f"ncu_volumes.py: no ncuvol-*-raw.csv in {a.dir} (written by scripts/device_sweeps.sh ncuvol)",
              file=sys.stderr)
        return 1
    rows, order, gpu, frames, file_notes = got
    out = a.out or a.dir
    write_outputs(out, "ncu_volumes", CSV_COLUMNS, [csv_row(r) for r in rows],
                  markdown(rows, order, gpu, frames, file_notes))
    n_missing = sum(r["status"] == "missing" for r in rows)
    print(f"ncu_volumes.py: {len(rows)} row(s), {n_missing} missing -> {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
