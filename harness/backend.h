// The one seam between the commands and the GPU: the commands never test
// OCTBENCH_HAVE_CUDA. A CUDA build implements it in harness/gpu/backend_cuda.cpp
// over gpu_render.h; a CPU-only build links harness/backend_cpu.cpp, whose
// GPU is never usable.
#pragma once

#include "gpu/error.h"
#include "gpu/launch_config.h"
#include "gpu/placement.h"
#include "harness/cpu/cpu_render.h"
#include "harness/record/tile_times.h"

#include <nlohmann/json.hpp>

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

// The driver, runtime and device properties for results (results.h), or
// gpu = "none: <reason>".
std::vector<std::pair<std::string, std::string>> gpuProvenance();

// Frame times of an orbit and the counters of its counting pass.
struct OrbitTiming {
    std::vector<double> frameMs;
    double raysPerFrame = 0;
    bool haveCounters = false;
    CounterTotals counters;  // over all frames
    uint64_t hitPixels = 0;  // over all frames
    KernelChoice kernel;     // the timed kernel (core/spec.h)
};

// One prepared volume on the device, rendered with one placement and launch
// configuration. Throws GpuError when the scene cannot be uploaded.
class GpuSession {
public:
    virtual ~GpuSession() = default;
    static std::unique_ptr<GpuSession> open(const PreparedVolume& pv, Placement placement, const LaunchConfig& launch);

    virtual std::string deviceLabel() const = 0;  // the GPU's name
    // One frame with counters; `kernel` gets gpu, placement, launch,
    // registers, local_bytes, static_shared_bytes and occupancy.
    virtual Frame render(RendererKind kind, const FrameSettings& s, nlohmann::json& kernel) = 0;
    // One frame through `camera` itself (its width x height pixels) instead
    // of an orbit camera: e.g. a 1x1 camera whose pixel is one world ray
    // (the stability suite, harness/check/truth_scene.h); `kernel` as for render.
    virtual Frame render(RendererKind kind, const Camera& camera, const RenderParams& p, nlohmann::json& kernel) = 0;
    // The thesis' FPS protocol (6.1): `frames` frames turning `stepDeg`
    // about y; `kernel` as for render.
    virtual OrbitTiming orbit(RendererKind kind, const FrameSettings& s, int frames, float stepDeg,
                              nlohmann::json& kernel) = 0;
    // One more timed launch of s's frame that records each warp's (blocks)
    // or tile's (persistent) start and end (harness/record/tile_times.h); writes
    // the records as CSV to csvPath unless it is empty.
    virtual TileTimeSummary tileTimes(RendererKind kind, const FrameSettings& s, const std::string& csvPath) = 0;
};

}  // namespace oct
