"""Which kernel's rows each table takes (octbench-bench --kernels auto,generic), and the note that says so."""

# The axes a table varies (Data.select's vary), for the kernels its rows ran;
# None: the table reads every record.
TABLE_VARY = {
    "table_6_1_macro_levels": ("macro_levels",), "table_6_2_register_caps": ("reg_cap",),
    "table_6_3_threads_per_block": ("block", "threads"), "table_6_4_block_shapes": ("block", "threads"),
    "table_6_5_precache": ("precache",), "table_6_6_speedup": (), "table_image_size": ("size",),
    "internal_voxels_macro_levels": ("macro_levels",), "internal_single_child": ("macro_levels",),
    "internal_index_2d_vs_linear": ("placement",), "internal_stack_bytes": None, "occupancy_sm90": None,
}
# The kernel request (octbench-bench --kernels) each table takes first: the
# generic kernel, so that the tables compare with every earlier result (all
# generic), except 6.5, whose pre-cache is built into the specialised kernels only.
KERNEL_PREFERENCE = {"table_6_5_precache": ("auto", "generic")}
DEFAULT_PREFERENCE = ("generic", "auto")


def kernel_note(view, stem, other):
    """The table's note on its kernel, for a folder with both requests (`other`: the request left out)."""
    vary = TABLE_VARY.get(stem)
    recs = view.records if vary is None else view.select(vary=vary)
    names = sorted({r["kernel"] for r in recs})
    if view.kernel_request == "generic":
        return ("Kernel: the generic one (`kernel_request=generic`, what every earlier result ran), so that these "
                "rows compare with them; this folder's `kernel_request=auto` rows (specialised kernels, core/spec.h) "
                "are left out (analysis/tables.py compares the two kernels).")
    note = ("Kernel: `kernel_request=auto` (the scene's specialised kernel, core/spec.h, where the curated set has "
            "one, else the generic one){}; kernels in these rows: {}.".format(
                "" if other is None else ", as no `kernel_request={}` rows measure this table".format(other),
                ", ".join("`{}`".format(n) for n in names) or "—"))
    if "generic" in names and len(names) > 1:
        note += (" Mixed: where the curated set has no kernel for the scene (another placement, a register cap, "
                 "the tree depth or voxel type; core/spec.h) the generic kernel ran, so a comparison across such "
                 "rows includes the kernels' difference.")
    return note


def on_kernel(data, stem, build):
    """build(view) for the view of the first request in the table's preference whose rows measure it (a table
    with rows and sources); else the first one. Where the folder has both requests, a note says which."""
    order = KERNEL_PREFERENCE.get(stem, DEFAULT_PREFERENCE)
    requests = data.requests
    first = None
    for req in order:
        view = data.only(req)
        out = build(view)
        t = out[0] if isinstance(out, tuple) else out
        if first is None:
            first = (view, out, t)
        if t.measured and t.sources:
            break
    else:
        view, out, t = first
    t.view = view
    if "auto" in requests and len(requests) > 1 or view.kernel_request == "auto" and view.records:
        # A request preferred to the one taken that the folder has (it measured nothing here).
        before = [q for q in order[:order.index(view.kernel_request)] if q in requests]
        t.notes.append(kernel_note(view, stem, before[0] if before else None))
    return out


def default_view(data):
    """The records of one kernel request: generic where there are any (every earlier result), else auto."""
    return data.only("generic" if "generic" in data.requests or not data.records else "auto")
