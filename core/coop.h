// Cooperative slow rays (issue 26): a frame at 512x512 ends when its
// slowest warp does, and that warp is a few grazing rays that walk dozens of
// non-empty macro cells while their 31 neighbours idle. Here a ray's macro
// cells are shared out among the lanes of its warp.
//
// Two phases, one warp at a time:
//   alone   every lane traces its own ray as usual, but stops when it meets
//           its (budget + 1)-th non-empty macro cell: that ray is deferred.
//   shared  the warp's k deferred rays are traced again, each by a group of
//           G = coopGroupLanes(k) lanes (32 for one ray, 16 for two, ...).
//           Every lane of a group runs the same traversal of the same ray,
//           so the group's control flow is uniform; of the non-empty macro
//           cells it meets, the first `budget` (walked in the alone phase,
//           without a crossing) are skipped, and the rest are dealt out in
//           ray order in batches of 2, 4, 8, ... up to G macro cells: lane r
//           of the group walks the r-th of a batch, all at once. The ray's
//           crossing is that of the lowest-ordered macro cell of the first
//           batch that has one. The batches grow because the traversal must
//           find a batch's macro cells before the walks start, and those past
//           the crossing are wasted: small first batches waste little on a
//           ray that ends soon, large ones walk a long ray's many macro cells
//           side by side (the warp model, analysis/warp_model.py --coop).
//
// Why the image is the one every renderer makes (core/render.h): an opaque
// ray's pixel is its first crossing, which lies in the first non-empty
// macro cell, in ray order, whose cell walk has one. A macro cell's walk
// depends only on the macro cell and its entry event (walkMacroCell; a
// continued run steps into the state a fresh start sets), and, before the
// ray's first crossing, on no other state: the colour is still zero. So a
// lane that walks macro cell i alone from the event the traversal gave for
// it finds what the ray's own walk would find there, and the lowest i with
// a crossing is the ray's first crossing, shaded by the same code from the
// same state. Transparent rays composite every crossing in order, which
// does not split this way: cooperative launches are opaque only.
//
// The decomposition is written once here; the lanes are a policy. On the
// CPU, EmulatedLanes walks a batch's macro cells one after another, every
// one of them as the GPU lanes do, and picks the lowest with a crossing
// (harness/cpu/cpu_render.cpp; tests/coop_test.cpp proves the images
// bit-identical for every exact renderer, budget and group size). On the
// GPU, gpu/coop_lanes.cuh gives each lane one macro cell of the batch and
// settles the winner with a ballot and shuffles.
#pragma once

#include "core/render.h"

#include <type_traits>

namespace oct {

// Whether a traversal has a cooperative mode: every one whose macro cells
// reach the walks below, unless it says `static constexpr bool kCooperative
// = false;` (dda and march walk no macro cells; the oracle walks one).
template <typename Tr, typename = void>
struct CooperativeTrait : std::true_type {};
template <typename Tr>
struct CooperativeTrait<Tr, std::void_t<decltype(Tr::kCooperative)>> : std::bool_constant<Tr::kCooperative> {};
template <typename Tr>
constexpr bool kCooperative = CooperativeTrait<Tr>::value;

// The first crossing of one macro cell's walk from a ray state with none.
template <typename T>
struct LeafOutcome {
    bool hit = false;
    RGBA color{0, 0, 0, 0};
    Vec3<T> firstHit{0, 0, 0};
};

// The first batch's macro cells (then twice as many each time, up to the
// group's lanes).
constexpr int kCoopFirstBatch = 2;
OCT_HOSTDEV OCT_INLINE int nextCoopBatch(int batch, int lanes) { return 2 * batch < lanes ? 2 * batch : lanes; }

// Lanes per deferred ray when k rays of a 32-lane warp are deferred: the
// largest power of two G with k * G <= 32 (1 from k = 17 on: every ray its
// own lane again, its traversal repeated and its first `budget` non-empty
// macro cells not walked again).
OCT_HOSTDEV OCT_INLINE int coopGroupLanes(int deferred) {
    int g = 32;
    while (g > 1 && deferred * g > 32) g >>= 1;
    return g;
}

// The context a traversal runs with in either phase. It hides RayContext's
// macro-cell walks (the overloads every traversal calls; trace is a
// template on the context, so the traversal's code is unchanged): in the
// alone phase (no lanes) each walks as usual until the budget is spent; in
// the shared phase each hands its macro cell to the lanes. A traversal's
// own decisions never read what a walk found, only whether the ray goes on.
// The phase is a run-time choice, so a kernel inlines the traversal once.
template <typename T, typename SceneT, typename Lanes>
struct CoopRayContext : RayContext<T, SceneT> {
    using Base = RayContext<T, SceneT>;
    Lanes* lanes = nullptr;  // shared phase: the group that walks the macro cells; alone phase: null
    // Alone: the non-empty macro cells a ray walks before it is deferred.
    // Shared: those it skips (walked alone already, without a crossing).
    uint32_t budget = 0;
    uint32_t met = 0;  // non-empty macro cells met so far
    bool deferred = false;

    OCT_HOSTDEV CoopRayContext(const SceneT& s, const Ray<T>& r, T tStart) : Base(s, r, nullptr, tStart) {}

    OCT_HOSTDEV bool walkMacroCellRun(MacroCellRun<T>& run, Int3 m, const Event<T>& e) {
        if (lanes != nullptr) return share(m, e);
        if (met++ == budget) return defer();
        return Base::walkMacroCellRun(run, m, e);
    }
    OCT_HOSTDEV bool walkMacroCellRun(MacroCellRun<T>& run, Int3 m) {
        if (lanes != nullptr) return share(m, entryOf(m));
        if (met++ == budget) return defer();
        return Base::walkMacroCellRun(run, m);
    }
    template <typename... Entry>
    OCT_HOSTDEV bool walkMacroCell(Int3 m, const Entry&... e) {
        static_assert(sizeof...(Entry) <= 1, "walkMacroCell(m) or walkMacroCell(m, entry event)");
        MacroCellRun<T> alone;
        return walkMacroCellRun(alone, m, e...);
    }

    // Walks macro cell m from event e as a ray with no crossing yet, and
    // returns its first crossing; the context is left with none.
    OCT_HOSTDEV LeafOutcome<T> walkOne(Int3 m, const Event<T>& e) {
        Base::walkMacroCell(m, e);
        this->finishHit();
        const LeafOutcome<T> o{this->anyHit, this->color, this->firstHit};
        this->anyHit = false;
        this->done = false;
        this->color = RGBA{0, 0, 0, 0};
        return o;
    }
    // Takes o, the ray's first crossing, as this ray's: it is finished.
    OCT_HOSTDEV void adopt(const LeafOutcome<T>& o) {
        this->color = o.color;
        this->firstHit = o.firstHit;
        this->anyHit = true;
        this->done = true;
    }

private:
    OCT_HOSTDEV bool defer() {
        deferred = true;
        return false;
    }
    OCT_HOSTDEV bool share(Int3 m, const Event<T>& e) {
        if (met++ < budget) return true;
        return lanes->add(*this, m, e);
    }
    OCT_HOSTDEV Event<T> entryOf(Int3 m) const {
        Int3 lo, hi;
        this->nodeCells(this->layout().depth - 1, m, lo, hi);
        return this->grid.boxEntry(lo, hi);
    }
};

// One phase of pixel `pixel`'s ray r. Alone (lanes null): the ray's result,
// unless `deferred` (then it has no crossing yet, and its first `budget`
// non-empty macro cells had none). Shared: run by every lane of the
// deferred ray's group with the same arguments (lanes: that lane's view of
// the group), skipping the first `budget` non-empty macro cells; every lane
// gets the ray's result. tStart: where the ray starts (its tile's beam
// start, core/beam.h; 0: the eye).
template <typename T>
struct CoopResult {
    PixelResult<T> pixel{RGBA{0, 0, 0, 0}, false, {}, {0, 0, 0}};
    bool deferred = false;
};

template <typename Traversal, typename T, typename SceneT, typename Lanes>
OCT_HOSTDEV CoopResult<T> traceCoop(const SceneT& scene, const Ray<T>& r, uint32_t budget, Lanes* lanes,
                                    int pixel, T tStart) {
    CoopResult<T> out;
    Vec3<T> h = vcast<T>(scene.volume.halfExtent());
    if (!intersectBox(r, -h, h, T(0), std::numeric_limits<T>::infinity()).hit) return out;
    CoopRayContext<T, SceneT, Lanes> ctx(scene, r, tStart);
    ctx.pixel = pixel;
    ctx.budget = budget;
    ctx.lanes = lanes;
    if (ctx.grid.hit) {
        Traversal::trace(ctx);
        if (lanes != nullptr && !ctx.done && lanes->pending()) lanes->flush(ctx);  // the last, partial batch
        ctx.finishHit();  // the alone phase's crossing
    }
    out.deferred = ctx.deferred;
    out.pixel.color = ctx.color;
    out.pixel.hit = ctx.anyHit;
    out.pixel.hitPoint = ctx.firstHit;
    if constexpr (SceneT::Spec::kCount) out.pixel.counters = ctx.counters;
    return out;
}

// The CPU's lanes: a group of `size` lanes emulated one after another.
// Every macro cell of a batch is walked, as every GPU lane walks its own,
// and the lowest-ordered one with a crossing wins, as the ballot decides.
template <typename T>
struct EmulatedLanes {
    int size = 32;  // lanes in the group, 1..32
    int count = 0;  // macro cells in the batch
    int batch = 0;  // this batch's macro cells (0: the first, kCoopFirstBatch)
    Int3 m[32];
    Event<T> e[32];

    bool pending() const { return count != 0; }
    template <typename Ctx>
    bool add(Ctx& ctx, Int3 mc, const Event<T>& ev) {
        if (batch == 0) batch = kCoopFirstBatch < size ? kCoopFirstBatch : size;
        m[count] = mc;
        e[count] = ev;
        return ++count == batch ? flush(ctx) : true;
    }
    // False when a macro cell of the batch has a crossing: the ray is finished.
    template <typename Ctx>
    bool flush(Ctx& ctx) {
        LeafOutcome<T> first;
        for (int l = 0; l < count; ++l) {
            const LeafOutcome<T> o = ctx.walkOne(m[l], e[l]);
            if (o.hit && !first.hit) first = o;
        }
        count = 0;
        batch = nextCoopBatch(batch, size);
        if (!first.hit) return true;
        ctx.adopt(first);
        return false;
    }
};

// The counters of two traces of one ray, added (the deepest stack: the larger).
inline RayCounters sumCounters(RayCounters a, const RayCounters& b) {
    const uint32_t deepest = a.maxStackDepth > b.maxStackDepth ? a.maxStackDepth : b.maxStackDepth;
#define OCT_COUNTER_ADD(field, key, doc) a.field += b.field;
    OCT_RAY_COUNTERS(OCT_COUNTER_ADD)
#undef OCT_COUNTER_ADD
    a.maxStackDepth = deepest;
    return a;
}

}  // namespace oct
