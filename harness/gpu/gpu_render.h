// GPU side of the harness: the same renderers as the CPU loop
// (harness/cpu_render.h), run by one thin kernel per renderer
// (harness/gpu/kernels.cuh). This header has no CUDA types, so g++ code (the
// CLI, the benchmark) can include it; it exists only when CMake found nvcc
// (OCTBENCH_HAVE_CUDA=1 on the octbench_gpu target).
#pragma once

#include "harness/cpu_render.h"

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace oct {

// Every GPU failure: no device, a CUDA error, too little memory, a texture
// larger than the device allows. The caller decides on a CPU fallback.
struct GpuError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// False (with the reason) when no usable CUDA device is present.
bool gpuAvailable(std::string* why = nullptr);

// The properties a result file records (STYLE.md: which GPU produced it).
struct DeviceInfo {
    int index = 0;
    std::string name;
    int ccMajor = 0, ccMinor = 0;
    int smCount = 0;
    int smClockMHz = 0, memClockMHz = 0;  // peak clocks the driver reports
    int memBusBits = 0;
    uint64_t totalBytes = 0, freeBytes = 0;
    int l2Bytes = 0;
    int driverVersion = 0, runtimeVersion = 0;  // e.g. 13000 = 13.0
    int maxThreadsPerSm = 0, regsPerSm = 0;
    int maxTexture2D[2] = {0, 0}, maxTexture3D[3] = {0, 0, 0};
    std::string pciBusId;
};
DeviceInfo deviceInfo();  // the current device

// Where the data lives on the device: a measured axis. Thesis 5.2.1 keeps the
// octree in a 2D CUDA array texture (node pair per texel at the 2D index) and
// the volume in a texture; the alternatives are plain global memory read
// through the very VolumeView/OctreeView the CPU uses.
enum class VolumePlacement : uint8_t { Texture3D, Global };
enum class TreePlacement : uint8_t { Texture2D, Linear };
struct Placement {
    VolumePlacement volume = VolumePlacement::Texture3D;
    TreePlacement tree = TreePlacement::Texture2D;
};
const char* placementName(VolumePlacement p);  // "tex3d" | "global"
const char* placementName(TreePlacement p);    // "tex2d" | "linear"
std::string placementLabel(Placement p);       // "tex3d-tex2d": volume-tree
// Parses placementLabel's form; false on anything else.
bool parsePlacement(const std::string& s, Placement& out);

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
    VoxelType voxelType() const;
    const OctreeLayout& layout() const;
    uint64_t volumeBytes() const;  // as allocated on the device
    uint64_t treeBytes() const;

    struct Impl;  // CUDA handles: harness/gpu/device_scene.h
    const Impl& impl() const { return *mImpl; }

private:
    std::unique_ptr<Impl> mImpl;
};

// Register caps compiled for every renderer (thesis 6.1.2): 0 = none. Each
// is a separate kernel instantiation with __maxnreg__(cap); one more, with
// no cap, counts. Shorten this list to cut the CUDA build time.
constexpr int kRegisterCaps[] = {0, 128, 64, 32};

// Run-time launch parameters (thesis 6.1.3: threads per block and warp
// shape). Threads are numbered x fastest, so a warp covers
// min(blockX, 32) x (32 / blockX) pixels.
struct LaunchConfig {
    int blockX = 16, blockY = 16;
    int maxRegisters = 0;  // one of kRegisterCaps
    int threads() const { return blockX * blockY; }
};
std::string launchLabel(const LaunchConfig& c);  // "256thr/16x16/reg0"
// "WxH" -> blockX, blockY; false on anything else.
bool parseBlockShape(const std::string& s, LaunchConfig& c);

// What the compiler made of one kernel (cudaFuncGetAttributes) and the
// theoretical occupancy of a launch of it.
struct KernelInfo {
    int registers = 0;
    uint64_t localBytes = 0;         // per thread: spills and stack frame
    uint64_t staticSharedBytes = 0;  // per block
    uint64_t constBytes = 0;
    int maxThreadsPerBlock = 0;      // launches with more threads fail
    int ptxVersion = 0, binaryVersion = 0;
    int activeBlocksPerSm = 0;
    int activeWarpsPerSm = 0, maxWarpsPerSm = 0;
    double occupancy = 0;  // active warps / max warps per SM
};
KernelInfo kernelInfo(RendererKind kind, const DeviceScene& scene, const LaunchConfig& launch, bool counting = false);

// One frame: the image (float RGBA, row 0 at the top, as Frame), the time of
// one non-counting launch from CUDA events (after an untimed warm-up launch),
// and, with counters, the totals of a separate counting launch.
struct GpuFrame : Frame {
    Placement placement;
    LaunchConfig launch;
    KernelInfo kernel;
};
GpuFrame renderGpu(RendererKind kind, const DeviceScene& scene, const FrameSettings& s,
                   const LaunchConfig& launch = {}, bool counters = true);

// The thesis' FPS test (6.1): the dataset turns about y in `frames` steps of
// stepDeg degrees, starting at s.camera.angleDeg; each frame is one launch
// timed by its own pair of CUDA events, so launch gaps are not counted.
struct FpsSettings {
    int warmupFrames = 10;
    int frames = 360;
    float stepDeg = 1.0f;
    // Counters come from a second pass over the same angles with the
    // counting kernel, so the timed kernel carries no counting code.
    bool countingPass = true;
};
struct FpsResult {
    int frames = 0;
    uint64_t raysPerFrame = 0;
    std::vector<float> frameMs;  // per frame, in orbit order
    double totalMs = 0;          // sum of frameMs
    double wallMs = 0;           // first event to last: includes launch gaps
    double avgFps = 0;           // frames / totalMs (a harmonic mean)
    double minFps = 0, maxFps = 0, medianMs = 0;
    double mraysPerSec = 0;      // frames * rays / totalMs
    bool haveCounters = false;
    CounterTotals counters;      // over all frames of the counting pass
    uint64_t hitPixels = 0;      // over all frames of the counting pass
};
FpsResult measureFps(RendererKind kind, const DeviceScene& scene, const FrameSettings& s, const LaunchConfig& launch,
                     const FpsSettings& fps = {});

}  // namespace oct
