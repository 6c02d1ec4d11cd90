"""The records every table reads (octbench_results.load_records), with their shared orders and labels."""

import copy

from .config import BASELINE, FAMILY_ORDER_FIRST, FAMILY_ORDER_LAST


def renderer_order(names):
    names = sorted(set(names))
    first = [n for n in FAMILY_ORDER_FIRST if n in names]
    last = [n for n in FAMILY_ORDER_LAST if n in names]
    return first + [n for n in names if n not in first and n not in last] + last


class Data:
    """All records, with the orders and labels every table shares."""

    def __init__(self, records, files):
        self.records, self.files = records, files
        self.renderers = renderer_order(r["renderer"] for r in records)
        isos = {}
        for r in records:
            isos.setdefault(r["dataset"], set()).add(r["iso"])
        self.multi_iso = {d for d, s in isos.items() if len(s) > 1}
        self.datasets = sorted({(r["dataset"], r["iso"]) for r in records}, key=lambda d: (d[0], _isokey(d[1])))

    @property
    def requests(self):
        """The kernel requests (octbench-bench --kernels) of the records: {"generic"} for earlier results."""
        return {r["kernel_request"] for r in self.records}

    def only(self, request):
        """The records of one kernel request; orders and labels stay those of every record."""
        v = copy.copy(self)
        v.records = [r for r in self.records if r["kernel_request"] == request]
        v.kernel_request = request
        return v

    def dlabel(self, d):
        name, iso = d
        return "{} {}".format(name, iso) if name in self.multi_iso and iso != "" else name

    def select(self, vary=(), **fixed):
        """Records at the baseline on every axis but `vary`, and equal to `fixed`."""
        out = []
        for r in self.records:
            ok = True
            for axis, base in BASELINE.items():
                if axis in vary or axis in fixed:
                    continue
                v = r[axis]
                if v is not None and v != base:
                    ok = False
                    break
            if ok and all(r[k] == v for k, v in fixed.items()):
                out.append(r)
        return out

    def source_lines(self, recs):
        srcs = sorted({r.src for r in recs})
        lines = []
        for s in srcs:
            c = self.files.get(s, {})
            sha = str(c.get("octbench_git_sha", "?"))[:7]
            dirty = {"0": "clean", "1": "dirty"}.get(str(c.get("octbench_git_dirty")), "dirty flag unknown")
            reps = sorted({r.reps for r in recs if r.src == s})
            lines.append("Source: `{}` — {} (CC {}, {} SMs), driver {}, octbench commit {} ({}), {}; "
                         "{} repetition(s) per benchmark, median.".format(
                             s, c.get("gpu", "?"), c.get("gpu_cc", "?"), c.get("gpu_sm_count", "?"),
                             c.get("cuda_driver", "?"), sha, dirty, c.get("octbench_protocol", "protocol unknown"),
                             "/".join(str(x) for x in reps)))
        return lines


def _isokey(iso):
    try:
        return (0, float(iso))
    except ValueError:
        return (1, iso)


def fps_grid(recs, axis):
    """{(dataset, renderer): {axis value: record}}."""
    g = {}
    for r in recs:
        if r.get("fps") is None:
            continue
        g.setdefault(((r["dataset"], r["iso"]), r["renderer"]), {})[r[axis]] = r
    return g


def grid_rows(data, grid, min_values=1):
    """The grid's (dataset, renderer) keys in table order; with min_values=2, only those measured at two or more
    values of the table's axis (a row at the baseline alone, e.g. from bench-L3.json, says nothing of the axis)."""
    keys = sorted((k for k in grid if len(grid[k]) >= min_values),
                  key=lambda k: (data.datasets.index(k[0]), data.renderers.index(k[1])))
    return keys
