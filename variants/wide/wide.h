// Wide occupancy-tree traversal (issue 32; beyond the thesis): the walk of
// today's wide bitmask trees (VDB's hierarchical DDA, brickmaps) over the
// occupancy masks' 64-ary tree (core/cell_mask.h): one 64-bit word per node
// of 4x4x4 children, the bricks' cell bits its leaves. One loop, one walker
// whose cells are 4^k trilinear cells at level k: a child whose bit is clear
// is stepped over with ALU only (the node's word stays in a register), a set
// one is descended into (one word load), a set cell gets the canonical
// per-cell processing, and leaving a node moves the walker up.
//
// Exact: a cell's bit is set iff the reference would build its cubic (its
// macro cell's min/max test and its corner test, core/cell_mask.h), a clear
// bit at a coarser level means no set cell under it, and every level walks
// the same integer planes with the same events (core/grid.h): a walker
// started at the event through which its parent cell was entered, or moved
// up at the event that left a node, is the continuous walk from that event.
// So the cells processed, their order and their entry and exit events are the
// reference's, and the image is too (tests: per-ray holding-cell sequences).
// It ignores the min/max octree: the masks are its only structure, built for
// it whatever --cell-masks says (kNeedsCellMasks).
#pragma once

#include "core/traversal.h"

namespace oct {

struct WideTraversal {
    static constexpr const char* kName = "wide";
    static constexpr bool kCooperative = false;    // one loop over every level, no macro-cell walks (core/coop.h)
    static constexpr bool kNeedsCellMasks = true;  // the occupancy tree is its structure
    static constexpr bool kTreeLeaves = false;     // walks 4^3-cell bricks, not the tree's macro cells
    OCT_HOSTDEV static constexpr uint32_t stackBytes(int /*depth*/) { return 0; }

    template <typename Ctx>
    OCT_HOSTDEV static void trace(Ctx& ctx) {
        using T = typename Ctx::Scalar;
        const CellMaskView& m = ctx.scene.params.cellMask;
        const GridRay<T>& g = ctx.grid;
        if (!m.enabled()) {  // the harness always gives it the masks (readsCellMasks): a bug, counted
            ++ctx.counters.capHits;
            return;
        }
        Walk<T> s;
        s.k = m.levels - 1;
        s.node = {0, 0, 0};
        s.word = m.nodeWord(s.k, s.node);
        s.parentWord = 0;
        s.w.start(g, g.entry, Int3{0, 0, 0}, childHi(m, g, s.k, s.node), 2 * s.k);
        // Every iteration steps one cell of some level or descends one level:
        // per level at most the cells a ray crosses, and as many descents.
        const uint32_t cap = uint32_t(2 * m.levels) * uint32_t(g.cells.x + g.cells.y + g.cells.z + 4) + 64;
        for (IterationGuard guard(cap);;) {
            if (guard.exhausted(ctx)) return;
            const bool set = (s.word >> CellMaskView::bitIndex(s.w.cell)) & 1u;
            if (s.k > 0) noteCoarseTest(ctx, s.k, set);
            if (set && s.k > 0) {  // down into child w.cell, from the event that entered it
                s.parentWord = s.word;
                s.node = s.w.cell;
                --s.k;
                s.word = m.nodeWord(s.k, s.node);
                noteEntered(ctx, s.k, s.node);
                s.w.start(g, s.w.current, cornerOf(s.node), childHi(m, g, s.k, s.node), 2 * s.k);
                continue;
            }
            // One step at every level, so that lanes on different levels share it: only a set cell's
            // corners and exact test are extra.
            const Event<T> e = s.w.nextEvent(g);
            if (s.k == 0) {
                if (set) {
                    if (!ctx.processCell(s.w.cell, ctx.scene.volume.cornerVoxels(s.w.cell), s.w.current, e)) return;
                } else {
                    ++ctx.counters.cellsStepped;
                    if (ctx.observer) ctx.observer->maskedCell(s.w.cell);
                }
            }
            if (!advance(ctx, m, s, e)) return;
        }
    }

private:
    // The walk's state: the walker over the children of `node` (level k),
    // its word, and the word of its parent (0 at the top) kept for the way up.
    template <typename T>
    struct Walk {
        GridWalker<T> w;
        int k;
        Int3 node;
        uint64_t word, parentWord;
    };

    OCT_HOSTDEV static Int3 cornerOf(Int3 n) { return {4 * n.x, 4 * n.y, 4 * n.z}; }

    // The last child of node n of level k, per axis, within the data: level
    // k's walker has ceil(cells / 4^k) cells per axis (the words per axis of
    // level k - 1; the cells themselves at k = 0).
    template <typename T>
    OCT_HOSTDEV static Int3 childHi(const CellMaskView& m, const GridRay<T>& g, int k, Int3 n) {
        const Int3 count = k == 0 ? g.cells : m.dims[k - 1];
        return {minOf(4 * n.x + 3, count.x - 1), minOf(4 * n.y + 3, count.y - 1), minOf(4 * n.z + 3, count.z - 1)};
    }

    // A coarse bit tested (level k >= 1), seen as the tree's tests: a brick's
    // bit as a leaf's (M / m), a coarser one as an inner node's.
    template <typename Ctx>
    OCT_HOSTDEV static void noteCoarseTest(Ctx& ctx, int k, bool set) {
        if (k == 1) ++ctx.counters.macroCellsVisited;
        if (ctx.observer) ctx.observer->nodeTest(ctx.layout().depth - k, set);
    }
    // Entered node n of level k from above (k = 0: a brick).
    template <typename Ctx>
    OCT_HOSTDEV static void noteEntered(Ctx& ctx, int k, Int3 n) {
        if (k == 0) {
            ++ctx.counters.macroCellsEntered;
            if (ctx.observer) ctx.observer->macroCell(n);
        } else {
            ++ctx.counters.nodesEntered;
        }
    }

    // Steps the walker across event e (its next event). A walk that leaves
    // its brick through e into a neighbour brick of the same level-1 node
    // whose bit is set steps straight into it (GridWalker::stepInto: e left
    // one brick and enters the next, so the state is the one the way up,
    // the level-1 step and the descent would start, bit for bit, as a
    // MacroCellRun's onward step). Otherwise, where e leaves the node, the
    // walker moves up until a node holds the cell behind the node's exit:
    // that exit event is its parent cell's next event too (the node's exit
    // planes are coarser planes of the same set), recomputed at each level
    // from the parent's planes. False when the ray leaves the data.
    template <typename Ctx, typename T>
    OCT_HOSTDEV static bool advance(Ctx& ctx, const CellMaskView& m, Walk<T>& s, Event<T> e) {
        const GridRay<T>& g = ctx.grid;
        if (s.w.advanceTo(g, e)) return true;
        if (s.k == 0 && e.axis <= 2) {
            const int a = e.axis;
            Int3 next = s.node;
            next.set(a, next[a] + g.step[a]);
            if (next[a] >= 0 && next[a] < m.bricks[a] && (next[a] >> 2) == (s.node[a] >> 2) &&
                ((s.parentWord >> CellMaskView::bitIndex(next)) & 1u)) {
                noteCoarseTest(ctx, 1, true);
                s.node = next;
                s.word = m.nodeWord(0, next);
                noteEntered(ctx, 0, next);
                // The cell behind e is the brick's first on axis a and the last one's on the others: inside.
                s.w.stepInto(g, e, cornerOf(next), childHi(m, g, 0, next));
                return true;
            }
        }
        for (;;) {
            if (s.k == m.levels - 1) return false;
            ++ctx.counters.upMoves;
            ++s.k;
            s.w.cell = s.node;  // the walker now stands on the node it left, one level up
            s.node = parentOf(s.node, 2);
            s.word = s.parentWord;
            s.parentWord = s.k + 1 < m.levels ? m.nodeWord(s.k + 1, parentOf(s.node, 2)) : 0;  // used on the way up
            s.w.lo = cornerOf(s.node);
            s.w.hi = childHi(m, g, s.k, s.node);
            s.w.shift = 2 * s.k;
            OCT_UNROLL for (int a = 0; a < 3; ++a)
                s.w.tNext.set(a, g.step[a] != 0 ? g.planeT(a, s.w.nextPlane(g, a)) : std::numeric_limits<T>::infinity());
            e = s.w.nextEvent(g);
            if (s.w.advanceTo(g, e)) return true;
        }
    }
};

}  // namespace oct
