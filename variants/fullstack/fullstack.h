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
            if (!tryChild(ctx, node, node.level, node.c)) continue;  // a popped node is tested now
            if (l.isLeafLevel(node.level)) {
                if (!ctx.walkMacroCellRun(run, node.c)) return;
                continue;
            }
            ++ctx.counters.nodesEntered;
            NodeGeometry<Ctx> n(ctx, node.level, node.c);
            int axes[3];
            int crossings = midPlaneCrossings(ctx, n, axes);
            noteChildCrossings(ctx, crossings);
            Int3 children[4];
            children[0] = childAt(ctx, n, node.c, n.entry);
            OCT_UNROLL for (int i = 0; i < 3; ++i)  // constant indices: children[] stays in registers
                children[i + 1] = flipChild(children[i], axes[i]);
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
