// The one seam between the commands and the GPU: the commands never test
// OCTBENCH_HAVE_CUDA. A CUDA build implements it in harness/gpu/backend_cuda.cpp
// over gpu_render.h; a CPU-only build links harness/backend_cpu.cpp, whose
// GPU is never usable.
#pragma once

#include "gpu/error.h"
#include "gpu/launch_config.h"
#include "gpu/placement.h"
#include "gpu/probe.h"
#include "harness/cpu/cpu_render.h"
#include "harness/record/tile_times.h"

#include <array>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace oct {

enum class Device : uint8_t { Cpu, Gpu, Auto };
inline const char* deviceName(Device d) { return d == Device::Cpu ? "cpu" : d == Device::Gpu ? "gpu" : "auto"; }

// False, with the reason, when this build has no CUDA kernels or no usable
// CUDA device is present.
bool gpuUsable(std::string* why);
// Refusal text for `--device gpu` when gpuUsable is false.
std::string gpuRefusal(const std::string& why);

// Whether this build's kernels have register cap `cap` (gpu/register_caps.h
// registerCapCompiled; 0, no cap, always): a CPU-only build has none other.
bool gpuRegisterCapCompiled(int cap);

// The driver, runtime and device properties for results (results.h), or
// gpu = "none: <reason>".
std::vector<std::pair<std::string, std::string>> gpuProvenance();

// What the compiler made of one kernel (cudaFuncGetAttributes) and the
// theoretical occupancy of a launch of it (harness/gpu/gpu_render.h
// kernelInfo).
struct KernelResources {
    int registers = 0;
    uint64_t localBytes = 0;         // per thread: spills and stack frame
    uint64_t staticSharedBytes = 0;  // per block
    int maxThreadsPerBlock = 0;      // launches with more threads fail
    int activeWarpsPerSm = 0;
    double occupancy = 0;            // theoretical: active warps / max warps per SM
};

// What ran on the GPU: the timed kernel (core/spec.h), its resources, on
// which GPU, placement and launch. Written by results.h (kernelFactsJson,
// kernelValues) under one key set.
struct KernelFacts : KernelResources {
    KernelChoice choice;
    std::string gpu, placement, launch;
};

// The scene as it lies on the device.
struct SceneFacts {
    int treeDepth = 0;
    uint64_t volumeBytes = 0, treeBytes = 0;  // as allocated
    int treeCacheNodes = 0;  // the nodes a tree-cache launch copies (core/octree.h cachedTopNodeCount)
    double treeBuildMs = 0;  // the octree's build on the CPU (PreparedVolume::buildMs)
    double uploadMs = 0;     // allocations, copies and texture objects of the scene
    // The occupancy masks built last (core/cell_mask.h; 0 when none were):
    // their bytes and the build kernel's time, apart from every frame.
    uint64_t maskBytes = 0;
    double maskBuildMs = 0;
};

// The thesis' FPS protocol (6.1): `frames` frames turning stepDeg about y
// from the camera's angle, each timed by its own CUDA events, after
// `warmupFrames` untimed ones; with `counting`, a second pass over the same
// angles with the counting kernel fills the counters.
struct OrbitSettings {
    int frames = 360;
    float stepDeg = 1.0f;
    int warmupFrames = 10;
    bool counting = true;
};

// Frame times of an orbit and the counters of its counting pass.
struct OrbitTiming {
    std::vector<double> frameMs;
    double wallMs = 0;  // first event to last: launch gaps included
    double raysPerFrame = 0;
    bool haveCounters = false;
    CounterTotals counters;  // over all frames
    uint64_t hitPixels = 0;  // over all frames
    KernelFacts kernel;      // the timed kernel
};

// One prepared volume on the device, rendered with one placement; each
// frame's launch is its FrameSettings' (the one home of the launch's knobs).
// Throws GpuError when the scene cannot be uploaded. Every command reaches
// the GPU here: render, run, sweep, stability, auto, the probe and
// octbench-bench.
class GpuSession {
public:
    virtual ~GpuSession() = default;
    static std::unique_ptr<GpuSession> open(const PreparedVolume& pv, Placement placement);

    virtual std::string deviceLabel() const = 0;  // the GPU's name
    virtual SceneFacts scene() const = 0;
    // Chooses the timed kernel of kind's frames under s (its launch,
    // compositing, shading, kernel request and size) and checks the launch
    // against it and the device, once: the frames (those through their own
    // camera included), orbits and timelines after it with the same settings
    // run that kernel unchosen (issue 33).
    // Throws GpuError when the launch cannot run here.
    virtual void prepare(RendererKind kind, const FrameSettings& s) = 0;
    // One frame with counters; `kernel`, when given, gets what ran.
    virtual Frame render(RendererKind kind, const FrameSettings& s, KernelFacts* kernel = nullptr) = 0;
    // One frame through `camera` itself (its width x height pixels) instead
    // of an orbit camera, under `launch`: e.g. a 1x1 camera whose pixel is
    // one world ray (the stability suite, harness/check/truth_scene.h);
    // `kernel` as for render.
    virtual Frame render(RendererKind kind, const Camera& camera, const RenderParams& p, const LaunchConfig& launch,
                         KernelFacts* kernel = nullptr) = 0;
    virtual OrbitTiming orbit(RendererKind kind, const FrameSettings& s, const OrbitSettings& orbit) = 0;
    // One more timed launch of s's frame that records each warp's (blocks)
    // or tile's (persistent) start and end (harness/record/tile_times.h); writes
    // the records as CSV to csvPath unless it is empty.
    // records, when given, gets the raw records (harness/record/tile_times.h tileRegion maps them to pixels).
    virtual TileTimeSummary tileTimes(RendererKind kind, const FrameSettings& s, const std::string& csvPath,
                                      std::vector<TileTime>* records = nullptr) = 0;
    // The event probe (gpu/probe.h): each pixel's ray of s's frame alone, clock64 at every event; `kernel`
    // gets the kernel that ran. `together`: each 32 pixels in one warp, stamping only their entry and end
    // (probeRays). The default placement only; not the oracle.
    virtual std::vector<ProbedRay> probe(RendererKind kind, const FrameSettings& s,
                                         const std::vector<std::array<int, 2>>& pixels, std::string* kernel,
                                         bool together = false) = 0;
};

}  // namespace oct
