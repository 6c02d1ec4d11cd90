// Full index stack traversal (thesis 3.2.1): the classical approach. At each
// inner node the children the ray crosses are found from the sorted
// mid-plane crossings; all but the first are pushed with their full
// coordinates, and the first is processed next. When nothing is left, the
// next node is popped; an empty stack ends the ray.
#pragma once

#include "core/traversal.h"

namespace oct {

struct FullStackTraversal {
    static constexpr const char* kName = "fullstack";
    // Up to three to-be-processed children per inner level, 32 bits each:
    // 9 x 3 x 32 bit = 108 B at 10 levels (3.2.1).
    static constexpr int kChildrenPerLevel = 3;
    OCT_HOSTDEV static constexpr uint32_t stackBytes(int depth) {
        return uint32_t(depth - 1) * kChildrenPerLevel * sizeof(PackedNode);
    }

    template <typename Ctx>
    OCT_HOSTDEV static void trace(Ctx& ctx) {
        const OctreeLayout& l = ctx.layout();
        PackedNode stack[(Ctx::kMaxDepth - 1) * kChildrenPerLevel];  // sized by the spec (core/spec.h)
        int top = 0;
        NodeRef node{0, {0, 0, 0}};
        bool haveNode = true;  // a node to process from the previous cycle
        MacroCellRun<typename Ctx::Scalar> run;  // consecutive leaves share one cell walk
        for (IterationGuard guard(l);;) {
            if (guard.exhausted(ctx)) return;
            if (!haveNode) {
                if (top == 0) return;
                PackedNode p = stack[--top];
                ++ctx.counters.pops;
                node = {p.level(), p.coords()};
            }
            haveNode = false;
            // The node's min/max test (a popped node is tested now), in two
            // halves: while its texel is in flight, the node's children are
            // found as if it held the isovalue (branch-free, core/grid.h;
            // unused for a leaf or an empty node, and counted only for a node
            // entered).
            const bool leaf = l.isLeafLevel(node.level);
            const auto read = ctx.readNode(node.level, node.c);
            const NodeGeometry<Ctx> n(ctx, node.level, node.c);
            int axes[3];
            const int crossings = midPlaneOrder(ctx, n, axes);
            Int3 children[4];
            children[0] = childUnder(ctx, n, node.c, n.entry);
            OCT_UNROLL for (int i = 0; i < 3; ++i)  // constant indices: children[] stays in registers
                children[i + 1] = flipChild(children[i], axes[i]);
            if (leaf) ++ctx.counters.macroCellsVisited;  // tryChild's count
            if (!ctx.nodeHolds(node.level, node.c, read)) continue;
            if (leaf) {
                if (!ctx.walkMacroCellRun(run, node.c)) return;
                continue;
            }
            ++ctx.counters.nodesEntered;
            countMidPlaneTests(ctx);
            noteChildCrossings(ctx, crossings);
            ctx.counters.midPlaneTests += 3u;  // childUnder's
            OCT_UNROLL for (int i = 3; i >= 1; --i)
                if (i <= crossings) stack[top++] = PackedNode::pack(node.level + 1, children[i]);
            ctx.counters.pushes += uint32_t(crossings);
            ctx.counters.noteStackDepth(uint32_t(top));
            node = {node.level + 1, children[0]};
            haveNode = true;
        }
    }
};

}  // namespace oct
