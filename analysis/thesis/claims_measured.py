"""The claims' rules that read measurements: each (claim, data, ctx) -> (ours, verdict, rule)."""

import statistics

from .config import CHANGED, CONFIRMED, NOT_YET, REFUTED, THESIS_RENDERER, thesis_dataset
from .fmt import geomean
from .index_2d import index_pairs
from .single_child import single_child
from .table_6_6 import speedups
from .voxels import cell_renderer

VOXEL_TOLERANCE_POINTS = 10  # "about 70 %": within ±10 percentage points
INDEX_PENALTY_FLOOR = 0.02  # "no penalty": 2D at most max(2 %, the noise) slower than linear
GAIN_TOLERANCE = 0.10  # "up to 3.5x": best speed-up at least 90 % of it


def claim_voxels(c, data, ctx):
    reds = ctx["voxel_reds"]
    rule = "mean reduction within ±{} points of {}%; else refuted (counts do not depend on the GPU)".format(
        VOXEL_TOLERANCE_POINTS, c["value"])
    if not reds:
        return "—", NOT_YET, rule
    m = 100 * statistics.fmean(reds)
    ok = abs(m - c["value"]) <= VOXEL_TOLERANCE_POINTS
    return "{:.1f}% (mean of {} datasets, {:.1f}–{:.1f}%)".format(m, len(reds), 100 * min(reds), 100 * max(reds)), \
        CONFIRMED if ok else REFUTED, rule


def _level_order(m):
    have = sorted(m, key=lambda l: (-m[l], l))
    return " > ".join("L{}".format(l) for l in have)


def claim_level_order(c, data, ctx):
    rule = ("our {} fps ordering over levels 2, 3, 4 equals the thesis' (L2 > L3 > L4) on every stand-in (every "
            "dataset when no stand-in is measured); else changed on modern GPUs").format(THESIS_RENDERER)
    recs = data.select(vary=("macro_levels",))
    by = {}
    for r in recs:
        if r["renderer"] == THESIS_RENDERER and r["macro_levels"] in (2, 3, 4) and r.get("fps") is not None:
            by.setdefault((r["dataset"], r["iso"]), {})[r["macro_levels"]] = r.get("fps")
    by = {d: m for d, m in by.items() if len(m) == 3}
    if not by:
        return "—", NOT_YET, rule
    mapped = {d: m for d, m in by.items() if thesis_dataset(d[0])}
    use = mapped or by
    thesis = "L2 > L3 > L4"
    same = [d for d, m in use.items() if _level_order(m) == thesis]
    ours = "; ".join("{}: {}".format(data.dlabel(d), _level_order(use[d])) for d in sorted(use, key=data.datasets.index))
    ours += " ({} of {} as the thesis)".format(len(same), len(use))
    return ours, CONFIRMED if len(same) == len(use) else CHANGED, rule


def claim_macro_count(c, data, ctx):
    rule = "macro cells entered per ray rise as the levels fall (2 < 3 < 4 < 5 levels) on every dataset; else refuted"
    recs = data.select(vary=("macro_levels",))
    rend = cell_renderer(data, recs)
    by = {}
    for r in recs:
        if r["renderer"] == rend and r.get("macro_cells_entered_per_ray") is not None:
            by.setdefault((r["dataset"], r["iso"]), {})[r["macro_levels"]] = r.get("macro_cells_entered_per_ray")
    by = {d: m for d, m in by.items() if len(m) > 1}
    if not by:
        return "—", NOT_YET, rule
    ok = [d for d, m in by.items() if all(m[a] > m[b] for a, b in zip(sorted(m), sorted(m)[1:]))]
    return "{} of {} datasets".format(len(ok), len(by)), CONFIRMED if len(ok) == len(by) else REFUTED, rule


def claim_single_child(c, data, ctx):
    rule = ("{}: mean share over the measured datasets ≤ {}% and worst ≤ {}%; else refuted (a count, not a "
            "timing)").format(THESIS_RENDERER, c["value"]["average_below"], c["value"]["worst"])
    sc = single_child(data).get(THESIS_RENDERER)
    if not sc:
        return "—", NOT_YET, rule
    vals = [v[0] for v in sc.values()]
    mean, worst = 100 * statistics.fmean(vals), 100 * max(vals)
    worst_k = max(sc, key=lambda k: (sc[k][0], data.dlabel(k[0])))
    ok = mean <= c["value"]["average_below"] and worst <= c["value"]["worst"]
    return "mean {:.1f}%, worst {:.1f}% ({} L{}), {} cases".format(mean, worst, data.dlabel(worst_k[0]), worst_k[1],
                                                                   len(vals)), CONFIRMED if ok else REFUTED, rule


def claim_index(c, data, ctx):
    rule = ("geomean of 2D/linear fps ≥ 1 − max({:.0f}%, median noise) over every dataset × renderer; else changed on "
            "modern GPUs").format(100 * INDEX_PENALTY_FLOOR)
    pairs = index_pairs(data)
    if not pairs:
        return "—", NOT_YET, rule
    ratios = [a.get("fps") / b.get("fps") for a, b in pairs.values()]
    noise = [max(x for x in (a.spread, b.spread, 0.0) if x is not None) for a, b in pairs.values()]  # unknown: 0
    g = geomean(ratios)
    tol = max(INDEX_PENALTY_FLOOR, statistics.median(noise))
    return "2D/linear geomean {:.3f} ({:.3f}–{:.3f}, {} pairs)".format(g, min(ratios), max(ratios), len(ratios)), \
        CONFIRMED if g >= 1 - tol else CHANGED, rule


def claim_gain(c, data, ctx):
    rule = ("best fps({0})/fps(dda) over the datasets ≥ {1:.0f}% of {2}×; else changed on modern GPUs").format(
        THESIS_RENDERER, 100 * (1 - GAIN_TOLERANCE), c["value"])
    sp, _ = speedups(data)
    xs = {d: m[THESIS_RENDERER][1] for d, m in sp.items() if THESIS_RENDERER in m}
    if not xs:
        return "—", NOT_YET, rule
    best = max(xs, key=lambda d: (xs[d], data.dlabel(d)))
    allbest = max(((m[r][1], r, data.dlabel(d)) for d, m in sp.items() for r in m if r != "dda"), default=None)
    ours = "{}: best {:.2f}× ({}), geomean {:.2f}×".format(THESIS_RENDERER, xs[best], data.dlabel(best),
                                                            geomean(list(xs.values())))
    if allbest:
        ours += "; best of any renderer {:.2f}× ({}, {})".format(*allbest)
    return ours, CONFIRMED if xs[best] >= (1 - GAIN_TOLERANCE) * c["value"] else CHANGED, rule


def _reg_diff(data, rend):
    recs = [r for r in data.select() if r.get("registers") is not None]
    regs = {}
    for r in recs:
        regs.setdefault(r["renderer"], set()).add(int(r.get("registers")))
    if rend not in regs or THESIS_RENDERER not in regs:
        return None, None
    return max(regs[rend]) - max(regs[THESIS_RENDERER]), (max(regs[rend]), max(regs[THESIS_RENDERER]))


def claim_reg_extra(rend):
    def f(c, data, ctx):
        want = c["value"] if isinstance(c["value"], int) else c["value"]["extra"]
        rule = ("registers({}) − registers({}) at the baseline within ±1 of {}; else changed on modern GPUs (another "
                "ISA and compiler)").format(rend, THESIS_RENDERER, want)
        d, pair = _reg_diff(data, rend)
        if d is None:
            return "—", NOT_YET, rule
        return "{:+d} ({} − {})".format(d, pair[0], pair[1]), CONFIRMED if abs(d - want) <= 1 else CHANGED, rule
    return f


def claim_reg_spills(c, data, ctx):
    rule = ("at the lowest measured cap, local bytes rise and fps falls against no cap for most renderer × dataset "
            "rows; else changed on modern GPUs")
    recs = data.select(vary=("reg_cap",))
    caps = sorted({r["reg_cap"] for r in recs if r["reg_cap"]})
    if not caps:
        return "—", NOT_YET, rule
    low = caps[0]
    by = {}
    for r in recs:
        if r["reg_cap"] in (0, low):
            by.setdefault(((r["dataset"], r["iso"]), r["renderer"]), {})[r["reg_cap"]] = r
    pairs = [(m[0], m[low]) for m in by.values() if 0 in m and low in m]
    if not pairs:
        return "—", NOT_YET, rule
    spill = sum(1 for a, b in pairs if (b.get("local_bytes") or 0) > (a.get("local_bytes") or 0))
    slower = sum(1 for a, b in pairs if (b.get("fps") or 0) < (a.get("fps") or 0))
    both = sum(1 for a, b in pairs if (b.get("local_bytes") or 0) > (a.get("local_bytes") or 0)
               and (b.get("fps") or 0) < (a.get("fps") or 0))
    ours = "cap {}: more local bytes in {}, slower in {}, both in {} of {} rows".format(low, spill, slower, both,
                                                                                      len(pairs))
    return ours, CONFIRMED if both * 2 > len(pairs) else CHANGED, rule
