// octbench-bench: the GPU sweep as Google Benchmark benchmarks, one per
// renderer x dataset x macro-cell levels x launch configuration x placement,
// named fps/<renderer>/<dataset>/L3/iso80/256thr/16x16/reg0/tex3d-tex2d/512x512
// so that --benchmark_filter selects them.
//
// One iteration is the thesis' FPS test (6.1): 360 frames turning the
// dataset 1 degree about y each, every frame timed by CUDA events; the
// iteration's manual time is the sum of the frame times. Iterations are fixed
// (--iterations, default 1): use --benchmark_repetitions (>= 9 for
// compare.py's U test) for independent samples. Before the timed iterations
// one untimed orbit with the counting kernel warms up and gives the per-ray
// counters, so the timed kernel carries no counting code. After them one
// more launch at the first angle records every warp's (persistent: tile's)
// start and end: the counters tile_*_us, sm_busy, tail_share and
// longest_share (harness/tile_times.h).
//
// Our flags (CLI11, harness/options.h; everything else goes to Google
// Benchmark; --octbench-help lists ours):
//   --data DIR            volumes (default: harness/data_dir.h)
//   --shard i/N           keep benchmark k only if k % N == i (Slurm arrays)
//   --renderers a,b|all|auto   --datasets stem,stem@1024,stem@XxYxZ,...|all   --levels 2,3,4
//   --blocks 16x16,32x8   --regs 0,128,64,32        --placements tex3d-tex2d,global-linear|all
//   --schedules blocks,persistent,spread   --kernels auto,generic (core/spec.h)   --tree-caches none,shared
//   --march 0.5:4:0,0.25:4:1   the march renderer's (h, k, skip-empty) settings, one benchmark each
//   --iso-tests exact,linear   --stackless-thresholds 0.001,0.1 (stackless-thesis)
//   --compositing opaque,0.3:0.95   issue 12's quality knobs (alpha:ert-alpha = transparent)
//   --shadings lit,flat   flat: the surface colour, no gradient (core/shading.h)
//   --size 512x512        --frames 360   --warmup 10   --iterations 1   --no-counters
//   --auto-frames 4       calibration frames per candidate of `auto`
// `auto` in --renderers adds fps/auto/<dataset>/Lauto/... per launch and
// placement: calibrated untimed first (harness/bench/auto_pick.h), then the
// chosen renderer and L measured like every other benchmark.
// Every benchmark's axes are also data: its label ("renderer=dda
// dataset=aneurism iso=80 levels=3 ...") and numeric counters, which
// analysis/ reads instead of splitting the name.
// Merge shards' JSON output with analysis/merge_results.py.
#include "harness/bench/auto_pick.h"
#include "harness/bench/bench_case.h"
#include "harness/bench/scene_cache.h"
#include "harness/data_dir.h"
#include "harness/datasets.h"
#include "harness/gpu/gpu_render.h"
#include "harness/options.h"
#include "harness/results.h"
#include "harness/tile_times.h"
#include "io/resample.h"
#include "io/volume_io.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

using namespace oct;
using namespace oct::bench;

namespace {


// Parses our flags with CLI11 and leaves the rest (in order) in argv for
// benchmark::Initialize. Throws CLI::ParseError or std::invalid_argument.
Options parseOptions(int& argc, char** argv) {
    Options o;
    CLI::App app{"octbench-bench: the GPU renderers as Google Benchmark benchmarks"};
    app.allow_extras();
    app.set_help_flag("--octbench-help", "print octbench-bench's own flags (--help: Google Benchmark's)");
    std::string shard = "0/1", renderers = "all", datasets = "all", levels = "2,3,4", blocks = "16x16", regs = "0",
                placements = "tex3d-tex2d", size = "512x512", schedules = "blocks", march = "0.5:4:0",
                kernels = "auto", treeCaches = "none", isoTests = "exact", thresholds, compositing = "opaque",
                shadings = "lit", coops = "-1";
    bool noCounters = false;
    addDataOption(&app, o.data);
    app.add_option("--shard", shard, "i/N: keep benchmark k only if k % N == i");
    app.add_option("--renderers", renderers,
                   "comma-separated renderer names, all, and/or auto (calibrate every exact renderer but the oracle "
                   "x --levels on the GPU, then measure the fastest; harness/auto_select.h)");
    app.add_option("--datasets", datasets,
                   "comma-separated file stems of harness/datasets.h (NAME, or NAME@N: resampled to longest side N, "
                   "NAME@XxYxZ: to those dims; trilinear, io/resample.h), or all");
    app.add_option("--levels", levels, "comma-separated macro-cell levels");
    app.add_option("--blocks", blocks, "comma-separated block shapes WxH");
    app.add_option("--regs", regs, "comma-separated register caps (compiled: OCTBENCH_REGISTER_CAPS)");
    app.add_option("--schedules", schedules, "comma-separated: blocks (one thread per pixel, the thesis' launch), "
                                             "persistent (warps take 8x4 tiles from a counter), spread (a warp's lanes "
                                             "ceil(pixels/32) raster pixels apart)");
    app.add_option("--coops", coops,
                   "comma-separated cooperative slow-ray budgets (core/coop.h, issue 26): N = a ray walks N non-empty "
                   "macro cells alone, then its warp's lanes share the rest; -1 = off. Budgets >= 0 run the generic "
                   "kernel, opaque, uncapped, blocks/spread, on the renderers that have the mode (not dda, march, "
                   "oracle); other combinations are left out");
    app.add_option("--kernels", kernels,
                   "comma-separated: auto (the scene's specialised kernel where the curated set has one, "
                   "core/spec.h), generic (the run-time generic kernel, the baseline)");
    app.add_option("--tree-caches", treeCaches,
                   "comma-separated: none, shared (the top 3 tree levels in shared memory per block, thesis 5.4.1; "
                   "specialised opaque exact kernels)");
    app.add_option("--placements", placements, "comma-separated VOLUME-TREE placements, or all");
    app.add_option("--march", march, "comma-separated H:K:S settings of the march renderer (step h in cells, "
                                     "k bisection steps, skip-empty 0|1), one benchmark each");
    app.add_option("--iso-tests", isoTests, "comma-separated: exact, linear (every renderer but march)");
    app.add_option("--stackless-thresholds", thresholds,
                   "comma-separated thresholds in cells of the stackless-thesis renderer (default: RenderParams')");
    app.add_option("--compositing", compositing,
                   "comma-separated: opaque (the first hit), or A:E (transparent: alpha A in (0,1) per crossing, "
                   "early termination at accumulated opacity E in (0,1], 1 = none)");
    app.add_option("--shadings", shadings,
                   "comma-separated: lit (headlight Blinn-Phong), flat (the surface colour; no gradient is read)");
    app.add_option("--size", size, "image size WxH");
    app.add_option("--frames", o.frames, "frames per orbit")->check(CLI::Range(1, 100000));
    app.add_option("--warmup", o.warmup, "warm-up frames")->check(CLI::Range(0, 100000));
    app.add_option("--iterations", o.iterations, "orbits per benchmark iteration")->check(CLI::Range(1, 100000));
    app.add_flag("--no-counters", noCounters, "skip the counting orbit");
    app.add_option("--auto-frames", o.autoFrames, "auto: calibration frames per candidate, evenly over 360 degrees")
        ->check(CLI::Range(1, 360));
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp&) {
        std::printf("%s", app.help().c_str());
        std::exit(0);
    }

    parseShard("--shard", shard, o.shard, o.shards);
    std::vector<std::string> names = splitList(renderers);
    if (names.empty()) throw CLI::ValidationError("--renderers", "empty list");
    o.autoPick = std::find(names.begin(), names.end(), "auto") != names.end();
    names.erase(std::remove(names.begin(), names.end(), "auto"), names.end());
    o.renderers.clear();
    for (const std::string& n : names)
        for (RendererKind k : parseRenderers("--renderers", n)) o.renderers.push_back(k);
    o.datasets.clear();
    if (datasets != "all") o.datasets = splitList(datasets);
    o.levels = parseMacroLevels("--levels", levels);
    o.blocks.clear();
    for (const std::string& b : splitList(blocks)) {
        LaunchConfig c;
        if (!parseBlockShape(b, c)) throw CLI::ValidationError("--blocks", "expected WxH with W*H <= 1024, got '" + b + "'");
        o.blocks.push_back(c);
    }
    o.regs.clear();
    for (const std::string& r : splitList(regs)) {
        char* end = nullptr;
        const long cap = std::strtol(r.c_str(), &end, 10);
        if (*end || !registerCapCompiled(int(cap)))
            throw CLI::ValidationError("--regs", "cap " + r + " is not compiled (see OCTBENCH_REGISTER_CAPS)");
        o.regs.push_back(int(cap));
    }
    o.kernels.clear();
    for (const std::string& k : splitList(kernels)) o.kernels.push_back(parseKernelRequest("--kernels", k));
    o.treeCaches.clear();
    for (const std::string& t : splitList(treeCaches)) {
        if (t != "none" && t != "shared")
            throw CLI::ValidationError("--tree-caches", "expected none|shared, got '" + t + "'");
        o.treeCaches.push_back(t == "shared");
    }
    o.schedules.clear();
    for (const std::string& sc : splitList(schedules)) {
        Schedule parsed{};
        if (!parseSchedule(sc, parsed))
            throw CLI::ValidationError("--schedules", "expected blocks|persistent|spread, got '" + sc + "'");
        o.schedules.push_back(parsed);
    }
    o.coops.clear();
    for (const std::string& cp : splitList(coops)) {
        char* end = nullptr;
        const long n = std::strtol(cp.c_str(), &end, 10);
        if (cp.empty() || *end || n < -1 || n > (1 << 20))
            throw CLI::ValidationError("--coops", "expected budgets -1..1048576, got '" + cp + "'");
        o.coops.push_back(int(n));
    }
    o.placements.clear();
    if (placements == "all")
        o.placements.assign(std::begin(kAllPlacements), std::end(kAllPlacements));
    else
        for (const std::string& p : splitList(placements)) o.placements.push_back(parsePlacementOption("--placements", p));
    o.march.clear();
    for (const std::string& m : splitList(march)) {
        MarchSetting ms;
        int skip = 0, used = 0;
        if (std::sscanf(m.c_str(), "%f:%d:%d%n", &ms.step, &ms.refine, &skip, &used) != 3 || used != int(m.size()) ||
            !(ms.step > 0) || ms.refine < 0 || (skip != 0 && skip != 1))
            throw CLI::ValidationError("--march", "expected H:K:S (h > 0, k >= 0, s 0 or 1), got '" + m + "'");
        ms.skipEmpty = skip == 1;
        o.march.push_back(ms);
    }
    if (o.march.empty()) throw CLI::ValidationError("--march", "empty list");
    o.isoTests.clear();
    for (const std::string& t : splitList(isoTests)) o.isoTests.push_back(parseIsoTest("--iso-tests", t));
    if (!thresholds.empty()) {
        o.thresholds.clear();
        for (const std::string& t : splitList(thresholds)) {
            float v = 0;
            int used = 0;
            if (std::sscanf(t.c_str(), "%f%n", &v, &used) != 1 || used != int(t.size()) || !(v >= 0) || !(v < 1e30f))
                throw CLI::ValidationError("--stackless-thresholds", "expected a finite number >= 0, got '" + t + "'");
            o.thresholds.push_back(v);
        }
        if (o.thresholds.empty()) throw CLI::ValidationError("--stackless-thresholds", "empty list");
    }
    o.compositing.clear();
    for (const std::string& m : splitList(compositing)) {
        CompositingSetting cm;
        int used = 0;
        if (m != "opaque" &&
            (std::sscanf(m.c_str(), "%f:%f%n", &cm.alpha, &cm.ertAlpha, &used) != 2 || used != int(m.size()) ||
             !(cm.alpha > 0 && cm.alpha < 1) || !(cm.ertAlpha > 0 && cm.ertAlpha <= 1)))
            throw CLI::ValidationError("--compositing",
                                       "expected opaque or A:E (0 < A < 1, 0 < E <= 1), got '" + m + "'");
        o.compositing.push_back(cm);
    }
    o.shadings.clear();
    for (const std::string& sh : splitList(shadings)) o.shadings.push_back(parseShading("--shadings", sh));
    parseSize("--size", size, o.width, o.height);
    o.counters = !noCounters;
    if (o.blocks.empty() || o.regs.empty() || o.placements.empty() || o.schedules.empty() || o.kernels.empty() ||
        o.coops.empty() ||
        o.treeCaches.empty() || o.isoTests.empty() || o.compositing.empty() ||
        o.shadings.empty())
        throw CLI::ValidationError(
            "--blocks/--regs/--placements/--schedules/--coops/--kernels/--tree-caches/--iso-tests/--compositing/"
            "--shadings",
            "empty list");

    const std::vector<std::string> rest = app.remaining();
    argc = 1;
    static std::vector<std::string> kept;  // argv's strings must outlive benchmark::Initialize
    kept = rest;
    for (std::string& r : kept) argv[argc++] = r.data();
    argv[argc] = nullptr;
    return o;
}


void runCase(benchmark::State& state, const Case& asked, const Options& o, SceneCache& cache, AutoPicks& picks) {
    try {
        Case c = asked;
        const AutoPick* pick = nullptr;
        if (c.autoPick) {
            pick = &picks.get(cache, o.data, c.name, c.dataset, o.width, o.height, o.levels, o.autoFrames, c.launch,
                              c.placement);
            c.kind = pick->kind;
            c.levels = pick->levels;
        }
        const DeviceScene& scene = cache.get(o.data, c.name, c.dataset.file, c.levels, c.placement);
        FrameSettings fs;
        fs.width = o.width;
        fs.height = o.height;
        fs.render.iso = c.dataset.iso;
        fs.render.marchStep = c.march.step;
        fs.render.marchRefine = c.march.refine;
        fs.render.marchSkipEmpty = c.march.skipEmpty;
        fs.render.isoTest = c.isoTest;
        fs.render.stacklessThreshold = c.threshold;
        fs.render.alpha = c.compositing.alpha;
        fs.render.ertAlpha = c.compositing.ertAlpha;
        fs.render.shading.lit = c.lit;
        fs.kernel = c.kernel;
        const KernelChoice choice = kernelChoice(scene, fs.render, c.launch, c.kernel);
        const KernelInfo k = kernelInfo(c.kind, scene, c.launch, false, choice.key);
        FpsSettings fps;
        fps.frames = o.frames;
        fps.warmupFrames = o.warmup;
        fps.countingPass = o.counters;
        // The untimed first orbit: warm-up, and the counters.
        const FpsResult counted = measureFps(c.kind, scene, fs, c.launch, fps);
        fps.countingPass = false;
        double wallMs = 0;
        int frames = 0;
        std::vector<double> all;
        for (auto _ : state) {
            FpsResult r = measureFps(c.kind, scene, fs, c.launch, fps);
            state.SetIterationTime(r.totalMs * 1e-3);
            wallMs += r.wallMs;
            frames += r.frames;
            all.insert(all.end(), r.frameMs.begin(), r.frameMs.end());
        }
        if (all.empty()) return;
        // One more launch at the orbit's first angle, every warp's (tile's)
        // span recorded: how much of a frame the SMs are busy, and its tail.
        const TileTimeline timeline = recordTileTimes(c.kind, scene, fs, c.launch);
        const TileTimeSummary tiles = summariseTileTimes(timeline.records, timeline.smCount, timeline.perBlock);
        const double rays = double(fs.width) * double(fs.height);
        const FpsStats st = fpsStats(all, rays);
        auto& ctr = state.counters;
        ctr["fps"] = st.avgFps;
        ctr["fps_min"] = st.minFps;
        ctr["fps_max"] = st.maxFps;
        ctr["frame_ms_median"] = st.medianMs;
        ctr["fps_wall"] = double(frames) * 1e3 / wallMs;  // launch gaps included
        ctr["mrays_per_s"] = st.mraysPerSec;
        ctr["tile_span_us"] = tiles.spanUs;
        ctr["tile_p50_us"] = tiles.perRecord.p50Us;
        ctr["tile_p99_us"] = tiles.perRecord.p99Us;
        ctr["tile_max_us"] = tiles.perRecord.maxUs;
        ctr["sm_busy"] = tiles.smBusy;
        ctr["tail_share"] = tiles.tailShare;
        ctr["longest_share"] = tiles.longestShare;
        ctr["registers"] = k.registers;
        ctr["local_bytes"] = double(k.localBytes);
        ctr["static_smem_bytes"] = double(k.staticSharedBytes);
        ctr["occupancy"] = k.occupancy;
        ctr["active_warps_per_sm"] = k.activeWarpsPerSm;
        ctr["stack_bytes"] = stackBytes(c.kind, scene.layout().depth);  // variants/variants.h
        ctr["tree_depth"] = scene.layout().depth;
        ctr["volume_bytes"] = double(scene.volumeBytes());
        ctr["tree_bytes"] = double(scene.treeBytes());
        // The axes as numbers too (the label has them all as text).
        ctr["macro_levels"] = c.levels;
        ctr["iso"] = c.dataset.iso;
        ctr["block_x"] = c.launch.blockX;
        ctr["block_y"] = c.launch.blockY;
        ctr["reg_cap"] = c.launch.maxRegisters;
        ctr["persistent"] = c.launch.schedule == Schedule::Persistent ? 1 : 0;
        ctr["spread"] = c.launch.schedule == Schedule::Spread ? 1 : 0;
        ctr["tree_cache"] = c.launch.treeCache ? 1 : 0;
        ctr["coop_budget"] = c.launch.coopBudget;
        ctr["tree_cache_nodes"] = c.launch.treeCache ? cachedTopNodeCount(scene.layout()) : 0;
        ctr["specialised"] = choice.specialised ? 1 : 0;
        ctr["width"] = fs.width;
        ctr["height"] = fs.height;
        if (counted.haveCounters) {
            const double orbitRays = rays * double(counted.frames);
            for (const auto& [key, value] : perRayValues(counted.counters, orbitRays))
                ctr[key == "deepest_stack" || key == "cap_hits" ? key : key + "_per_ray"] = value;
            ctr["hit_fraction"] = double(counted.hitPixels) / orbitRays;
        }
        const std::string label = caseLabel(c, o) + " kernel=" + choice.name;
        if (pick) {
            addAutoCounters(ctr, *pick);
            state.SetLabel("renderer=auto chosen_" + label + " auto_frames=" + std::to_string(pick->frames) +
                           " auto_ms=" + pick->times);
        } else {
            state.SetLabel(label);
        }
    } catch (const std::exception& e) {
        state.SkipWithError(e.what());
    }
}

// The provenance block of every octbench output (harness/results.h), then
// this run's own settings.
void addContext(const Options& o) {
    for (const auto& [key, value] : provenanceFields()) benchmark::AddCustomContext(key, value);
    benchmark::AddCustomContext("octbench_data", dataDirectory(o.data));
    std::string renderers;  // the registry's order, for tables (analysis/tables.py)
    for (RendererKind k : kAllRenderers) renderers += (renderers.empty() ? "" : ",") + std::string(rendererName(k));
    benchmark::AddCustomContext("octbench_renderers", renderers);
    if (o.autoPick)
        benchmark::AddCustomContext("octbench_auto", std::to_string(o.autoFrames) +
                                                         " calibration frames per candidate on the GPU at --size, "
                                                         "exact renderers but the oracle x --levels, lowest mean "
                                                         "frame time (harness/auto_select.h)");
    benchmark::AddCustomContext("octbench_shard", std::to_string(o.shard) + "/" + std::to_string(o.shards));
    benchmark::AddCustomContext("octbench_protocol", std::to_string(o.frames) + " frames x 1 deg about y, " +
                                                         std::to_string(o.warmup) + " warm-up, " +
                                                         std::to_string(o.iterations) + " orbit(s) per iteration");
}

}  // namespace

int main(int argc, char** argv) {
    Options o;
    try {
        o = parseOptions(argc, argv);
    } catch (const std::exception& e) {  // CLI::ParseError, std::invalid_argument
        std::fprintf(stderr, "octbench-bench: %s\n", e.what());
        return 2;
    }
    for (const std::string& name : o.datasets) {
        const std::string base = name.substr(0, name.find('@'));
        if (std::none_of(sharedDatasets().begin(), sharedDatasets().end(),
                         [&](const DatasetIso& d) { return fileStem(d.file) == base; })) {
            std::fprintf(stderr, "octbench-bench: --datasets: '%s' is not in harness/datasets.h\n", base.c_str());
            return 2;
        }
        if (base != name) try {
                parseScaledSpec(name);
            } catch (const std::exception& e) {
                std::fprintf(stderr, "octbench-bench: --datasets: %s\n", e.what());
                return 2;
            }
    }
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;

    // Registration order (dataset, levels, placement outermost) keeps
    // consecutive benchmarks on one device scene; the shard index counts
    // every case, so shards partition the full sweep.
    SceneCache cache;  // destroyed before main returns, while CUDA is still up
    AutoPicks picks;
    std::vector<Case> cases;
    std::vector<std::pair<std::string, DatasetIso>> sets;  // (name, dataset), in --datasets order
    if (o.datasets.empty())
        for (const DatasetIso& d : sharedDatasets()) sets.push_back({fileStem(d.file), d});
    for (const std::string& name : o.datasets)
        for (const DatasetIso& d : sharedDatasets())
            if (fileStem(d.file) == name.substr(0, name.find('@'))) sets.push_back({name, d});
    // The renderer's knob settings: the product of the axes it reads (march
    // its own settings, every other renderer the iso tests, stackless-thesis
    // the thresholds; all of them compositing and shading).
    auto knobs = [&](RendererKind k) {
        std::vector<Case> out;
        for (std::size_t mi = 0; mi < (isMarch(k) ? o.march.size() : 1); ++mi)
            for (std::size_t ti = 0; ti < (isMarch(k) ? 1 : o.isoTests.size()); ++ti)
                for (std::size_t hi = 0; hi < (isThesisStackless(k) ? o.thresholds.size() : 1); ++hi)
                    for (const CompositingSetting& cm : o.compositing)
                        for (bool lit : o.shadings) {
                            Case c{};
                            if (isMarch(k)) c.march = o.march[mi];
                            if (!isMarch(k)) c.isoTest = o.isoTests[ti];
                            if (isThesisStackless(k)) c.threshold = o.thresholds[hi];
                            c.compositing = cm;
                            c.lit = lit;
                            out.push_back(c);
                        }
        return out;
    };
    auto add = [&](const std::string& name, const DatasetIso& d, RendererKind k, int levels, Placement p, bool pick) {
        for (LaunchConfig b : o.blocks)
            for (int reg : o.regs)
                for (Schedule sc : o.schedules)
                  for (int coop : o.coops)
                    for (bool treeCache : o.treeCaches)
                        for (KernelRequest kr : o.kernels)
                            for (Case c : knobs(k)) {
                                if (sc == Schedule::Persistent && reg != 0) continue;  // uncapped only
                                if (sc == Schedule::Spread && b.threads() % 32 != 0) continue;  // whole warps only
                                // Cooperative slow rays: the renderers with the mode, opaque, uncapped, in whole
                                // warps, blocks or spread (core/coop.h).
                                if (coop >= 0 && (!isCooperative(k) || pick || sc == Schedule::Persistent || reg != 0 ||
                                                  b.threads() % 32 != 0 || c.compositing.transparent()))
                                    continue;
                                if (coop >= 0 && kr == KernelRequest::Auto &&
                                    std::count(o.kernels.begin(), o.kernels.end(), KernelRequest::Generic))
                                    continue;  // generic either way: one benchmark
                                b.coopBudget = coop;
                                b.maxRegisters = reg;
                                b.schedule = sc;
                                b.treeCache = treeCache;
                                c.kind = k;
                                c.name = name;
                                c.dataset = d;
                                c.levels = levels;
                                c.launch = b;
                                c.placement = p;
                                c.autoPick = pick;
                                c.kernel = kr;
                                cases.push_back(c);
                            }
    };
    for (const auto& [name, d] : sets) {
        for (int levels : o.levels)
            for (Placement p : o.placements)
                for (RendererKind k : o.renderers) add(name, d, k, levels, p, false);
        if (o.autoPick)  // after the dataset's fixed benchmarks, so its scene is dropped only then
            for (Placement p : o.placements) add(name, d, kReferenceRenderer, 0, p, true);
    }
    for (std::size_t i = 0; i < cases.size(); ++i) {
        if (int(i % std::size_t(o.shards)) != o.shard) continue;
        const Case c = cases[i];
        benchmark::RegisterBenchmark(caseName(c, o).c_str(),
                                     [c, &o, &cache, &picks](benchmark::State& st) { runCase(st, c, o, cache, picks); })
            ->UseManualTime()
            ->Iterations(o.iterations)
            ->Unit(benchmark::kMillisecond);
    }
    addContext(o);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
