// Host side of a render: a loaded volume with its octree, and the
// multithreaded CPU loop that runs any renderer's host/device code per pixel.
#pragma once

#include "core/render.h"
#include "gpu/launch_config.h"
#include "io/volume_io.h"
#include "variants/variants.h"

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace oct {

// The scalar type rays are traced in on the CPU: float (what the GPU
// kernels run), or double for ground truth and error measurements (issue
// #12): renderPixel<Traversal, double>, roots refined to 1e-12.
enum class Precision : uint8_t { Float, Double };

struct FrameSettings {
    int width = 512, height = 512;
    CameraParams camera;
    RenderParams render;
    int threads = 0;  // 0 = all hardware threads
    Precision precision = Precision::Float;
    bool recordHits = false;  // fill Frame::hitPoints
    // The specialised kernel for the scene when the curated set has one, or
    // always the generic one (`--kernel`, core/spec.h).
    KernelRequest kernel = KernelRequest::Auto;
    // The launch (gpu/launch_config.h, the one home of its knobs): the GPU
    // runs the frame with all of it; the CPU loop reads three of them.
    // treeCache: the top tree levels read from a pre-filled copy (on the
    // GPU shared memory, thesis 5.4.1): specialised opaque exact kernels
    // only. coopBudget: cooperative slow rays (core/coop.h): on the CPU a
    // warp is 32 pixels of a row and its lanes are emulated (EmulatedLanes);
    // renderers without the mode (dda, march, oracle; isCooperative) ignore
    // it. beam: the beam over beam x beam pixel tiles (core/beam.h), each
    // tile's start computed at the frame's start, inside its time. Same image.
    LaunchConfig launch;
    // With a cooperative launch, every deferred ray gets this many emulated
    // lanes instead of the kernel's group size (tests); 0 = the kernel's.
    int coopGroupLanes = 0;
    // Set by a cooperative render: how many rays were deferred.
    uint64_t* coopDeferred = nullptr;
};

// Counter totals over a frame (core/render.h's OCT_RAY_COUNTERS, in that
// order); divide by rays for the per-ray averages.
struct CounterTotals {
    static constexpr int kCount = kRayCounterCount;
    std::array<uint64_t, kCount> sum{};
    uint64_t deepestStack = 0;  // the largest max_stack_depth of any ray

    uint64_t capHits() const { return sum[RayCounterIndex::capHits]; }
    uint64_t operator[](int i) const { return sum[std::size_t(i)]; }
    void add(const RayCounters& c);
    void merge(const CounterTotals& o);
};

struct Frame {
    int width = 0, height = 0;
    std::vector<float> rgba;  // width*height*4, row 0 at the top
    uint64_t hitPixels = 0;
    double milliseconds = 0;
    CounterTotals counters;
    // With FrameSettings::recordHits: per pixel (row 0 at the top) the first
    // shaded point in cell coordinates, x y z; NaN on a miss.
    std::vector<double> hitPoints;
    KernelChoice kernel;  // the kernel that rendered it, and why

    uint64_t rays() const { return uint64_t(width) * uint64_t(height); }
    uint64_t imageHash() const;  // FNV-1a 64 of the float RGBA bytes
};

// One isovalue's occupancy masks (core/cell_mask.h) as built, apart from
// any frame: where they lie, their size and the build's time (CPU: wall
// time on every hardware thread; GPU: the build kernel's CUDA events).
struct CellMaskBuild {
    CellMaskView view;
    float iso = 0;
    uint64_t bytes = 0;
    double buildMs = 0;
};

// A volume prepared for rendering at one macro-cell size.
class PreparedVolume {
public:
    virtual ~PreparedVolume() = default;
    // Throws InputError when the volume cannot be rendered (see makeOctreeLayout).
    static std::unique_ptr<PreparedVolume> create(std::shared_ptr<const HostVolume> volume, int macroLevels);

    virtual const HostVolume& volume() const = 0;
    virtual const OctreeLayout& layout() const = 0;
    // The octree build's wall time in create (every hardware thread), apart
    // from any frame (issue 26 item 4: build, upload and frame times apart).
    virtual double buildMs() const = 0;
    virtual Frame renderCpu(RendererKind kind, const FrameSettings& s) const = 0;
    // Traces one world-space ray from tStart (a beam start, core/beam.h; 0:
    // the eye); when macroCells is given, appends the non-empty macro cells
    // the ray enters, in order (wide: its bricks); when holdingCells is, the
    // cells whose cubic it builds, in order.
    virtual PixelResult<float> traceRay(RendererKind kind, const Ray<float>& ray, const RenderParams& p,
                                        std::vector<Int3>* macroCells, std::vector<Int3>* holdingCells = nullptr,
                                        float tStart = 0.0f) const = 0;
    // The beam's starts (core/beam.h) of the camera's image over tile x tile
    // pixel tiles at isovalue iso: beamTiles(width) x beamTiles(height),
    // row-major. What renderCpu computes with FrameSettings::beam.
    virtual std::vector<float> beamStarts(const Camera& camera, float iso, int tile) const = 0;
    // The octree's MinMax<V> nodes in linear index order, layout().nodeCount()
    // of 2 * voxelBytes each: what the GPU side uploads (harness/gpu/).
    virtual const void* octreeNodes() const = 0;
    // Smallest and largest voxel value.
    virtual std::array<double, 2> valueRange() const = 0;
    // The occupancy masks of isovalue iso (core/cell_mask.h), built on first
    // use and kept with the volume for every isovalue asked for (1 bit per
    // cell each); thread-safe. renderCpu and traceRay use them when
    // RenderParams::cellMasks asks and the renderer reads them
    // (usesCellMasks).
    virtual CellMaskBuild cellMask(float iso) const = 0;
};

}  // namespace oct
