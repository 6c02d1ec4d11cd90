// The occupancy masks' build on the device (core/cell_mask.h, issue 31): one
// thread per 4x4x4-cell brick computes its word with cellMaskWord, the
// function the CPU build runs, over the scene's own accessors (the values
// the walk reads), so the words are the CPU's bit for bit.
#include "core/cell_mask.h"
#include "gpu/cuda_check.h"
#include "gpu/kernels.cuh"

namespace oct::gpu {

template <typename Vol, typename Tree>
__global__ void cellMaskKernel(const Vol vol, const Tree tree, Int3 bricks, float iso, uint64_t* __restrict__ words) {
    const uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
    const uint32_t perSlice = uint32_t(bricks.x) * uint32_t(bricks.y);
    if (i >= perSlice * uint32_t(bricks.z)) return;
    const Int3 b{int(i % uint32_t(bricks.x)), int((i / uint32_t(bricks.x)) % uint32_t(bricks.y)), int(i / perSlice)};
    words[i] = cellMaskWord(vol, tree, b, iso);
}

void launchCellMask(const DeviceSceneView& s, cudaStream_t stream, float iso, uint64_t* words) {
    const Int3 bricks = cellMaskBricks({s.dims.x - 1, s.dims.y - 1, s.dims.z - 1});
    const uint64_t n = uint64_t(bricks.x) * uint64_t(bricks.y) * uint64_t(bricks.z);
    if (n > kMaxCellMaskWords) throw GpuError("occupancy masks take at most 2^32 words");
    withAccessors(s, [&](auto vol, auto tree) {
        constexpr unsigned kThreads = 128;
        cellMaskKernel<<<unsigned((n + kThreads - 1) / kThreads), kThreads, 0, stream>>>(vol, tree, bricks, iso, words);
        OCT_CUDA_CHECK(cudaGetLastError());
    });
}

}  // namespace oct::gpu
