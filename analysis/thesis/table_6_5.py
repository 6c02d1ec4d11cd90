"""Table 6.5: fps with the top tree levels pre-cached in shared memory off and on, and the gain."""

import occupancy as occ  # analysis/occupancy.py: __init__.py puts analysis/ on sys.path
from octbench_results import TREE_CACHE_LEVELS

from .config import NEEDS, THESIS_RENDERER, standin_note, thesis_dataset
from .data import fps_grid, grid_rows
from .fmt import fcsv, ffps, fnum, fx
from .table import measured_table


def thesis_6_5(values):
    """{thesis dataset: {"fps_off", "fps_on", "gain"}} from thesis_values.json's `table_6_5` (absent: our copy of
    the thesis ends before table 6.5), and whether our copy has the table."""
    out = {}
    for v in values.get("table_6_5", {}).get("values", []):
        off, on = v.get("fps_off"), v.get("fps_on")
        out[v["dataset"]] = {"fps_off": off, "fps_on": on,
                             "gain": v.get("gain", on / off if off and on else None)}
    entry = [t for t in values.get("list_of_tables", []) if t.get("table") == "6.5"]
    return out, (entry[0] if entry else {})


def table_6_5(data, values):
    recs = data.select(vary=("precache",))
    grid = fps_grid(recs, "precache")
    t65, listed = thesis_6_5(values)
    rows, crows, used = [], [], []
    for k in grid_rows(data, grid):
        g = grid[k]
        if "off" in g and "on" in g:
            off, on = g["off"].get("fps"), g["on"].get("fps")
            depth = g["on"]["precache_depth"]
            tree_depth = g["on"].get("tree_depth")
            nodes = occ.tree_nodes(min(depth, int(tree_depth)) if tree_depth else depth) if depth is not None else None
            smem = g["on"].get("static_smem_bytes")
            if smem is not None:
                smem += g["on"].get("dynamic_smem_bytes", 0) or 0
            th_name = thesis_dataset(k[0][0]) if k[1].startswith(THESIS_RENDERER) else None
            th = t65.get(th_name) if th_name else None
            kernels = "{} → {}".format(g["off"]["kernel"], g["on"]["kernel"])
            rows.append([data.dlabel(k[0]), k[1], kernels, ffps(off), ffps(on), fx(on / off if off else None),
                         "{} ({} nodes)".format(depth, nodes) if depth is not None else "—",
                         fnum(smem), fx(th["gain"]) if th else "—"])
            crows.append([k[0][0], k[0][1], k[1], fcsv(off), fcsv(on), fcsv(on / off if off else None, 4),
                          depth if depth is not None else "", nodes if nodes is not None else "",
                          fcsv(smem, 0), g["off"]["kernel"], g["on"]["kernel"],
                          fcsv(th["fps_off"]) if th else "", fcsv(th["fps_on"]) if th else "",
                          fcsv(th["gain"], 4) if th else "", th_name if th else ""])
            used += [g["off"], g["on"]]
    notes = ["FPS with the top tree levels pre-cached in shared memory off and on (`octbench-bench --tree-caches "
             "none,shared`: each block copies the top {} levels, at most 73 nodes, into shared memory before its "
             "rays start; thesis 5.4.1: depth 3, 73 nodes, 584 B of float min/max, where ours keep the tree's own "
             "voxel type, so `shared B`, the timed kernel's static shared memory, is smaller for 8- and 16-bit "
             "data). The cache is built into the specialised opaque exact kernels only, so both rows of a pair are "
             "`kernel_request=auto` (kernel: off → on); other axes at the baseline. Depth: the JSON does not "
             "record it; {} is octbench's fixed value (core/octree.h kCachedTopLevels), nodes "
             "(8^d − 1)/7 of the scene's min(d, tree depth).".format(TREE_CACHE_LEVELS, TREE_CACHE_LEVELS),
             "The thesis' gain is beside our `{}*` rows for the stand-ins where analysis/thesis_values.json has "
             "it{}. {}".format(THESIS_RENDERER, "" if t65 or listed.get("in_our_copy", True) else
                               " (none: our copy of the thesis ends before table 6.5, p. {})".format(
                                   listed.get("table_page", "?")), standin_note())]
    return measured_table(data, used, "table_6_5_precache",
                          "Table 6.5: performance gain for tree pre-cached in shared memory", notes,
                          ["dataset", "renderer", "kernel", "off fps", "on fps", "gain", "depth", "shared B",
                           "thesis gain"], rows,
                          ["dataset", "iso", "renderer", "fps_off", "fps_on", "gain", "precache_depth",
                           "precache_nodes", "shared_bytes_on", "kernel_off", "kernel_on", "thesis_fps_off",
                           "thesis_fps_on", "thesis_gain", "thesis_dataset"], crows, NEEDS["6.5"])
