"""fps and Mrays/s against the image size."""

from .config import NEEDS
from .data import fps_grid, grid_rows
from .fmt import fcsv, ffps, fnum, noise_note
from .table import Table


def size_pixels(s):
    w, h = s.split("x")
    return int(w) * int(h)


def table_image_size(data):
    recs = data.select(vary=("size",))
    sizes = sorted({r["size"] for r in recs if r["size"]}, key=size_pixels)
    measured = len(sizes) > 1
    grid = fps_grid(recs, "size")
    cols = ["dataset", "renderer"] + ["{} fps".format(s) for s in sizes] + ["{} Mrays/s".format(s) for s in sizes]
    rows, crows = [], []
    for k in grid_rows(data, grid, 2):
        g = grid[k]
        rows.append([data.dlabel(k[0]), k[1]] + [ffps(g[s].get("fps")) if s in g else "—" for s in sizes] +
                    [fnum(g[s].get("mrays_per_s")) if s in g else "—" for s in sizes])
        for s in sizes:
            if s in g:
                crows.append([k[0][0], k[0][1], k[1], s, fcsv(g[s].get("fps")), fcsv(g[s].get("mrays_per_s"))])
    notes = ["FPS and Mrays/s against the image size, other axes at the baseline: a 512² frame is about one wave "
             "of threads on 132 SMs, so larger frames show throughput rather than the slowest rays' latency."]
    if rows and measured:
        notes.append(noise_note(recs))
    return Table("table_image_size", "Image size scaling", notes, cols, rows if measured else [],
                 ["dataset", "iso", "renderer", "size", "fps", "mrays_per_s"], crows if measured else [],
                 NEEDS["size"], data.source_lines(recs) if measured else [])
