"""The claims' rules that are arithmetic or the occupancy model (the stack bytes: the measured ones where a
variant is built): each (claim, data, ctx) -> (ours, verdict, rule)."""

import occupancy as occ  # analysis/occupancy.py: __init__.py puts analysis/ on sys.path

from .config import CONFIRMED, REFUTED, VARIANT_OF
from .stack_bytes import stack_bytes_ours


def claim_stack_bytes(c, data, ctx):
    rule = "each built variant's depth-10 bytes (see internal_stack_bytes) equal the thesis'; model for the rest"
    ours = stack_bytes_ours(data)
    parts, ok = [], True
    for variant, tb in c["value"].items():
        rend = {v: r for r, v in VARIANT_OF.items()}.get(variant)
        if rend and rend in ours:
            b = ours[rend][0]
            parts.append("{} {}".format(rend, b))
        else:
            b = occ.stack_bytes(variant, 10)
            parts.append("{} {} (model)".format(variant, b))
        ok = ok and b == tb
    return " / ".join(parts), CONFIRMED if ok else REFUTED, rule


def claim_occ_stacks(c, data, ctx):
    rule = "the CC 1.3 model at 64 threads, printed as the thesis prints (halves up), equals every figure"
    rows = {r["variant"]: r for r in occ.chapter3_rows()}
    got = {v: occ.thesis_round(rows[v]["occupancy"]) for v in c["value"]}
    ok = all(got[v] == c["value"][v] for v in c["value"])
    return " / ".join("{}".format(got[v]) for v in c["value"]) + " % (model)", CONFIRMED if ok else REFUTED, rule


def claim_block_sizes(c, data, ctx):
    rule = ("the block sizes (multiples of 32 up to 512) at which the CC 1.3 model (R·ceil(T,32) rule, 32 registers) "
            "reaches ≥ 46.875% (the thesis' \"50 %\" rounds 96 threads' 46.9% up) are exactly {}; else refuted").format(
        ", ".join(map(str, c["value"])))
    found = [r["threads"] for r in occ.budget_rows() if r["sm_13-thesis"]["occupancy"] >= 0.46875 - 1e-12]
    extra = [t for t in found if t not in c["value"]]
    missing = [t for t in c["value"] if t not in found]
    ours = ", ".join(map(str, found)) + " (model)"
    return ours, CONFIRMED if not extra and not missing else REFUTED, rule


def claim_precache(c, data, ctx):
    rule = "(8^d − 1)/7 nodes × 2 floats at d = 3 equals the thesis' nodes and bytes; the measured gain is table 6.5"
    d = c["value"]["depth"]
    n, b = occ.tree_nodes(d), occ.precache_bytes(d)
    ok = n == c["value"]["nodes"] and b == c["value"]["bytes"]
    gains = [float(r[5]) for r in ctx["t65"].csv_rows if r[5] != ""]
    if not gains:
        gain = "not measured yet"
    elif len(gains) == 1:
        gain = "{:.2f}× (1 pair, table 6.5)".format(gains[0])
    else:
        gain = "{:.2f}–{:.2f}× over {} pairs (table 6.5)".format(min(gains), max(gains), len(gains))
    ours = "{} nodes, {} B (arithmetic); gain: {}".format(n, b, gain)
    return ours, CONFIRMED if ok else REFUTED, rule


def claim_footprint(c, data, ctx):
    rule = "5.2's formula 2 × (8^(11−L+1) − 1)/7 bytes for 8-bit 1024³ (11 levels): L = 3 exact, L = 2 within 5% of 290 MB"
    b3 = 2 * occ.tree_nodes(11 - 3 + 1)
    b2 = 2 * occ.tree_nodes(11 - 2 + 1)
    mb2 = b2 / 2 ** 20
    ok = b3 == c["value"]["levels3_bytes"] and abs(mb2 / c["value"]["levels2_mb_approx"] - 1) <= 0.05
    return "{} B; L2 {:.0f} MiB (arithmetic)".format(b3, mb2), CONFIRMED if ok else REFUTED, rule


def claim_macro_size(c, data, ctx):
    rule = "side = 2^(levels − 1) voxels at 3 levels"
    return "{} voxels".format(2 ** (3 - 1)), CONFIRMED if 2 ** (3 - 1) == c["value"]["levels3_side"] else REFUTED, rule
