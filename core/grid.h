// Exact, path-independent 3D DDA in cell space (Amanatides & Woo 1987).
//
// A ray crosses axis-aligned planes x = k, y = k, z = k (k integer, in
// trilinear-cell units). Each crossing is an Event (t, axis, k) with
// t = (k - o[axis]) * invD[axis], computed from k alone, never accumulated.
// Events are totally ordered by (t, axis, k along the step direction; an
// Event stores that k as its rank, k times the step's sign): the
// continuous walk through every cell is the merge of the three axes' event
// sequences in that order. Every coarser grid (macro cells, octree nodes,
// mid-planes) uses the same integer planes and the same formula, so its
// events are a subsequence of the cell walk's, in the same order. Hence:
//   - a walk started at any event gives exactly the cells the continuous walk
//     has from that event on (cellAt),
//   - the macro-cell walk, every octree traversal and the plain cell walk see
//     the same cells in the same order, bit for bit, and
//   - the order of an octree node's children along the ray is exact: there
//     is no epsilon, no skipped child and no cycle (thesis 5.4.2's "infinite
//     cycle problem" cannot occur: every step takes a strictly later event).
// Axis-parallel rays: a component that is 0.0 or -0.0, or so small that 1/d
// is not finite, has no events (step 0); its cell is floor(o), the cell
// [k, k+1) that holds o, so a ray lying in the plane x = k belongs to cell k.
#pragma once

#include "core/math.h"
#include "core/ray.h"

namespace oct {

constexpr int kStartAxis = -1;  // the ray start: before every plane at its t

template <typename T>
struct Event {
    T t;
    int axis;  // 0..2, or kStartAxis
    // The plane crossed, k in trilinear-cell units, times the direction the
    // walk crosses its axis' planes in: +k where the ray's step is +1, -k
    // otherwise (GridRay::rankOf). Two events of one axis are then ordered by
    // rank alone, with no look-up of the axis' step in the comparison that
    // every traversal decision makes (GridRay::before); GridRay::planeOf
    // gives k back.
    int rank;
};

template <typename T>
struct GridRay {
    Vec3<T> o, d, invD;  // cell space; t is the world-space ray parameter
    Int3 step;           // +1, -1, or 0 for axis-parallel
    Int3 cells;          // trilinear cells per axis
    Event<T> entry;      // first event inside the data box [0, cells]
    Event<T> exit;       // the event that leaves it
    bool hit;

    OCT_HOSTDEV T planeT(int a, int k) const { return (T(k) - o[a]) * invD[a]; }
    OCT_HOSTDEV int rankOf(int a, int k) const { return step[a] > 0 ? k : -k; }
    OCT_HOSTDEV int planeOf(int a, const Event<T>& e) const { return step[a] > 0 ? e.rank : -e.rank; }
    OCT_HOSTDEV Event<T> plane(int a, int k) const { return {planeT(a, k), a, rankOf(a, k)}; }

    // The total order of events: along one axis the order the walk crosses
    // its planes in (the rank), otherwise by t, ties to the lower axis.
    // Every operand is computed and combined with & and | (no short
    // circuit), so the GPU decides by predicates: as && and || these were
    // branches, each with its reconvergence point, six to a node box
    // (issue 31: the SASS of e9fb122's kernels,
    // results/nvidia-h100-80gb-hbm3/sass/ea6016d/).
    // The same truth table, so the same decisions.
    OCT_HOSTDEV OCT_INLINE bool before(const Event<T>& e, const Event<T>& f) const {
        const bool byRank = (e.axis == f.axis) & (e.axis >= 0);
        const bool tFirst = (e.t < f.t) | ((e.t == f.t) & (e.axis < f.axis));
        return byRank ? e.rank < f.rank : tFirst;
    }
    OCT_HOSTDEV OCT_INLINE Event<T> later(const Event<T>& e, const Event<T>& f) const { return pick(before(e, f), f, e); }
    OCT_HOSTDEV OCT_INLINE Event<T> earlier(const Event<T>& e, const Event<T>& f) const {
        return pick(before(f, e), f, e);
    }
    // c ? x : y field by field: three selects, never a branch.
    OCT_HOSTDEV static OCT_INLINE Event<T> pick(bool c, const Event<T>& x, const Event<T>& y) {
        return {c ? x.t : y.t, c ? x.axis : y.axis, c ? x.rank : y.rank};
    }

    // Has the walk crossed plane k of axis a by event e (e included)?
    OCT_HOSTDEV OCT_INLINE bool crossed(int a, int k, const Event<T>& e) const {
        const bool parallel = step[a] == 0;  // no events: the half that holds o
        const bool ahead = before(e, plane(a, k));
        return parallel ? T(k) <= o[a] : !ahead;
    }

    // The plane through which the walk enters the cell range [lo, hi] of
    // axis a (lo/hi in cells), and the one through which it leaves it.
    OCT_HOSTDEV int entryPlane(int a, int lo, int hi) const { return step[a] > 0 ? lo : hi + 1; }
    OCT_HOSTDEV int exitPlane(int a, int lo, int hi) const { return step[a] > 0 ? hi + 1 : lo; }

    // The event at which the walk enters the box of cells [lo, hi] (clipped
    // by the data box): the latest of its entry planes and the data entry.
    // (An axis without events has no plane: its t, computed anyway, is never
    // picked. Selects, not branches, as in before.)
    OCT_HOSTDEV Event<T> boxEntry(Int3 lo, Int3 hi) const {
        Event<T> e = entry;
        OCT_UNROLL for (int a = 0; a < 3; ++a) {
            const Event<T> p = plane(a, entryPlane(a, lo[a], hi[a]));
            e = pick((step[a] != 0) & before(e, p), p, e);
        }
        return e;
    }
    // The event at which it leaves that box: the earliest exit plane, or the
    // data exit.
    OCT_HOSTDEV Event<T> boxExit(Int3 lo, Int3 hi) const {
        Event<T> e = exit;
        OCT_UNROLL for (int a = 0; a < 3; ++a) {
            const Event<T> p = plane(a, exitPlane(a, lo[a], hi[a]));
            e = pick((step[a] != 0) & before(p, e), p, e);
        }
        return e;
    }

    // The cell index along axis a, in [lo, hi], that the continuous walk
    // occupies right after event e, on a grid of cells 2^shift cells wide
    // (lo/hi in units of that grid). Exact: a floor() guess corrected against
    // the plane events themselves, so rounding in o + t*d never decides.
    // Plane indices are never negative (every event lies in [0, cells]), so
    // k >> shift is k / 2^shift; and x * 2^-shift is x / 2^shift, rounded
    // once, bit for bit: the GPU does neither division.
    OCT_HOSTDEV int cellAt(int a, const Event<T>& e, int lo, int hi, int shift) const {
        const int scale = 1 << shift;
        const T inv = T(1) / T(scale);  // exact: a power of two
        if (step[a] == 0) return clampTo(int(std::floor(o[a] * inv)), lo, hi);
        if (e.axis == a) {  // entered through a plane of this axis
            const int k = planeOf(a, e);
            int c = step[a] > 0 ? k >> shift : ((k + scale - 1) >> shift) - 1;
            return clampTo(c, lo, hi);
        }
        T p = (o[a] + e.t * d[a]) * inv;
        int c = (p > T(lo) && p < T(hi)) ? int(std::floor(p)) : (p >= T(hi) ? hi : lo);
        if (step[a] > 0) {  // largest c whose lower plane is crossed
            while (c > lo && !crossed(a, c * scale, e)) --c;
            while (c < hi && crossed(a, (c + 1) * scale, e)) ++c;
        } else {  // smallest c whose upper plane is crossed
            while (c < hi && !crossed(a, (c + 1) * scale, e)) ++c;
            while (c > lo && crossed(a, c * scale, e)) --c;
        }
        return c;
    }
};

// Sets up the cell-space ray for a world-space ray: the data box spans
// `cells` trilinear cells, world = cell * spacing - halfExtent. The ray
// starts at t = tStart.
template <typename T>
OCT_HOSTDEV GridRay<T> makeGridRay(const Ray<T>& world, Vec3<T> spacing, Vec3<T> halfExtent, Int3 cells,
                                   T tStart = T(0)) {
    GridRay<T> g;
    g.cells = cells;
    g.hit = true;
    bool anyStep = false;
    OCT_UNROLL for (int a = 0; a < 3; ++a) {
        g.o[a] = divideBySpacing(world.o[a] + halfExtent[a], spacing[a]);
        g.d[a] = divideBySpacing(world.d[a], spacing[a]);
        T inv = T(1) / g.d[a];
        // -0.0 and +0.0 alike (and 1/d overflow) mean parallel: pbrt-v4's
        // majorant DDA rule. Never step on a non-finite inverse.
        bool parallel = !(inv < std::numeric_limits<T>::infinity() && inv > -std::numeric_limits<T>::infinity());
        g.step[a] = parallel ? 0 : (g.d[a] > T(0) ? 1 : -1);
        g.invD[a] = parallel ? T(0) : inv;
        anyStep = anyStep || !parallel;
        if (parallel && !(g.o[a] >= T(0) && g.o[a] < T(cells[a]))) g.hit = false;
    }
    g.entry = {tStart, kStartAxis, 0};
    g.exit = {std::numeric_limits<T>::infinity(), 3, 0};
    if (!anyStep) {
        g.hit = false;
        return g;
    }
    OCT_UNROLL for (int a = 0; a < 3; ++a)
        if (g.step[a] != 0) {
            g.entry = g.later(g.entry, g.plane(a, g.entryPlane(a, 0, cells[a] - 1)));
            g.exit = g.earlier(g.exit, g.plane(a, g.exitPlane(a, 0, cells[a] - 1)));
        }
    g.hit = g.hit && g.before(g.entry, g.exit);
    return g;
}

// Amanatides & Woo walk over a grid of 2^shift-wide cells restricted to the
// index box [lo, hi]. Each axis' next plane comes from the current index and
// its t from planeT, the same formula every event uses, so restarting
// anywhere reproduces the continuous walk. The t of each axis' next plane is
// kept (tNext) and recomputed only for the axis that steps: one planeT per
// step instead of three, with the very same values. A coarse cell that
// sticks out of the data box ends at the data's plane, so the walk never
// runs on outside the data. kCells: a walk over trilinear cells (shift 0)
// inside [0, cells - 1], the cell walks of core/render.h; none of its cells
// sticks out, so its next plane needs no clamp (the same planes).
template <typename T, bool kCells = false>
struct GridWalker {
    Int3 cell, lo, hi;
    int shift;  // cells of 2^shift trilinear cells
    Event<T> current;  // the event through which `cell` was entered
    Vec3<T> tNext;     // t of each axis' next plane; +inf on an axis without events

    OCT_HOSTDEV void start(const GridRay<T>& g, const Event<T>& e, Int3 lo_, Int3 hi_, int shift_) {
        current = e;
        Int3 c;
        OCT_UNROLL for (int a = 0; a < 3; ++a) c[a] = g.cellAt(a, e, lo_[a], hi_[a], shift_);
        moveTo(g, c, lo_, hi_, shift_);
    }

    // The plane through which the walk leaves `cell` along axis a.
    OCT_HOSTDEV int nextPlane(const GridRay<T>& g, int a) const {
        if constexpr (kCells)
            return g.step[a] > 0 ? cell[a] + 1 : cell[a];
        else
            return g.step[a] > 0 ? minOf((cell[a] + 1) << shift, g.cells[a]) : cell[a] << shift;
    }

    // The earliest of the three axes' next events in the order of
    // GridRay::before: the smallest t, ties to the lower axis.
    // (By selects, like GridRay::before: a walk that finds its next event
    // while a fetch is in flight keeps both in one block of instructions.)
    OCT_HOSTDEV Event<T> nextEvent(const GridRay<T>& g) const {
        const int a = (tNext.x <= tNext.y) & (tNext.x <= tNext.z) ? 0 : (tNext.y <= tNext.z ? 1 : 2);
        const Event<T> none{std::numeric_limits<T>::infinity(), 3, 0};  // no axis has events
        return GridRay<T>::pick(g.step[a] == 0, none, {tNext[a], a, g.rankOf(a, nextPlane(g, a))});
    }

    // Steps into the cell behind event e (= nextEvent(g)); false when the
    // walk leaves [lo, hi].
    OCT_HOSTDEV bool advanceTo(const GridRay<T>& g, const Event<T>& e) {
        if (e.axis > 2) return false;
        int a = e.axis;
        int c = cell[a] + g.step[a];
        if (c < lo[a] || c > hi[a]) return false;
        cell.set(a, c);
        current = e;
        tNext.set(a, g.planeT(a, nextPlane(g, a)));
        return true;
    }
    OCT_HOSTDEV bool advance(const GridRay<T>& g) { return advanceTo(g, nextEvent(g)); }

    // Puts the walker on cell c_ of a grid of 2^shift_-wide cells with
    // index range [lo_, hi_], keeping the event through which it was entered
    // (current): every tNext from the planes of c_ by the formula start uses,
    // so the state start(g, current, lo_, hi_, shift_) sets where c_ is the
    // cell it finds there (the caller knows it is).
    OCT_HOSTDEV void moveTo(const GridRay<T>& g, Int3 c_, Int3 lo_, Int3 hi_, int shift_) {
        cell = c_;
        lo = lo_;
        hi = hi_;
        shift = shift_;
        OCT_UNROLL for (int a = 0; a < 3; ++a)
            tNext[a] = g.step[a] != 0 ? g.planeT(a, nextPlane(g, a)) : std::numeric_limits<T>::infinity();
    }

    // Makes [lo_, hi_] the walk's range and steps into the cell behind event
    // e (= nextEvent(g), which left the old range): the state start(g, e,
    // lo_, hi_, shift) would set, bit for bit, when e is also the event at
    // which the walk enters the new range (the caller checks it): the cell on
    // e's axis is the neighbour across e's plane, on the other axes it is
    // unchanged, and every tNext comes from the same planes by the same
    // formula. False when e is no plane event or that cell is outside the
    // new range; the walker must then be started again.
    OCT_HOSTDEV bool stepInto(const GridRay<T>& g, const Event<T>& e, Int3 lo_, Int3 hi_) {
        lo = lo_;
        hi = hi_;
        return advanceTo(g, e);
    }
};

}  // namespace oct
