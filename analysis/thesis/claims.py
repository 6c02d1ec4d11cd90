"""The claims table: each claim of thesis_values.json, ours, and a verdict by an explicit rule."""

import json
import os

from . import claims_measured as measured
from . import claims_model as model
from .config import NA
from .kernels import default_view
from .table import Table

# Each measurable claim's rule and the table it cites (its `evidence`; the rule reads that table's rows).
CLAIM_RULES = {
    "voxels_4_vs_2_levels": (measured.claim_voxels, "internal_voxels_macro_levels.md"),
    "macro_level_order": (measured.claim_level_order, "table_6_1_macro_levels.md"),
    "macro_cell_count": (measured.claim_macro_count, "table_6_1_macro_levels.csv"),
    "single_child_share": (measured.claim_single_child, "internal_single_child.md"),
    "index_2d_vs_linear": (measured.claim_index, "internal_index_2d_vs_linear.md"),
    "accelerated_gain": (measured.claim_gain, "table_6_6_speedup.md"),
    "stack_bytes_depth10": (model.claim_stack_bytes, "internal_stack_bytes.md"),
    "occupancy_stack_variants": (model.claim_occ_stacks, "occupancy_cc13.md"),
    "block_sizes_50pct": (model.claim_block_sizes, "occupancy_cc13.md"),
    "precache_depth3": (model.claim_precache, "table_6_5_precache.md"),
    "registers_parentstore_extra": (measured.claim_reg_extra("parentstore"), "occupancy_sm90.md"),
    "registers_skipstore_extra": (measured.claim_reg_extra("skipstore"), "occupancy_sm90.md"),
    "register_cap_spills": (measured.claim_reg_spills, "table_6_2_register_caps.md"),
    "tree_footprint_1024": (model.claim_footprint, "(arithmetic; tests/octree_test.cpp)"),
    "macro_cell_size": (model.claim_macro_size, "(arithmetic; --macro-levels)"),
}
# Claims octbench cannot measure, and why.
NOT_MEASURABLE = {
    "registers_common_globals": "the registers of shared globals cannot be isolated in a whole kernel",
    "main_branches": "code structure, not a measurement",
    "max_dataset_side": "a design limit of the thesis' implementation",
    "linear_texture_levels": "a limit of the thesis' 1D texture layout, which octbench does not build",
    "texture_2d_levels": "a layout limit; octbench's 2D index is tested in tests/octree_test.cpp",
    "target_volume_sizes": "the thesis' scope; our stand-ins are listed under table 6.1",
    "baseline_dda": "a definition: our baseline renderer is `dda`",
    "octree_vs_kdtree_branching": "a property of the data structures",
}


def thesis_value_str(c):
    v = c["value"]
    if v is None:
        return "qualitative"
    if isinstance(v, dict):
        return ", ".join("{} {}".format(k, json.dumps(x) if not isinstance(x, (int, float)) else x)
                         for k, x in v.items())
    if isinstance(v, list):
        return ", ".join(map(str, v))
    return str(v)


def table_claims(data, values, ctx):
    rows, crows = [], []
    json_srcs = ", ".join("`{}`".format(s) for s in sorted(data.files)) or "—"
    for c in values["claims"]:
        cid = c["id"]
        if cid in CLAIM_RULES:
            fn, evidence = CLAIM_RULES[cid]
            # The rows of the table the claim cites (the same kernel), else the generic kernel's where there are any.
            view = ctx.get("views", {}).get(os.path.splitext(evidence)[0]) or default_view(data)
            ours, verdict, rule = fn(c, view, ctx)
        else:
            evidence = "—"
            ours, verdict, rule = "—", NA, NOT_MEASURABLE.get(cid, "no rule defined")
        ev = evidence if evidence.startswith("(") or evidence == "—" else "`{}`".format(evidence)
        rows.append([cid, "{} p. {}".format(c["section"], c["page"]), "{} ({})".format(thesis_value_str(c), c["unit"]),
                     ours, verdict, rule, ev])
        crows.append([cid, c["section"], c["page"], thesis_value_str(c), c["unit"], ours, verdict, rule, evidence])
    notes = ["Each claim of analysis/thesis_values.json (its quote, page and line are there), the thesis' value, "
             "ours from the results under this folder's parent ({}), and the verdict by the rule in the `rule` "
             "column (analysis/thesis_tables.py, CLAIM_RULES). Verdicts: confirmed; refuted (a count or arithmetic "
             "that does not hold); changed on modern GPUs (a timing or compiler outcome that differs on this card); "
             "not measured yet; not measurable here.".format(json_srcs)]
    return Table("claims", "Claims of the thesis: confirmed, refuted or changed", notes,
                 ["claim", "where", "thesis", "ours", "verdict", "rule", "evidence"], rows,
                 ["claim", "section", "page", "thesis_value", "unit", "ours", "verdict", "rule", "evidence"], crows,
                 extra_md=ctx.get("beyond", ""))
