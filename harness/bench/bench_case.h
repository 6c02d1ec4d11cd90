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
#include "harness/launch_axes.h"
#include "harness/options.h"
#include "harness/run.h"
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
    // The product of the launch axes' lists (harness/launch_axes.h launchProduct).
    std::vector<LaunchConfig> launches{LaunchConfig{}};
    std::vector<KernelRequest> kernels{KernelRequest::Auto};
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
    std::vector<bool> cellMasks{false};  // RenderParams::cellMasks (core/cell_mask.h); dda and march: off only
    int width = 512, height = 512;
    int frames = 360, warmup = 10, iterations = 1;
    bool counters = true;
    bool autoPick = false;  // `auto` in --renderers
    int autoFrames = kDefaultAutoFrames;
};

// One benchmark: a run description (harness/run.h) of a dataset as named
// on the command line.
struct Case {
    RunSpec run;
    std::string name;  // the dataset as named on the command line (stem, or stem@N)
    DatasetIso dataset;
    bool autoPick = false;  // `auto`: the renderer and levels come from the calibration
};

// The quality knobs that differ from the defaults, for the name
// ("/linear/thr0.01/a0.3-ert0.9/flat"; a renderer's knobs as one token group
// of tag+value, those it names always and those off their default: march's
// "/march_step0.5-march_refine4-march_skip_empty0"), and all of them for the
// label (" iso_test=exact stackless_threshold=0.001 alpha=1 shading=lit",
// ert_alpha where it applies), the keys analysis/error_plot.py matches
// against octbench error's CSV columns.
inline std::string qualityName(const RunSpec& r) {
    const RenderParams& p = r.params;
    std::string n = p.isoTest == IsoTest::Linear ? "/linear" : "", knobs;
    for (const RendererParam& k : rendererParams(r.renderer))
        if (k.alwaysNamed || !k.isDefault(p)) knobs += (knobs.empty() ? "/" : "-") + (k.tag + k.text(p));
    n += knobs;
    char b[64];
    if (p.alpha < 1.0f) {
        std::snprintf(b, sizeof b, "/a%g-ert%g", double(p.alpha), double(p.ertAlpha));
        n += b;
    }
    if (!p.shading.lit) n += "/flat";
    return p.cellMasks ? n + "/masks" : n;
}

inline std::string qualityLabel(const RunSpec& r) {
    const RenderParams& p = r.params;
    std::string l = std::string(" iso_test=") + (p.isoTest == IsoTest::Linear ? "linear" : "exact");
    for (const RendererParam& k : rendererParams(r.renderer)) l += std::string(" ") + k.key + "=" + k.text(p);
    char b[64];
    std::snprintf(b, sizeof b, " alpha=%g", double(p.alpha));
    l += b;
    if (p.alpha < 1.0f) {
        std::snprintf(b, sizeof b, " ert_alpha=%g", double(p.ertAlpha));
        l += b;
    }
    return l + " shading=" + (p.shading.lit ? "lit" : "flat") + " cell_masks=" + (readsCellMasks(r.renderer, p) ? "on" : "off");
}

inline std::string caseName(const Case& c) {
    const RunSpec& r = c.run;
    char iso[32];
    std::snprintf(iso, sizeof iso, "%g", double(c.dataset.iso));
    return std::string("fps/") + (c.autoPick ? "auto" : rendererName(r.renderer)) + "/" + c.name + "/L" +
           (c.autoPick ? "auto" : std::to_string(r.macroLevels)) + "/iso" + iso + "/" + launchLabel(r.launch) + "/" +
           placementLabel(r.placement) + "/" + std::to_string(r.width) + "x" + std::to_string(r.height) +
           qualityName(r) + (r.kernel == KernelRequest::Generic ? "/generic" : "");
}

// The axes as data: "renderer=dda dataset=aneurism iso=80 levels=3
// threads=256 block=16x16 reg=0 ... placement=tex3d-tex2d size=512x512 ...",
// the launch axes' key=text in their declaration order (harness/launch_axes.h).
inline std::string caseLabel(const Case& c) {
    const RunSpec& r = c.run;
    char iso[32];
    std::snprintf(iso, sizeof iso, "%g", double(c.dataset.iso));
    std::string launch = " threads=" + std::to_string(r.launch.threads());
    for (const LaunchAxis& a : launchAxes()) launch += std::string(" ") + a.key + "=" + a.text(r.launch);
    return std::string("renderer=") + rendererName(r.renderer) + " dataset=" + c.name + " iso=" + iso +
           " levels=" + std::to_string(r.macroLevels) + launch + " placement=" + placementLabel(r.placement) +
           " size=" + std::to_string(r.width) + "x" + std::to_string(r.height) + qualityLabel(r) +
           " kernel_request=" + kernelRequestName(r.kernel);
}

// Parses our flags and leaves the rest (in order) in argv for
// benchmark::Initialize. Throws CLI::ParseError or std::invalid_argument
// (harness/bench/bench_options.cpp).
Options parseOptions(int& argc, char** argv);

}  // namespace oct::bench
