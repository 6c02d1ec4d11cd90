// octbench-bench's benchmark cases: its options (harness/bench/bench.cpp
// parses them), one case per benchmark, and the case's name and label (the
// axes as text, which analysis/ reads).
#pragma once

#include "core/render.h"
#include "core/spec.h"
#include "gpu/launch_config.h"
#include "gpu/placement.h"
#include "harness/auto/auto_select.h"
#include "harness/datasets.h"
#include "harness/options.h"
#include "variants/variants.h"

#include <array>
#include <cstdio>
#include <string>
#include <vector>

namespace oct::bench {

// One compositing setting (RenderParams::alpha, ertAlpha): alpha 1 is the
// opaque first hit; below 1 each crossing adds alpha and the ray stops once
// its accumulated opacity reaches ertAlpha (1: no early termination).
struct CompositingSetting {
    float alpha = RenderParams{}.alpha;
    float ertAlpha = RenderParams{}.ertAlpha;
    bool transparent() const { return alpha < 1.0f; }
};

struct Options {
    std::string data;  // empty: dataDirectory()'s default
    int shard = 0, shards = 1;
    std::vector<RendererKind> renderers{kAllRenderers.begin(), kAllRenderers.end()};
    std::vector<std::string> datasets;  // file stems; empty = all
    std::vector<int> levels{2, 3, 4};
    std::vector<LaunchConfig> blocks{LaunchConfig{}};
    std::vector<int> regs{0};
    std::vector<Schedule> schedules{Schedule::Blocks};
    std::vector<int> coops{-1};  // cooperative slow rays' budgets (core/coop.h); -1 = off
    std::vector<KernelRequest> kernels{KernelRequest::Auto};
    std::vector<bool> treeCaches{false};
    std::vector<Placement> placements{Placement{}};
    // Per renderer, the settings of its declared knobs (variants/params.h;
    // only those fields of each RenderParams are read), one benchmark each:
    // --settings, --march, --stackless-thresholds. Default: one, RenderParams'.
    std::array<std::vector<RenderParams>, kRendererCount> knobSettings = [] {
        std::array<std::vector<RenderParams>, kRendererCount> a;
        for (auto& v : a) v.assign(1, RenderParams{});
        return a;
    }();
    // Issue 12's image-quality axes: the iso test (every renderer but the
    // samplers, samplesField), compositing, shading.
    std::vector<IsoTest> isoTests{IsoTest::Exact};
    std::vector<CompositingSetting> compositing{CompositingSetting{}};
    std::vector<bool> shadings{true};  // ShadingParams::lit
    int width = 512, height = 512;
    int frames = 360, warmup = 10, iterations = 1;
    bool counters = true;
    bool autoPick = false;  // `auto` in --renderers
    int autoFrames = kDefaultAutoFrames;
};

struct Case {
    RendererKind kind;
    std::string name;  // the dataset as named on the command line (stem, or stem@N)
    DatasetIso dataset;
    int levels;
    LaunchConfig launch;
    Placement placement;
    RenderParams knobs;  // the renderer's declared knobs are read from here (variants/params.h)
    bool autoPick = false;  // `auto`: kind and levels come from the calibration
    KernelRequest kernel = KernelRequest::Auto;
    IsoTest isoTest = IsoTest::Exact;  // samplers (march): always Exact (they have no iso test)
    CompositingSetting compositing;
    bool lit = true;  // ShadingParams::lit
};


// The quality knobs that differ from the defaults, for the name
// ("/linear/thr0.01/a0.3-ert0.9/flat"; a renderer's knobs as one token group
// of tag+value, those it names always and those off their default: march's
// "/march_step0.5-march_refine4-march_skip_empty0"), and all of them for the
// label (" iso_test=exact stackless_threshold=0.001 alpha=1 shading=lit",
// ert_alpha where it applies), the keys analysis/error_plot.py matches
// against octbench error's CSV columns.
inline std::string qualityName(const Case& c) {
    std::string n = c.isoTest == IsoTest::Linear ? "/linear" : "", knobs;
    for (const RendererParam& p : rendererParams(c.kind))
        if (p.alwaysNamed || !p.isDefault(c.knobs)) knobs += (knobs.empty() ? "/" : "-") + (p.tag + p.text(c.knobs));
    n += knobs;
    char b[64];
    if (c.compositing.transparent()) {
        std::snprintf(b, sizeof b, "/a%g-ert%g", double(c.compositing.alpha), double(c.compositing.ertAlpha));
        n += b;
    }
    return c.lit ? n : n + "/flat";
}

inline std::string qualityLabel(const Case& c) {
    std::string l = std::string(" iso_test=") + (c.isoTest == IsoTest::Linear ? "linear" : "exact");
    for (const RendererParam& p : rendererParams(c.kind)) l += std::string(" ") + p.key + "=" + p.text(c.knobs);
    char b[64];
    std::snprintf(b, sizeof b, " alpha=%g", double(c.compositing.alpha));
    l += b;
    if (c.compositing.transparent()) {
        std::snprintf(b, sizeof b, " ert_alpha=%g", double(c.compositing.ertAlpha));
        l += b;
    }
    return l + " shading=" + (c.lit ? "lit" : "flat");
}

inline std::string caseName(const Case& c, const Options& o) {
    char iso[32];
    std::snprintf(iso, sizeof iso, "%g", double(c.dataset.iso));
    return std::string("fps/") + (c.autoPick ? "auto" : rendererName(c.kind)) + "/" + c.name + "/L" +
           (c.autoPick ? "auto" : std::to_string(c.levels)) +
           "/iso" + iso + "/" + launchLabel(c.launch) + "/" + placementLabel(c.placement) + "/" +
           std::to_string(o.width) + "x" + std::to_string(o.height) + qualityName(c) +
           (c.kernel == KernelRequest::Generic ? "/generic" : "");
}

// The axes as data: "renderer=dda dataset=aneurism iso=80 levels=3
// threads=256 block=16x16 reg=0 placement=tex3d-tex2d size=512x512".
inline std::string caseLabel(const Case& c, const Options& o) {
    char iso[32];
    std::snprintf(iso, sizeof iso, "%g", double(c.dataset.iso));
    return std::string("renderer=") + rendererName(c.kind) + " dataset=" + c.name + " iso=" + iso +
           " levels=" + std::to_string(c.levels) + " threads=" + std::to_string(c.launch.threads()) + " block=" +
           std::to_string(c.launch.blockX) + "x" + std::to_string(c.launch.blockY) + " reg=" +
           std::to_string(c.launch.maxRegisters) + " schedule=" + scheduleName(c.launch.schedule) +
           " tree_cache=" + (c.launch.treeCache ? "shared" : "none") + " coop=" + std::to_string(c.launch.coopBudget) +
           " placement=" + placementLabel(c.placement) + " size=" +
           std::to_string(o.width) + "x" + std::to_string(o.height) + qualityLabel(c) +
           " kernel_request=" + kernelRequestName(c.kernel);
}

// Parses our flags and leaves the rest (in order) in argv for
// benchmark::Initialize. Throws CLI::ParseError or std::invalid_argument
// (harness/bench/bench_options.cpp).
Options parseOptions(int& argc, char** argv);

}  // namespace oct::bench
