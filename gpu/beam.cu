// The beam's pre-pass on the device (core/beam.h, issue 32): a group of 8
// lanes per N x N pixel tile runs beamTileStart, the function the CPU runs
// with one lane (the same decisions on the same values), over the scene's
// own tree accessor and the camera the render kernel gets. The starts are
// the CPU's but for the device's rounding (FMA contraction, its sqrt, acos,
// cos and sin), which may order two frontier nodes the other way: 2-3% of
// tiles differ (H100, 2d82d34), each start still a lower bound
// (tests/beam_test.cpp, gpu_render_test).
#include "core/beam.h"
#include "gpu/cuda_check.h"
#include "gpu/kernels.cuh"

namespace oct::gpu {

// A tile's group of 8 lanes of one warp (core/beam.h's Lanes): each tests one
// of a node's eight children and scans every 8th frontier entry; the whole
// group takes every decision together, so the shuffles see all 8.
struct WarpBeamLanes {
    static constexpr int kSize = 8;
    unsigned mask;  // the group's lanes
    int r;          // this lane's rank in it
    __device__ int rank() const { return r; }
    template <typename T>
    __device__ T from(T v, int lane) const { return __shfl_sync(mask, v, lane, kSize); }
    __device__ void nearest(float& d2, int& index) const {
        OCT_UNROLL for (int o = kSize / 2; o > 0; o >>= 1) {
            const float d = __shfl_xor_sync(mask, d2, o, kSize);
            const int i = __shfl_xor_sync(mask, index, o, kSize);
            if (d < d2 || (d == d2 && i < index)) d2 = d, index = i;
        }
    }
};

template <typename Tree>
__global__ void beamKernel(const Tree tree, const Camera camera, int tile, int tilesX, int tilesY,
                           Vec3<float> spacing, Vec3<float> halfExtent, float iso, float* __restrict__ starts) {
    const unsigned t = blockIdx.x * blockDim.x + threadIdx.x;
    const int i = int(t / WarpBeamLanes::kSize);  // the tile: whole groups leave together
    if (i >= tilesX * tilesY) return;
    const unsigned lane = threadIdx.x & 31u, group = lane & ~unsigned(WarpBeamLanes::kSize - 1);
    const WarpBeamLanes lanes{0xffu << group, int(lane - group)};
    const float s = beamTileStart(tree, camera, tile, i % tilesX, i / tilesX, spacing, halfExtent, iso, lanes);
    if (lanes.rank() == 0) starts[i] = s;
}

void launchBeamStarts(const DeviceSceneView& s, cudaStream_t stream, const FrameSpec& frame, int tile,
                      float* starts) {
    if (tile < 1) throw GpuError("a beam tile is at least 1 pixel wide");
    const int tx = beamTiles(frame.width, tile), ty = beamTiles(frame.height, tile);
    constexpr unsigned kThreads = 128;
    withAccessors(s, [&](auto vol, auto tree) {
        const auto scene = frameScene<GenericSpec>(vol, tree, frame);  // the camera the render kernel gets
        const unsigned threads = unsigned(tx * ty) * unsigned(WarpBeamLanes::kSize);
        beamKernel<<<(threads + kThreads - 1) / kThreads, kThreads, 0, stream>>>(
            tree, scene.camera, tile, tx, ty, vol.spacing, vol.halfExtent(), frame.render.iso, starts);
        OCT_CUDA_CHECK(cudaGetLastError());
    });
}

}  // namespace oct::gpu
