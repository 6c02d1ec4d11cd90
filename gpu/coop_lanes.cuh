// The GPU's lanes for cooperative slow rays (core/coop.h): lane r of a
// group of G keeps the r-th macro cell of each batch (2, 4, ... up to G
// macro cells), the group walks the batch's macro cells at once, and a ballot over the group finds the lowest-ordered
// one with a crossing, whose colour and hit point a shuffle hands to every
// lane. The CPU's EmulatedLanes (core/coop.h) is the same decision made one
// lane after another.
#pragma once

#include "core/coop.h"

namespace oct::gpu {

template <typename T>
struct WarpGroupLanes {
    unsigned mask;  // the group's lanes in the warp
    int rank;       // this lane's place in the group, 0..size-1
    int size;       // lanes in the group
    int count = 0;  // macro cells in the batch (the same in every lane of the group)
    int batch = 0;  // this batch's macro cells (0: the first, kCoopFirstBatch); ranks past it idle
    bool have = false;
    Int3 m{0, 0, 0};
    Event<T> e{};

    __device__ bool pending() const { return count != 0; }
    template <typename Ctx>
    __device__ bool add(Ctx&ctx, Int3 mc, const Event<T>& ev) {
        if (batch == 0) batch = kCoopFirstBatch < size ? kCoopFirstBatch : size;
        if (count == rank) m = mc, e = ev, have = true;
        return ++count == batch ? flush(ctx) : true;
    }
    template <typename Ctx>
    __device__ bool flush(Ctx& ctx) {
        LeafOutcome<T> o;
        if (have) o = ctx.walkOne(m, e);  // the group's lanes diverge here, one macro cell each
        have = false;
        count = 0;
        batch = nextCoopBatch(batch, size);
        const unsigned hits = __ballot_sync(mask, o.hit);
        if (hits == 0u) return true;
        const int src = __ffs(int(hits)) - 1;  // the lowest lane: the first macro cell in ray order
        LeafOutcome<T> first;
        first.hit = true;
        first.color = RGBA{__shfl_sync(mask, o.color.r, src), __shfl_sync(mask, o.color.g, src),
                           __shfl_sync(mask, o.color.b, src), __shfl_sync(mask, o.color.a, src)};
        first.firstHit = Vec3<T>{__shfl_sync(mask, o.firstHit.x, src), __shfl_sync(mask, o.firstHit.y, src),
                                 __shfl_sync(mask, o.firstHit.z, src)};
        ctx.adopt(first);
        return false;
    }
};

// Lane index of the n-th (from 0) set bit of `bits` (n < popcount).
__device__ __forceinline__ int nthSetLane(unsigned bits, int n) {
    for (int i = 0; i < n; ++i) bits &= bits - 1u;
    return __ffs(int(bits)) - 1;
}

}  // namespace oct::gpu
