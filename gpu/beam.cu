// The beam's pre-pass on the device (core/beam.h, issue 32): one thread per
// N x N pixel tile runs beamTileStart, the function the CPU runs, over the
// scene's own tree accessor and the camera the render kernel gets, so the
// starts are the CPU's bit for bit (up to the device's sqrt/acos/cos/sin:
// they only move a start, which stays a cell short of every non-empty
// macro cell; tests/beam_test.cpp, gpu_render_test).
#include "core/beam.h"
#include "gpu/cuda_check.h"
#include "gpu/kernels.cuh"

namespace oct::gpu {

template <typename Tree>
__global__ void beamKernel(const Tree tree, const Camera camera, int tile, int tilesX, int tilesY,
                           Vec3<float> spacing, Vec3<float> halfExtent, float iso, float* __restrict__ starts) {
    const int i = int(blockIdx.x * blockDim.x + threadIdx.x);
    if (i >= tilesX * tilesY) return;
    starts[i] = beamTileStart(tree, camera, tile, i % tilesX, i / tilesX, spacing, halfExtent, iso);
}

void launchBeamStarts(const DeviceSceneView& s, cudaStream_t stream, const FrameSpec& frame, int tile,
                      float* starts) {
    if (tile < 1) throw GpuError("a beam tile is at least 1 pixel wide");
    const int tx = beamTiles(frame.width, tile), ty = beamTiles(frame.height, tile);
    constexpr unsigned kThreads = 64;
    withAccessors(s, [&](auto vol, auto tree) {
        const auto scene = frameScene<GenericSpec>(vol, tree, frame);  // the camera the render kernel gets
        const unsigned blocks = unsigned((tx * ty + int(kThreads) - 1) / int(kThreads));
        beamKernel<<<blocks, kThreads, 0, stream>>>(tree, scene.camera, tile, tx, ty, vol.spacing, vol.halfExtent(),
                                                    frame.render.iso, starts);
        OCT_CUDA_CHECK(cudaGetLastError());
    });
}

}  // namespace oct::gpu
