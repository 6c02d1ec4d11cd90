// GPU kernels of the oracle bound (gpu/kernels.cuh), and its pre-pass: the
// reference renderer recording, per pixel, the macro cell of the first hit.
#include "gpu/kernels.cuh"
#include "variants/oracle/oracle.h"
#include "variants/reference/reference.h"

OCTBENCH_GPU_RENDERER(OracleTraversal)

namespace oct::gpu {

template <typename SceneT>
__global__ void oracleHintsKernel(const SceneT scene, uint32_t* __restrict__ hints) {
    const int x = int(blockIdx.x * blockDim.x + threadIdx.x);
    const int y = int(blockIdx.y * blockDim.y + threadIdx.y);
    const int w = scene.camera.width;
    if (x >= w || y >= scene.camera.height) return;
    LastMacroCellObserver last;
    PixelResult<float> r = renderPixel<ReferenceTraversal, float>(scene, x, y, &last);
    hints[std::size_t(y) * std::size_t(w) + std::size_t(x)] = r.hit ? last.leaf : kNoOracleLeaf;
}

void launchOracleHints(const DeviceSceneView& s, cudaStream_t stream, const FrameSpec& frame, uint32_t* hints) {
    withAccessors(s, [&](auto vol, auto tree) {
        auto scene = frameScene<GenericSpec>(vol, tree, frame);
        const dim3 block(16, 16);
        const dim3 grid(unsigned((frame.width + 15) / 16), unsigned((frame.height + 15) / 16));
        oracleHintsKernel<<<grid, block, 0, stream>>>(scene, hints);
        OCT_CUDA_CHECK(cudaGetLastError());
    });
}

}  // namespace oct::gpu
