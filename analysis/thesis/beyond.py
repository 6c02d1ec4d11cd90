"""The section of claims.md beyond the thesis (issue 32 item 4): the traversals today's renderers use against
the thesis' variants, on the card's runs in its beyond/ folder (scripts/device_sweeps.sh stages beyond and
beyondbig: one binary, one call, 16x16 blocks, L3, beam 0 and 8).

Every ratio is over the best thesis variant of the same benchmark (the fastest of fullstack, parentstore,
skipstore and stackless on that dataset, size and beam 0), then the geometric mean over the benchmarks of a
class; the beam's is FPS with --beam 8 over FPS without, same renderer and benchmark. Issue 32's targets follow,
each with its rule and a verdict (met, not met, not measured)."""

import os

import octbench_results as obr

from .fmt import geomean

THESIS = ("fullstack", "parentstore", "skipstore", "stackless")
ORDER = ("dda",) + THESIS + ("reference", "esvo", "wide")
BIG = ("engine@2048x2048x1024", "aneurism@2048")  # the 2048^3 class (resampled on the card's host)
CLASSES = (("512² shipped", False, "512x512"), ("2048² engine, aneurism", False, "2048x2048"),
           ("2048³ class 512²", True, "512x512"), ("2048³ class 2048²", True, "2048x2048"))
# NanoVDB's HDDA on engine 2048x2048x1024 (../shared/NOTES.md, peer figures): FPS at 512^2 and 2048^2, by card.
NANOVDB = {"NVIDIA H200": {"512x512": 951.0, "2048x2048": 417.0}}
MET, NOT_MET, NOT_YET = "met", "not met", "not measured"


def load(folder):
    """{(renderer, dataset, iso, size, beam): fps} of every bench JSON in folder (blocks, L3, the cell masks
    each renderer runs with in the bench), and the card's name; ({}, None) without the folder."""
    fps, cards = {}, set()
    if not os.path.isdir(folder):
        return fps, None
    for f in sorted(os.listdir(folder)):
        got = obr.load_bench(os.path.join(folder, f)) if f.endswith(".json") else None
        if not got:
            continue
        rows, ctx = got
        cards.add(str(ctx.get("gpu") or "card unknown"))
        for r in rows:
            if r.get("schedule") == "blocks" and r.get("levels") == 3 and r.get("fps"):
                fps[(r["renderer"], r["dataset"], str(r["iso"]), r["size"], int(float(r.get("beam") or 0)))] = r["fps"]
    # Runs of several cards are no one card's figures: no peer figure applies to them.
    return fps, " + ".join(sorted(cards)) or None


def benchmarks(fps, big, size):
    return sorted({(d, i) for (_, d, i, s, _) in fps if s == size and (d in BIG) == big})


def best_thesis(fps, d, i, size, beam=0):
    got = [fps[(r, d, i, size, beam)] for r in THESIS if (r, d, i, size, beam) in fps]
    return max(got) if got else None


def span(xs):
    return "{:.2f} ({:.2f}–{:.2f})".format(geomean(xs), min(xs), max(xs)) if xs else "–"


def ratios(fps, renderer, big, size):
    """Per benchmark of the class: FPS over the best thesis variant (beam 0), and beam 8 over beam 0."""
    over, beam = [], []
    for d, i in benchmarks(fps, big, size):
        b, f0, f8 = best_thesis(fps, d, i, size), fps.get((renderer, d, i, size, 0)), fps.get((renderer, d, i, size, 8))
        if b and f0:
            over.append(f0 / b)
        if f0 and f8:
            beam.append(f8 / f0)
    return over, beam


def targets(fps, card):
    """Issue 32's targets: (target, ours, verdict, rule) rows."""
    rows = []

    def verdict(ok, have):
        return NOT_YET if not have else (MET if ok else NOT_MET)

    # wide >= 1.5x the best thesis variant at 2048^2 on both 2048^3-class volumes.
    xs = [(d, fps[("wide", d, i, "2048x2048", 0)] / best_thesis(fps, d, i, "2048x2048"))
          for d, i in benchmarks(fps, True, "2048x2048")
          if ("wide", d, i, "2048x2048", 0) in fps and best_thesis(fps, d, i, "2048x2048")]
    rows.append(("wide ≥ 1.5× the best thesis variant, 2048², 2048³ class",
                 ", ".join("{} {:.2f}×".format(d, x) for d, x in xs) or "–", verdict(all(x >= 1.5 for _, x in xs), xs),
                 "FPS(wide) / the fastest of the thesis' four on each 2048³-class volume at 2048² ≥ 1.5"))
    # wide >= dda on every shipped pair but bucky at 512^2.
    xs = [(d + " " + i, fps[("wide", d, i, "512x512", 0)] / fps[("dda", d, i, "512x512", 0)])
          for d, i in benchmarks(fps, False, "512x512")
          if d != "bucky" and ("wide", d, i, "512x512", 0) in fps and ("dda", d, i, "512x512", 0) in fps]
    below = [p for p, x in xs if x < 1]
    rows.append(("wide ≥ dda at 512², every shipped pair but bucky",
                 "{} of {} pairs{}".format(len(xs) - len(below), len(xs),
                                           "; below: " + ", ".join(below) if below else "") if xs else "–",
                 verdict(not below, xs), "FPS(wide) ≥ FPS(dda) on each pair"))
    # The beam: >= 1.3x at 2048^2 on the 2048^3 class, never below 0.97x at 512^2 on the shipped volumes.
    for name, big, size, test, rule in (
            ("--beam 8 ≥ 1.3×, every exact traversal, 2048², 2048³ class", True, "2048x2048", lambda x: x >= 1.3,
             "FPS(beam 8) / FPS(beam 0) ≥ 1.3 for every renderer on each volume"),
            ("--beam 8 never below 0.97×, shipped volumes, 512²", False, "512x512", lambda x: x >= 0.97,
             "FPS(beam 8) / FPS(beam 0) ≥ 0.97 for every renderer on each pair")):
        per = {r: ratios(fps, r, big, size)[1] for r in ORDER}
        have = {r: v for r, v in per.items() if v}
        fail = sorted(r for r, v in have.items() if not all(test(x) for x in v))
        ours = "; ".join("{} {:.2f}–{:.2f}".format(r, min(v), max(v)) for r, v in have.items()) or "–"
        rows.append((name, ours, verdict(not fail, have), rule))
    # The best of everything >= 3x NanoVDB's HDDA on engine 2048x2048x1024 (the card's own peer figure).
    peer = NANOVDB.get(card or "")
    for size in ("512x512", "2048x2048"):
        got = [(f, r, b) for (r, d, i, s, b), f in fps.items() if d == BIG[0] and s == size]
        if not peer:
            ours, v = "no NanoVDB figure on this card ({})".format(card or "unknown"), NOT_YET
        elif not got:
            ours, v = "–", NOT_YET
        else:
            f, r, b = max(got)
            ours = "{} {}: {:.0f} FPS = {:.2f}× NanoVDB's {:.0f}".format(r, "beam {}".format(b) if b else "no beam",
                                                                        f, f / peer[size], peer[size])
            v = MET if f >= 3 * peer[size] else NOT_MET
        rows.append(("best ≥ 3× NanoVDB, engine 2048×2048×1024, " + size.replace("x", "×"), ours, v,
                     "the fastest renderer and beam / NanoVDB's HDDA on the same card (../shared/NOTES.md) ≥ 3"))
    return rows


def section(results_dir):
    """The markdown section claims.md ends with."""
    folder = os.path.join(results_dir, "beyond")
    fps, card = load(folder)
    out = ["## Beyond the thesis: today's traversals against the thesis' variants (issue 32)", ""]
    if not fps:
        return "\n".join(out + ["not measured yet (needs: bench JSON in this card's beyond/ folder, "
                                "`scripts/device_sweeps.sh beyond beyondbig`)", ""])
    names = sorted(f for f in os.listdir(folder) if f.endswith(".json"))
    out += ["From `beyond/` ({}; {}): 16×16 blocks, L3; `wide` with its occupancy masks, the others without. "
            "Each cell: the geometric mean (min–max) over the class's benchmarks of FPS over the fastest thesis "
            "variant (fullstack, parentstore, skipstore, stackless) of the same benchmark, beam 0; then the beam's "
            "FPS(--beam 8) / FPS(no beam) for the same renderer.".format(", ".join("`{}`".format(n) for n in names),
                                                                          card or "card unknown"), ""]
    cls = [(label, big, size) for label, big, size in CLASSES if benchmarks(fps, big, size)]
    out.append("| renderer | " + " | ".join("{0} over best thesis | {0} beam 8 / none".format(c[0]) for c in cls)
               + " |")
    out.append("|---|" + "---:|---:|" * len(cls))
    for r in ORDER:
        cells = []
        for _, big, size in cls:
            over, beam = ratios(fps, r, big, size)
            cells += [span(over), span(beam)]
        if any(c != "–" for c in cells):
            out.append("| {} | {} |".format(r, " | ".join(cells)))
    out += ["", "| target (issue 32) | ours | verdict | rule |", "|---|---|---|---|"]
    out += ["| {} | {} | {} | {} |".format(*t) for t in targets(fps, card)]
    return "\n".join(out + [""])
