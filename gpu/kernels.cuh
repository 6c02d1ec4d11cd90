// The render kernels: thin wrappers around oct::renderPixel, the very
// function the CPU loop runs (STYLE.md, NanoVDB's ex_raytrace_iso_surface);
// their launch is gpu/launch.cuh, their timeline policy gpu/timeline.cuh,
// the probe's kernel gpu/probe.cuh, all included from here. A renderer's
// .cu file is one line:
//
//   // variants/fullstack/fullstack.cu
//   #include "gpu/kernels.cuh"
//   #include "variants/fullstack/fullstack.h"
//   OCTBENCH_GPU_RENDERER(FullStackTraversal)
//
// registered by octbench_add_variant(fullstack) in variants/CMakeLists.txt;
// a renderer in variants/variants.h without its .cu file fails to link with
// an undefined oct::gpu::RendererKernels<...>. Each renderer compiles 4 voxel
// types x 4 placements x (kRegisterCaps + counting + persistent) generic
// kernels, and on the default placement, for the voxel types kSpecVoxel
// names, the curated specs' timed and persistent kernels (core/spec.h).
// Includes only core/ and gpu/.
#pragma once

#include "core/render.h"
#include "core/scene.h"
#include "gpu/accessors.cuh"
#include "gpu/coop_lanes.cuh"
#include "gpu/cuda_check.h"
#include "gpu/kernels.h"
#include "gpu/launch_config.h"
#include "gpu/timeline.cuh"

#include <algorithm>
#include <iterator>
#include <string>
#include <utility>

namespace oct::gpu {

// Adds this thread's counters into the 64-bit totals: a warp reduction
// (every thread of the block takes part, those outside the image with zeros),
// shared-memory totals per block, then one global atomic per slot and block.
// A warp's 32-bit sum cannot wrap: a ray's counters stay far below 2^27.
__device__ inline void accumulateCounters(const RayCounters& n, bool hit, unsigned long long* totals) {
    __shared__ unsigned long long block[kCounterSlots];
    const int tid = threadIdx.y * blockDim.x + threadIdx.x;
    const int threads = blockDim.x * blockDim.y;
    for (int i = tid; i < kCounterSlots; i += threads) block[i] = 0;
    __syncthreads();
    const int lanes = min(32, threads - (tid & ~31));  // the last warp may be partial
    const unsigned mask = lanes == 32 ? 0xffffffffu : (1u << lanes) - 1u;
    // By OCT_RAY_COUNTERS' order, as CounterTotals::add fills it on the CPU.
    unsigned v[kSumSlots];
    n.forEach([&](int i, uint32_t value) { v[i] = value; });
    v[kHitsSlot] = hit ? 1u : 0u;
    const bool leader = (tid & 31) == 0;
#pragma unroll
    for (int i = 0; i < kSumSlots; ++i) {
        unsigned s = __reduce_add_sync(mask, v[i]);
        if (leader && s) atomicAdd(&block[i], (unsigned long long)s);
    }
    unsigned deepest = __reduce_max_sync(mask, n.maxStackDepth);
    if (leader && deepest) atomicMax(&block[kMaxStackSlot], (unsigned long long)deepest);
    __syncthreads();
    for (int i = tid; i < kCounterSlots; i += threads)
        if (block[i]) {
            if (i == kMaxStackSlot)
                atomicMax(&totals[i], block[i]);
            else
                atomicAdd(&totals[i], block[i]);
        }
}

// Calls f(scene) with the scene a block's rays see: for a spec with the top
// tree levels pre-cached (core/spec.h, thesis 5.4.1), a copy whose tree
// reads them from shared memory, filled by the whole block first (every
// thread reaches the barrier: none has returned yet); otherwise the scene.
template <typename SceneT, typename F>
__device__ __forceinline__ void withBlockScene(const SceneT& scene, F&& f) {
    if constexpr (SceneT::Spec::kTopCache) {
        using Tree = decltype(scene.octree);
        using V = typename Tree::Voxel;
        __shared__ MinMax<V> top[kCachedTopNodes];
        fillCachedTop(scene.octree, top, int(threadIdx.y * blockDim.x + threadIdx.x), int(blockDim.x * blockDim.y));
        __syncthreads();
        const Scene<decltype(scene.volume), TopCachedTree<Tree, V>, typename SceneT::Spec> cached{
            scene.volume, {scene.octree.layout, scene.octree, top}, scene.camera, scene.params};
        f(cached);
    } else {
        f(scene);
    }
}

// The pixel of this thread. Tiled (spreadWarps == 0): pixel (x, y) from the
// block's position and the run-time block shape. Spread (spreadWarps = n =
// ceil(width * height / 32), whole warps per block; Schedule::Spread): lane l
// of the launch's warp k renders raster pixel k + l * n, so a warp's 32 rays
// lie n pixels apart (at 512x512, 16 rows apart in one column) and the slow
// rays of a silhouette fall into many warps instead of diverging inside a few
// (issue 9). A thread past the image gets x = width.
__device__ __forceinline__ void threadPixel(int w, int h, unsigned spreadWarps, int& x, int& y) {
    const int tid = int(threadIdx.y * blockDim.x + threadIdx.x);
    x = int(blockIdx.x * blockDim.x + threadIdx.x), y = int(blockIdx.y * blockDim.y + threadIdx.y);
    if (spreadWarps != 0) {
        const unsigned blockId = blockIdx.y * gridDim.x + blockIdx.x;
        const unsigned warp = (blockId * unsigned(blockDim.x * blockDim.y) + unsigned(tid)) >> 5;
        const unsigned p = spreadPixel(warp, unsigned(tid & 31), spreadWarps);
        const bool inside = warp < spreadWarps && p < unsigned(w) * unsigned(h);  // <= kMaxSpreadPixels
        x = inside ? int(p % unsigned(w)) : w;
        y = inside ? int(p / unsigned(w)) : h;
    }
}

__device__ __forceinline__ void storePixel(float4* __restrict__ out, int w, int x, int y, const RGBA& c) {
    out[std::size_t(y) * std::size_t(w) + std::size_t(x)] = make_float4(c.r, c.g, c.b, c.a);
}

// One thread per pixel (threadPixel). Threads past the image only join the
// counting.
template <typename Traversal, typename SceneT, bool Count>
__device__ __forceinline__ void renderThread(const SceneT& blockScene, float4* __restrict__ out,
                                             unsigned long long* __restrict__ counters, WarpTimeline timeline,
                                             unsigned spreadWarps) {
  const int tid = int(threadIdx.y * blockDim.x + threadIdx.x);
  const int threads = int(blockDim.x * blockDim.y);
  const unsigned blockId = blockIdx.y * gridDim.x + blockIdx.x;
  const unsigned record = blockId * unsigned((threads + 31) / 32) + unsigned(tid >> 5);
  timeline.start(record, blockId);
  withBlockScene(blockScene, [&](const auto& scene) {
    const int w = scene.camera.width, h = scene.camera.height;
    int x, y;
    threadPixel(w, h, spreadWarps, x, y);
    [[maybe_unused]] RayCounters n{};
    [[maybe_unused]] bool hit = false;
    if (x < w && y < h) {
        PixelResult<float> r = renderPixel<Traversal, float>(scene, x, y);
        storePixel(out, w, x, y, r.color);
        if constexpr (Count) n = r.counters, hit = r.hit;
    }
    if constexpr (Count) accumulateCounters(n, hit, counters);
  });
  const int lanes = min(32, threads - (tid & ~31));  // the last warp may be partial
  timeline.end(record, lanes == 32 ? 0xffffffffu : (1u << lanes) - 1u);
}

// Cooperative slow rays (core/coop.h; LaunchConfig::coopBudget): the pixels
// of renderThread, each ray first alone with a budget of `budget` non-empty
// macro cells; then the warp's deferred rays, each traced by a group of
// lanes that walk its macro cells side by side (gpu/coop_lanes.cuh). Whole
// warps per block, so every lane of a warp reaches the ballots (threads past
// the image defer nothing and join a group). Opaque generic kernels only.
// Capped at 128 registers: two 256-thread blocks per SM, the occupancy of
// the plain generic kernels (123-127 registers); uncapped, ptxas gave the
// cooperative ones 138-140 (reference, fullstack, stackless; u8), one block.
constexpr int kCoopMaxRegisters = 128;

template <typename Traversal, typename SceneT>
__global__ void __maxnreg__(kCoopMaxRegisters) renderKernelCoop(const SceneT scene, float4* __restrict__ out, WarpTimeline timeline, unsigned spreadWarps,
                                 unsigned budget) {
    const int tid = int(threadIdx.y * blockDim.x + threadIdx.x);
    const int lane = tid & 31;
    const unsigned blockId = blockIdx.y * gridDim.x + blockIdx.x;
    const unsigned record = blockId * unsigned(blockDim.x * blockDim.y / 32) + unsigned(tid >> 5);
    timeline.start(record, blockId);
    const int w = scene.camera.width, h = scene.camera.height;
    int x, y;
    threadPixel(w, h, spreadWarps, x, y);
    bool trace = x < w && y < h, deferred = false;
    bool writes = true;  // alone: every lane its own pixel; shared: rank 0 of each group
    WarpGroupLanes<float> group{0u, 0, 0};
    WarpGroupLanes<float>* lanes = nullptr;
    // One call site for both phases, so the traversal is inlined once.
#pragma unroll 1
    for (int phase = 0; phase < 2; ++phase) {
        if (phase == 1) {
            const unsigned all = __ballot_sync(0xffffffffu, deferred);
            if (all == 0u) break;
            const int k = __popc(all), size = coopGroupLanes(k);
            const int g = lane / size, src = g < k ? nthSetLane(all, g) : lane;
            x = __shfl_sync(0xffffffffu, x, src);
            y = __shfl_sync(0xffffffffu, y, src);
            trace = g < k;
            writes = lane % size == 0;
            group = {size == 32 ? 0xffffffffu : ((1u << size) - 1u) << (g * size), lane % size, size};
            lanes = &group;
        }
        if (trace) {
            const CoopResult<float> r =
                traceCoop<Traversal, float>(scene, scene.camera.template ray<float>(x, y), budget, lanes, y * w + x,
                                            scene.params.beam.startAt(x, y));
            deferred = r.deferred;
            if (writes && !deferred) storePixel(out, w, x, y, r.pixel.color);
        }
    }
    timeline.end(record);
}

// The uncapped kernels (timed, and counting): no register attribute at all,
// so ptxas allocates as it would for any kernel.
template <typename Traversal, typename SceneT, bool Count>
__global__ void renderKernel(const SceneT scene, float4* __restrict__ out, unsigned long long* __restrict__ counters,
                             WarpTimeline timeline, unsigned spreadWarps) {
    renderThread<Traversal, SceneT, Count>(scene, out, counters, timeline, spreadWarps);
}

// A capped timed kernel (thesis 6.1.2). __maxnreg__ caps registers per kernel
// without tying the cap to a block size (__launch_bounds__(T, B) would also
// forbid blocks above T threads, and block shape is a run-time axis of its
// own, 6.1.3).
template <typename Traversal, typename SceneT, int MaxRegisters>
__global__ void __maxnreg__(MaxRegisters)
    renderKernelCapped(const SceneT scene, float4* __restrict__ out, unsigned long long* __restrict__ counters,
                       WarpTimeline timeline, unsigned spreadWarps) {
    renderThread<Traversal, SceneT, false>(scene, out, counters, timeline, spreadWarps);
}

// Persistent warps (Aila & Laine, "Understanding the efficiency of ray
// traversal on GPUs", HPG 2009): a grid that just fills the GPU, each warp
// taking the next 8x4-pixel tile from a global counter until none is left.
// A frame then ends when the last tile does, not when the last statically
// assigned block does: the SMs stay busy while the slow tiles finish, which
// at 512x512 (about one wave of threads) is most of a frame. work[0] is the
// next tile, work[1] counts finished warps; the last warp resets both, so
// the next launch on the stream starts from zero with no memset. The
// timeline records each tile's span as record `tile`.
// The tile shape, kTileW x kTileH, is in gpu/launch_config.h (the host
// sizes the per-tile records by it).

template <typename Traversal, typename SceneT>
__device__ __forceinline__ void persistentTiles(const SceneT& blockScene, float4* __restrict__ out,
                                                unsigned* __restrict__ work, WarpTimeline timeline) {
  withBlockScene(blockScene, [&](const auto& scene) {
    const int w = scene.camera.width, h = scene.camera.height;
    const unsigned tilesX = unsigned(w + kTileW - 1) / unsigned(kTileW);
    const unsigned tiles = tilesX * (unsigned(h + kTileH - 1) / unsigned(kTileH));
    const int lane = int(threadIdx.x & 31u);
    for (;;) {
        unsigned tile = 0;
        if (lane == 0) tile = atomicAdd(&work[0], 1u);
        tile = __shfl_sync(0xffffffffu, tile, 0);
        if (tile >= tiles) break;
        timeline.start(tile, blockIdx.x * (blockDim.x / 32u) + threadIdx.x / 32u);
        const int x = int(tile % tilesX) * kTileW + lane % kTileW;
        const int y = int(tile / tilesX) * kTileH + lane / kTileW;
        if (x < w && y < h) {
            PixelResult<float> r = renderPixel<Traversal, float>(scene, x, y);
            out[std::size_t(y) * std::size_t(w) + std::size_t(x)] =
                make_float4(r.color.r, r.color.g, r.color.b, r.color.a);
        }
        timeline.end(tile);
    }
    if (lane == 0) {
        const unsigned warps = gridDim.x * (blockDim.x / 32u);
        __threadfence();
        if (atomicAdd(&work[1], 1u) == warps - 1u) work[0] = 0u, work[1] = 0u;
    }
  });
}

template <typename Traversal, typename SceneT>
__global__ void renderKernelPersistent(const SceneT scene, float4* __restrict__ out, unsigned* __restrict__ work,
                                       WarpTimeline timeline) {
    persistentTiles<Traversal>(scene, out, work, timeline);
}

// The specialised kernels (core/spec.h) are capped at 128 registers: two
// 256-thread blocks per SM (25% occupancy), the cliff a specialisation must
// not fall over. Uncapped, the specialised reference kernel took 130
// registers against the generic one's 124, halved its occupancy at 16x16
// blocks and ran at 0.81-0.95x the generic kernel (H100, 11 volumes).
constexpr int kSpecMaxRegisters = 128;

template <typename Traversal, typename SceneT>
__global__ void __maxnreg__(kSpecMaxRegisters)
    renderKernelPersistentSpec(const SceneT scene, float4* __restrict__ out, unsigned* __restrict__ work,
                               WarpTimeline timeline) {
    persistentTiles<Traversal>(scene, out, work, timeline);
}

}  // namespace oct::gpu

#include "gpu/launch.cuh"  // RendererKernels<Traversal>::function and ::launch
#include "gpu/probe.cuh"   // RendererKernels<Traversal>::probe, instantiated with the rest below

// Instantiates every kernel of renderer `Traversal` (a struct in namespace
// oct) and its launch entry; one line per variant .cu file.
#define OCTBENCH_GPU_RENDERER(Traversal) template struct oct::gpu::RendererKernels<oct::Traversal>;
