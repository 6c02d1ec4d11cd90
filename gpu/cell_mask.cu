// The occupancy masks' build on the device (core/cell_mask.h, issue 31): one
// thread per 4x4x4-cell brick computes its word with cellMaskWord, the
// function the CPU build runs, over the scene's own accessors (the values
// the walk reads), so the words are the CPU's bit for bit; then one thread
// per node builds each level of the occupancy tree above the bricks.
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

// One thread per node of level k >= 1 of the occupancy tree: its word from
// level k - 1's, by the CPU's cellMaskNodeWord.
__global__ void cellMaskNodeKernel(const CellMaskView v, int k, uint64_t* __restrict__ words) {
    const uint32_t i = blockIdx.x * blockDim.x + threadIdx.x;
    const Int3 d = v.dims[k];
    const uint32_t perSlice = uint32_t(d.x) * uint32_t(d.y);
    if (i >= perSlice * uint32_t(d.z)) return;
    const Int3 n{int(i % uint32_t(d.x)), int((i / uint32_t(d.x)) % uint32_t(d.y)), int(i / perSlice)};
    words[v.offset[k] + i] = cellMaskNodeWord(v, k, n);
}

void launchCellMask(const DeviceSceneView& s, cudaStream_t stream, float iso, uint64_t* words) {
    const Int3 cells{s.dims.x - 1, s.dims.y - 1, s.dims.z - 1}, bricks = cellMaskBricks(cells);
    const uint64_t n = uint64_t(bricks.x) * uint64_t(bricks.y) * uint64_t(bricks.z);
    if (cellMaskLevels(cells).totalWords > kMaxCellMaskWords) throw GpuError("occupancy masks take at most 2^32 words");
    constexpr unsigned kThreads = 128;
    withAccessors(s, [&](auto vol, auto tree) {
        cellMaskKernel<<<unsigned((n + kThreads - 1) / kThreads), kThreads, 0, stream>>>(vol, tree, bricks, iso, words);
        OCT_CUDA_CHECK(cudaGetLastError());
    });
    const CellMaskView v = makeCellMaskView(words, cells);
    for (int k = 1; k < v.levels; ++k) {  // each level after the one below it, on the same stream
        const uint64_t m = uint64_t(v.dims[k].x) * uint64_t(v.dims[k].y) * uint64_t(v.dims[k].z);
        cellMaskNodeKernel<<<unsigned((m + kThreads - 1) / kThreads), kThreads, 0, stream>>>(v, k, words);
        OCT_CUDA_CHECK(cudaGetLastError());
    }
}

}  // namespace oct::gpu
