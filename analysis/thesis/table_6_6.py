"""Table 6.6: every renderer's speed-up over dda per dataset at the baseline."""

from .config import NEEDS
from .fmt import fcsv, ffps, fx, geomean
from .table import measured_table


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
    return measured_table(data, used, "table_6_6_speedup",
                          "Table 6.6: performance gain of the accelerated isosurface renderers", notes, cols, rows,
                          ["dataset", "iso", "renderer", "fps", "speedup_over_dda"], crows, NEEDS["6.6"])
