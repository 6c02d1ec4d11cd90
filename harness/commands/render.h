// What `render` and `run` share: their options and the render-compare-report
// loop (harness/commands/render.cpp).
#pragma once

#include "harness/auto/auto_select.h"
#include "harness/options.h"

#include <string>

namespace oct {

struct RenderOptions {
    std::string volume;
    float iso = 0.0f;
    std::string renderer = "reference";
    std::string size = "512x512";
    float angle = 0.0f;
    float elevation = 0.0f;
    int macroLevels = kDefaultMacroLevels;
    bool macroLevelsGiven = false;  // on the command line: restricts --renderer auto to it
    int autoFrames = kDefaultAutoFrames;
    std::string isoTest = "exact";
    std::string shading = "lit";  // lit | flat (ShadingParams::lit)
    float transparent = 0.0f;  // 0 = opaque
    std::string device = "auto";
    std::string out, stats, tileTimes;
    std::string image;  // run: the reference renderer's image, written before the table
    int threads = 0;
    RenderParams knobs;  // the renderers' declared knobs (addRendererParamOptions)
    std::string precision = "float";
    std::string kernel = "auto";  // --kernel auto|generic (core/spec.h)
    std::string cellMasks = "off";  // --cell-masks off|on (core/cell_mask.h)
    GpuOptions gpu;
};

// Renders o.volume with each renderer, prints one table row per renderer,
// checks every image against the reference's and writes --out/--stats;
// exits 3 when several renderers were asked for and an image differs.
int renderVolume(const RenderOptions& o);

// The options `render` and `run` both have.
void addFrameOptions(CLI::App* c, RenderOptions& o);

}  // namespace oct
