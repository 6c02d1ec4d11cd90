"""Table 6.3: fps against threads per block (the fastest shape of each count)."""

from .config import NEEDS
from .data import grid_rows
from .fmt import fcsv, ffps, noise_note
from .table import Table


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
