// octbench run: the main job. Renders the embedded Marschner-Lobb scene with
// every renderer and compares the images (exit 3 if any differs).
#include "harness/commands/commands.h"
#include "harness/commands/render.h"
#include "harness/scenes.h"
#include "io/image_io.h"

#include <memory>
#include <string>

namespace oct {

Command addRunCommand(CLI::App& app) {
    auto o = std::make_shared<RenderOptions>();
    o->volume = kMainJobVolume;
    o->iso = kMarschnerLobbIso;
    o->renderer = "all";
    o->elevation = kMainJobElevationDeg;
    auto* c = app.add_subcommand(
        "run", "Main job: render the embedded Marschner-Lobb scene with every renderer and compare the images");
    addFrameOptions(c, *o);
    c->add_option("--macro-levels", o->macroLevels, "macro-cell levels L")
        ->check(CLI::Range(kMinMacroLevels, kMaxMacroLevels))
        ->capture_default_str();
    addDeviceOption(c, o->device);
    o->image = imageOutputAvailable() ? "octbench-run.png" : "octbench-run.pam";
    c->add_option("--image", o->image,
                  "the reference renderer's image (.png, .exr or .pam; .pam without OpenImageIO); '' writes none")
        ->capture_default_str();
    c->add_option("--out", o->out, "also write each renderer's image (.png, .exr or .pam)");
    c->add_option("--stats", o->stats, "write per-renderer statistics as JSON");
    c->add_option("--threads", o->threads, "CPU threads (0 = all)")->capture_default_str();
    addGpuOptions(c, o->gpu);
    addCellMaskOption(c, o->cellMasks);
    addRendererParamOptions(c, o->knobs);
    return {c, [o] { return renderVolume(*o); }};
}

}  // namespace oct
