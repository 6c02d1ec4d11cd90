// octbench-bench's own flags (harness/bench/bench.cpp's header lists them):
// CLI11 parses them into Options (bench_case.h); the rest of argv is left,
// in order, for Google Benchmark.
#include "harness/bench/bench_case.h"
#include "harness/launch_axes.h"
#include "harness/options.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

namespace oct::bench {

namespace {

// The items of a comma-separated list flag, each parsed by item(); throws
// "empty list" for none.
template <typename F>
auto parseEach(const char* flag, const std::string& s, F item) {
    std::vector<decltype(item(std::string()))> out;
    for (const std::string& x : splitList(s)) out.push_back(item(x));
    if (out.empty()) throw CLI::ValidationError(flag, "empty list");
    return out;
}

// "a:b:c" -> {a, b, c}; empty parts kept.
std::vector<std::string> splitColons(const std::string& s) {
    std::vector<std::string> parts;
    for (std::size_t a = 0, b; a <= s.size(); a = b + 1) {
        b = std::min(s.find(':', a), s.size());
        parts.push_back(s.substr(a, b - a));
    }
    return parts;
}

// One setting of renderer k's declared knobs from KEY=V items (the rest at
// RenderParams' defaults).
RenderParams parseKnobs(const char* flag, RendererKind k, const std::vector<std::string>& items) {
    RenderParams p;
    for (const std::string& item : items) {
        const std::size_t eq = item.find('=');
        const std::string key = item.substr(0, eq);
        const RendererParam* param = nullptr;
        for (const RendererParam& q : rendererParams(k))
            if (key == q.key) param = &q;
        std::string keys;
        for (const RendererParam& q : rendererParams(k)) keys += (keys.empty() ? "" : ", ") + std::string(q.key);
        if (!param)
            throw CLI::ValidationError(flag, std::string(rendererName(k)) + " has no knob '" + key + "' (it has: " +
                                                 (keys.empty() ? "none" : keys) + ")");
        double v = 0;
        if (eq == std::string::npos || !fullNumber(item.substr(eq + 1), v) || !param->accepts(v))
            throw CLI::ValidationError(flag, "expected " + key + "=V with V in " + param->range() +
                                                 (param->type == RendererParam::Type::Real ? "" : ", whole") +
                                                 ", got '" + item + "'");
        param->set(p, v);
    }
    return p;
}

// "R:KEY=V:KEY=V" -> (R, its knob setting).
std::pair<RendererKind, RenderParams> parseSetting(const std::string& s) {
    const std::vector<std::string> parts = splitColons(s);
    RendererKind k{};
    if (!findRenderer(parts[0].c_str(), k))
        throw CLI::ValidationError("--settings", "expected RENDERER:KEY=V[:KEY=V...], no renderer '" + parts[0] + "'");
    return {k, parseKnobs("--settings", k, {parts.begin() + 1, parts.end()})};
}

}  // namespace

Options parseOptions(int& argc, char** argv) {
    Options o;
    CLI::App app{"octbench-bench: the GPU renderers as Google Benchmark benchmarks"};
    app.allow_extras();
    app.set_help_flag("--octbench-help", "print octbench-bench's own flags (--help: Google Benchmark's)");
    std::string shard = "0/1", renderers = "all", datasets = "all", levels = "2,3,4", placements = "tex3d-tex2d",
                size = "512x512", march = "0.5:4:0", kernels = "auto", isoTests = "exact", thresholds,
                compositing = "opaque", shadings = "lit", cellMasks = "off", settings;
    const std::vector<LaunchAxis>& axes = launchAxes();
    std::vector<std::string> launchLists(axes.size());  // per launch axis its list; default LaunchConfig{}'s text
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
    for (std::size_t i = 0; i < axes.size(); ++i) {
        launchLists[i] = axes[i].text(LaunchConfig{});
        app.add_option(axes[i].listOption, launchLists[i], axes[i].listHelp);
    }
    app.add_option("--kernels", kernels,
                   "comma-separated: auto (the scene's specialised kernel where the curated set has one, "
                   "core/spec.h), generic (the run-time generic kernel, the baseline)");
    app.add_option("--placements", placements, "comma-separated VOLUME-TREE placements, or all");
    app.add_option("--cell-masks", cellMasks,
                   "comma-separated: off, on (occupancy masks, core/cell_mask.h: empty cells and leaves skipped "
                   "without reading their corners; same image). dda and march never read them: off only");
    app.add_option("--settings", settings,
                   "comma-separated RENDERER:KEY=V[:KEY=V...] settings of a renderer's declared knobs "
                   "(variants/params.h; e.g. march:march_step=0.25:march_refine=2), one benchmark each; the "
                   "renderers named here take these instead of --march's or --stackless-thresholds'");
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
    std::vector<std::vector<std::string>> launchItems;
    for (std::size_t i = 0; i < axes.size(); ++i)
        launchItems.push_back(parseEach(axes[i].listOption, launchLists[i], [](const std::string& x) { return x; }));
    o.launches = launchProduct(launchItems);  // throws, under the list option, for an item that is none
    o.kernels = parseEach("--kernels", kernels, [](const std::string& k) { return parseKernelRequest("--kernels", k); });
    o.cellMasks = parseEach("--cell-masks", cellMasks, [](const std::string& m) { return parseCellMasks("--cell-masks", m); });
    if (placements == "all")
        o.placements.assign(std::begin(kAllPlacements), std::end(kAllPlacements));
    else
        o.placements = parseEach("--placements", placements,
                                 [](const std::string& p) { return parsePlacementOption("--placements", p); });
    // The declared knobs' settings per renderer: the shorthands first, then --settings.
    RendererKind marchKind{}, thesisKind{};
    findRenderer("march", marchKind);
    findRenderer("stackless-thesis", thesisKind);
    o.knobSettings[std::size_t(marchKind)] = parseEach("--march", march, [&](const std::string& m) {
        const std::vector<std::string> hks = splitColons(m);
        try {
            if (hks.size() != 3) throw CLI::ValidationError("--march", "");
            return parseKnobs("--march", marchKind,
                              {"march_step=" + hks[0], "march_refine=" + hks[1], "march_skip_empty=" + hks[2]});
        } catch (const CLI::ValidationError&) {
            throw CLI::ValidationError("--march", "expected H:K:S (h in [1e-4, 64] cells, k a whole 0..64, s 0 or 1), "
                                                  "got '" + m + "'");
        }
    });
    if (!thresholds.empty())
        o.knobSettings[std::size_t(thesisKind)] = parseEach("--stackless-thresholds", thresholds, [&](const std::string& t) {
            return parseKnobs("--stackless-thresholds", thesisKind, {"stackless_threshold=" + t});
        });
    if (!settings.empty()) {
        std::array<bool, kRendererCount> named{};
        for (const auto& [k, p] : parseEach("--settings", settings, parseSetting)) {
            if (std::find(o.renderers.begin(), o.renderers.end(), k) == o.renderers.end())
                throw CLI::ValidationError("--settings", std::string("names ") + rendererName(k) +
                                                             ", which --renderers leaves out");
            if (!named[std::size_t(k)]) o.knobSettings[std::size_t(k)].clear();
            named[std::size_t(k)] = true;
            o.knobSettings[std::size_t(k)].push_back(p);
        }
    }
    o.isoTests = parseEach("--iso-tests", isoTests, [](const std::string& t) { return parseIsoTest("--iso-tests", t); });
    o.compositing = parseEach("--compositing", compositing, [](const std::string& m) {
        CompositingSetting cm;
        int used = 0;
        if (m != "opaque" &&
            (std::sscanf(m.c_str(), "%f:%f%n", &cm.alpha, &cm.ertAlpha, &used) != 2 || used != int(m.size()) ||
             !(cm.alpha > 0 && cm.alpha < 1) || !(cm.ertAlpha > 0 && cm.ertAlpha <= 1)))
            throw CLI::ValidationError("--compositing",
                                       "expected opaque or A:E (0 < A < 1, 0 < E <= 1), got '" + m + "'");
        return cm;
    });
    o.shadings = parseEach("--shadings", shadings, [](const std::string& sh) { return parseShading("--shadings", sh); });
    parseSize("--size", size, o.width, o.height);
    o.counters = !noCounters;

    const std::vector<std::string> rest = app.remaining();
    argc = 1;
    static std::vector<std::string> kept;  // argv's strings must outlive benchmark::Initialize
    kept = rest;
    for (std::string& r : kept) argv[argc++] = r.data();
    argv[argc] = nullptr;
    return o;
}

}  // namespace oct::bench
