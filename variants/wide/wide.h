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
// Two variations measured slower and were removed: stepping from a brick
// straight into a set neighbour brick with the parent's word kept in a
// register (11e4ad8: 0.92-1.07 of this walk, geomean 0.98, H200, one call;
// 4 more registers and 16 B of local memory), and the parent's word alone
// (d5258ad: 0.97-1.00, geomean 0.99, H100, each against the reference in its
// call): results/nvidia-h200/wide/, the measurement log.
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
        const int top = m.levels - 1;
        int k = top;        // the walker's cells are 4^k trilinear cells, the children of node `node` of level k
        Int3 node{0, 0, 0};
        uint64_t word = m.nodeWord(k, node);
        GridWalker<T> w;
        w.start(g, g.entry, Int3{0, 0, 0}, childHi(m, g, k, node), 2 * k);
        // Every iteration steps one cell of some level or descends one level:
        // per level at most the cells a ray crosses, and as many descents.
        const uint32_t cap = uint32_t(2 * m.levels) * uint32_t(g.cells.x + g.cells.y + g.cells.z + 4) + 64;
        for (IterationGuard guard(cap);;) {
            if (guard.exhausted(ctx)) return;
            const bool set = (word >> CellMaskView::bitIndex(w.cell)) & 1u;
            if (k > 0) {
                if (k == 1) ++ctx.counters.macroCellsVisited;
                // Seen as the tree's tests: a brick's bit as a leaf's (M / m), a coarser one as a node's.
                if (ctx.observer) ctx.observer->nodeTest(ctx.layout().depth - k, set);
            }
            if (set && k > 0) {  // down into child w.cell, from the event that entered it
                node = w.cell;
                --k;
                word = m.nodeWord(k, node);
                if (k == 0) {
                    ++ctx.counters.macroCellsEntered;
                    if (ctx.observer) ctx.observer->macroCell(node);
                } else {
                    ++ctx.counters.nodesEntered;
                }
                const Int3 lo{4 * node.x, 4 * node.y, 4 * node.z};
                w.start(g, w.current, lo, childHi(m, g, k, node), 2 * k);
                continue;
            }
            // One step at every level, so that lanes on different levels share it: only a set cell's
            // corners and exact test are extra.
            const Event<T> e = w.nextEvent(g);
            if (k == 0) {
                if (set) {
                    if (!ctx.processCell(w.cell, ctx.scene.volume.cornerVoxels(w.cell), w.current, e)) return;
                } else {
                    ctx.maskedCell(w.cell);
                }
            }
            if (!advance(ctx, m, w, k, node, word, e)) return;
        }
    }

private:
    // The last child of node n of level k, per axis, within the data: level
    // k's walker has ceil(cells / 4^k) cells per axis (the words per axis of
    // level k - 1; the cells themselves at k = 0).
    template <typename T>
    OCT_HOSTDEV static Int3 childHi(const CellMaskView& m, const GridRay<T>& g, int k, Int3 n) {
        const Int3 count = k == 0 ? g.cells : m.dims[k - 1];
        return {minOf(4 * n.x + 3, count.x - 1), minOf(4 * n.y + 3, count.y - 1), minOf(4 * n.z + 3, count.z - 1)};
    }

    // Steps the walker across event e (its next event); where that leaves the
    // node, moves up until a node holds the cell behind the node's exit. The
    // exit event of a node is its parent cell's next event too (the node's
    // exit planes are coarser planes of the same set), recomputed at each
    // level from the parent's planes. False when the ray leaves the data.
    template <typename Ctx, typename T>
    OCT_HOSTDEV static bool advance(Ctx& ctx, const CellMaskView& m, GridWalker<T>& w, int& k, Int3& node,
                                    uint64_t& word, Event<T> e) {
        const GridRay<T>& g = ctx.grid;
        while (!w.advanceTo(g, e)) {
            if (k == m.levels - 1) return false;
            ++ctx.counters.upMoves;
            ++k;
            const Int3 left = node;  // the walker now stands on the node it left, one level up
            node = parentOf(node, 2);
            word = m.nodeWord(k, node);
            w.moveTo(g, left, Int3{4 * node.x, 4 * node.y, 4 * node.z}, childHi(m, g, k, node), 2 * k);
            e = w.nextEvent(g);
        }
        return true;
    }
};

}  // namespace oct
