// The event probe's kernel (issue 31 item 1; gpu/probe.h for the stamps'
// kinds): RendererKernels<Traversal>::probe, included at the end of
// gpu/kernels.cuh so that OCTBENCH_GPU_RENDERER instantiates it with every
// renderer's other kernels. Device code and its launch only.
#pragma once

#include "gpu/kernels.cuh"
#include "gpu/probe.h"

namespace oct::gpu {

// The event probe (gpu/probe.h): the observer stamps clock64 at every hook.
// Each stamp's read takes the decision it marks as an input operand, so the
// compiler cannot hoist it above the work that decided; the stores are
// fire-and-forget. A ray's two entry stamps measure the probe's own cost.
// Without `events` (the warps traced together) only the entry and the end
// are stamped: the hooks' one uniform test is all the rays' extra work.
struct ProbeObserver {
    ProbeStamp* out;
    int leafLevel;
    bool events = true;
    int n = 0;
    __device__ __forceinline__ void event(char kind, unsigned after) {
        if (events) stamp(kind, after);
    }
    __device__ __forceinline__ void stamp(char kind, unsigned after) {
        unsigned long long c;
        asm volatile("mov.u64 %0, %%clock64;" : "=l"(c) : "r"(after) : "memory");
        if (n < kMaxProbeStamps) out[n] = ProbeStamp{c, uint32_t(kind), 0u};
        ++n;
    }
    __device__ void rayStart() { event('B', 0u); }
    __device__ void macroCell(Int3) {}
    __device__ void nodeTest(int level, bool holds) { event(level == leafLevel ? (holds ? 'M' : 'm') : 'n', holds); }
    __device__ void cell(Int3, bool holds) { event(holds ? 'N' : 'E', holds); }
    __device__ void cellTested(bool crossing) { event(crossing ? 'T' : 't', crossing); }
    __device__ void maskedCell(Int3 c) { event('e', unsigned(c.x)); }
};

// Alone (lanes 1): block i's one thread traces pixel i, every event stamped.
// Together (lanes 32): block i's 32 threads, one warp, trace pixels 32i ..
// 32i + 31 side by side, each stamping its entry and its end only.
template <typename Traversal, typename SceneT>
__global__ void probeKernel(const SceneT scene, const int* __restrict__ xy, int n, ProbeStamp* __restrict__ stamps,
                            int* __restrict__ counts) {
    const int i = int(blockIdx.x * blockDim.x + threadIdx.x);
    if (i >= n) return;
    ProbeObserver o{stamps + std::size_t(i) * kMaxProbeStamps, scene.octree.layout.depth - 1, blockDim.x == 1};
    o.stamp('A', 0u);
    o.stamp('A', 0u);
    const PixelResult<float> r = renderPixel<Traversal, float>(scene, xy[2 * i], xy[2 * i + 1], &o);
    o.stamp(r.hit ? 'H' : 'X', __float_as_uint(r.color.a));
    counts[i] = o.n;
}

// The timed kernels' specs the probe has (an opaque exact lit kernel without
// counters, the shipped volumes' timed kernel at their depths), else generic.
using ProbeSpec7 = KernelSpec<Compositing::Opaque, IsoChoice::Exact, 7, false, false, ShadeChoice::Lit>;
using ProbeSpec9 = KernelSpec<Compositing::Opaque, IsoChoice::Exact, 9, false, false, ShadeChoice::Lit>;

template <typename Traversal>
void RendererKernels<Traversal>::probe(const DeviceSceneView& s, cudaStream_t stream, const FrameSpec& frame,
                                       const int* xy, int n, bool together, ProbeStamp* stamps, int* counts,
                                       SpecKey& spec) {
    withAccessors(s, [&](auto vol, auto tree) {
        using Vol = decltype(vol);
        using Tree = decltype(tree);
        if constexpr (kCoopAccessors<Vol, Tree>) {
            auto run = [&](auto sp) {
                using Spec = decltype(sp);
                const auto scene = frameScene<Spec>(vol, tree, frame);
                spec = specKey<Spec>();
                const unsigned lanes = together ? 32u : 1u;
                probeKernel<Traversal, decltype(scene)>
                    <<<(unsigned(n) + lanes - 1) / lanes, lanes, 0, stream>>>(scene, xy, n, stamps, counts);
                OCT_CUDA_CHECK(cudaGetLastError());
            };
            if constexpr (kSpecVoxel<typename Tree::Voxel>) {
                if (frame.spec == specKey<ProbeSpec7>()) return run(ProbeSpec7{});
                if (frame.spec == specKey<ProbeSpec9>()) return run(ProbeSpec9{});
            }
            run(GenericSpec{});
        } else {
            throw GpuError("the event probe runs on the default placement (tex3d-tex2d) only");
        }
    });
}

}  // namespace oct::gpu
