// One unit of work's span in a timed launch, as the kernels record it when
// asked (gpu/kernels.cuh, `render --tile-times`, the bench's tile counters):
// a warp of a block on the blocks schedule, an 8x4 tile on the persistent
// one. Plain data, shared by the kernels and the host summary
// (harness/record/tile_times.h); no CUDA.
#pragma once

#include <cstdint>

namespace oct {

struct TileTime {
    uint64_t startNs, endNs;        // %globaltimer: one clock for all SMs
    uint64_t startClock, endClock;  // clock64 of the SM it ran on
    uint32_t sm;                    // %smid
    uint32_t block;                 // linear block index (blocks) or the warp's global index (persistent)
};
static_assert(sizeof(TileTime) == 40, "the kernels write this layout");

}  // namespace oct
