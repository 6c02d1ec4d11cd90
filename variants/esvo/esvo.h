// Laine and Karras' traversal ("Efficient Sparse Voxel Octrees", 2010,
// section 3.2 and their listing), over the implicit min/max octree (issue
// 32 item 2; written from the paper). Its three moves:
//   PUSH     descend into the child the ray is in where it entered the node
//            (their child index from the mid-plane t values: childAt, the
//            exact event order instead of floats);
//   ADVANCE  step to the neighbour across the plane through which the ray
//            leaves the node (their step mask: the exit event's axis);
//   POP      when that neighbour lies in another parent, resume at once at
//            the level where the old and new position first differ: the
//            highest differing bit of the two coordinates on that axis (their
//            "highest differing bit" of the position), not one level a move.
// Their stack, indexed by scale, keeps each ancestor's node pointer and t_max
// so that POP can restore the parent and the test that the ray left it. An
// implicit tree needs neither: a node's ancestors are its coordinates
// shifted, and leaving the parent is a coordinate change on the exit axis,
// decided by the exact events (core/grid.h), not a comparison of t values.
// So the stack has nothing to hold here: zero bytes.
//
// Exact: every node is entered through the event at which the continuous
// walk enters it (the neighbour across an exit event, or a child under the
// entry event), so the non-empty macro cells walked are the reference's, in
// its order; every node is entered once (no up-move re-enters an ancestor).
#pragma once

#include "core/traversal.h"

namespace oct {

// Index of the highest set bit of x (x != 0).
OCT_HOSTDEV OCT_INLINE int highestBit(uint32_t x) {
#ifdef __CUDA_ARCH__
    return 31 - __clz(int(x));
#else
    return 31 - __builtin_clz(x);
#endif
}

struct EsvoTraversal {
    static constexpr const char* kName = "esvo";
    OCT_HOSTDEV static constexpr uint32_t stackBytes(int /*depth*/) { return 0; }

    template <typename Ctx>
    OCT_HOSTDEV static void trace(Ctx& ctx) {
        using T = typename Ctx::Scalar;
        const OctreeLayout& l = ctx.layout();
        const int leafLevel = l.depth - 1;
        NodeRef node{0, {0, 0, 0}};   // the root first
        Event<T> e = ctx.grid.entry;  // the event through which the walk entered `node`
        MacroCellRun<T> run;          // consecutive leaves share one cell walk
        for (IterationGuard guard(l);;) {
            if (guard.exhausted(ctx)) return;
            const auto range = ctx.readNode(node.level, node.c);
            if (node.level != leafLevel) {
                // An inner node's min/max test in two halves (RayContext::readNode,
                // nodeHolds): while its texel is in flight, its box and the child
                // under e are found for either move: PUSH takes the child,
                // ADVANCE the box's exit.
                const NodeGeometry<Ctx> n(ctx, node.level, node.c);
                const Int3 child = childUnder(ctx, n, node.c, e);
                if (ctx.nodeHolds(node.level, node.c, range)) {  // PUSH: into the child the walk is in after e
                    ++ctx.counters.nodesEntered;
                    int axes[3];
                    noteChildCrossings(ctx, midPlaneCrossings(ctx, n, axes));  // counters only: the timed kernels drop it
                    ctx.counters.midPlaneTests += 3u;                          // childUnder's
                    node = {node.level + 1, child};
                    continue;
                }
                if (!advance(ctx, node, e, n.exit)) return;  // ADVANCE, and POP where it leaves the parent
                continue;
            }
            // A leaf: its cells if it holds the isovalue, then ADVANCE (its exit
            // found after the walk: kept across it, the box spilled in ptxas).
            ++ctx.counters.macroCellsVisited;  // tryChild's count
            if (ctx.nodeHolds(node.level, node.c, range) && !ctx.walkMacroCellRun(run, node.c, e)) return;
            if (!advance(ctx, node, e, nodeExit(ctx, node.level, node.c))) return;
        }
    }

private:
    // From `node` to the node the walk enters when it leaves it, e the event
    // of that: the neighbour across e's plane, as high up as it lies in
    // another parent. False when the walk leaves the data (or the root).
    // exit: node's (nodeExit, its NodeGeometry's).
    template <typename Ctx>
    OCT_HOSTDEV static bool advance(Ctx& ctx, NodeRef& node, Event<typename Ctx::Scalar>& e,
                                    const Event<typename Ctx::Scalar>& exit) {
        e = exit;
        if (!ctx.grid.before(e, ctx.grid.exit)) return false;
        const int a = e.axis;  // 0..2: a plane event inside the data
        const int from = node.c[a], to = from + ctx.grid.step[a];
        if (to < 0 || to >= (1 << node.level)) return false;  // outside the root: never inside the data
        const int up = highestBit(uint32_t(from ^ to));  // the levels above where they first differ
        ctx.counters.upMoves += uint32_t(up);
        Int3 c = node.c;
        c.set(a, to);
        node = {node.level - up, parentOf(c, up)};
        return true;
    }
};

}  // namespace oct
