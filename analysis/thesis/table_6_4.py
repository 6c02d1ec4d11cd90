"""Table 6.4: fps of the block shapes of one thread count."""

from .config import NEEDS
from .fmt import fcsv, ffps
from .table import measured_table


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
    return measured_table(data, used, "table_6_4_block_shapes",
                          "Table 6.4: performance for various warp (block) shapes", notes, cols, rows,
                          ["dataset", "iso", "renderer", "threads", "block", "fps"], crows, NEEDS["6.4"])
