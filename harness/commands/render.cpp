// octbench render VOLUME --iso V [--renderer NAME|all|auto] ...: renders with one
// or all renderers and compares each image with the reference's; auto
// first picks the renderer and macro-cell size (harness/auto/auto_select.h).
#include "harness/commands/render.h"

#include "harness/auto/auto_select.h"
#include "harness/commands/commands.h"
#include "harness/check/image_diff.h"
#include "harness/launch_axes.h"
#include "harness/record/results.h"
#include "harness/run.h"
#include "harness/scenes.h"
#include "harness/session.h"
#include "io/image_io.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace oct {

namespace {

std::string outPathFor(const std::string& out, const std::string& name, bool many) {
    if (!many) return out;
    auto dot = out.find_last_of('.');
    return dot == std::string::npos ? out + "-" + name : out.substr(0, dot) + "-" + name + out.substr(dot);
}

nlohmann::json diffJson(const ImageDiff& d) {
    return {{"hit_mismatches", d.hitMismatches},
            {"colour_mismatches", d.colourMismatches},
            {"max_colour_diff", d.maxColourDiff},
            {"passes", d.passes()}};
}

struct RenderOutcome {
    nlohmann::json stats = nlohmann::json::array();
    CellMaskBuild mask;   // --cell-masks on: the isovalue's masks as built (bytes 0 when none were)
    bool allIdentical = true;
    Device device = Device::Cpu;  // the device that rendered
};

// The run description of render's and run's options: all but the renderer
// (one table row each), the GPU placement and the launch axes the CPU loop
// does not read, which are parsed only where the GPU renders (renderTable).
RunSpec runFrom(const RenderOptions& o) {
    RunSpec run;
    parseSize("--size", o.size, run.width, run.height);
    run.camera.angleDeg = o.angle;
    run.camera.elevationDeg = o.elevation;
    run.macroLevels = o.macroLevels;
    RenderParams& p = run.params;
    p.iso = o.iso;
    p.isoTest = parseIsoTest("--iso-test", o.isoTest);
    p.shading.lit = parseShading("--shading", o.shading);
    if (o.transparent < 0.0f || o.transparent > 1.0f)
        throw CLI::ValidationError("--transparent", "alpha must be in (0, 1]");
    p.alpha = o.transparent > 0.0f ? o.transparent : 1.0f;
    applyRendererParams(p, o.knobs);
    p.cellMasks = parseCellMasks("--cell-masks", o.cellMasks);
    run.kernel = parseKernelRequest("--kernel", o.kernel);
    run.launch = launchFromTexts(o.gpu.launch, true);  // the axes the CPU loop reads too (harness/launch_axes.h)
    if (const LaunchProblem problem = validate(run)) throw CLI::ValidationError(problem.flag, problem.reason);
    return run;
}

void printRow(const PreparedVolume& pv, RendererKind k, const Frame& f, const std::string& same,
              const nlohmann::json& extra) {
    auto perRay = [&](int i) { return double(f.counters.sum[i]) / double(f.rays()); };
    char stack[32];
    std::snprintf(stack, sizeof stack, "%u/%u", stackBytes(k, pv.layout().depth), stackBytes(k, kMaxTreeDepth));
    double first = perRay(RayCounterIndex::firstEntries);
    std::printf("%-16s %9.3f %8.2f %10llu %016llx %5s %9s %7.2f %7.2f %7.2f %7.2f %6.1f%%\n", rendererName(k),
                f.milliseconds, f.milliseconds > 0 ? double(f.rays()) / (f.milliseconds * 1e3) : 0.0,
                static_cast<unsigned long long>(f.hitPixels), static_cast<unsigned long long>(f.imageHash()),
                same.c_str(), stack, perRay(RayCounterIndex::cellsStepped), perRay(RayCounterIndex::macroCellsEntered),
                perRay(RayCounterIndex::nodesEntered), perRay(RayCounterIndex::upMoves),
                first > 0 ? 100.0 * perRay(RayCounterIndex::singleChildNodes) / first : 0.0);
    if (extra.contains("vs_cpu"))
        std::printf("  %-14s %d registers, %llu B local, occupancy %.0f%%; vs CPU: %llu hit/miss, %llu colour "
                    "mismatches (max diff %.2g)\n",
                    "", extra["registers"].get<int>(), (unsigned long long)extra["local_bytes"].get<uint64_t>(),
                    100.0 * extra["occupancy"].get<double>(),
                    (unsigned long long)extra["vs_cpu"]["hit_mismatches"].get<uint64_t>(),
                    (unsigned long long)extra["vs_cpu"]["colour_mismatches"].get<uint64_t>(),
                    extra["vs_cpu"]["max_colour_diff"].get<double>());
    std::fflush(stdout);
}

// Renders with each renderer, prints one table row per renderer and checks
// each image against the reference image: bit-identical float RGBA on the
// CPU; on the GPU bit-identical or within the agreement criterion (hit/miss
// on 99.99% of pixels, colour within 1/255), and each GPU image is also
// compared with the CPU image of the same renderer.
// Each renderer's --stats entry is its one-frame run's row (runRow: the
// bench's key set and the run's spec) with the frame's own facts.
RenderOutcome renderTable(const PreparedVolume& pv, const std::vector<RendererKind>& kinds, RunSpec run,
                          const FrameSettings& s, Device device, bool autoDevice, const GpuOptions& gpu,
                          const std::string& out, const std::string& tileCsv, const std::string& referenceImage,
                          double loadMs) {
    RenderOutcome r;
    run.protocol.frames = 1;  // each renderer's row is one frame, untimed before it
    run.protocol.warmupFrames = 0;
    std::unique_ptr<Session> session;
    const LaunchConfig cpuLaunch = run.launch;
    if (device == Device::Gpu) {
        run.placement = parsePlacementOption("--placement", gpu.placement);
        run.launch = parseLaunchOption(gpu);
        run.launch.beam = cpuLaunch.beam;  // --beam, or auto's choice of it
        try {
            session = Session::open(Device::Gpu, pv, run);
            std::printf("GPU: %s, %s placement, launch %s; scene uploaded in %.1f ms\n",
                        session->deviceLabel().c_str(), gpu.placement.c_str(), launchLabel(run.launch).c_str(),
                        session->scene().uploadMs);
        } catch (const GpuError& e) {
            if (!autoDevice) throw;
            std::fprintf(stderr, "octbench: %s: rendering on the CPU instead\n", e.what());
            device = Device::Cpu;
            run.placement = {};
            run.launch = cpuLaunch;
        }
    }
    if (!session) session = Session::open(Device::Cpu, pv, run, {s.threads, s.precision});
    r.device = device;
    std::vector<std::string> tileLines;  // GPU: each renderer's launch timeline, after the table
    // One renderer's frame; its row's run result into `result`; on the GPU
    // also its kernel's facts, its image against the CPU's and one more timed
    // launch's timeline.
    auto renderOne = [&](RendererKind k, nlohmann::json& extra, RunResult& result) -> Frame {
        run.renderer = k;
        Frame f = session->frame(run, &result);
        result.loadMs = loadMs;
        if (GpuSession* g = session->gpu()) {
            kernelFactsJson(result.counted.kernel, extra);
            extra["vs_cpu"] = diffJson(compareImages(f, pv.renderCpu(k, s)));
            result.tiles =
                g->tileTimes(k, run.frame(), tileCsv.empty() ? "" : outPathFor(tileCsv, rendererName(k), kinds.size() > 1));
            extra["tile_times"] = tileTimesJson(result.tiles);
            tileLines.push_back(std::string(rendererName(k)) + ": " +
                                tileTimesLine(result.tiles, run.launch.schedule == Schedule::Persistent ? "tile" : "warp"));
        }
        return f;
    };
    std::printf("%-16s %9s %8s %10s %16s %5s %9s %7s %7s %7s %7s %7s\n", "renderer", "ms", "Mrays/s", "hit_pixels",
                "image_hash", "same", "stack_B", "cells", "macro", "nodes", "up", "1child");
    Frame ref;
    nlohmann::json refExtra = nlohmann::json::object();
    RunResult refResult;
    bool haveRef = false;
    for (RendererKind k : kinds)
        if (k == kReferenceRenderer) ref = renderOne(k, refExtra, refResult), haveRef = true;

    for (RendererKind k : kinds) {
        nlohmann::json extra = nlohmann::json::object();
        RunResult result;
        Frame f = k == kReferenceRenderer ? ref : renderOne(k, extra, result);
        if (k == kReferenceRenderer) extra = refExtra, result = refResult;
        // Exact renderers must equal the reference (on the GPU: agree with it);
        // the others are only measured against it: "(N)" differing pixels.
        const bool exact = isExact(k);
        std::string same = "-";
        if (haveRef) {
            bool eq = f.rgba == ref.rgba;
            same = eq ? "yes" : "NO";
            if (!eq && (device == Device::Gpu || !exact)) {
                ImageDiff d = compareImages(f, ref);
                extra["vs_reference"] = diffJson(d);
                const uint64_t n = d.hitMismatches + d.colourMismatches;
                eq = exact ? d.passes() : true;
                same = !exact ? "(" + std::to_string(n) + ")" : (eq ? "~" + std::to_string(n) : "NO");
            }
            r.allIdentical = r.allIdentical && eq;
        }
        printRow(pv, k, f, same, extra);
        if (f.counters.capHits()) {
            std::printf("  %s: %llu rays reached the iteration cap%s\n", rendererName(k),
                        static_cast<unsigned long long>(f.counters.capHits()),
                        exact ? "" : " (expected of this renderer: it has no exactness guarantee)");
            r.allIdentical = r.allIdentical && !exact;
        }
        run.renderer = k;
        nlohmann::json j = runRow(run, result);  // run.launch: the GPU's, or the default on the CPU
        j.update(frameFactsJson(f, k, deviceName(device), s.precision));
        j.update(extra);
        r.stats.push_back(j);
        if (!out.empty()) writeImage(outPathFor(out, rendererName(k), kinds.size() > 1), f.width, f.height, f.rgba.data());
    }
    if (haveRef && !referenceImage.empty()) {
        writeImage(referenceImage, ref.width, ref.height, ref.rgba.data());
        std::printf("image: %s (the reference renderer's)\n", referenceImage.c_str());
    }
    if (std::any_of(kinds.begin(), kinds.end(), [&](RendererKind k) { return readsCellMasks(k, s.render); })) {
        if (session->gpu()) {
            const SceneFacts f = session->scene();
            r.mask.bytes = f.maskBytes;
            r.mask.buildMs = f.maskBuildMs;
        } else {
            r.mask = pv.cellMask(s.render.iso);
        }
        if (r.mask.bytes)
            std::printf("cell masks: %.2f MiB, built on the %s in %.2f ms (apart from the frame times)\n",
                        double(r.mask.bytes) / (1024.0 * 1024.0), session->gpu() ? "GPU" : "CPU", r.mask.buildMs);
    }
    if (!tileLines.empty()) std::printf("one more timed launch each, every warp's start and end (harness/record/tile_times.h):\n");
    for (const std::string& line : tileLines) std::printf("  %s\n", line.c_str());
    return r;
}

// --renderer auto: calibrates on `device` (harness/auto/auto_select.h), falling
// back to the CPU when the GPU was only auto-detected and cannot take the
// scene; prints the table and returns the choice.
AutoChoice calibrateAuto(const RenderOptions& o, std::shared_ptr<const HostVolume> v, const FrameSettings& s,
                         Device& device) {
    AutoSettings a;
    if (o.macroLevelsGiven) a.levels = {o.macroLevels};  // an explicit L restricts the candidates
    a.frames = o.autoFrames;
    a.device = device;
    a.chooseBeam = true;  // with --beam N: each candidate with and without it
    FrameSettings cs = s;  // the candidates' frames, under the GPU's launch there
    if (device == Device::Gpu) {
        a.placement = parsePlacementOption("--placement", o.gpu.placement);
        cs.launch = parseLaunchOption(o.gpu);
    }
    AutoChoice c;
    try {
        c = calibrate(v, cs, a);
    } catch (const GpuError& e) {
        if (device != Device::Gpu || o.device != "auto") throw;
        std::fprintf(stderr, "octbench: %s: calibrating and rendering on the CPU instead\n", e.what());
        device = a.device = Device::Cpu;
        a.placement = {};
        c = calibrate(v, s, a);
    }
    printAutoTable(c, stdout);
    return c;
}

}  // namespace

int renderVolume(const RenderOptions& o) {
    RunSpec run = runFrom(o);
    FrameSettings s = run.frame();
    s.threads = o.threads;
    s.precision = parsePrecision("--precision", o.precision);
    const bool autoPick = o.renderer == "auto";
    std::vector<RendererKind> kinds = autoPick ? autoRenderers() : parseRenderers("--renderer", o.renderer);
    // Before the device is resolved, so the refusal does not depend on
    // whether this host has a GPU.
    if (s.precision == Precision::Double && o.device == "gpu")
        throw CLI::ValidationError("--precision", "double renders on the CPU only (the GPU kernels are float); "
                                                  "use --device cpu");
    if (s.render.alpha < 1.0f) {  // the oracle names one macro cell per pixel: opaque only
        const std::size_t before = kinds.size();
        kinds.erase(std::remove_if(kinds.begin(), kinds.end(), needsOracleHints), kinds.end());
        if (kinds.empty()) throw CLI::ValidationError("--renderer", "the oracle renders opaque images only");
        if (kinds.size() != before) std::printf("(oracle left out: opaque images only)\n");
    }
    for (const std::string* path : {&o.out, &o.image})
        if (!path->empty() && imageFormatFromPath(*path) != ImageFormat::PAM && !imageOutputAvailable())
            throw std::runtime_error(*path + ": this build has no PNG/EXR output (OpenImageIO off); .pam works");
    const auto t0 = std::chrono::steady_clock::now();
    auto v = std::make_shared<HostVolume>(loadVolumeOrBuiltin(o.volume));
    const double loadMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    Device device = s.precision == Precision::Double
                              ? Device::Cpu  // --device auto: the CPU, the only device with a double path
                              : resolveDevice(parseDevice(o.device));  // after the input is known to be good
    std::unique_ptr<PreparedVolume> pv;
    nlohmann::json autoBlock;
    if (autoPick) {
        AutoChoice c = calibrateAuto(o, v, s, device);
        kinds = {c.kind()};
        run.params.cellMasks = s.render.cellMasks = c.cellMasks();  // auto's choices, as L
        run.launch.beam = s.launch.beam = c.beam();
        autoBlock = autoJson(c);
        pv = std::move(c.prepared);
    } else {
        pv = PreparedVolume::create(v, o.macroLevels);
    }
    const OctreeLayout& l = pv->layout();
    std::printf("%s: %lldx%lldx%lld %s, iso %g (%s%s), %dx%d, angle %g, %d-level macro cells (depth %d), device %s%s\n",
                v->source.c_str(), (long long)v->dims[0], (long long)v->dims[1], (long long)v->dims[2],
                voxelTypeName(v->type), s.render.iso, o.isoTest.c_str(),
                s.render.alpha < 1.0f ? (", alpha " + std::to_string(s.render.alpha)).c_str() : ", opaque", s.width,
                s.height, s.camera.angleDeg, l.macroLevels, l.depth, deviceName(device),
                s.precision == Precision::Double ? ", double precision" : "");
    std::printf("volume loaded in %.1f ms, octree built in %.1f ms\n", loadMs, pv->buildMs());
    if (!o.tileTimes.empty() && device != Device::Gpu)
        throw CLI::ValidationError("--tile-times", "records GPU launches only; use --device gpu");
    run.macroLevels = l.macroLevels;  // auto's choice
    RenderOutcome r =
        renderTable(*pv, kinds, run, s, device, o.device == "auto", o.gpu, o.out, o.tileTimes, o.image, loadMs);
    if (!r.stats.empty()) {  // the scene's kernel: the same for every renderer
        const nlohmann::json& k = r.stats.front();
        std::string out;
        for (const auto& x : k["kernel_left_out"]) out += (out.empty() ? "" : ", ") + x.get<std::string>();
        std::printf("kernel: %s (%s%s%s)\n", k["kernel"].get<std::string>().c_str(),
                    k["kernel_reason"].get<std::string>().c_str(), out.empty() ? "" : "; left out: ", out.c_str());
    }
    if (!o.stats.empty()) {
        nlohmann::json j;
        j["volume"] = v->source;
        j["provenance"] = provenanceJson();
        j["renderers"] = r.stats;
        if (autoPick) j["auto"] = autoBlock;
        writeJson(o.stats, j);
    }
    if (kinds.size() > 1) {
        // Only the exact renderers are held to the reference's image; the
        // others' differing pixels are in their rows, as (N).
        const std::size_t exact = std::size_t(std::count_if(kinds.begin(), kinds.end(), isExact));
        const std::size_t other = kinds.size() - exact;
        const std::string rest = other ? " (" + std::to_string(other) + " inexact renderer(s) measured, not held to it)" : "";
        if (r.device == Device::Gpu)
            std::printf(r.allIdentical ? "all %zu exact renderers' GPU images agree with the GPU reference%s\n"
                                       : "GPU IMAGES DIFFER among %zu exact renderers%s\n",
                        exact, rest.c_str());
        else
            std::printf(r.allIdentical ? "all %zu exact renderers' images identical%s\n"
                                       : "IMAGES DIFFER among %zu exact renderers%s\n",
                        exact, rest.c_str());
        if (!r.allIdentical) return 3;
    }
    return 0;
}

void addFrameOptions(CLI::App* c, RenderOptions& o) { addViewOptions(c, o.size, o.angle, o.elevation); }

Command addRenderCommand(CLI::App& app) {
    auto o = std::make_shared<RenderOptions>();
    auto* c = app.add_subcommand("render", "Render a volume with one or all renderers, or the one a calibration finds fastest (auto)");
    addSceneOptions(c, o->volume, o->iso);
    c->add_option("--renderer", o->renderer,
                  "renderer name, all, or auto: calibrate every exact renderer (not the oracle) x L 2..5 over "
                  "--auto-frames frames on the device that renders (the GPU at --size; the CPU at --size scaled "
                  "down to at most 128x128 pixels), then render with the one of lowest mean frame time")
        ->capture_default_str();
    addFrameOptions(c, *o);
    auto* levels = c->add_option("--macro-levels", o->macroLevels,
                                 "macro-cell levels L (cells of 2^(L-1)); with --renderer auto: the only L tried")
                       ->check(CLI::Range(kMinMacroLevels, kMaxMacroLevels))
                       ->capture_default_str();
    c->add_option("--auto-frames", o->autoFrames,
                  "--renderer auto: calibration frames per candidate, spread evenly over 360 degrees from --angle")
        ->check(CLI::Range(1, 360))
        ->capture_default_str();
    c->add_option("--iso-test", o->isoTest, "exact | linear")->capture_default_str();
    c->add_option("--shading", o->shading,
                  "lit (headlight Blinn-Phong of the gradient) | flat (the surface colour; no gradient is read)")
        ->capture_default_str();
    c->add_option("--transparent", o->transparent, "opacity per isosurface crossing (omit for opaque)");
    addDeviceOption(c, o->device);
    c->add_option("--out", o->out, "image path (.png 8-bit or .exr float); with --renderer all, -NAME is appended");
    c->add_option("--stats", o->stats, "write per-renderer statistics as JSON");
    c->add_option("--tile-times", o->tileTimes,
                  "GPU: write every warp's (persistent: tile's) SM, start, end and pixels (spread: their bounding "
                  "box) of one more timed launch as CSV (analysis/tile_map.py maps it); with --renderer all, -NAME is appended (the summary is in "
                  "--stats and printed either way)");
    c->add_option("--threads", o->threads, "CPU threads (0 = all)")->capture_default_str();
    addGpuOptions(c, o->gpu);
    addKernelOption(c, o->kernel);
    addCellMaskOption(c, o->cellMasks);
    c->add_option("--precision", o->precision, "float | double: the scalar type of the CPU render (double: CPU only)")
        ->check(CLI::IsMember({"float", "double"}))
        ->capture_default_str();
    addRendererParamOptions(c, o->knobs);
    return {c, [o, levels] {
                o->macroLevelsGiven = levels->count() > 0;
                return renderVolume(*o);
            }};
}

}  // namespace oct
