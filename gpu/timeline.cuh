// The launch timeline as a kernel policy (`render --tile-times`, the bench's
// tile counters; gpu/tile_time.h for a record, harness/record/tile_times.h
// for the summary): every kernel takes one WarpTimeline by value and calls
// start before a warp's unit of work and end after it, nothing else. A unit
// is a warp of a block (record block * warpsPerBlock + warp) on the blocks
// and spread schedules, an 8x4 tile (record = tile) on the persistent one.
//
// Whether the launch records lives in the policy's one pointer, not in the
// kernel's type: a compile-time policy would double the timed, persistent
// and cooperative instantiations of every renderer, voxel type and placement
// (about 60% more kernel compile time in every build, CI's included) to save
// one uniform, predicted branch per warp and unit. Nothing is held in
// registers across the work: the start goes to memory at once.
#pragma once

#include "gpu/tile_time.h"

namespace oct::gpu {

__device__ __forceinline__ unsigned long long globalTimerNs() {
    unsigned long long t;
    asm volatile("mov.u64 %0, %%globaltimer;" : "=l"(t));
    return t;
}

struct WarpTimeline {
    TileTime* times;  // null: this launch records nothing

    // Lane 0 of the warp stamps the unit's start: SM, block, both clocks.
    __device__ __forceinline__ void start(unsigned record, unsigned block) const {
        if (times == nullptr || (threadIdx.x + threadIdx.y * blockDim.x) % 32u != 0u) return;
        unsigned sm;
        asm volatile("mov.u32 %0, %%smid;" : "=r"(sm));
        TileTime* r = times + record;
        r->startClock = (unsigned long long)clock64();
        r->startNs = globalTimerNs();
        r->sm = sm;
        r->block = block;
    }
    // Every lane of the warp calls it (`lanes`: the warp's live lanes); lane 0
    // stamps the end once the whole warp is done.
    __device__ __forceinline__ void end(unsigned record, unsigned lanes = 0xffffffffu) const {
        if (times == nullptr) return;
        __syncwarp(lanes);
        if ((threadIdx.x + threadIdx.y * blockDim.x) % 32u != 0u) return;
        TileTime* r = times + record;
        r->endNs = globalTimerNs();
        r->endClock = (unsigned long long)clock64();
    }
};

}  // namespace oct::gpu
