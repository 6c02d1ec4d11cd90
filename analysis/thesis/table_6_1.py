"""Table 6.1: fps against macro-cell levels, beside the thesis' own table for the stand-ins."""

from .config import BASELINE, NEEDS, STANDINS, THESIS_RENDERER, standin_note, thesis_dataset
from .data import fps_grid, grid_rows
from .fmt import fcsv, ffps, reg_label
from .table import measured_table


def thesis_6_1(values):
    out = {}
    for v in values["table_6_1"]["values"]:
        out.setdefault(v["dataset"], {})[v["macro_levels"]] = v["fps"]
    return out


def table_6_1(data, values):
    levels = [2, 3, 4, 5]
    recs = data.select(vary=("macro_levels",))
    recs = [r for r in recs if r["macro_levels"] in levels]
    grid = fps_grid(recs, "macro_levels")
    t61 = thesis_6_1(values)
    tl = sorted({l for d in t61.values() for l in d})
    cols = ["dataset", "renderer"] + ["L{}".format(l) for l in levels] + ["fastest"] + \
        ["thesis L{}".format(l) for l in tl] + ["thesis dataset"]
    rows, crows = [], []
    for k in grid_rows(data, grid, 2):
        d, rend = k
        g = grid[k]
        th = thesis_dataset(d[0]) if rend.startswith(THESIS_RENDERER) else None
        have = {l: g[l].get("fps") for l in levels if l in g}
        fastest = "L{}".format(max(have, key=lambda l: (have[l], -l))) if len(have) > 1 else "—"
        rows.append([data.dlabel(d), rend] + [ffps(have.get(l)) for l in levels] + [fastest] +
                    [str(t61[th][l]) if th and l in t61.get(th, {}) else "—" for l in tl] + [th or "—"])
        for l in levels:
            if l in g:
                crows.append([d[0], d[1], rend, l, fcsv(g[l].get("fps")), fcsv(g[l].get("cells_stepped_per_ray"), 4),
                              fcsv(g[l].get("macro_cells_entered_per_ray"), 4), th or ""])
        if th:
            for l in tl:
                crows.append([d[0], d[1], "thesis:" + THESIS_RENDERER, l, str(t61[th][l]), "", "", th])
    if len({r["macro_levels"] for r in recs}) < 2:
        rows, crows = [], []
    thesis_md = ["The thesis' table 6.1 (GTX 280, stackless, 512x512, 360 x 1 deg, average fps):", "",
                 "| thesis dataset | dims | " + " | ".join("L{}".format(l) for l in tl) + " | our stand-in |",
                 "|---|---|" + "---|" * len(tl) + "---|"]
    dims = {v["dataset"]: "x".join(map(str, v["dims"])) for v in values["table_6_1"]["values"]}
    for th in sorted(t61):
        ours = sorted(k for k, v in STANDINS.items() if v[0] == th)
        thesis_md.append("| {} | {} | ".format(th, dims.get(th, "?")) + " | ".join(
            str(t61[th].get(l, "—")) for l in tl) + " | {} |".format(", ".join("`{}`".format(o) for o in ours) or "—"))
    notes = [
        "FPS (median of the repetitions) against macro-cell levels; all other axes at the baseline "
        "({}, {} blocks, register cap {}, {}, precache {}).".format(
            BASELINE["size"], BASELINE["block"], reg_label(BASELINE["reg_cap"]), BASELINE["placement"],
            BASELINE["precache"]),
        "The thesis' table 6.1 (GTX 280, its stackless renderer, average fps) is beside our `{}*` rows for the "
        "matching stand-ins. {}".format(THESIS_RENDERER, standin_note()),
    ]
    return measured_table(data, recs, "table_6_1_macro_levels", "Table 6.1: performance for various macro cell sizes",
                          notes, cols, rows, ["dataset", "iso", "renderer", "macro_levels", "fps",
                                              "cells_stepped_per_ray", "macro_cells_entered_per_ray", "thesis_dataset"],
                          crows, NEEDS["6.1"], "\n".join(thesis_md))
