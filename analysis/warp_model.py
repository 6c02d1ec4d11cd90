#!/usr/bin/env python3
"""What a warp of 32 rays pays for a traversal's loop structure: a SIMT model.

    analysis/warp_model.py STEPS.txt [--tile 8x4] [--costs leaf=60,node=200,...] [--timeline TILES.csv]
                           [--coop B,B,...]
    analysis/warp_model.py STEPS.txt... --together PROBE.json   (the probe's slowest warps: frame, alone, model)

STEPS.txt is what `octbench steps` writes: per pixel its sequence of steps,
m / M a leaf test that excludes / admits the isovalue, n an inner node's
test, E / N a cell whose corner range excludes / holds it, e a cell an occupancy mask steps over
without reading its corners (--cell-masks on; core/cell_mask.h) (N: the exact test
runs). A hit ray's last N is its hit, where the exact test's root search
runs; the model charges the search there only (see the costs below). A warp is a tile of pixels (8x4: the persistent schedule's; 16x2: a
warp of a 16x16 block), or with --tile spread the spread schedule's 32
pixels ceil(pixels / 32) apart in raster order (gpu/launch_config.h). Its lanes execute in lockstep; an iteration costs the
sum of the kinds of work its active lanes need, each kind once (a diverged
branch runs once for all the lanes that take it). Two loop structures:

  nested  the traversal's loop steps (m, M, n) in lockstep; after a step
          that enters a leaf (M), the leaf's cells are walked in a loop of
          their own, which runs until the lane with the most cells is done
          while the other lanes wait (core/render.h before 86d7e50)
  flat    one loop: each iteration is the next step of every active lane,
          a traversal step or one cell (core/render.h since 86d7e50)
  merged  the flat loop with one walker for both grids (84f2ae8's
          reference): an iteration's leaf tests, cell steps and masked
          steps are one step of the same code, so it pays the dearest of
          them, times 1 + mix (default 0.1: the fetches that differ) where
          more than one is present. That loop measured 0.84 of the nested
          one and was reverted; its longest warps matched the flat model
          (results/nvidia-h200/baseline/certain-303f5a4/): the GPU did not
          run the lanes' different steps together

Costs, in instructions per lane-step kind (--costs; the defaults are rough
figures for the exact kernels, to be replaced by measured ones):
leaf=60 a leaf test with its walker's advance, node=200 an inner node's step,
enter=120 entering a leaf's cell walk, cell=90 a cell step, exact=100 the
exact test's cubic and no-root proof on top of a cell step (N), search=200
the root search on top of that (extrema, four evaluations; the probe's T - t) at a
hit ray's last N (since 303f5a4 a crossing certain from its cell's ends leaves its search to the walk's end,
core/render.h finishHit, so the probe puts it in H and this cost falls to what the uncertain hits still pay), ray=900 ray setup, and the hit's refinement and shading once the
walk has ended (core/render.h finishHit; the probe's B + H), for a warp with any step,
idle=100 a warp whose rays take none, lane=0 per lane of an iteration that
reads its cell's corners (E, N: a warp's texel reads grow with its reading
lanes; about 10 cycles on an H200, results/nvidia-h200/warps/), skip=30 a
masked cell step (e: the DDA step and a bit test; no fetch, so an iteration
of e steps only waits on nothing). mix=0.1 the merged model's surcharge on an iteration
whose lanes take different step kinds. The search is charged at hits only
because the proof (core/isosurface.h provablyNoRoot) rules out nearly every
other cell: counted on the CPU at 13a22b8 (reference, 512x512, angle 0, the
11 shared pairs), 28,567-161,648 exact tests per pair, of which every search
but 0-125 per pair found a root. The model ignores
memory latency, occupancy and scheduling (but see --frame); what it is good for is the ratio
of two loop structures, and which warps are slowest and why.

  coop    cooperative slow rays (core/coop.h, --coop BUDGETS): the nested
          model of each lane's steps up to its (B+1)-th leaf entry (M): the
          alone phase; then the warp's k deferred rays, each by a group of G
          lanes (32 for one ray, 16 for two, ..., 1 from 17 on): the group
          repeats the ray's traversal steps in lockstep (one lane's cost),
          skips the cells of its first B leaves, and walks the rest in batches
          of 2, 4, ... up to G leaves side by side (the longest walk of the
          batch, its kinds per cell index), until the batch that holds the hit. The groups of a
          warp are lanes of one nested model; share=40 per batch (ballot and
          shuffles), ray=900 again for the phase. The steps file stops at the
          hit, but the kernel fills the hit's batch first: the leaves it would
          meet past the hit are modelled as the batch's own leaves again (its
          traversal steps and cells, no search).

Printed per model: the slowest warp (its tile and how many iterations held
each kind), the 99th percentile, the mean, the sum over warps, and the
slowest lone ray (its own steps, no other lane); then flat / nested and merged / nested. With
--timeline (a `render --tile-times` CSV of the same view and renderer: the
persistent schedule's 8x4 tiles, or a blocks launch's warps with --tile
16x2 for 16x16 blocks), the nested model's warp costs against the measured
warp durations: Pearson and Spearman correlation over the warps both have,
and the slowest five of each. Standard library only.

Frame time (--frame STEPS... [--sms 132 --warps-per-sm 16 --issue 4 --latency L --hide K --clock 1.98]):
each steps file's frame on a model GPU, in the blocks schedule (16x16 blocks of 8 warps of 16x2
pixels, launch order = raster order of blocks, warp i of a block its rows 2i, 2i+1) and the spread
schedule (block b holds spread warps 8b..8b+7, as warps() numbers them). A warp is its flat-loop
cost C (instructions, the costs above) and its dependent fetches F: the iterations in which some
active lane waits on a fetch issued in that iteration (fetches(): every step before the cell
read-ahead of f8a1011; since then an iteration of cells that each follow a cell was fetched one
iteration ahead and waits only for the stall less that iteration's work). A warp on an SM with r
warps resident needs D(r) = C / rate + F * stall + sum over its read-ahead iterations of
max(0, stall - previous iteration's cost / rate) cycles, rate = min(1, issue / r), stall = latency *
max(0, 1 - (r - 1) / hide): it issues at most one instruction a cycle and the SM `issue`,
shared; a fetch stalls it for `latency` cycles less what the other resident warps hide. It progresses
1 / D(r) of itself per cycle while r holds (processor sharing, r changes as warps end). Blocks go to
the SMs in launch order, warps-per-sm / 8 at a time per SM, the next to the SM where a block's last
warp ended first. Printed per file: frame time (us at --clock GHz), longest warp, sm_busy (as
harness/record/tile_times.h), for blocks and spread with read-ahead and blocks without; the spread/blocks
FPS ratio and the read-ahead's (with / without, blocks). --bench bench-sched.json (octbench-bench JSON,
read by octbench_results.py) and --readahead compare.md (compare_runs' table, new / base) give the
measured ratios and the model's error (predicted / measured - 1); --fit LATENCIES:HIDES picks the
grid point with the least largest |error| over the spread/blocks ratios of the --fit-on dataset and
reports in- and out-of-sample errors separately.
"""

import argparse
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from octbench_results import load_bench  # noqa: E402

DEFAULT_COSTS = dict(leaf=60, node=200, enter=120, cell=90, exact=100, search=200, ray=900, idle=100, share=40,
                     skip=30, lane=0, mix=0.1)
FETCHING = set("EN") | {"H"}  # lane steps that read a cell's corners (`lane`: their cost per lane and iteration)
TRAVERSAL = set("mMn")
SEARCH = "H"  # internal: the hit cell of a hit ray (an N whose root search runs)
MASKED = "e"  # a cell an occupancy mask steps over: no corner fetch (core/cell_mask.h)
CELLS = set("EN") | {MASKED}
KINDS = ("leaf", "node", "enter", "cell", "exact", "search", "share", "skip")


def parse_costs(s):
    costs = dict(DEFAULT_COSTS)
    for item in filter(None, s.split(",")):
        key, _, value = item.partition("=")
        if key not in costs or not value:
            raise ValueError("--costs: expected KEY=NUMBER with KEY one of %s, got '%s'" % (", ".join(costs), item))
        costs[key] = float(value)
    return costs


# How many probe stamps each cost of warp_model_costs nets (harness/record/probe_report.h): leaf m, node n, cell
# E, skip e one each; enter M - m and search T - t none; exact N + t - E one; ray B + H two.
STAMPS_PER_COST = dict(leaf=1, node=1, cell=1, skip=1, enter=0, search=0, exact=1, ray=2)


def stamp_excess(renderer_probe):
    """Cycles per event the probe's stamps still add after its subtraction (negative: it subtracted too much):
    the median over its slowest warps of (the slowest ray stamped - the same ray unstamped, as a warp of 32 copies
    of itself) / its events; None for a probe without the unstamped rays."""
    xs = [(w["slowest_ray_alone_cycles"] - w["slowest_ray_unstamped_cycles"]) / w["slowest_ray_events"]
          for w in renderer_probe.get("slowest_warps", [])
          if w.get("slowest_ray_unstamped_cycles") and w.get("slowest_ray_events")]
    return statistics.median(xs) if xs else None


def probe_costs(probe_path, steps_path, overrides=""):
    """The costs of the steps file's renderer as `octbench probe` measured them (cycles per event kind), less the
    stamps' excess per event where the probe measured it (stamp_excess), with --costs' KEY=NUMBER items on top;
    idle = a ray's setup."""
    import json
    with open(probe_path) as f:
        probe = json.load(f)
    renderer = steps_header(steps_path)[2]
    for r in probe.get("renderers", []):
        if r.get("renderer") == renderer:
            costs = parse_costs(r["warp_model_costs"])
            excess = stamp_excess(r)
            if excess is not None:
                for k, n in STAMPS_PER_COST.items():
                    if n and costs[k] > 0:  # a kind the renderer has: its cost less its stamps' excess
                        costs[k] = max(0.0, costs[k] - n * excess)
            costs["idle"] = costs["ray"]
            for item in filter(None, overrides.split(",")):
                key, _, value = item.partition("=")
                costs[key] = float(value)
            return costs
    raise ValueError("%s: no probe of renderer %s" % (probe_path, renderer))


def load(path):
    """{(x, y): steps string or ''}, and the image size."""
    rays, w, h = {}, 0, 0
    with open(path) as f:
        for n, line in enumerate(f, 1):
            if line.startswith("#") or not line.strip():
                continue
            parts = line.split()
            if len(parts) != 4 or parts[2] not in ("0", "1"):
                raise ValueError("%s:%d: expected 'x y hit steps', got %r" % (path, n, line.rstrip()))
            x, y, steps = int(parts[0]), int(parts[1]), parts[3]
            if steps != "-" and set(steps) - TRAVERSAL - CELLS:
                raise ValueError("%s:%d: unknown step kinds %s" % (path, n, "".join(sorted(set(steps) - TRAVERSAL - CELLS))))
            if steps != "-" and steps[0] in CELLS and set(steps) & TRAVERSAL:
                raise ValueError("%s:%d: cells before the first traversal step" % (path, n))
            if steps == "-":
                steps = ""
            elif parts[2] == "1" and steps[-1] == "N":
                steps = steps[:-1] + SEARCH  # the hit: the one cell whose search runs
            rays[(x, y)] = steps
            w, h = max(w, x + 1), max(h, y + 1)
    if not rays:
        raise ValueError("%s: no pixels" % path)
    return rays, w, h


def kinds(active):
    """The kinds of work a set of lane steps needs."""
    need = set()
    for s in active:  # one step each; "" (a dda ray's traversal step) needs nothing
        if s in ("m", "M"):
            need.add("leaf")
        if s == "M":
            need.add("enter")
        if s == "n":
            need.add("node")
        if s in ("E", "N", SEARCH):
            need.add("cell")
        if s == MASKED:
            need.add("skip")
        if s in ("N", SEARCH):
            need.add("exact")
        if s == SEARCH:
            need.add("search")
    return need


STEP_KINDS = ("leaf", "cell", "skip")  # what the merged loop's one walker step is (see merged())


def iteration(active, costs, tally, cells=True, merge=False):
    """The cost of one lockstep iteration whose active lanes take the steps `active` (each kind of work once;
    with `cells`, `lane` per lane that reads its corners); counts its kinds in tally. With `merge`, the step
    kinds present (STEP_KINDS) are one step: the dearest of them, times 1 + mix where more than one is present."""
    cost = 0
    need = kinds(active)
    for k in need:
        tally[k] += 1
        if not (merge and k in STEP_KINDS):
            cost += costs[k]
    if merge:
        steps = [costs[k] for k in STEP_KINDS if k in need]
        if steps:
            cost += max(steps) * (1 + costs.get("mix", 0) if len(steps) > 1 else 1)
    if cells:
        cost += costs.get("lane", 0) * sum(1 for a in active if a in FETCHING)
    return cost


def flat(lanes, costs, merge=False):
    """Cost and per-kind iteration counts of one warp, one loop."""
    lanes = [s for s in lanes if s]
    tally = dict.fromkeys(KINDS, 0)
    if not lanes:
        return costs["idle"], tally
    cost = costs["ray"]
    for j in range(max(len(s) for s in lanes)):
        cost += iteration([s[j] for s in lanes if j < len(s)], costs, tally, merge=merge)
    return cost, tally


def merged(lanes, costs):
    """The flat loop with one walker for every grid (84f2ae8's reference, reverted): a lane's leaf test and
    another's cell step are one step of the same code, whose fetches differ."""
    return flat(lanes, costs, merge=True)


def split(steps):
    """A ray's steps as [(traversal step, cells after it)]; a dda ray (cells only) is one cell loop
    after no traversal step ("")."""
    if steps and steps[0] not in TRAVERSAL:
        return [("", steps)]
    groups = []
    for s in steps:
        if s in TRAVERSAL:
            groups.append([s, ""])
        else:
            groups[-1][1] += s
    return [tuple(g) for g in groups]


def nested(lanes, costs):
    """Cost and per-kind iteration counts of one warp, cell loops nested in the traversal's loop."""
    lanes = [split(s) for s in lanes if s]
    tally = dict.fromkeys(KINDS, 0)
    if not lanes:
        return costs["idle"], tally
    cost = costs["ray"]
    for i in range(max(len(g) for g in lanes)):
        steps = [g[i] for g in lanes if i < len(g)]
        cost += iteration([s for s, _ in steps], costs, tally, cells=False)
        walks = [cells for s, cells in steps if cells]
        for j in range(max((len(c) for c in walks), default=0)):
            cost += iteration([c[j] for c in walks if j < len(c)], costs, tally)
    return cost, tally


def group_lanes(deferred):
    """Lanes per deferred ray when `deferred` rays of a warp are (core/coop.h coopGroupLanes)."""
    g = 32
    while g > 1 and deferred * g > 32:
        g //= 2
    return g


def alone_prefix(steps, budget):
    """A ray's steps in the alone phase, and whether it is deferred: everything up to its (budget+1)-th
    leaf entry M, which it tests but does not walk."""
    met = 0
    for i, s in enumerate(steps):
        if s == "M":
            met += 1
            if met == budget + 1:
                return steps[:i + 1], True
    return steps, False


FIRST_BATCH = 2  # core/coop.h kCoopFirstBatch


def shared_program(steps, budget, size, first=FIRST_BATCH):
    """A deferred ray's shared phase as [(traversal step, [cells of each lane's leaf] or None)]: the
    group's lockstep traversal steps, a batch's walks after the step that fills it (or ends the ray).
    Batches hold `first` leaves, then twice as many, ... up to `size` (core/coop.h)."""
    groups = split(steps)
    limit = min(first, size)
    prog, batch, segs, met = [], [], [], 0
    seg = []  # the traversal steps since the last M, for padding the hit's batch
    for s, cells in groups:
        seg.append(s)
        prog.append([s, None])
        if s != "M":
            continue
        met += 1
        if met <= budget:
            seg = []
            continue
        batch.append(cells)
        segs.append((seg, cells))
        seg = []
        if len(batch) == limit:
            prog[-1][1] = batch
            if SEARCH in "".join(batch):
                return prog
            batch, segs = [], []
            limit = min(2 * limit, size)
    if batch:  # the hit's (or the ray's last) batch, filled as the kernel fills it
        i = 0
        while len(batch) < limit and SEARCH in "".join(batch):
            pre, cells = segs[i % len(segs)]
            for s in pre[:-1]:
                prog.append([s, None])
            batch.append(cells.replace(SEARCH, "N"))
            prog.append(["M", None])
            i += 1
        prog[-1][1] = batch
    return prog


def coop(lanes, costs, budget):
    """Cost and per-kind iteration counts of one warp of the cooperative kernel at `budget`."""
    alone = [alone_prefix(s, budget) for s in lanes]
    cost, tally = nested([p for p, _ in alone], costs)
    late = [s for s, (_, d) in zip(lanes, alone) if d]
    if not late:
        return cost, tally
    size = group_lanes(len(late))
    progs = [shared_program(s, budget, size) for s in late]
    cost += costs["ray"]
    for i in range(max(len(p) for p in progs)):
        steps = [p[i] for p in progs if i < len(p)]
        cost += iteration([s for s, _ in steps], costs, tally, cells=False)
        walks = [c for _, b in steps if b for c in b if c]
        if any(b for _, b in steps):
            cost += costs["share"]
            tally["share"] += 1
        for j in range(max((len(c) for c in walks), default=0)):
            cost += iteration([c[j] for c in walks if j < len(c)], costs, tally, cells=False)
    return cost, tally


def warps(rays, w, h, tw, th):
    """(key, lanes' steps) per warp: tw x th tiles keyed by their corner, or with tw = 0 the spread
    schedule's warps (lane l of warp k: raster pixel k + l * n, n = ceil(w * h / 32)) keyed by
    warp k's first pixel."""
    if tw == 0:
        n = (w * h + 31) // 32
        for k in range(n):
            yield (k % w, k // w), [rays.get((p % w, p // w), "") for p in range(k, w * h, n)][:32]
        return
    for y0 in range(0, h, th):
        for x0 in range(0, w, tw):
            yield (x0, y0), [rays.get((x, y), "") for y in range(y0, min(y0 + th, h)) for x in range(x0, min(x0 + tw, w))]


def summary(rays, w, h, tw, th, model, costs):
    results = sorted(((model(lanes, costs)[0], tile, lanes) for tile, lanes in warps(rays, w, h, tw, th)),
                     key=lambda r: r[0])
    total = sum(r[0] for r in results)
    slowest = results[-1]
    lone = max(model([s], costs)[0] for s in rays.values())
    return dict(max=slowest[0], tile=slowest[1], tally=model(slowest[2], costs)[1],
                lanes_max=max(model([s], costs)[0] for s in slowest[2]),
                p99=results[min(len(results) - 1, int(len(results) * 0.99))][0],
                mean=total / len(results), sum=total, lone=lone, warps=len(results))


def load_timeline(path, tw, th, w=0, h=0):
    """{(x0, y0): duration in us} of the records whose pixels are a tw x th tile; with tw = 0 (a spread
    launch of a w x h image) record k is warp k, keyed as warps() keys it."""
    import csv
    out = {}
    n = (w * h + 31) // 32
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            try:
                x0, y0, x1, y1 = (int(row[k]) for k in ("x0", "y0", "x1", "y1"))
                d = (int(row["end_ns"]) - int(row["start_ns"])) / 1000.0
                k = int(row["record"])
            except (KeyError, ValueError):
                raise ValueError("%s: not a tile-times CSV with record and pixel columns (x0, y0, x1, y1)" % path)
            if tw == 0:
                if k < n:  # its box only bounds the lanes' pixels: the record index is the warp
                    out[(k % w, k // w)] = d
            elif (x1 - x0, y1 - y0) == (tw, th):
                out[(x0, y0)] = d
    if not out:
        raise ValueError("%s: no record covers a %s (--tile must match the launch's warps)" %
                         (path, "spread warp" if tw == 0 else "%dx%d tile" % (tw, th)))
    return out


def correlations(xs, ys):
    """Pearson and Spearman (average ranks for ties) of two equal-length lists."""
    def pearson(a, b):
        n = len(a)
        ma, mb = sum(a) / n, sum(b) / n
        cov = sum((x - ma) * (y - mb) for x, y in zip(a, b))
        va, vb = sum((x - ma) ** 2 for x in a), sum((y - mb) ** 2 for y in b)
        return cov / (va * vb) ** 0.5 if va > 0 and vb > 0 else float("nan")

    def ranks(v):
        order = sorted(range(len(v)), key=lambda i: v[i])
        r = [0.0] * len(v)
        i = 0
        while i < len(order):
            j = i
            while j + 1 < len(order) and v[order[j + 1]] == v[order[i]]:
                j += 1
            for k in range(i, j + 1):
                r[order[k]] = (i + j) / 2.0
            i = j + 1
        return r
    return pearson(xs, ys), pearson(ranks(xs), ranks(ys))


def fetches(lanes, ahead=True, costs=None):
    """Dependent fetches of one warp in the flat loop: the iterations in which some active lane's step
    waits on its own fetch. Without read-ahead every step does; with it (f8a1011) a cell right after a
    cell was fetched one step ahead, issued before the previous iteration's work: an iteration whose
    lanes are all such cells waits only for what that work did not cover. Returns the count of full
    waits, or with `costs` (count, {previous iteration's cost: read-ahead iterations after one})."""
    lanes = [s for s in lanes if s]
    n, ahead_after = 0, {}
    for j in range(max((len(s) for s in lanes), default=0)):
        active = [s for s in lanes if j < len(s)]
        if all(s[j] == MASKED for s in active):
            continue  # the mask's word is in a register: no lane waits on a fetch
        if not ahead or any(s[j] in TRAVERSAL or j == 0 or s[j - 1] in TRAVERSAL for s in active):
            n += 1
        elif costs is not None:
            prev = sum(costs[k] for k in kinds(s[j - 1] for s in lanes if j - 1 < len(s)))
            ahead_after[prev] = ahead_after.get(prev, 0) + 1
    return n if costs is None else (n, ahead_after)


BLOCK = (16, 16)  # the bench's blocks (256 threads): 8 warps of 16x2 pixels


def frame_blocks(rays, w, h, schedule, costs, ahead=True):
    """The launch's blocks in launch order, each a list of its warps' (flat cost, dependent fetches):
    blocks (16x16 in raster order, warp i its rows 2i, 2i+1) or spread (block b: spread warps 8b..8b+7)."""
    bw, bh = BLOCK
    per = bw * bh // 32
    if schedule == "spread":
        ws = [lanes for _, lanes in warps(rays, w, h, 0, 0)]
        groups = [ws[i:i + per] for i in range(0, len(ws), per)]
    else:
        groups = []
        for y0 in range(0, h, bh):
            for x0 in range(0, w, bw):
                groups.append([[rays.get((x, y), "") for y in range(y0 + 2 * i, y0 + 2 * i + 2)
                                for x in range(x0, x0 + bw)] for i in range(per)])
    return [[(flat(l, costs)[0],) + fetches(l, ahead, costs) for l in g] for g in groups]


def simulate(blocks, sms=132, warps_per_sm=16, issue=4.0, latency=400.0, hide=8.0):
    """Frame of `blocks` (lists of (cost, fetches[, {previous cost: read-ahead iterations}]) per warp) on
    `sms` SMs holding warps_per_sm warps each (whole blocks); a warp with r warps resident on its SM
    needs D(r) = cost / rate + fetches * stall + sum over read-ahead iterations of max(0, stall -
    previous cost / rate) cycles, rate = min(1, issue / r), stall = latency * max(0, 1 - (r - 1) / hide),
    and progresses 1 / D(r) of itself per cycle. {span, longest warp, sm_busy} in cycles / a share."""
    import heapq
    slots = max(1, warps_per_sm // max(1, max(len(b) for b in blocks)))

    def dur(c, f, r, after=None):
        rate = min(1.0, issue / r)
        stall = latency * max(0.0, 1.0 - (r - 1) / hide)
        return c / rate + f * stall + sum(n * max(0.0, stall - p / rate) for p, n in (after or {}).items())

    nxt = 0
    res = [dict(t=0.0, warps=[], end=0.0) for _ in range(sms)]  # warps: [left, cost, fetches, block, start]
    left_in = {}
    longest, heap = 0.0, []

    def dispatch(s, t):
        nonlocal nxt
        if nxt >= len(blocks):
            return
        b = nxt
        nxt += 1
        left_in[b] = len(blocks[b])
        for wk in blocks[b]:
            res[s]["warps"].append([1.0, wk[0], wk[1], b, t, wk[2] if len(wk) > 2 else None])

    def schedule(s):
        ws = res[s]["warps"]
        if ws:
            r = len(ws)
            heapq.heappush(heap, (res[s]["t"] + min(x[0] * dur(x[1], x[2], r, x[5]) for x in ws), s))

    for _ in range(slots):
        for s in range(sms):
            dispatch(s, 0.0)
    for s in range(sms):
        schedule(s)
    while heap:
        t, s = heapq.heappop(heap)
        st = res[s]
        ws = st["warps"]
        r, dt = len(ws), t - st["t"]
        done = []
        for x in ws:
            x[0] -= dt / dur(x[1], x[2], r, x[5])
            if x[0] <= 1e-9:
                done.append(x)
        st["t"] = t
        for x in done:
            ws.remove(x)
            longest = max(longest, t - x[4])
            left_in[x[3]] -= 1
            if left_in[x[3]] == 0:
                dispatch(s, t)
        st["end"] = t
        schedule(s)
    span = max(st["end"] for st in res)
    return dict(span=span, longest=longest, sm_busy=sum(st["end"] for st in res) / (sms * span) if span else 0.0)


def steps_header(path):
    """(dataset, iso, renderer) from a steps file's first line, or the file name's."""
    with open(path) as f:
        first = f.readline().split()
    try:
        vol = os.path.splitext(os.path.basename(first[first.index("steps:") + 1]))[0]
        iso = first[first.index("iso") + 1]
        iso = "%g" % float(iso)
        return vol, iso, first[first.index("renderer") + 1]
    except (ValueError, IndexError):
        return os.path.splitext(os.path.basename(path))[0], "", ""


def bench_fps(path):
    """{(renderer, dataset, iso, schedule): fps} of a bench JSON (octbench_results.load_bench's rows): the
    median over the repetitions of that key (of every benchmark with it, where other axes such as the levels
    or the kernel vary)."""
    got = load_bench(path)
    if got is None:
        raise ValueError("%s: not an octbench-bench JSON" % path)
    fps = {}
    for r in got[0]:
        if r["fps"] is not None:
            fps.setdefault((r["renderer"], r["dataset"], r["iso"], r["schedule"]), []).append(r["fps"])
    return {k: statistics.median(v) for k, v in fps.items()}


def compare_ratios(path):
    """{(renderer, dataset, iso): new / base} from a compare_runs markdown table
    (| renderer | DATASET iso V | base FPS | new FPS | new / base | ...)."""
    import re
    out = {}
    with open(path) as f:
        for line in f:
            m = re.match(r"\|\s*([\w-]+)\s*\|\s*(\S+) iso (\S+)\s*\|\s*[\d.]+\s*\|\s*[\d.]+\s*\|\s*([\d.]+)\s*\|", line)
            if m:
                out[(m.group(1), m.group(2), "%g" % float(m.group(3)))] = float(m.group(4))
    return out


def frame_runs(works, p):
    """Per file (key, {name: simulate()}) at parameters p for the precomputed block lists `works`."""
    out = []
    for key, wk in works:
        sims = {name: simulate(b, p["sms"], p["warps_per_sm"], p["issue"], p["latency"], p["hide"])
                for name, b in wk.items()}
        out.append((key, sims))
    return out


def frame_errors(runs, measured_sched, measured_ahead):
    """[(key, which, predicted, measured, error)] of the spread/blocks and read-ahead ratios."""
    rows = []
    for key, sims in runs:
        ren, vol, iso = key
        sb = sims["blocks"]["span"] / sims["spread"]["span"]
        ra = sims["blocks-noahead"]["span"] / sims["blocks"]["span"]
        mb, ms = measured_sched.get((ren, vol, iso, "blocks")), measured_sched.get((ren, vol, iso, "spread"))
        rows.append((key, "spread/blocks", sb, ms / mb if mb and ms else None))
        rows.append((key, "read-ahead", ra, measured_ahead.get(key)))
    return [(k, wh, p, m, p / m - 1 if m else None) for k, wh, p, m in rows]


def frame_main(a, costs):
    p = dict(sms=a.sms, warps_per_sm=a.warps_per_sm, issue=a.issue, latency=a.latency, hide=a.hide)
    works = []
    for path in a.steps:
        rays, w, h = load(path)
        vol, iso, ren = steps_header(path)
        works.append(((ren, vol, iso), dict(blocks=frame_blocks(rays, w, h, "blocks", costs, True),
                                            spread=frame_blocks(rays, w, h, "spread", costs, True),
                                            **{"blocks-noahead": frame_blocks(rays, w, h, "blocks", costs, False)})))
    msched = bench_fps(a.bench) if a.bench else {}
    mahead = compare_ratios(a.readahead) if a.readahead else {}
    if a.fit:
        lats, _, hides = a.fit.partition(":")
        lats = [float(x) for x in lats.split(",") if x]
        hides = [float(x) for x in hides.split(",") if x]
        fitset = [(k, wk) for k, wk in works if k[1] == a.fit_on]
        if not fitset or not lats or not hides:
            raise ValueError("--fit needs LATENCIES:HIDES and --fit-on naming a dataset of the steps files")
        best = None
        for L in lats:
            for K in hides:
                q = dict(p, latency=L, hide=K)
                runs = frame_runs([(k, dict(blocks=wk["blocks"], spread=wk["spread"], **{"blocks-noahead": wk["blocks"]}))
                                   for k, wk in fitset], q)
                errs = [abs(e) for _, wh, _, _, e in frame_errors(runs, msched, {}) if wh == "spread/blocks" and e is not None]
                if not errs:
                    raise ValueError("--fit: no measured spread/blocks ratio for dataset %s in --bench" % a.fit_on)
                score = (max(errs), sum(errs))
                if best is None or score < best[0]:
                    best = (score, L, K)
        p["latency"], p["hide"] = best[1], best[2]
        print("fit on %s spread/blocks (%d renderers): latency %g, hide %g; largest |error| %.3f" %
              (a.fit_on, len(fitset), best[1], best[2], best[0][0]))
    print("frame model: %d SMs, %d warps/SM, issue %g/cycle, latency %g cycles, hide %g warps, %g GHz; costs %s" %
          (p["sms"], p["warps_per_sm"], p["issue"], p["latency"], p["hide"], a.clock,
           ",".join("%s=%g" % kv for kv in costs.items())))
    runs = frame_runs(works, p)
    us = lambda c: c / a.clock / 1000.0
    print("%-10s %-14s %9s %9s %9s %9s %7s %7s %9s" % ("renderer", "dataset", "blocks us", "spread us", "noahead us",
                                                      "warp max", "busy b", "busy s", "measured"))
    for (ren, vol, iso), sims in runs:
        b, s, n = sims["blocks"], sims["spread"], sims["blocks-noahead"]
        mb = msched.get((ren, vol, iso, "blocks"))
        print("%-10s %-14s %9.1f %9.1f %9.1f %9.1f %7.3f %7.3f %9s" % (
            ren, "%s %s" % (vol, iso), us(b["span"]), us(s["span"]), us(n["span"]), us(b["longest"]),
            b["sm_busy"], s["sm_busy"], "%.1f" % (1e6 / mb) if mb else "-"))
    print("ratio          renderer   dataset        predicted  measured  error  within %g%%" % (100 * a.tolerance))
    errs = frame_errors(runs, msched, mahead)
    groups = {}
    for (ren, vol, iso), wh, pr, m, e in errs:
        tag = "in-sample" if a.fit and vol == a.fit_on and wh == "spread/blocks" else "out-of-sample"
        print("%-14s %-10s %-14s %9.3f %9s %6s  %s  %s" % (
            wh, ren, "%s %s" % (vol, iso), pr, "%.3f" % m if m else "-", "%+.3f" % e if e is not None else "-",
            "-" if e is None else ("yes" if abs(e) <= a.tolerance else "NO"), tag if a.fit else ""))
        if e is not None:
            groups.setdefault((wh, tag), []).append(abs(e))
    for (wh, tag), v in sorted(groups.items()):
        print("%s %s: %d ratios, mean |error| %.3f, largest %.3f, %d within %g%%" % (
            wh, tag, len(v), sum(v) / len(v), max(v), sum(1 for e in v if e <= a.tolerance), 100 * a.tolerance))
    return 0


def measured_longest(probe_path, steps_path):
    """The frame's longest warp in cycles (the launch timeline's slowest warp) that `octbench probe --slowest`
    recorded for the steps file's renderer."""
    import json
    with open(probe_path) as f:
        probe = json.load(f)
    renderer = steps_header(steps_path)[2]
    for r in probe.get("renderers", []):
        if r.get("renderer") == renderer and r.get("slowest_warps"):
            return max(w["cycles"] for w in r["slowest_warps"])
    raise ValueError("%s: no slowest warps of renderer %s" % (probe_path, renderer))


def together_main(a):
    """--together PROBE.json: per renderer of the probe with a steps file among a.steps, per slowest warp the
    frame's cycles (the launch timeline), the warp traced alone (`together`), its slowest ray alone, and the
    model's flat union of its lanes' kinds with that renderer's probe costs: together / union is how far the
    union model is from the warp's divergence, frame / together what the other warps on the SM cost it."""
    import json
    with open(a.together) as f:
        probe = json.load(f)
    by = {steps_header(p)[2]: p for p in a.steps}
    print("%-10s %4s %10s %10s %10s %10s %9s %9s %9s" % ("renderer", "warp", "frame", "together", "union",
                                                          "ray alone", "tog/union", "frame/tog", "tog/ray"))
    found = False
    for r in probe.get("renderers", []):
        ren, warps_ = r.get("renderer"), r.get("slowest_warps", [])
        if ren not in by or not warps_ or "together_cycles" not in warps_[0]:
            continue
        found = True
        rays, _, _ = load(by[ren])
        costs = probe_costs(a.together, by[ren], a.costs)
        tu, ft = [], []
        for i, wp in enumerate(warps_):
            lanes = r["rays"][32 * i:32 * i + 32]
            union = flat([rays.get((x["x"], x["y"]), "") for x in lanes], costs)[0]
            tog, frame = wp["together_cycles"], wp["cycles"]
            alone = (wp.get("slowest_ray_unstamped_cycles") or wp.get("slowest_ray_alone_cycles") or
                     max(x["cycles"] for x in lanes))
            tu.append(tog / union)
            ft.append(frame / tog)
            print("%-10s %4d %10.0f %10.0f %10.0f %10.0f %9.2f %9.2f %9.2f" % (ren, i, frame, tog, union, alone,
                                                                               tog / union, frame / tog, tog / alone))
        print("%-10s median together / union %.2f, frame / together %.2f" % (ren, statistics.median(tu),
                                                                             statistics.median(ft)))
    if not found:
        raise ValueError("%s: no renderer with warps traced together and a steps file" % a.together)
    return 0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("steps", nargs="+", help="steps file from `octbench steps` (several with --frame)")
    ap.add_argument("--frame", action="store_true", help="frame-time model of each steps file (blocks, spread, "
                    "read-ahead): see the docstring")
    ap.add_argument("--sms", type=int, default=132, help="--frame: SMs (default 132, H200)")
    ap.add_argument("--warps-per-sm", type=int, default=16, help="--frame: resident warps per SM (default 16)")
    ap.add_argument("--issue", type=float, default=4.0, help="--frame: instructions an SM issues a cycle (default 4)")
    ap.add_argument("--latency", type=float, default=400.0, help="--frame: cycles a dependent fetch stalls a warp alone")
    ap.add_argument("--hide", type=float, default=8.0, help="--frame: other resident warps that hide a fetch fully")
    ap.add_argument("--clock", type=float, default=1.98, help="--frame: SM clock in GHz (default 1.98, H200)")
    ap.add_argument("--bench", help="--frame: bench JSON with blocks and spread FPS of the same pairs")
    ap.add_argument("--readahead", help="--frame: compare_runs markdown (read-ahead new / base) of the same pairs")
    ap.add_argument("--fit", help="--frame: LATENCY,...:HIDE,... grid fitted on --fit-on's spread/blocks ratios")
    ap.add_argument("--fit-on", default="engine", help="--frame --fit: the dataset fitted on (default engine)")
    ap.add_argument("--tolerance", type=float, default=0.15, help="--frame: |error| counted as met (default 0.15)")
    ap.add_argument("--tile", default="8x4", help="pixels per warp, WxH with W*H = 32 (default 8x4), or spread: "
                    "the spread schedule's warps (a warp's lanes ceil(pixels/32) raster pixels apart)")
    ap.add_argument("--costs", default="", help="KEY=NUMBER,... overriding " +
                    ",".join("%s=%g" % kv for kv in DEFAULT_COSTS.items()))
    ap.add_argument("--timeline", help="tile-times CSV of the same view to compare the nested model with")
    ap.add_argument("--probe", help="`octbench probe --json` of the same view: the costs, in cycles, measured per "
                    "event on the GPU for the steps file's renderer (its warp_model_costs); the slowest warp is then "
                    "also given in microseconds at --clock")
    ap.add_argument("--measured", help="with --probe: `octbench probe --slowest N --json` of the schedule --tile "
                    "models (16x2: blocks, spread): the frame's longest warp, against the model's slowest")
    ap.add_argument("--together", help="`octbench probe --slowest N --json` of the same view: per slowest warp the "
                    "frame's cycles, the warp alone, its slowest ray alone and the model's union (one steps file per "
                    "renderer)")
    ap.add_argument("--coop", default="", help="comma-separated budgets B >= 0: the cooperative kernel's model "
                    "(core/coop.h) at each, against the nested model")
    a = ap.parse_args(argv)
    try:
        if a.tile == "spread":
            tw, th = 0, 0
        else:
            tw, _, th = a.tile.partition("x")
            tw, th = int(tw), int(th)
            if tw < 1 or th < 1 or tw * th != 32:
                raise ValueError("--tile: W*H must be 32, got %s" % a.tile)
        costs = parse_costs(a.costs)
        if a.together:
            return together_main(a)
        if a.probe:
            costs = probe_costs(a.probe, a.steps[0], a.costs)
        if a.frame:
            if a.hide <= 0 or a.issue <= 0 or a.sms < 1 or a.warps_per_sm < 1 or a.clock <= 0:
                raise ValueError("--frame: --hide, --issue, --sms, --warps-per-sm and --clock must be positive")
            return frame_main(a, costs)
        if len(a.steps) != 1:
            raise ValueError("one steps file (several only with --frame)")
        a.steps = a.steps[0]
        budgets = [int(b) for b in filter(None, a.coop.split(","))]
        if any(b < 0 for b in budgets):
            raise ValueError("--coop: budgets must be >= 0, got %s" % a.coop)
        rays, w, h = load(a.steps)
        measured = load_timeline(a.timeline, tw, th, w, h) if a.timeline else None
    except (ValueError, OSError) as e:
        print("warp_model.py: error: %s" % e, file=sys.stderr)
        return 2
    print("%s: %dx%d pixels, %d warps of %s; costs %s" % (a.steps, w, h, len(list(warps(rays, w, h, tw, th))),
                                                       "spread lanes" if tw == 0 else "%dx%d" % (tw, th),
                                                       ",".join("%s=%g" % kv for kv in costs.items())))
    res = {}
    for name, model in (("nested", nested), ("flat", flat), ("merged", merged)):
        r = res[name] = summary(rays, w, h, tw, th, model, costs)
        print("%-6s slowest warp %9.0f at tile (%d, %d) [its slowest lane alone %.0f; iterations with %s], "
              "p99 %.0f, mean %.0f, sum %.0f; slowest lone ray %.0f" %
              (name, r["max"], r["tile"][0], r["tile"][1], r["lanes_max"],
               ", ".join("%s %d" % kv for kv in r["tally"].items()), r["p99"], r["mean"], r["sum"], r["lone"]))
    if a.probe:
        measured_max = measured_longest(a.measured, a.steps) if a.measured else None
        for name in ("nested", "flat", "merged"):
            print("%-6s slowest warp %.0f cycles = %.1f us at %.2f GHz (probe costs)%s" %
                  (name, res[name]["max"], res[name]["max"] / (a.clock * 1e3), a.clock,
                   "; the frame's longest warp %.0f cycles (%s): model / measured - 1 = %+.3f" %
                   (measured_max, a.measured, res[name]["max"] / measured_max - 1) if measured_max else ""))
    for name in ("flat", "merged"):
        print("%s / nested: slowest warp %.3f, p99 %.3f, sum %.3f" %
              (name, res[name]["max"] / res["nested"]["max"], res[name]["p99"] / res["nested"]["p99"],
               res[name]["sum"] / res["nested"]["sum"]))
    for b in budgets:
        r = summary(rays, w, h, tw, th, lambda lanes, c: coop(lanes, c, b), costs)
        late = sum(1 for s in rays.values() if alone_prefix(s, b)[1])
        print("coop %d: slowest warp %.0f at tile (%d, %d) [iterations with %s], p99 %.0f, mean %.0f, sum %.0f; "
              "%d rays deferred; coop / nested: slowest warp %.3f, p99 %.3f, sum %.3f" %
              (b, r["max"], r["tile"][0], r["tile"][1], ", ".join("%s %d" % kv for kv in r["tally"].items()),
               r["p99"], r["mean"], r["sum"], late, r["max"] / res["nested"]["max"],
               r["p99"] / res["nested"]["p99"], r["sum"] / res["nested"]["sum"]))
    if measured is not None:
        model = {tile: nested(lanes, costs)[0] for tile, lanes in warps(rays, w, h, tw, th)}
        keys = sorted(k for k in model if k in measured)
        if len(keys) < 2:
            print("warp_model.py: error: %s shares fewer than 2 warps with the steps file" % a.timeline,
                  file=sys.stderr)
            return 2
        p, sp = correlations([model[k] for k in keys], [measured[k] for k in keys])
        top = lambda d: sorted(keys, key=lambda k: -d[k])[:5]
        print("timeline %s: %d warps in both; nested model against measured duration: Pearson %.3f, Spearman %.3f" %
              (a.timeline, len(keys), p, sp))
        print("  slowest by the model:  " + ", ".join("(%d, %d) %.1f us" % (k[0], k[1], measured[k]) for k in top(model)))
        print("  slowest measured:      " + ", ".join("(%d, %d) %.0f" % (k[0], k[1], model[k]) for k in top(measured)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
