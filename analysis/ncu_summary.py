#!/usr/bin/python3
"""Nsight Compute profiles of one frame per renderer and kernel (issue 9), by one command:

    /usr/bin/python3 analysis/ncu_summary.py DIR [--out OUTDIR]

Reads what scripts/device_sweeps.sh's stage `ncu` writes into one folder, for
each renderer r (dda reference fullstack parentstore skipstore stackless
stackless-thesis oracle; others found in DIR follow, sorted) and kernel
request k (auto, generic):
  ncu-<r>-<k>-raw.csv      `ncu -i ... --csv --page raw`: a header row of
                           metric names, a row of units, a row per kernel
  ncu-<r>-<k>-details.csv  `ncu -i ... --csv --page details`: a row per
                           metric ("Section Name", "Metric Name", "Metric
                           Unit", "Metric Value", beside "Kernel Name",
                           "Device", "CC", ...)
  ncu-<r>-<k>-stats.json   `octbench render --stats` of the same frame
                           ({"renderers": [...]}, a list of entries, or one
                           entry: "renderer", "width", "height", "kernel",
                           "kernel_specialised", "gpu", "per_ray" {...})
  ncu-<r>-<k>.log          ncu's output, read only to say why a run is missing
and writes into --out (default DIR):
  ncu_summary.csv  one row per (renderer, kernel request): the kernel octbench
                   names and the profiled CUDA kernel, duration (us),
                   thread and warp instructions, active threads per warp,
                   SM and memory throughput (% of peak), achieved and
                   theoretical occupancy (%), registers per thread, the
                   SMs' busy share, the top 3 warp stall reasons and the
                   instructions per cell step and per traversal step
  ncu_summary.md   the same as a table, the formulas, auto (specialised)
                   against generic per renderer, and the runs missing

Each figure is read from the raw page where it is there (full precision),
else from the details page (its display name, e.g. "Duration", "Compute (SM)
Throughput", "Memory Throughput" of the Speed Of Light section, "Achieved
Occupancy", "Theoretical Occupancy", "Registers Per Thread", or the metric's
own name under "Command line profiler metrics"). Numbers may carry thousands
separators ("1,234,567"); durations in any of ns/nsecond, us/usecond,
ms/msecond, s/second are converted to microseconds. Of several profiled
kernels in one file the first (lowest ID) is used, and the notes say so.

Warp stalls: of the families smsp__warp_issue_stalled_<reason>_per_warp_active.pct,
smsp__average_warp_latency_issue_stalled_<reason>,
smsp__average_warps_issue_stalled_<reason>_per_issue_active.ratio and
smsp__pcsamp_warps_issue_stalled_<reason> (sampled counts), the first one
present, in that order; the _not_issued variants are left out; the three
largest, ties by reason name.

Per-step figures, with rays = width * height and the per-ray counters of the
stats (core/render.h OCT_RAY_COUNTERS; totals = per-ray mean * rays):
  instructions per cell step      = thread_inst / (rays * cells_stepped)
  instructions per traversal step = thread_inst / (rays * (nodes_entered
                                     + macro_cells_visited + cells_stepped))
thread_inst (smsp__thread_inst_executed.sum) counts the whole kernel, so both
include ray setup and the shading of hit pixels (issue 9's definition). A
figure whose counter is missing or zero is left empty.

The GPU: the details' "Device" column where it holds a name (ncu usually
writes the device's index there), else the raw page's
device__attribute_display_name, else the stats' "gpu".

A run whose raw and details files are both missing or hold no kernel is
reported as missing (with the log's first ==ERROR== line), never fatal.
Exits 1 if DIR holds no ncu-*-raw.csv or ncu-*-details.csv at all.

Deterministic output (as analysis/thesis_tables.py): no dates or paths, rows
in the fixed renderer order, numbers at fixed precision. Standard library only.
"""

import argparse
import csv
import json
import math
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from octbench_results import RENDERERS  # noqa: E402  the registry's order

KERNELS = ["auto", "generic"]
# The per-ray counters of the per-step figures (core/render.h OCT_RAY_COUNTERS).
COUNTERS = ["cells_stepped", "nodes_entered", "macro_cells_visited"]
FILE_RE = re.compile(r"^ncu-(?P<r>.+)-(?P<k>auto|generic)(?:-raw\.csv|-details\.csv|-stats\.json|\.log|\.ncu-rep)$")

# Durations to microseconds.
TIME_UNITS = {"ns": 1e-3, "nsecond": 1e-3, "nanosecond": 1e-3, "us": 1.0, "usecond": 1.0, "\u00b5s": 1.0,
              "\u03bcs": 1.0, "microsecond": 1.0, "ms": 1e3, "msecond": 1e3, "millisecond": 1e3, "s": 1e6,
              "second": 1e6}

# figure: (raw metric names, details display names, is a percentage)
METRICS = {
    "duration": (["gpu__time_duration.sum"], ["Duration"], False),
    "thread_inst": (["smsp__thread_inst_executed.sum"], [], False),
    "warp_inst": (["smsp__inst_executed.sum"], ["Executed Instructions"], False),
    "sm_pct": (["sm__throughput.avg.pct_of_peak_sustained_elapsed"], ["Compute (SM) Throughput"], True),
    "mem_pct": (["gpu__compute_memory_throughput.avg.pct_of_peak_sustained_elapsed"], ["Memory Throughput"], True),
    "occ_achieved": (["sm__warps_active.avg.pct_of_peak_sustained_active"], ["Achieved Occupancy"], True),
    "occ_theoretical": (["sm__maximum_warps_per_active_cycle_pct"], ["Theoretical Occupancy"], True),
    "registers": (["launch__registers_per_thread"], ["Registers Per Thread"], False),
    "sm_active": (["sm__cycles_active.avg"], ["SM Active Cycles"], False),
    "sm_elapsed": (["sm__cycles_elapsed.avg"], [], False),
}

# (label, pattern capturing the reason, value format), in order of preference.
STALL_FAMILIES = [
    ("smsp__warp_issue_stalled_*_per_warp_active.pct",
     re.compile(r"^smsp__warp_issue_stalled_(.+)_per_warp_active\.pct$"), "{:.2f}"),
    ("smsp__average_warp_latency_issue_stalled_*",
     re.compile(r"^smsp__average_warp_latency_issue_stalled_(.+?)(?:_per_warp_active)?(?:\.(?:ratio|pct|sum|avg))?$"),
     "{:.2f}"),
    ("smsp__average_warps_issue_stalled_*_per_issue_active.ratio",
     re.compile(r"^smsp__average_warps_issue_stalled_(.+)_per_issue_active\.ratio$"), "{:.2f}"),
    ("smsp__pcsamp_warps_issue_stalled_*", re.compile(r"^smsp__pcsamp_warps_issue_stalled_(.+?)(?:\.sum)?$"), "{:.0f}"),
]

CSV_COLUMNS = ["renderer", "kernel_request", "status", "octbench_kernel", "kernel_specialised", "cuda_kernel",
               "duration_us", "thread_inst", "warp_inst", "active_threads_per_warp", "sm_throughput_pct",
               "memory_throughput_pct", "achieved_occupancy_pct", "theoretical_occupancy_pct",
               "registers_per_thread", "sm_busy_share", "stall_1", "stall_2", "stall_3", "stall_metric", "rays",
               "cells_stepped_per_ray", "nodes_entered_per_ray", "macro_cells_visited_per_ray",
               "inst_per_cell_step", "inst_per_traversal_step", "notes"]


# ---------------------------------------------------------------------------
# Reading.

def number(text):
    """A float from ncu's text ("1,234,567.5"), or None ("", "n/a", not a number)."""
    if text is None:
        return None
    t = str(text).strip().replace(",", "")
    if not t:
        return None
    try:
        v = float(t)
    except ValueError:
        return None
    return v if math.isfinite(v) else None


def read_rows(path):
    """The CSV rows from the header row (first cell "ID") on; [] for a missing or empty file."""
    try:
        with open(path, newline="", encoding="utf-8", errors="replace") as f:
            rows = list(csv.reader(f))
    except OSError:
        return []
    for i, row in enumerate(rows):
        if row and row[0].lstrip("\ufeff").strip() == "ID":
            rows[i] = [row[0].lstrip("\ufeff")] + row[1:]
            return [r for r in rows[i:] if any(c.strip() for c in r)]
    return []


def read_raw_kernels(path):
    """Raw page: every kernel row, lowest ID first (ties in file order):
    [(ID text, {column: (value, unit, text)})]; [] for a missing or empty file."""
    rows = read_rows(path)
    if not rows:
        return []
    head, body = rows[0], rows[1:]
    units = [""] * len(head)
    if body and not body[0][0].strip():  # the units row: no ID
        units = body[0] + [""] * (len(head) - len(body[0]))
        body = body[1:]
    out = []
    for pos, r in enumerate(body):
        if not r[0].strip():
            continue
        m = {}
        for j, name in enumerate(head):
            if name and name not in m:
                text = r[j] if j < len(r) else ""
                m[name] = (number(text), units[j].strip(), text.strip())
        kid = number(r[0])
        out.append(((math.inf if kid is None else kid, pos), r[0].strip(), m))
    return [(kid, m) for _, kid, m in sorted(out, key=lambda t: t[0])]


def read_raw(path):
    """Raw page: (kernel count, {column: (value, unit, text)} of the first kernel)."""
    kernels = read_raw_kernels(path)
    return (len(kernels), kernels[0][1]) if kernels else (0, {})


def _is_sol(section):
    s = section.replace(" ", "").lower()
    return "speedoflight" in s


def read_details(path):
    """Details page: (kernel count, {metric name: (value, unit, text)}, {column: text}) of the first kernel.
    A metric named in several sections is taken from Speed Of Light where it is there, else its first."""
    rows = read_rows(path)
    if not rows:
        return 0, {}, {}
    head = rows[0]
    col = {name: j for j, name in enumerate(head)}
    if "Metric Name" not in col or "Metric Value" not in col:
        return 0, {}, {}

    def cell(r, name):
        j = col.get(name)
        return r[j].strip() if j is not None and j < len(r) else ""

    body = [r for r in rows[1:] if cell(r, "ID") and cell(r, "Metric Name")]
    ids = sorted({cell(r, "ID") for r in body}, key=lambda s: (number(s) is None, number(s) or 0, s))
    if not ids:
        return 0, {}, {}
    mine = [r for r in body if cell(r, "ID") == ids[0]]
    m, sol = {}, set()
    for r in mine:
        name, section = cell(r, "Metric Name"), cell(r, "Section Name")
        if name not in m or (_is_sol(section) and name not in sol):
            m[name] = (number(cell(r, "Metric Value")), cell(r, "Metric Unit"), cell(r, "Metric Value"))
            if _is_sol(section):
                sol.add(name)
    info = {c: cell(mine[0], c) for c in ("Kernel Name", "Device", "CC")}
    return len(ids), m, info


def stats_entries(j):
    """The renderer entries of a `render --stats` file ({"renderers": [...]}, a list, or one entry); None if none."""
    if isinstance(j, dict) and isinstance(j.get("renderers"), list):
        return j["renderers"]
    if isinstance(j, list):
        return j
    if isinstance(j, dict) and "renderer" in j:
        return [j]
    return None


def read_stats(path, renderer):
    """(the stats entry of `renderer`, None), or (None, why not)."""
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except OSError:
        return None, "stats missing"
    if not text.strip():
        return None, "stats empty"
    try:
        j = json.loads(text)
    except ValueError:
        return None, "stats not JSON"
    entries = stats_entries(j)
    if entries is None:
        return None, "stats hold no renderer entry"
    entries = [e for e in entries if isinstance(e, dict)]
    volume = j.get("volume") if isinstance(j, dict) else None
    for e in entries:
        if e.get("renderer") == renderer:
            return dict(e, _volume=volume), None
    return None, f"stats hold no entry for {renderer}"


def first_error(path):
    """The first ==ERROR== (or 'No kernels were profiled') line of a log, shortened."""
    try:
        with open(path, encoding="utf-8", errors="replace") as f:
            for line in f:
                s = line.strip()
                if "==ERROR==" in s or "No kernels were profiled" in s:
                    return s[:160]
    except OSError:
        pass
    return None


def short_kernel(name):
    """The kernel's own identifier: "void oct::gpu::renderKernelCapped<...>(...)" -> "renderKernelCapped"."""
    s = (name or "").strip()
    if not s:
        return ""
    if s.startswith("_Z"):  # mangled: the last name of the nested name
        i, nested, last = 2, s[2:3] == "N", None
        if nested:
            i += 1
        while i < len(s) and s[i].isdigit():
            j = i
            while j < len(s) and s[j].isdigit():
                j += 1
            n = int(s[i:j])
            last, i = s[j:j + n], j + n
            if not nested:
                break
        return last or s
    s = s.replace("(anonymous namespace)::", "").replace("{anonymous}::", "")
    head = re.split(r"[<(]", s, maxsplit=1)[0].strip()
    head = head.split("::")[-1].strip()
    words = head.split()
    return words[-1] if words else head


def device_name(text):
    """A device name without the " (0)" some ncu versions append; None for a bare index."""
    t = re.sub(r"\s*\(\d+\)$", "", (text or "").strip())
    return None if not t or re.fullmatch(r"\d+", t) else t


# ---------------------------------------------------------------------------
# One run.

def lookup(raw, details, key):
    """(value, unit) of a figure: the raw page first, then the details page."""
    raw_names, display, percent = METRICS[key]
    for n in raw_names:
        v = raw.get(n)
        if v and v[0] is not None:
            return v[0], v[1]
    for n in display + raw_names:
        v = details.get(n)
        if v and v[0] is not None and (not percent or v[1] in ("%", "")):
            return v[0], v[1]
    return None, ""


def stalls(raw, details):
    """(family label, [(reason, value)] largest first, value format) of the first family present."""
    merged = dict(details)
    merged.update(raw)
    for label, pat, fmt in STALL_FAMILIES:
        found = {}
        for name, (v, _, _) in merged.items():
            m = pat.match(name)
            if not m or v is None or ("_" + m.group(1)).endswith("_not_issued") or m.group(1) in found:
                continue
            found[m.group(1)] = v
        if found:
            return label, sorted(found.items(), key=lambda kv: (-kv[1], kv[0])), fmt
    return "", [], "{:.2f}"


def ratio(a, b):
    return a / b if a is not None and b not in (None, 0) else None


def to_microseconds(v, unit):
    """(a duration in microseconds, or None; a note when its unit is unknown, else None)."""
    if v is None:
        return None, None
    scale = TIME_UNITS.get(unit, TIME_UNITS.get(unit.lower()))
    return (None, f"duration unit '{unit}' unknown") if scale is None else (v * scale, None)


def per_step(thread_inst, stats):
    """(rays, {counter: per-ray mean}, instructions per cell step, per traversal step) of one frame's
    `render --stats` entry and its kernel's thread instructions, by the formulas above."""
    # A row (harness/record/results.h runRow) holds "<counter>_per_ray" flat; files written before it
    # nest them under "per_ray".
    nested = stats.get("per_ray") if stats and isinstance(stats.get("per_ray"), dict) else None
    w, h = (number(stats.get("width")), number(stats.get("height"))) if stats else (None, None)
    rays = w * h if w and h else None
    c = {k: number(nested.get(k)) if nested is not None else number(stats.get(k + "_per_ray")) if stats else None
         for k in COUNTERS}
    per_cell = per_traversal = None
    if thread_inst is not None and rays:
        if c["cells_stepped"]:
            per_cell = thread_inst / (rays * c["cells_stepped"])
        if None not in c.values() and sum(c.values()) > 0:
            per_traversal = thread_inst / (rays * sum(c.values()))
    return rays, c, per_cell, per_traversal


def summarise(d, renderer, kernel):
    """Everything one row needs, as numbers and strings (formatting is left to the writers)."""
    stem = f"ncu-{renderer}-{kernel}"
    r = {"renderer": renderer, "kernel_request": kernel, "notes": [], "sources": []}
    raw_path, det_path = os.path.join(d, stem + "-raw.csv"), os.path.join(d, stem + "-details.csv")
    stats_path, log_path = os.path.join(d, stem + "-stats.json"), os.path.join(d, stem + ".log")
    n_raw, raw = read_raw(raw_path)
    n_det, details, info = read_details(det_path)
    for path, n, what in ((det_path, n_det, "details csv"), (raw_path, n_raw, "raw csv")):
        if not os.path.exists(path):
            r["notes"].append(f"{what} missing")
        elif n == 0:
            r["notes"].append(f"{what} {'empty' if os.path.getsize(path) == 0 else 'holds no kernel'}")
        else:
            r["sources"].append(os.path.basename(path))
            if n > 1:
                r["notes"].append(f"{what}: {n} kernels profiled, the first used")
    stats, why = read_stats(stats_path, renderer)
    if stats is None:
        r["notes"].append(why)
    else:
        r["sources"].append(os.path.basename(stats_path))
    r["stats"] = stats
    r["status"] = "ok" if (n_raw or n_det) else "missing"
    if r["status"] == "missing":
        err = first_error(log_path)
        if err:
            r["notes"].append("log: " + err)
    elif stats is None:
        r["status"] = "no stats"

    r["octbench_kernel"] = str(stats.get("kernel", "")) if stats else ""
    spec = stats.get("kernel_specialised") if stats else None
    r["kernel_specialised"] = "" if spec is None else ("yes" if spec else "no")
    kname = raw.get("Kernel Name", (None, "", ""))[2] or info.get("Kernel Name", "")
    r["cuda_kernel"] = short_kernel(kname)

    vals = {}
    for key in METRICS:
        vals[key] = lookup(raw, details, key)
    r["duration_us"], note = to_microseconds(*vals["duration"])
    if note:
        r["notes"].append(note)
    for key in ("thread_inst", "warp_inst", "sm_pct", "mem_pct", "occ_achieved", "occ_theoretical", "registers"):
        r[key] = vals[key][0]
    r["threads_per_warp"] = ratio(r["thread_inst"], r["warp_inst"])
    r["sm_busy"] = ratio(vals["sm_active"][0], vals["sm_elapsed"][0])
    r["stall_family"], r["stalls"], r["stall_fmt"] = stalls(raw, details)

    r["gpu_details"] = device_name(info.get("Device"))
    r["gpu_raw"] = device_name(raw.get("device__attribute_display_name", (None, "", ""))[2])
    r["gpu_stats"] = device_name(str(stats.get("gpu", ""))) if stats else None
    r["cc"] = info.get("CC") or raw.get("CC", (None, "", ""))[2] or ""

    r["rays"], r["counters"], r["inst_per_cell"], r["inst_per_step"] = per_step(r["thread_inst"], stats)
    return r


# ---------------------------------------------------------------------------
# Writing.

def f(v, fmt):
    return "" if v is None else fmt.format(v)


def stall_texts(r):
    return [f"{k} {r['stall_fmt'].format(v)}" for k, v in r["stalls"][:3]] + [""] * (3 - min(3, len(r["stalls"])))


def csv_row(r):
    c = r["counters"]
    return [r["renderer"], r["kernel_request"], r["status"], r["octbench_kernel"], r["kernel_specialised"],
            r["cuda_kernel"], f(r["duration_us"], "{:.2f}"), f(r["thread_inst"], "{:.0f}"),
            f(r["warp_inst"], "{:.0f}"), f(r["threads_per_warp"], "{:.2f}"), f(r["sm_pct"], "{:.2f}"),
            f(r["mem_pct"], "{:.2f}"), f(r["occ_achieved"], "{:.2f}"), f(r["occ_theoretical"], "{:.2f}"),
            f(r["registers"], "{:.0f}"), f(r["sm_busy"], "{:.3f}")] + stall_texts(r) + [
            r["stall_family"], f(r["rays"], "{:.0f}"), f(c["cells_stepped"], "{:.4f}"),
            f(c["nodes_entered"], "{:.4f}"), f(c["macro_cells_visited"], "{:.4f}"), f(r["inst_per_cell"], "{:.2f}"),
            f(r["inst_per_step"], "{:.2f}"), "; ".join(r["notes"])]


def md_cell(v, fmt):
    return "-" if v is None else fmt.format(v)


def gpu_line(rows):
    for key in ("gpu_details", "gpu_raw", "gpu_stats"):
        names = sorted({r[key] for r in rows if r[key]})
        if names:
            ccs = sorted({r["cc"] for r in rows if r["cc"]})
            return ", ".join(names) + (f" (CC {', '.join(ccs)})" if ccs else "")
    return "unknown"


def frame_line(rows):
    """The volume(s) and the frame(s) of the stats: "engine.nrrd, iso 80, 512x512, L3, angle 0"."""
    volumes, frames = set(), set()
    for r in rows:
        s = r["stats"]
        if not s:
            continue
        if s.get("_volume"):
            volumes.add(os.path.basename(str(s["_volume"])))
        iso, lv, angle = number(s.get("iso")), number(s.get("macro_levels")), number(s.get("angle"))
        parts = [] if iso is None else [f"iso {iso:g}"]
        if s.get("width") is not None and s.get("height") is not None:
            parts.append(f"{s['width']}x{s['height']}")
        parts += ([] if lv is None else [f"L{lv:g}"]) + ([] if angle is None else [f"angle {angle:g}"])
        frames.add(", ".join(parts))
    if not frames:
        return "unknown (no stats)"
    return ", ".join(sorted(volumes) or ["volume not named"]) + ", " + "; ".join(sorted(frames))


def markdown(rows):
    out = ["Generated by `/usr/bin/python3 analysis/ncu_summary.py` from the Nsight Compute exports and "
           "`render --stats` files in this folder (scripts/device_sweeps.sh ncu); do not edit.",
           "",
           "# Nsight Compute: one frame per renderer and kernel",
           "",
           f"GPU: {gpu_line(rows)}. Frame: {frame_line(rows)}. One profiled launch of the timed kernel per row "
           "(the counting kernel is not profiled).",
           "",
           "| renderer | request | octbench kernel | CUDA kernel | duration us | thread inst | warp inst | "
           "threads/warp | SM % | memory % | occupancy achieved % | occupancy theoretical % | registers | "
           "SMs busy | top warp stalls | inst / cell step | inst / traversal step |",
           "|---|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|---:|"]
    for r in rows:
        if r["status"] == "missing":
            out.append(f"| {r['renderer']} | {r['kernel_request']} | {r['octbench_kernel'] or '-'} | missing |"
                       + " - |" * 13)
            continue
        st = ", ".join(t for t in stall_texts(r) if t) or "-"
        out.append(f"| {r['renderer']} | {r['kernel_request']} | {r['octbench_kernel'] or '-'} | "
                   f"{r['cuda_kernel'] or '-'} | {md_cell(r['duration_us'], '{:.2f}')} | "
                   f"{md_cell(r['thread_inst'], '{:,.0f}')} | {md_cell(r['warp_inst'], '{:,.0f}')} | "
                   f"{md_cell(r['threads_per_warp'], '{:.2f}')} | {md_cell(r['sm_pct'], '{:.2f}')} | "
                   f"{md_cell(r['mem_pct'], '{:.2f}')} | {md_cell(r['occ_achieved'], '{:.2f}')} | "
                   f"{md_cell(r['occ_theoretical'], '{:.2f}')} | {md_cell(r['registers'], '{:.0f}')} | "
                   f"{md_cell(r['sm_busy'], '{:.3f}')} | {st} | {md_cell(r['inst_per_cell'], '{:.2f}')} | "
                   f"{md_cell(r['inst_per_step'], '{:.2f}')} |")
    families = sorted({r["stall_family"] for r in rows if r["stall_family"]})
    out += ["",
            "Duration: gpu__time_duration.sum (or the details' Duration) in microseconds, whatever unit ncu wrote. "
            "Thread inst: smsp__thread_inst_executed.sum; warp inst: smsp__inst_executed.sum; threads/warp = "
            "their ratio (the average active threads per executed warp instruction). SM % and memory %: Speed Of "
            "Light's Compute (SM) Throughput and Memory Throughput. SMs busy = sm__cycles_active.avg / "
            "sm__cycles_elapsed.avg. Top warp stalls: the three largest of "
            + (", ".join(f"`{x}`" for x in families) if families else "(none profiled)")
            + " (_not_issued variants left out).",
            "",
            "Per-step figures, with rays = width x height of the stats and the per-ray means of its counters "
            "(core/render.h):",
            "",
            "- inst / cell step = thread_inst / (rays x cells_stepped)",
            "- inst / traversal step = thread_inst / (rays x (nodes_entered + macro_cells_visited + cells_stepped))",
            "",
            "thread_inst counts every instruction of the kernel, so both include ray setup and the shading of hit "
            "pixels (issue 9's definition): they are upper bounds on the cost of one step. Empty (-) where a "
            "counter is missing or zero.",
            "",
            "## Specialised (auto) against generic",
            "",
            "Ratios auto / generic (below 1: the specialised kernel is faster or executes fewer instructions).",
            "",
            "| renderer | auto kernel | generic kernel | duration | thread inst | inst / traversal step |",
            "|---|---|---|---:|---:|---:|"]
    by = {(r["renderer"], r["kernel_request"]): r for r in rows}
    for name in dict.fromkeys(r["renderer"] for r in rows):
        a, g = by.get((name, "auto")), by.get((name, "generic"))

        def pair(key):
            ok = a and g and a["status"] != "missing" and g["status"] != "missing"
            return md_cell(ratio(a[key], g[key]) if ok else None, "{:.3f}")

        ak = (a["octbench_kernel"] or "-") if a else "-"
        if a and a["kernel_specialised"] == "no":
            ak += " (auto ran the generic kernel)"
        gk = (g["octbench_kernel"] or "-") if g else "-"
        out.append(f"| {name} | {ak} | {gk} | {pair('duration_us')} | {pair('thread_inst')} | "
                   f"{pair('inst_per_step')} |")
    missing = [r for r in rows if r["status"] == "missing"]
    partial = [r for r in rows if r["status"] != "missing" and r["notes"]]
    out += ["", "## Missing runs", ""]
    out += [f"- {r['renderer']} {r['kernel_request']}: {'; '.join(r['notes'])}" for r in missing] or ["none"]
    if partial:
        out += ["", "Notes on the other runs:", ""]
        out += [f"- {r['renderer']} {r['kernel_request']} ({r['status']}): {'; '.join(r['notes'])}" for r in partial]
    out += ["", "## Sources", "", "Files read (names only), per run:", ""]
    out += [f"- {r['renderer']} {r['kernel_request']}: {', '.join(r['sources']) or 'none'}" for r in rows]
    return "\n".join(out) + "\n"


def write_outputs(out, stem, columns, csv_rows, md_text):
    """out/stem.csv (the columns, then the rows) and out/stem.md; out is created if need be."""
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, stem + ".csv"), "w", newline="") as fh:
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(columns)
        w.writerows(csv_rows)
    with open(os.path.join(out, stem + ".md"), "w") as fh:
        fh.write(md_text)


def runs_in(d):
    """(renderer, kernel) of every ncu-* file in d, in the fixed order; and whether any raw/details csv is there."""
    found, any_csv = set(), False
    for name in os.listdir(d):
        m = FILE_RE.match(name)
        if m:
            found.add(m.group("r"))
            any_csv = any_csv or name.endswith(("-raw.csv", "-details.csv"))
    order = [r for r in RENDERERS if r in found] + sorted(found - set(RENDERERS))
    return [(r, k) for r in order for k in KERNELS], any_csv


def folder_args(argv, doc, prog, what):
    """DIR and --out (default DIR) of an Nsight summary script; None (after a message) when DIR is no folder."""
    ap = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dir", help=f"folder holding {what}")
    ap.add_argument("--out", default=None, help="output directory (default: DIR)")
    a = ap.parse_args(argv)
    if not os.path.isdir(a.dir):
        print(f"{prog}: {a.dir} is not a directory", file=sys.stderr)
        return None
    return a


def main(argv=None):
    a = folder_args(argv, __doc__, "ncu_summary.py", "ncu-<renderer>-<kernel>-{raw,details}.csv and -stats.json")
    if a is None:
        return 1
    runs, any_csv = runs_in(a.dir)
    if not any_csv:
        print(f"ncu_summary.py: no ncu-*-raw.csv or ncu-*-details.csv in {a.dir} "
              "(written by scripts/device_sweeps.sh ncu)", file=sys.stderr)
        return 1
    rows = [summarise(a.dir, r, k) for r, k in runs]
    out = a.out or a.dir
    write_outputs(out, "ncu_summary", CSV_COLUMNS, [csv_row(r) for r in rows], markdown(rows))
    n_missing = sum(r["status"] == "missing" for r in rows)
    print(f"ncu_summary.py: {len(rows)} run(s), {n_missing} missing -> {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
