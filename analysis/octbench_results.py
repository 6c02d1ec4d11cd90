"""Readers for every kind of octbench output, as uniform rows. Standard library only.

    from octbench_results import load
    rows, context = load(path)

Kinds (detected from the content):
  bench   octbench-bench Google Benchmark JSON (or merge_results.py output):
          one row per repetition (run_type "iteration", no error); the axes
          come from the run's label ("renderer=dda dataset=aneurism iso=80
          levels=3 threads=256 block=16x16 reg=0 placement=tex3d-tex2d
          size=512x512"); files written before labels existed are read from
          the name's positions (fps/<renderer>/<dataset>/L3/iso80/256thr/
          16x16/reg0/tex3d-tex2d/512x512).
  render  `octbench render|run --stats` JSON: one row per renderer.
  sweep   `octbench sweep` JSON lines: one row per line.
Every row carries the axes renderer, dataset, iso (a string, as %g prints
it), levels, block, reg (as "reg0"), placement, size, schedule, kernel_request
("auto" | "generic": what --kernels asked for), kernel (the kernel that ran:
"generic" or a specialised one of core/spec.h, e.g. "opaque-exact-d7-nocount"),
specialised (bool) and tree_cache ("none" | "shared": the top tree levels in
shared memory); bench rows of renderer "auto" also chosen_renderer, with levels
the chosen L. Results written before an axis existed get its value of the
time: schedule "blocks", kernel_request and kernel "generic", tree_cache
"none" (every earlier run used the generic kernel without the cache). Plus
"fps" (bench: the repetition's mean FPS; sweep: fps_avg) where there is one,
and "raw", the record as stored. context is the bench context, or the provenance block of
the first render/sweep record.
"""

import json
import os
import sys


def _g(x):
    return f"{float(x):g}"


# The axes added after the first results, and their value in results written
# before them (octbench-bench's label has them as "key=value").
DEFAULTS = {"schedule": "blocks", "kernel_request": "generic", "kernel": "generic", "tree_cache": "none",
            "coop": "-1"}


def _from_label(label):
    kv = dict(item.split("=", 1) for item in label.split() if "=" in item)
    axes = {"renderer": kv["renderer"], "dataset": kv["dataset"], "iso": kv["iso"], "levels": int(kv["levels"]),
            "threads": kv["threads"] + "thr", "block": kv["block"], "reg": "reg" + kv["reg"],
            "placement": kv["placement"], "size": kv["size"]}
    axes.update({k: kv.get(k, v) for k, v in DEFAULTS.items()})
    if "chosen_renderer" in kv:  # renderer=auto: what its calibration chose (levels: the chosen L)
        axes["chosen_renderer"] = kv["chosen_renderer"]
    return axes


def _from_name(name):
    # The old format: the axes by position in the benchmark name.
    base = name.split("/repeats:")[0].split("/manual_time")[0].split("/")[:10]
    return {"renderer": base[1], "dataset": base[2], "levels": int(base[3][1:]), "iso": base[4][3:],
            "threads": base[5], "block": base[6], "reg": base[7], "placement": base[8], "size": base[9],
            **DEFAULTS}


def _bench(j):
    rows = []
    for b in j.get("benchmarks", []):
        if b.get("run_type", "iteration") != "iteration" or b.get("error_occurred"):
            continue
        axes = _from_label(b["label"]) if "renderer=" in b.get("label", "") else _from_name(b["name"])
        # The counter where there is one (octbench-bench: 0/1), else the kernel's name.
        spec = b.get("specialised")
        axes["specialised"] = bool(spec) if isinstance(spec, (int, float)) else axes["kernel"] != "generic"
        rows.append(dict(axes, fps=b.get("fps"), raw=b))
    return rows, j.get("context", {})


def _stem(path):
    if path.startswith("builtin:"):  # builtin:marschner-lobb[:N]
        return path.split(":")[1]
    return os.path.basename(path).split(".")[0]


def _kernel_fields(r):
    """render/sweep records: the kernel that ran (kernelChoiceJson's fields);
    they do not record the request or the cache, so a specialised kernel
    counts as asked for by `auto` and a generic one as `generic`."""
    kernel = r.get("kernel", DEFAULTS["kernel"])
    spec = bool(r.get("kernel_specialised", kernel != "generic"))
    return {"kernel": kernel, "specialised": spec,
            "kernel_request": r.get("kernel_request", "auto" if spec else "generic"),
            "tree_cache": r.get("tree_cache", DEFAULTS["tree_cache"])}


def _launch_fields(launch):
    """block, reg and schedule of a launch label ("256thr/16x16/reg0", then "/persistent" or "/spread",
    then "/treecache", then "/coopN": gpu/launch_config.h launchLabel); "-" where a CPU record has no launch."""
    parts = (launch or "-").split("/")
    reg = next((p for p in parts[2:] if p.startswith("reg")), "reg0")
    schedule = next((p for p in parts[3:] if p in ("persistent", "spread")), DEFAULTS["schedule"])
    coop = next((p[4:] for p in parts[3:] if p.startswith("coop")), DEFAULTS["coop"])  # "/coopN"
    return {"block": parts[1] if len(parts) > 1 else "-", "reg": reg, "schedule": schedule, "coop": coop}


def _render(j):
    rows = []
    for r in j["renderers"]:
        rows.append({"renderer": r["renderer"], "dataset": _stem(j["volume"]), "iso": _g(r["iso"]),
                     "levels": r["macro_levels"], **_launch_fields(r.get("launch")),
                     "placement": r.get("placement", "cpu"), "size": f"{r['width']}x{r['height']}",
                     **_kernel_fields(r), "fps": None, "raw": r})
    return rows, j.get("provenance", {})


def _sweep(lines):
    rows = []
    for r in lines:
        rows.append({"renderer": r["renderer"], "dataset": _stem(r["volume"]), "iso": _g(r["iso"]),
                     "levels": r["macro_levels"], **_launch_fields(r.get("launch")),
                     "placement": r.get("placement", r.get("device", "cpu")),
                     "size": f"{r['width']}x{r['height']}", **_kernel_fields(r), "fps": r.get("fps_avg"), "raw": r})
    return rows, (lines[0].get("provenance", {}) if lines else {})


def _truncated_bench(text):
    """The complete benchmarks of a Google Benchmark JSON file cut short (its
    run killed by a timeout: the reporter writes each run as it ends and the
    closing brackets last), as parsed JSON; None when text is not one."""
    start = text.find('"benchmarks": [')
    if not text.lstrip().startswith("{") or start < 0:
        return None
    end = text.rfind("\n    }")  # the last closed benchmark record (records sit at indent 4)
    if end < start:
        return None
    try:
        return json.loads(text[:end + 6] + "\n  ]\n}")
    except json.JSONDecodeError:
        return None


def load(path):
    """(rows, context) of one octbench output file of any kind. A bench file
    cut short is read up to its last complete benchmark, with a warning."""
    with open(path) as f:
        text = f.read()
    try:
        j = json.loads(text)
    except json.JSONDecodeError:
        j = _truncated_bench(text)
        if j is None:
            return _sweep([json.loads(line) for line in text.splitlines() if line.strip()])
        print(f"warning: {path} is cut short; read its {len(j['benchmarks'])} complete benchmark records",
              file=sys.stderr)
    if isinstance(j, dict) and "benchmarks" in j:
        return _bench(j)
    if isinstance(j, dict) and "renderers" in j:
        return _render(j)
    if isinstance(j, dict) and "key" in j:  # a one-row sweep log
        return _sweep([j])
    raise ValueError(f"{path}: not an octbench output (bench JSON, render --stats JSON or sweep JSON lines)")


def kind(path):
    """'bench', 'render' or 'sweep'."""
    with open(path) as f:
        text = f.read()
    try:
        j = json.loads(text)
    except json.JSONDecodeError:
        return "sweep"
    return "bench" if "benchmarks" in j else "render" if "renderers" in j else "sweep"
