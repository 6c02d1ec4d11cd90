"""What the thesis tables are configured by: the launch they hold fixed, our stand-ins for the thesis'
datasets, the renderer names of its variants, what octbench-bench must run to fill each table, and the
claims' verdicts."""

# The launch every table holds fixed except on the axis it varies: the
# thesis' protocol (6.1) with our defaults (README "Measured on ...").
BASELINE = {
    "macro_levels": 3,
    "block": "16x16",
    "threads": 256,
    "reg_cap": 0,  # 0 = no cap
    "placement": "tex3d-tex2d",
    "size": "512x512",
    "precache": "off",
    "schedule": "blocks",  # one thread per pixel in blocks (the thesis' launch); "persistent": tile-pulling warps
    # Issue 12's quality knobs (octbench-bench --iso-tests, --stackless-thresholds, --compositing, --shadings):
    # the thesis' tables measure the exact test, opaque, lit, at the default threshold of stackless-thesis.
    "iso_test": "exact",
    "stackless_threshold": "0.001",
    "alpha": "1",
    "shading": "lit",
}

# Our stand-ins for the thesis' datasets (table 6.1). A dataset matches when
# its name is the key or starts with key + "@" (a resampled copy, engine@1024).
# Edit here when the stand-ins change; the note under each table prints it.
STANDINS = {
    "engine": ("Engine head", "the shared engine.nrrd (256x256x128 uint8, industrial CT); `engine@1004x525x439` "
                              "is it resampled trilinearly to the thesis' Engine head dims, `engine@N` to longest "
                              "side N"),
    "cranium": ("Abdominal", "the shared cranium.nrrd (256x256x108 int16 clinical CT, the shipped CT closest to "
                             "an abdominal scan); `cranium@512x512x174` is it resampled trilinearly to the "
                             "thesis' Abdominal dims"),
}

# The thesis' accelerated renderer (chapter 5, table 6.1, 6.6) in octbench.
THESIS_RENDERER = "stackless"
# The thesis variants (3.2.1) octbench implements.
VARIANT_OF = {"fullstack": "fullstack", "parentstore": "midplanes", "skipstore": "counteronly",
              "stackless": "stackless"}

# README renderer table, "stack bytes per ray (depth 10)": used only where the
# bench JSON has no `stack_bytes_depth10` counter and no depth-10 scene.
README_STACK_BYTES_DEPTH10 = {"dda": 0, "reference": 0, "fullstack": 108, "parentstore": 45, "skipstore": 5,
                              "stackless": 0, "stackless-thesis": 0, "oracle": 0}

# What octbench-bench must be run with to fill each table.
NEEDS = {
    "6.1": "octbench-bench --levels 2,3,4,5",
    "6.2": "octbench-bench --regs 0,128,96,64,48,40,32",
    "6.3": "octbench-bench --blocks 32x1,32x2,32x4,32x8,16x16,32x16,32x32",
    "6.4": "octbench-bench --blocks 32x2,16x4,8x8,4x16 (several shapes of one size)",
    "6.5": "octbench-bench --tree-caches none,shared (the specialised opaque exact kernels only: --kernels auto, "
           "default placement, no register cap)",
    "6.6": "octbench-bench --renderers all (dda among them)",
    "size": "octbench-bench --size 512x512, --size 1024x1024, --size 2048x2048",
    "voxels": "octbench-bench --levels 2,4 (counters on)",
    "single": "octbench-bench with an octree renderer (counters on)",
    "index": "octbench-bench --placements tex3d-tex2d,tex3d-linear",
    "sm90": "octbench-bench (registers and occupancy counters)",
}

# The renderer order of every table: these first, the rest by name, these last.
FAMILY_ORDER_FIRST = ("dda", "reference")
FAMILY_ORDER_LAST = ("oracle",)

# The claims table's verdicts (claims.py; README: Verdicts).
CONFIRMED, REFUTED, CHANGED, NOT_YET, NA = ("confirmed", "refuted", "changed on modern GPUs", "not measured yet",
                                            "not measurable here")


def standin_note():
    return "Stand-ins for the thesis' datasets: " + "; ".join(
        "`{}` ↔ {} ({})".format(k, v[0], v[1]) for k, v in sorted(STANDINS.items())) + "."


def thesis_dataset(name):
    for k, v in STANDINS.items():
        if name == k or name.startswith(k + "@"):
            return v[0]
    return None
