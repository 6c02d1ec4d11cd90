"""Cells stepped per ray against macro-cell levels, and the reduction from 4 to 2 levels (thesis 6.1.1)."""

import statistics

from .config import NEEDS, THESIS_RENDERER
from .fmt import fcsv, fnum, fpct
from .table import Table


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
