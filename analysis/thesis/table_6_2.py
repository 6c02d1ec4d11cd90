"""Table 6.2: fps against the register cap, and each kernel's registers, local bytes and occupancy."""

from .config import NEEDS
from .data import fps_grid, grid_rows
from .fmt import fcsv, ffps, fnum, fpct, noise_note, reg_label, reg_order
from .table import Table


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
