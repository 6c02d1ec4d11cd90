// GPU backend of the harness: the same renderers as the CPU loop
// (harness/cpu/cpu_render.h), run by one thin kernel per renderer
// (gpu/kernels.cuh). This header has no CUDA types, so g++ code (the
// backend, the benchmark) can include it; it exists only when CMake found
// nvcc (the octbench_gpu target). Commands reach it
// only through harness/backend.h.
#pragma once

#include "gpu/error.h"
#include "gpu/launch_config.h"
#include "gpu/placement.h"
#include "gpu/probe.h"
#include "gpu/register_caps.h"
#include "gpu/tile_time.h"
#include "harness/backend.h"
#include "harness/cpu/cpu_render.h"

#include <array>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace oct {

// False (with the reason) when no usable CUDA device is present.
bool gpuAvailable(std::string* why = nullptr);

// The properties a result file records (STYLE.md: which GPU produced it).
struct DeviceInfo {
    std::string name;
    int ccMajor = 0, ccMinor = 0;
    int smCount = 0;
    int smClockMHz = 0, memClockMHz = 0;  // peak clocks the driver reports
    int memBusBits = 0;
    uint64_t totalBytes = 0;
    int l2Bytes = 0;
    int driverVersion = 0, runtimeVersion = 0;  // e.g. 13000 = 13.0
    std::string pciBusId;
};
DeviceInfo deviceInfo();  // the current device

// A prepared volume and its octree uploaded to the current device. Checks
// the bytes against cudaMemGetInfo and the texture limits first and throws
// GpuError ("volume needs X MiB, device has Y MiB free"). Owns its arrays,
// texture objects and stream; the destructor waits for that stream.
class DeviceScene {
public:
    explicit DeviceScene(const PreparedVolume& pv, Placement p = {});
    ~DeviceScene();
    DeviceScene(const DeviceScene&) = delete;
    DeviceScene& operator=(const DeviceScene&) = delete;

    Placement placement() const;
    const OctreeLayout& layout() const;
    uint64_t volumeBytes() const;  // as allocated on the device
    uint64_t treeBytes() const;
    double uploadMs() const;  // the constructor's wall time: allocations, copies, texture objects
    // The occupancy masks of isovalue iso (core/cell_mask.h), built on the
    // device by gpu/cell_mask.cu when another isovalue (or none) was built
    // last; throws GpuError when they do not fit.
    CellMaskBuild cellMask(float iso) const;
    // The masks built last (bytes 0 when none were).
    CellMaskBuild lastCellMask() const;

    struct Impl;  // CUDA handles: harness/gpu/device_scene.h
    const Impl& impl() const { return *mImpl; }

private:
    std::unique_ptr<Impl> mImpl;
};

// What the compiler made of one kernel (harness/backend.h KernelResources).
using KernelInfo = KernelResources;
// `spec`: the timed kernel's spec (kernelChoice's key; ignored when counting).
KernelInfo kernelInfo(RendererKind kind, const DeviceScene& scene, const LaunchConfig& launch, bool counting = false,
                      const SpecKey& spec = specKey<GenericSpec>());

// The timed kernel for a scene (core/spec.h's chooseKernel): a curated spec
// runs on the default placement without a register cap; otherwise, or with
// KernelRequest::Generic, the generic kernel, and the reason says why.
KernelChoice kernelChoice(const DeviceScene& scene, const RenderParams& p, const LaunchConfig& launch,
                          KernelRequest request);

// The timed kernel of a frame, chosen once (issue 33; GpuSession::prepare
// keeps it for a run's frames): kernelChoice's pick, the compiler's facts of
// it, and the launch checked against them and the image size; planKernel
// throws GpuError when the launch cannot run.
struct KernelPlan {
    KernelChoice choice;
    KernelInfo info;
};
KernelPlan planKernel(RendererKind kind, const DeviceScene& scene, const RenderParams& p, const LaunchConfig& launch,
                      KernelRequest request, int width, int height);
inline KernelPlan planKernel(RendererKind kind, const DeviceScene& scene, const FrameSettings& s) {
    return planKernel(kind, scene, s.render, s.launch, s.kernel, s.width, s.height);
}

// One frame: the image (float RGBA, row 0 at the top, as Frame), the time of
// one non-counting launch from CUDA events (after an untimed warm-up launch),
// and, with counters, the totals of a separate counting launch.
struct GpuFrame : Frame {
    KernelInfo kernel;
};
// Under s.launch, through `plan` when given (planKernel(kind, scene, s)), else its own.
GpuFrame renderGpu(RendererKind kind, const DeviceScene& scene, const FrameSettings& s, bool counters = true,
                   const KernelPlan* plan = nullptr);
// The same through `camera` itself (its width x height pixels) instead of
// the orbit camera of s.camera: e.g. a 1x1 camera whose only pixel is one
// world ray (the stability suite, harness/check/truth_scene.h rayCamera);
// through `plan` when given, as above.
GpuFrame renderGpu(RendererKind kind, const DeviceScene& scene, const Camera& camera, const RenderParams& p,
                   const LaunchConfig& launch = {}, bool counters = true,
                   KernelRequest request = KernelRequest::Auto, const KernelPlan* plan = nullptr);

// One timed launch of the frame at s.camera, under s.launch (after an untimed warm-up) that
// records when each warp (blocks, spread) or 8x4 tile (persistent) starts
// and ends: the input of harness/record/tile_times.h. The same kernel as the FPS
// test; the two stamps per warp are its only extra work.
struct TileTimeline {
    std::vector<TileTime> records;
    int smCount = 0;
    bool perBlock = false;  // blocks and spread: records group into blocks
};
TileTimeline recordTileTimes(RendererKind kind, const DeviceScene& scene, const FrameSettings& s,
                             const KernelPlan* plan = nullptr);

// The event probe (gpu/probe.h): each pixel's ray of s's frame traced alone
// (one thread per block) with clock64 stamped at every event, through the
// timed kernel's spec where the probe has it (an opaque exact lit one),
// else the generic kernel; `ran` gets the one that ran. `together`: pixels
// 32j .. 32j + 31 as one warp (block j of 32 threads, nothing else on the
// GPU), each ray stamping only its entry (A, A) and its end (H or X): what
// the warp costs alone, against its rays alone and the frame's warp. The
// default placement only; not the oracle (it needs a frame's hints).
std::vector<ProbedRay> probeRays(RendererKind kind, const DeviceScene& scene, const FrameSettings& s,
                                 const std::vector<std::array<int, 2>>& pixels, std::string* ran = nullptr,
                                 bool together = false);

// The thesis' FPS test (6.1, OrbitSettings in harness/backend.h): the
// dataset turns about y in `frames` steps of stepDeg degrees, starting at
// s.camera.angleDeg, after warmupFrames untimed ones; each frame is one
// launch timed by its own pair of CUDA events, so launch gaps are not
// counted. Counters come from a second pass over the same angles with the
// counting kernel, so the timed kernel carries no counting code. The result's
// kernel has the plan's choice and facts (GpuSession adds where it ran).
OrbitTiming measureFps(RendererKind kind, const DeviceScene& scene, const FrameSettings& s,
                       const OrbitSettings& fps = {}, const KernelPlan* plan = nullptr);

}  // namespace oct
