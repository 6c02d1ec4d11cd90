#!/usr/bin/env python3
"""Where a kernel's instructions and stalls are, per SASS instruction (issue 31 item 3).

    analysis/sass_profile.py SOURCE.csv[.xz]... [--top 12] [--runs N] [--out FILE.md]

SOURCE.csv is Nsight Compute's source page of one profiled kernel, as
scripts/device_sweeps.sh's stage `sass` writes it (`ncu -i R.ncu-rep --csv
--page source --print-source sass`): a row of the kernel's name, a header
row, then one row per SASS instruction with its address, its text, "Warp
Stall Sampling (All Samples)", "Instructions Executed" (warp level) and
"Thread Instructions Executed". The renderer is taken from the file name
(sass-<renderer>.csv, as the stage names them).

Printed per file, as a markdown table row: warp and thread instructions, the
lanes active per warp instruction (thread / warp), stall samples, and the
share of warp instructions and of stall samples that are control flow (BRA,
BSSY, BSYNC, BREAK, BMOV, PLOP3: branches, their reconvergence barriers and
the predicate logic of short-circuit conditions). Then per file the opcodes
(the mnemonic before its first '.') that hold the most warp instructions and
the most stall samples (--top), and with --runs N the N straight runs of
instructions (consecutive addresses executed equally often, as a basic
block is) that hold the most stall samples: where a step's cycles go.
Standard library only.
"""

import argparse
import collections
import csv
import io
import lzma
import os
import re
import sys

CONTROL = ("BRA", "BSSY", "BSYNC", "BREAK", "BMOV", "PLOP3")
STALLS = "Warp Stall Sampling (All Samples)"
WARP = "Instructions Executed"
THREAD = "Thread Instructions Executed"


def read_text(path):
    opener = lzma.open if path.endswith(".xz") else open
    with opener(path, "rt", newline="") as f:
        return f.read()


def number(s):
    s = (s or "").replace(",", "").strip()
    return int(float(s)) if s else 0


def opcode(text):
    """The mnemonic of a SASS line, predicate guard left off: '@!P1 BRA 0x..' -> 'BRA'."""
    m = re.match(r"\s*(?:@!?U?P[T0-9]+\s+)?([A-Z][A-Z0-9_]*)", text)
    return m.group(1) if m else ""


def load(path):
    """(kernel name, [instruction dicts in address order]) of one source page."""
    rows = list(csv.reader(io.StringIO(read_text(path))))
    if len(rows) < 2 or not rows[0] or rows[0][0] != "Kernel Name":
        raise ValueError("%s: not an Nsight Compute source page (no 'Kernel Name' row first)" % path)
    kernel = rows[0][1] if len(rows[0]) > 1 else ""
    header = rows[1]
    for col in ("Address", "Source", STALLS, WARP, THREAD):
        if col not in header:
            raise ValueError("%s: no column '%s'" % (path, col))
    out = []
    for r in rows[2:]:
        if len(r) < len(header):
            continue
        d = dict(zip(header, r))
        out.append({"address": int(d["Address"], 16), "text": d["Source"].strip(), "op": opcode(d["Source"]),
                    "warp": number(d[WARP]), "thread": number(d[THREAD]), "stalls": number(d[STALLS])})
    if not out:
        raise ValueError("%s: no instruction rows" % path)
    return kernel, out


def renderer_of(path):
    name = os.path.basename(path)
    m = re.match(r"sass-(.+?)\.csv(\.xz)?$", name)
    return m.group(1) if m else name


def summary(instrs):
    warp = sum(i["warp"] for i in instrs)
    thread = sum(i["thread"] for i in instrs)
    stalls = sum(i["stalls"] for i in instrs)
    cw = sum(i["warp"] for i in instrs if i["op"] in CONTROL)
    cs = sum(i["stalls"] for i in instrs if i["op"] in CONTROL)
    return {"warp": warp, "thread": thread, "stalls": stalls, "lanes": thread / warp if warp else 0.0,
            "control_warp": cw / warp if warp else 0.0, "control_stalls": cs / stalls if stalls else 0.0}


def top_opcodes(instrs, key, n):
    c = collections.Counter()
    for i in instrs:
        c[i["op"]] += i[key]
    total = sum(c.values()) or 1
    return [(op, v / total) for op, v in c.most_common(n)]


def runs(instrs):
    """Straight runs: consecutive instructions executed equally often (a new run at every BSYNC, a
    reconvergence point). Each: first address, length, executions, stall samples, opcodes."""
    out = []
    for i in instrs:
        cur = out[-1] if out else None
        if cur and cur["warp"] == i["warp"] and i["op"] != "BSYNC":
            cur["n"] += 1
            cur["stalls"] += i["stalls"]
            cur["ops"].append(i["op"])
        else:
            out.append({"address": i["address"], "n": 1, "warp": i["warp"], "stalls": i["stalls"], "ops": [i["op"]]})
    return out


def report(paths, top, nruns):
    lines = ["| renderer | warp inst | thread inst | lanes / warp inst | stall samples | control flow, warp inst | "
             "control flow, stall samples |", "|---|---:|---:|---:|---:|---:|---:|"]
    details = []
    for p in paths:
        kernel, instrs = load(p)
        s = summary(instrs)
        r = renderer_of(p)
        lines.append("| %s | %d | %d | %.1f | %d | %.1f%% | %.1f%% |" % (
            r, s["warp"], s["thread"], s["lanes"], s["stalls"], 100 * s["control_warp"], 100 * s["control_stalls"]))
        details.append("")
        details.append("%s (%s): %d SASS instructions" % (r, kernel[:120], len(instrs)))
        details.append("  by warp instructions: " + ", ".join("%s %.1f%%" % (o, 100 * f)
                                                           for o, f in top_opcodes(instrs, "warp", top)))
        details.append("  by stall samples:     " + ", ".join("%s %.1f%%" % (o, 100 * f)
                                                           for o, f in top_opcodes(instrs, "stalls", top)))
        if nruns:
            base = instrs[0]["address"]
            total = s["stalls"] or 1
            for run in sorted(runs(instrs), key=lambda x: -x["stalls"])[:nruns]:
                details.append("  run +0x%05x: %3d instructions x %d, %.1f%% of the samples: %s" % (
                    run["address"] - base, run["n"], run["warp"], 100 * run["stalls"] / total,
                    " ".join(run["ops"][:12]) + (" ..." if run["n"] > 12 else "")))
    return "\n".join(lines + details) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("sources", nargs="+", help="Nsight source pages (sass-<renderer>.csv, or .csv.xz)")
    ap.add_argument("--top", type=int, default=12, help="opcodes listed per file (default 12)")
    ap.add_argument("--runs", type=int, default=0, help="straight runs with the most stall samples, per file")
    ap.add_argument("--out", help="write the report here too")
    a = ap.parse_args(argv)
    try:
        text = report(a.sources, a.top, a.runs)
    except (OSError, ValueError) as e:
        print("sass_profile: %s" % e, file=sys.stderr)
        return 1
    sys.stdout.write(text)
    if a.out:
        with open(a.out, "w") as f:
            f.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
