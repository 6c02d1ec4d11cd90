// One run, described and answered in one typed form (issue 27): what a
// command asks of a renderer (RunSpec) and what came back (RunResult). The
// bench and the sweep build RunSpecs and hand them to the GPU seam
// (backend.h) or the CPU loop, render and run take their frames from
// RunSpec::frame(), the one mapping to what a frame reads, and each of
// error's configurations is one (its renderer and settings). results.h
// writes a result under the one key set (runValues).
#pragma once

#include "harness/backend.h"
#include "harness/cpu/cpu_render.h"
#include "harness/record/tile_times.h"
#include "harness/scenes.h"

#include <vector>

namespace oct {

struct RunSpec {
    RendererKind renderer = kReferenceRenderer;
    int macroLevels = kDefaultMacroLevels;
    // iso, the iso test, compositing, shading, and the renderer's declared
    // knobs (variants/params.h).
    RenderParams params;
    int width = 512, height = 512;
    CameraParams camera;
    Placement placement;     // GPU only
    LaunchConfig launch;     // the GPU's; its treeCache, coopBudget and beam reach the CPU loop too
    KernelRequest kernel = KernelRequest::Auto;
    OrbitSettings protocol;  // the thesis' FPS protocol (6.1): frames, step, warm-up, counting pass

    // The frame at the orbit's first angle.
    FrameSettings frame() const {
        FrameSettings s;
        s.width = width;
        s.height = height;
        s.camera = camera;
        s.render = params;
        s.kernel = kernel;
        s.launch = launch;
        return s;
    }
};

// Why `run` cannot run as asked (launchProblem: the launch and the
// cooperative mode, for this renderer and compositing), and the option that
// asks for it; empty when it can. What depends on the device (the kernel's
// threads per block, the tree cache's specialised kernel) the GPU layer
// checks when it chooses the kernel. The early-termination alpha is in
// (0, 1]: an opaque crossing (alpha 1) then always ends its ray, which
// core/render.h's processCell relies on when it finishes the hit after the walk.
inline LaunchProblem validate(const RunSpec& run) {
    if (!(run.params.ertAlpha > 0.0f && run.params.ertAlpha <= 1.0f))
        return {"--compositing", "the early-termination alpha must be in (0, 1]"};
    return launchProblem(run.launch, isCooperative(run.renderer), run.params.alpha);
}

// What a timed run gave: the timed orbits' frames, the counting orbit's
// counters (when it ran), one launch's timeline, and the scene's facts.
struct RunResult {
    std::vector<double> frameMs;  // every timed frame, orbit after orbit
    double wallMs = 0;            // the timed orbits' first event to last: launch gaps included
    OrbitTiming counted;          // the untimed counting orbit: counters, hit pixels, the kernel that ran
    TileTimeSummary tiles;
    SceneFacts scene;
    // The volume's load and (name@N) resampling: once per volume, so every run
    // on it reports the same (as scene's build and upload times, once per scene).
    double loadMs = 0, resampleMs = 0;
    uint64_t firstImageHash = 0;  // a CPU orbit's first frame's image hash (Frame::imageHash); 0 on the GPU
};

}  // namespace oct
