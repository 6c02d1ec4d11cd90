"""fps with the octree in a 2D texture against linear memory (thesis 5.2.1)."""

from .config import NEEDS
from .fmt import fcsv, ffps, fpct, fx
from .table import measured_table


def index_pairs(data):
    """(dataset, renderer) -> (2D record, linear record) for the tree in a 2D texture vs linear memory."""
    recs = data.select(vary=("placement",))
    by = {}
    for r in recs:
        if r.get("fps") is not None and r["placement"]:
            by.setdefault(((r["dataset"], r["iso"]), r["renderer"]), {})[r["placement"]] = r
    out = {}
    for k, m in by.items():
        for vol in ("tex3d", "global"):
            a, b = m.get(vol + "-tex2d"), m.get(vol + "-linear")
            if a and b:
                out[(k[0], k[1], vol)] = (a, b)
    return out


def table_index(data):
    pairs = index_pairs(data)
    keys = sorted(pairs, key=lambda k: (k[2] != "tex3d", k[2], data.datasets.index(k[0]), data.renderers.index(k[1])))
    rows, crows, used = [], [], []
    for k in keys:
        a, b = pairs[k]
        ratio = a.get("fps") / b.get("fps")
        known = [x for x in (a.spread, b.spread) if x is not None]
        noise = max(known) if known else None
        rows.append([data.dlabel(k[0]), k[1], k[2], ffps(a.get("fps")), ffps(b.get("fps")), fx(ratio), fpct(noise)])
        crows.append([k[0][0], k[0][1], k[1], k[2], fcsv(a.get("fps")), fcsv(b.get("fps")), fcsv(ratio, 4),
                      fcsv(noise, 4)])
        used += [a, b]
    notes = ["FPS with the octree in a 2D CUDA-array texture (5.2.1's 2D index) against linear memory, same volume "
             "placement, other axes at the baseline; noise = the larger max/min − 1 of the two. Thesis 5.2.1: the "
             "2D index causes no performance penalty."]
    return measured_table(data, used, "internal_index_2d_vs_linear", "2D vs linear octree index", notes,
                          ["dataset", "renderer", "volume", "2D fps", "linear fps", "2D / linear", "noise"], rows,
                          ["dataset", "iso", "renderer", "volume", "fps_tex2d", "fps_linear", "ratio", "noise"], crows,
                          NEEDS["index"])
