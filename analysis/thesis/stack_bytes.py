"""Stack bytes per ray at depth 10: the thesis', the record-layout model's and ours (thesis 3.2.1)."""

import occupancy as occ  # analysis/occupancy.py: __init__.py puts analysis/ on sys.path

from .config import README_STACK_BYTES_DEPTH10, VARIANT_OF
from .table import Table


def stack_bytes_ours(data):
    """renderer -> (bytes at depth 10, where from)."""
    out = {}
    for r in data.records:
        rend = r["renderer"]
        if r.get("stack_bytes_depth10") is not None:
            out[rend] = (int(r.get("stack_bytes_depth10")), "counter stack_bytes_depth10")
        elif rend not in out and r.get("tree_depth") == 10 and r.get("stack_bytes") is not None:
            out[rend] = (int(r.get("stack_bytes")), "counter stack_bytes at depth 10")
    for rend in data.renderers:
        if rend not in out and rend in README_STACK_BYTES_DEPTH10:
            out[rend] = (README_STACK_BYTES_DEPTH10[rend], "README constant")
    return out


def table_stack_bytes(data, values):
    ours = stack_bytes_ours(data)
    by_variant = {v: r for r, v in VARIANT_OF.items()}
    scene = {}
    for r in data.records:
        if r.get("stack_bytes") is not None and r.get("tree_depth") is not None:
            scene.setdefault(r["renderer"], set()).add((int(r.get("tree_depth")), int(r.get("stack_bytes"))))
    rows, crows = [], []
    for v in values["stack_bytes_depth10"]["values"]:
        rend = by_variant.get(v["variant"]) or v.get("octbench_renderer")
        o = ours.get(rend) if rend else None
        sc = ", ".join("{} B @ depth {}".format(b, d) for d, b in sorted(scene.get(rend, ()))) if rend else ""
        rows.append([v["thesis_name"], v["bytes"], occ.stack_bytes(v["variant"], 10), rend or "— (not built)",
                     o[0] if o else "—", o[1] if o else "—", sc or "—"])
        crows.append([v["variant"], v["bytes"], occ.stack_bytes(v["variant"], 10), rend or "", o[0] if o else "",
                      o[1] if o else "", sc])
    for rend in data.renderers:
        if rend not in VARIANT_OF:
            o = ours.get(rend)
            sc = ", ".join("{} B @ depth {}".format(b, d) for d, b in sorted(scene.get(rend, ())))
            rows.append(["(octbench only)", "—", "—", rend, o[0] if o else "—", o[1] if o else "—", sc or "—"])
            crows.append(["", "", "", rend, o[0] if o else "", o[1] if o else "", sc])
    notes = ["Stack bytes per ray at the thesis' depth 10 (3.2.1): the thesis' figure, the record-layout model "
             "(analysis/occupancy.py), and ours: the bench counter `stack_bytes_depth10` where the JSON has it, else "
             "`stack_bytes` of a depth-10 scene, else the README's renderer table (marked \"README constant\"). "
             "The last column is what the measured scenes needed."]
    srcs = data.source_lines([r for r in data.records if r.get("stack_bytes") is not None])
    return Table("internal_stack_bytes", "Stack bytes per variant at depth 10", notes,
                 ["thesis variant", "thesis B", "model B", "octbench renderer", "ours B", "ours from",
                  "measured scenes"], rows,
                 ["variant", "thesis_bytes", "model_bytes", "renderer", "ours_bytes", "ours_from", "measured_scenes"],
                 crows, None, srcs)
