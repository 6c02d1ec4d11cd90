// octbench-bench's own flags (harness/bench/bench.cpp's header lists them):
// CLI11 parses them into Options (bench_case.h); the rest of argv is left,
// in order, for Google Benchmark.
#include "harness/bench/bench_case.h"
#include "harness/options.h"
#include "gpu/register_caps.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <string>
#include <vector>

namespace oct::bench {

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
                   "x --levels on the GPU, then measure the fastest; harness/auto/auto_select.h)");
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

}  // namespace oct::bench
