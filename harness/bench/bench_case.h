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

#include <cstdio>
#include <string>
#include <vector>

namespace oct::bench {

// One setting of the march renderer's knobs (RenderParams::march*).
struct MarchSetting {
    float step = RenderParams{}.marchStep;
    int refine = RenderParams{}.marchRefine;
    bool skipEmpty = RenderParams{}.marchSkipEmpty;
};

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
    std::vector<MarchSetting> march{MarchSetting{}};
    // Issue 12's image-quality axes: the iso test (every renderer but march),
    // the thesis' stackless threshold (stackless-thesis only), compositing.
    std::vector<IsoTest> isoTests{IsoTest::Exact};
    std::vector<float> thresholds{RenderParams{}.stacklessThreshold};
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
    MarchSetting march;  // read by the march renderer only
    bool autoPick = false;  // `auto`: kind and levels come from the calibration
    KernelRequest kernel = KernelRequest::Auto;
    IsoTest isoTest = IsoTest::Exact;  // march: always Exact (it has no iso test)
    float threshold = RenderParams{}.stacklessThreshold;  // read by stackless-thesis only
    CompositingSetting compositing;
    bool lit = true;  // ShadingParams::lit
};


inline bool isMarch(RendererKind k) { return std::string(rendererName(k)) == "march"; }
inline bool isThesisStackless(RendererKind k) { return std::string(rendererName(k)) == "stackless-thesis"; }

inline std::string marchSuffix(const Case& c, const char* sep, const char* eq) {
    if (!isMarch(c.kind)) return "";
    char b[96];
    std::snprintf(b, sizeof b, "%smarch_step%s%g%smarch_refine%s%d%smarch_skip_empty%s%d", sep, eq, double(c.march.step),
                  sep, eq, c.march.refine, sep, eq, c.march.skipEmpty ? 1 : 0);
    return b;
}

// The quality knobs that differ from the defaults, for the name
// ("/linear/thr0.01/a0.3-ert0.9/flat"), and all of them for the label
// (" iso_test=exact alpha=1 shading=lit", plus stackless_threshold and ert_alpha where
// they apply), the keys analysis/error_plot.py matches against octbench
// error's CSV columns.
inline std::string qualityName(const Case& c) {
    char b[96] = "";
    int n = 0;
    if (c.isoTest == IsoTest::Linear) n += std::snprintf(b + n, sizeof b - std::size_t(n), "/linear");
    if (isThesisStackless(c.kind) && c.threshold != RenderParams{}.stacklessThreshold)
        n += std::snprintf(b + n, sizeof b - std::size_t(n), "/thr%g", double(c.threshold));
    if (c.compositing.transparent())
        n += std::snprintf(b + n, sizeof b - std::size_t(n), "/a%g-ert%g", double(c.compositing.alpha),
                           double(c.compositing.ertAlpha));
    if (!c.lit) std::snprintf(b + n, sizeof b - std::size_t(n), "/flat");
    return b;
}

inline std::string qualityLabel(const Case& c) {
    char b[128];
    int n = std::snprintf(b, sizeof b, " iso_test=%s", c.isoTest == IsoTest::Linear ? "linear" : "exact");
    if (isThesisStackless(c.kind))
        n += std::snprintf(b + n, sizeof b - std::size_t(n), " stackless_threshold=%g", double(c.threshold));
    n += std::snprintf(b + n, sizeof b - std::size_t(n), " alpha=%g", double(c.compositing.alpha));
    if (c.compositing.transparent())
        n += std::snprintf(b + n, sizeof b - std::size_t(n), " ert_alpha=%g", double(c.compositing.ertAlpha));
    std::snprintf(b + n, sizeof b - std::size_t(n), " shading=%s", c.lit ? "lit" : "flat");
    return b;
}

inline std::string caseName(const Case& c, const Options& o) {
    char iso[32];
    std::snprintf(iso, sizeof iso, "%g", double(c.dataset.iso));
    return std::string("fps/") + (c.autoPick ? "auto" : rendererName(c.kind)) + "/" + c.name + "/L" +
           (c.autoPick ? "auto" : std::to_string(c.levels)) +
           "/iso" + iso + "/" + launchLabel(c.launch) + "/" + placementLabel(c.placement) + "/" +
           std::to_string(o.width) + "x" + std::to_string(o.height) +
           (isMarch(c.kind) ? "/" + marchSuffix(c, "-", "").substr(1) : "") + qualityName(c) +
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
           std::to_string(o.width) + "x" + std::to_string(o.height) + marchSuffix(c, " ", "=") + qualityLabel(c) +
           " kernel_request=" + kernelRequestName(c.kernel);
}

// Parses our flags and leaves the rest (in order) in argv for
// benchmark::Initialize. Throws CLI::ParseError or std::invalid_argument
// (harness/bench/bench_options.cpp).
Options parseOptions(int& argc, char** argv);

}  // namespace oct::bench
