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
it), levels, block, reg (as "reg0"), placement, size (bench rows of renderer
"auto" also chosen_renderer, with levels the chosen L), plus "fps" (bench: the
repetition's mean FPS; sweep: fps_avg) where there is one, and "raw", the
record as stored. context is the bench context, or the provenance block of
the first render/sweep record.
"""

import json
import os


def _g(x):
    return f"{float(x):g}"


def _from_label(label):
    kv = dict(item.split("=", 1) for item in label.split() if "=" in item)
    axes = {"renderer": kv["renderer"], "dataset": kv["dataset"], "iso": kv["iso"], "levels": int(kv["levels"]),
            "threads": kv["threads"] + "thr", "block": kv["block"], "reg": "reg" + kv["reg"],
            "placement": kv["placement"], "size": kv["size"], "schedule": kv.get("schedule", "blocks")}
    if "chosen_renderer" in kv:  # renderer=auto: what its calibration chose (levels: the chosen L)
        axes["chosen_renderer"] = kv["chosen_renderer"]
    return axes


def _from_name(name):
    # The old format: the axes by position in the benchmark name.
    base = name.split("/repeats:")[0].split("/manual_time")[0].split("/")[:10]
    return {"renderer": base[1], "dataset": base[2], "levels": int(base[3][1:]), "iso": base[4][3:],
            "threads": base[5], "block": base[6], "reg": base[7], "placement": base[8], "size": base[9],
            "schedule": "blocks"}


def _bench(j):
    rows = []
    for b in j.get("benchmarks", []):
        if b.get("run_type", "iteration") != "iteration" or b.get("error_occurred"):
            continue
        axes = _from_label(b["label"]) if "renderer=" in b.get("label", "") else _from_name(b["name"])
        rows.append(dict(axes, fps=b.get("fps"), raw=b))
    return rows, j.get("context", {})


def _stem(path):
    if path.startswith("builtin:"):  # builtin:marschner-lobb[:N]
        return path.split(":")[1]
    return os.path.basename(path).split(".")[0]


def _render(j):
    rows = []
    for r in j["renderers"]:
        rows.append({"renderer": r["renderer"], "dataset": _stem(j["volume"]), "iso": _g(r["iso"]),
                     "levels": r["macro_levels"], "block": r.get("launch", "-/-/-").split("/")[1],
                     "reg": "reg" + r.get("launch", "-/-/reg0").split("/reg")[-1],
                     "placement": r.get("placement", "cpu"), "size": f"{r['width']}x{r['height']}",
                     "fps": None, "raw": r})
    return rows, j.get("provenance", {})


def _sweep(lines):
    rows = []
    for r in lines:
        launch = r.get("launch", "-/-/reg0")
        rows.append({"renderer": r["renderer"], "dataset": _stem(r["volume"]), "iso": _g(r["iso"]),
                     "levels": r["macro_levels"], "block": launch.split("/")[1] if "/" in launch else "-",
                     "reg": "reg" + launch.split("/reg")[-1], "placement": r.get("placement", r.get("device", "cpu")),
                     "size": f"{r['width']}x{r['height']}", "fps": r.get("fps_avg"), "raw": r})
    return rows, (lines[0].get("provenance", {}) if lines else {})


def load(path):
    """(rows, context) of one octbench output file of any kind."""
    with open(path) as f:
        text = f.read()
    try:
        j = json.loads(text)
    except json.JSONDecodeError:
        return _sweep([json.loads(line) for line in text.splitlines() if line.strip()])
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
