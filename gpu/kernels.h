// The kernel entry of one renderer: declared here for the host code that
// launches it (harness/gpu/gpu_render.cpp), defined in gpu/kernels.cuh and
// explicitly instantiated by OCTBENCH_GPU_RENDERER in the variant's .cu file.
#pragma once

#include "core/camera.h"
#include "core/render.h"
#include "core/spec.h"
#include "gpu/probe.h"
#include "gpu/register_caps.h"
#include "gpu/scene_view.h"
#include "gpu/tile_time.h"

#include <cuda_runtime.h>

#include <optional>

namespace oct::gpu {

// Slots of the counting kernel's 64-bit totals: OCT_RAY_COUNTERS in order,
// then hit pixels (sums), then the deepest stack (max).
constexpr int kSumSlots = kRayCounterCount + 1;
constexpr int kHitsSlot = kRayCounterCount;
constexpr int kMaxStackSlot = kSumSlots;
constexpr int kCounterSlots = kSumSlots + 1;

// One frame as the kernel sees it: the camera is built from these by the
// same recipe as on the CPU (core/scene.h), unless explicitCamera is given:
// then that camera itself (width x height must be its own), e.g. a 1x1
// camera whose only pixel is one world ray (the stability suite,
// harness/check/truth_scene.h rayCamera).
struct FrameSpec {
    int width = 0, height = 0;
    CameraParams camera;
    RenderParams render;
    std::optional<Camera> explicitCamera;
    // The timed kernel's compile-time spec (core/spec.h): a curated one that
    // RendererKernels has for the scene's accessors, or the generic one (the
    // counting kernel is always generic).
    SpecKey spec = specKey<GenericSpec>();
    // The timed kernel's lanes spread over the image (Schedule::Spread,
    // gpu/kernels.cuh renderThread) instead of tiling it; the counting kernel
    // and the persistent schedule ignore it.
    bool spreadLanes = false;
    // Cooperative slow rays (core/coop.h; LaunchConfig::coopBudget): the
    // non-empty macro cells a ray walks alone before its warp shares them
    // out, or -1 for the plain timed kernel. The counting kernel and the
    // persistent schedule ignore it.
    int coopBudget = -1;
};

// Which kernel of a renderer: the timed one (maxRegisters picks one of
// kRegisterCaps), the counting one (no cap, static blocks), the timed one
// on the persistent schedule (no cap; gpu/kernels.cuh), or the cooperative
// one (no cap, generic, default placement; core/coop.h).
enum class KernelRole : uint8_t { Timed, Counting, Persistent, Coop };

// Throws GpuError for a cap not compiled.
template <typename Traversal>
struct RendererKernels {
    static const void* function(const DeviceSceneView& s, int maxRegisters, KernelRole role,
                                const SpecKey& spec = specKey<GenericSpec>());
    // Enqueues one frame on `stream`: counting when counters (kCounterSlots)
    // is given, else timed (frame.spec's kernel), on the persistent schedule
    // when work (2 zeroed unsigneds, gpu/kernels.cuh) is given, else in
    // blocks of `block`. With `times` (timed launches only), every warp's
    // (blocks) or tile's (persistent) span is recorded (gpu/tile_time.h):
    // ceil(threads / 32) records per block, or one per 8x4 tile.
    static void launch(const DeviceSceneView& s, cudaStream_t stream, const FrameSpec& frame, dim3 block,
                       int maxRegisters, float4* out, unsigned long long* counters, unsigned* work,
                       TileTime* times = nullptr);
    // The event probe (gpu/probe.h): pixel i = (xy[2i], xy[2i+1]) of `frame` traced alone by block i's one
    // thread, its stamps at stamps[i * kMaxProbeStamps ...] and their count (all it made) at counts[i];
    // device pointers. `together`: pixels 32j .. 32j + 31 traced by block j's one warp, each stamping its
    // entry and its end only. The default placement only; frame.spec's kernel where it is an opaque exact
    // lit one, else the generic kernel (`spec` is set to the one that ran).
    static void probe(const DeviceSceneView& s, cudaStream_t stream, const FrameSpec& frame, const int* xy, int n,
                      bool together, ProbeStamp* stamps, int* counts, SpecKey& spec);
};

// The oracle's pre-pass (variants/oracle/oracle.cu): per pixel, the macro
// cell of the reference renderer's first hit, or kNoOracleLeaf; untimed.
void launchOracleHints(const DeviceSceneView& s, cudaStream_t stream, const FrameSpec& frame, uint32_t* hints);

// The beam's starts of `frame` over tile x tile pixel tiles (gpu/beam.cu,
// core/beam.h): beamTiles(width, tile) x beamTiles(height, tile) floats,
// row-major, the CPU's; enqueued on `stream`, so a frame that follows on it
// reads them (RenderParams::beam).
void launchBeamStarts(const DeviceSceneView& s, cudaStream_t stream, const FrameSpec& frame, int tile,
                      float* starts);

// The occupancy masks of isovalue iso (gpu/cell_mask.cu, core/cell_mask.h):
// cellMaskLevels(cells).totalWords words (the bricks, then the occupancy
// tree's levels above them), the CPU's build bit for bit; enqueued on
// `stream`. Throws GpuError past kMaxCellMaskWords.
void launchCellMask(const DeviceSceneView& s, cudaStream_t stream, float iso, uint64_t* words);

}  // namespace oct::gpu
