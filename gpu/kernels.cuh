// The render kernel: a thin wrapper around oct::renderPixel, the very
// function the CPU loop runs (STYLE.md, NanoVDB's ex_raytrace_iso_surface),
// and the per-renderer launch entry. A renderer's .cu file is one line:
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

// The span of one unit of work when the launch records them (times != null,
// gpu/tile_time.h; harness/record/tile_times.h summarises): lane 0 stamps the start
// before the work and the end after the whole warp is done. Nothing is held
// in registers across the work: the start goes to memory at once.
__device__ __forceinline__ unsigned long long globalTimerNs() {
    unsigned long long t;
    asm volatile("mov.u64 %0, %%globaltimer;" : "=l"(t));
    return t;
}
__device__ __forceinline__ void stampStart(TileTime* rec, unsigned block) {
    unsigned sm;
    asm volatile("mov.u32 %0, %%smid;" : "=r"(sm));
    rec->startClock = (unsigned long long)clock64();
    rec->startNs = globalTimerNs();
    rec->sm = sm;
    rec->block = block;
}
__device__ __forceinline__ void stampEnd(TileTime* rec) {
    rec->endNs = globalTimerNs();
    rec->endClock = (unsigned long long)clock64();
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
// counting. With `times`, each warp's span is record block * warpsPerBlock + warp.
template <typename Traversal, typename SceneT, bool Count>
__device__ __forceinline__ void renderThread(const SceneT& blockScene, float4* __restrict__ out,
                                             unsigned long long* __restrict__ counters, TileTime* times,
                                             unsigned spreadWarps) {
  const int tid = int(threadIdx.y * blockDim.x + threadIdx.x);
  const int threads = int(blockDim.x * blockDim.y);
  const unsigned blockId = blockIdx.y * gridDim.x + blockIdx.x;
  const unsigned record = blockId * unsigned((threads + 31) / 32) + unsigned(tid >> 5);
  if (times != nullptr && (tid & 31) == 0) stampStart(times + record, blockId);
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
  if (times != nullptr) {
      const int lanes = min(32, threads - (tid & ~31));  // the last warp may be partial
      __syncwarp(lanes == 32 ? 0xffffffffu : (1u << lanes) - 1u);
      if ((tid & 31) == 0) stampEnd(times + record);
  }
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
__global__ void __maxnreg__(kCoopMaxRegisters) renderKernelCoop(const SceneT scene, float4* __restrict__ out, TileTime* times, unsigned spreadWarps,
                                 unsigned budget) {
    const int tid = int(threadIdx.y * blockDim.x + threadIdx.x);
    const int lane = tid & 31;
    const unsigned blockId = blockIdx.y * gridDim.x + blockIdx.x;
    const unsigned record = blockId * unsigned(blockDim.x * blockDim.y / 32) + unsigned(tid >> 5);
    if (times != nullptr && lane == 0) stampStart(times + record, blockId);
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
                traceCoop<Traversal, float>(scene, scene.camera.template ray<float>(x, y), budget, lanes, y * w + x);
            deferred = r.deferred;
            if (writes && !deferred) storePixel(out, w, x, y, r.pixel.color);
        }
    }
    if (times != nullptr) {
        __syncwarp();
        if (lane == 0) stampEnd(times + record);
    }
}

// The uncapped kernels (timed, and counting): no register attribute at all,
// so ptxas allocates as it would for any kernel.
template <typename Traversal, typename SceneT, bool Count>
__global__ void renderKernel(const SceneT scene, float4* __restrict__ out, unsigned long long* __restrict__ counters,
                             TileTime* times, unsigned spreadWarps) {
    renderThread<Traversal, SceneT, Count>(scene, out, counters, times, spreadWarps);
}

// A capped timed kernel (thesis 6.1.2). __maxnreg__ caps registers per kernel
// without tying the cap to a block size (__launch_bounds__(T, B) would also
// forbid blocks above T threads, and block shape is a run-time axis of its
// own, 6.1.3).
template <typename Traversal, typename SceneT, int MaxRegisters>
__global__ void __maxnreg__(MaxRegisters)
    renderKernelCapped(const SceneT scene, float4* __restrict__ out, unsigned long long* __restrict__ counters,
                       TileTime* times, unsigned spreadWarps) {
    renderThread<Traversal, SceneT, false>(scene, out, counters, times, spreadWarps);
}

// Persistent warps (Aila & Laine, "Understanding the efficiency of ray
// traversal on GPUs", HPG 2009): a grid that just fills the GPU, each warp
// taking the next 8x4-pixel tile from a global counter until none is left.
// A frame then ends when the last tile does, not when the last statically
// assigned block does: the SMs stay busy while the slow tiles finish, which
// at 512x512 (about one wave of threads) is most of a frame. work[0] is the
// next tile, work[1] counts finished warps; the last warp resets both, so
// the next launch on the stream starts from zero with no memset. With
// `times`, each tile's span is record `tile`.
// The tile shape, kTileW x kTileH, is in gpu/launch_config.h (the host
// sizes the per-tile records by it).

template <typename Traversal, typename SceneT>
__device__ __forceinline__ void persistentTiles(const SceneT& blockScene, float4* __restrict__ out,
                                                unsigned* __restrict__ work, TileTime* times) {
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
        if (times != nullptr && lane == 0)
            stampStart(times + tile, blockIdx.x * (blockDim.x / 32u) + threadIdx.x / 32u);
        const int x = int(tile % tilesX) * kTileW + lane % kTileW;
        const int y = int(tile / tilesX) * kTileH + lane / kTileW;
        if (x < w && y < h) {
            PixelResult<float> r = renderPixel<Traversal, float>(scene, x, y);
            out[std::size_t(y) * std::size_t(w) + std::size_t(x)] =
                make_float4(r.color.r, r.color.g, r.color.b, r.color.a);
        }
        if (times != nullptr) {
            __syncwarp();
            if (lane == 0) stampEnd(times + tile);
        }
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
                                       TileTime* times) {
    persistentTiles<Traversal>(scene, out, work, times);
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
                               TileTime* times) {
    persistentTiles<Traversal>(scene, out, work, times);
}

template <typename Traversal, typename SceneT, int Cap>
const void* timedKernel() {
    if constexpr (Cap == 0)
        return reinterpret_cast<const void*>(&renderKernel<Traversal, SceneT, false>);
    else
        return reinterpret_cast<const void*>(&renderKernelCapped<Traversal, SceneT, Cap>);
}

// Calls f(volume, tree) with the accessors of s's voxel type and placement:
// the template axes of the kernels besides the traversal.
template <typename F>
void withAccessors(const DeviceSceneView& s, F&& f) {
    withVoxelType(s.type, [&](auto tag) {
        using V = decltype(tag);
        auto withTree = [&](auto vol) {
            if (s.placement.tree == TreePlacement::Texture2D)
                f(vol, TexOctreeView<V>{s.layout, s.nodesTex});
            else
                f(vol, OctreeView<V>{s.layout, static_cast<const MinMax<V>*>(s.nodesLinear)});
        };
        if (s.placement.volume == VolumePlacement::Texture3D) {
            TexVolumeView<V> v;
            v.tex = s.volumeTex;
            v.dims = s.dims;
            v.spacing = s.spacing;
            withTree(v);
        } else {
            VolumeView<V> v;
            v.data = static_cast<const V*>(s.volumeGlobal);
            v.dims = s.dims;
            v.spacing = s.spacing;
            withTree(v);
        }
    });
}

// The accessors with cooperative kernels (renderKernelCoop): the default
// placement, every voxel type.
template <typename Vol, typename Tree>
constexpr bool kCoopAccessors = false;
template <typename V>
constexpr bool kCoopAccessors<TexVolumeView<V>, TexOctreeView<V>> = true;

template <typename Traversal, typename SceneT, std::size_t... I>
const void* kernelFor(int maxRegisters, KernelRole role, std::index_sequence<I...>) {
    if (role == KernelRole::Counting) return reinterpret_cast<const void*>(&renderKernel<Traversal, SceneT, true>);
    if (role == KernelRole::Persistent) {
        if (maxRegisters != 0) throw GpuError("the persistent schedule runs uncapped kernels only (--reg-cap 0)");
        return reinterpret_cast<const void*>(&renderKernelPersistent<Traversal, SceneT>);
    }
    if (role == KernelRole::Coop) {
        if (maxRegisters != 0) throw GpuError("cooperative slow rays run uncapped kernels only (--reg-cap 0)");
        if constexpr (kCooperative<Traversal> && kCoopAccessors<decltype(SceneT::volume), decltype(SceneT::octree)>)
            return reinterpret_cast<const void*>(&renderKernelCoop<Traversal, SceneT>);
        else if constexpr (kCooperative<Traversal>)
            throw GpuError("cooperative kernels are compiled for the default placement (tex3d-tex2d) only");
        else
            throw GpuError(std::string(Traversal::kName) + " walks no macro cells: it has no cooperative kernel");
    }
    const void* fn = nullptr;
    ((maxRegisters == kRegisterCaps[I] ? (fn = timedKernel<Traversal, SceneT, kRegisterCaps[I]>()) : nullptr), ...);
    if (!fn) {
        std::string have;
        for (int c : kRegisterCaps) have += (have.empty() ? "" : ", ") + std::to_string(c);
        throw GpuError("register cap " + std::to_string(maxRegisters) + " is not compiled (have " + have +
                       "; see OCTBENCH_REGISTER_CAPS)");
    }
    return fn;
}

// The scene of one frame: its explicit camera, else the orbit camera by the
// CPU's recipe (core/scene.h).
template <typename Spec, typename Vol, typename Tree>
Scene<Vol, Tree, Spec> frameScene(const Vol& volume, const Tree& tree, const FrameSpec& frame) {
    if (frame.explicitCamera) return Scene<Vol, Tree, Spec>{volume, tree, *frame.explicitCamera, frame.render};
    return makeScene<Spec>(volume, tree, frame.camera, frame.width, frame.height, frame.render);
}

template <typename Traversal, typename SceneT>
const void* kernelFor(int maxRegisters, KernelRole role) {
    if constexpr (!SceneT::Spec::kGeneric) {  // a curated spec: its timed kernels only
        if (role == KernelRole::Counting || role == KernelRole::Coop || maxRegisters != 0)
            throw GpuError("specialised kernels take no --reg-cap, never count and are not cooperative (core/spec.h)");
        if (role == KernelRole::Persistent)
            return reinterpret_cast<const void*>(&renderKernelPersistentSpec<Traversal, SceneT>);
        return reinterpret_cast<const void*>(&renderKernelCapped<Traversal, SceneT, kSpecMaxRegisters>);
    } else {
        return kernelFor<Traversal, SceneT>(maxRegisters, role, std::make_index_sequence<std::size(kRegisterCaps)>{});
    }
}

// The accessors with curated specs (core/spec.h): the default placement, the
// voxel types kSpecVoxel names.
template <typename Vol, typename Tree>
constexpr bool kSpecialisable = false;
template <typename V>
constexpr bool kSpecialisable<TexVolumeView<V>, TexOctreeView<V>> = kSpecVoxel<V>;

// Calls f(Spec{}) with the curated spec `key` names where these accessors
// have it, else with GenericSpec; the counting and cooperative kernels are
// always generic.
template <typename Vol, typename Tree, typename F>
void withSpec(const SpecKey& key, KernelRole role, F&& f) {
    if constexpr (kSpecialisable<Vol, Tree>)
        if (role != KernelRole::Counting && role != KernelRole::Coop && !(key == specKey<GenericSpec>()) &&
            withCuratedSpec<false>(key, f))
            return;
    f(GenericSpec{});
}

template <typename Traversal>
const void* RendererKernels<Traversal>::function(const DeviceSceneView& s, int maxRegisters, KernelRole role,
                                                 const SpecKey& spec) {
    const void* fn = nullptr;
    withAccessors(s, [&](auto vol, auto tree) {
        using Vol = decltype(vol);
        using Tree = decltype(tree);
        withSpec<Vol, Tree>(spec, role, [&](auto sp) {
            fn = kernelFor<Traversal, Scene<Vol, Tree, decltype(sp)>>(maxRegisters, role);
        });
    });
    return fn;
}

template <typename Traversal>
void RendererKernels<Traversal>::launch(const DeviceSceneView& s, cudaStream_t stream, const FrameSpec& frame,
                                        dim3 block, int maxRegisters, float4* out, unsigned long long* counters,
                                        unsigned* work, TileTime* times) {
    const KernelRole role = counters != nullptr ? KernelRole::Counting
                            : work != nullptr   ? KernelRole::Persistent
                            : frame.coopBudget >= 0 ? KernelRole::Coop
                                                    : KernelRole::Timed;
    withAccessors(s, [&](auto vol, auto tree) {
      withSpec<decltype(vol), decltype(tree)>(frame.spec, role, [&](auto sp) {
        auto scene = frameScene<decltype(sp)>(vol, tree, frame);
        const void* fn = kernelFor<Traversal, decltype(scene)>(maxRegisters, role);
        if (role == KernelRole::Persistent) {
            // One block of block.x * block.y threads (whole warps) per slot the
            // SMs can hold at once.
            const int threads = int(block.x * block.y);
            if (threads % 32 != 0) throw GpuError("the persistent schedule needs whole warps per block");
            int device = 0, sms = 0, perSm = 0;
            OCT_CUDA_CHECK(cudaGetDevice(&device));
            OCT_CUDA_CHECK(cudaDeviceGetAttribute(&sms, cudaDevAttrMultiProcessorCount, device));
            OCT_CUDA_CHECK(cudaOccupancyMaxActiveBlocksPerMultiprocessor(&perSm, fn, threads, 0));
            void* args[] = {&scene, &out, &work, &times};
            OCT_CUDA_CHECK(cudaLaunchKernel(fn, dim3(unsigned(sms * std::max(perSm, 1))), dim3(unsigned(threads)), args,
                                            0, stream));
            return;
        }
        dim3 grid(unsigned((frame.width + int(block.x) - 1) / int(block.x)),
                  unsigned((frame.height + int(block.y) - 1) / int(block.y)));
        // Spread lanes (renderThread): the grid covers width * height threads
        // in whole warps, so it has at least ceil(width * height / 32) warps.
        unsigned spreadWarps = 0;
        if (frame.spreadLanes && role != KernelRole::Counting) {
            if (block.x * block.y % 32 != 0) throw GpuError("spread lanes need whole warps per block");
            const unsigned long long pixels = (unsigned long long)frame.width * (unsigned long long)frame.height;
            if (pixels > kMaxSpreadPixels)
                throw GpuError("spread lanes take frames of at most 2^31 pixels, not " + std::to_string(pixels));
            spreadWarps = spreadWarpCount(unsigned(pixels));
        }
        if (role == KernelRole::Coop) {
            if (block.x * block.y % 32 != 0) throw GpuError("cooperative slow rays need whole warps per block");
            if (!decltype(sp)::opaque(frame.render.alpha))
                throw GpuError("cooperative slow rays are opaque only (a transparent ray composites in ray order)");
            unsigned budget = unsigned(frame.coopBudget);
            void* args[] = {&scene, &out, &times, &spreadWarps, &budget};
            OCT_CUDA_CHECK(cudaLaunchKernel(fn, grid, block, args, 0, stream));
            return;
        }
        void* args[] = {&scene, &out, &counters, &times, &spreadWarps};
        OCT_CUDA_CHECK(cudaLaunchKernel(fn, grid, block, args, 0, stream));
      });
    });
}

}  // namespace oct::gpu

#include "gpu/probe.cuh"  // RendererKernels<Traversal>::probe, instantiated with the rest below

// Instantiates every kernel of renderer `Traversal` (a struct in namespace
// oct) and its launch entry; one line per variant .cu file.
#define OCTBENCH_GPU_RENDERER(Traversal) template struct oct::gpu::RendererKernels<oct::Traversal>;
