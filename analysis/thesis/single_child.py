"""The share of node intersections where the ray crosses one child only (thesis 4.4)."""

import statistics

from .config import NEEDS
from .fmt import fcsv, fpct
from .table import Table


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
