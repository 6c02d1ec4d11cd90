// Stackless traversal (thesis 4.3, listing 4.3, 5.4.2): no per-ray memory
// but the current node and the current event. Up-traversal shifts the node
// coordinates by one level; re-entering a node finds the child after the
// current event from its mid-planes.
//
// Unlike the thesis' kernel this needs no "infinite cycle" threshold: the
// child under an event is decided by the exact event order (core/grid.h),
// and the current event only moves forward, so no child is skipped and the
// loop ends by construction. The iteration cap only detects bugs. The
// thesis' own float-threshold kernel is the separate renderer
// `stackless-thesis` (variants/stackless_thesis/), so this kernel carries
// none of it.
#pragma once

#include "core/traversal.h"

namespace oct {

struct StacklessTraversal {
    static constexpr const char* kName = "stackless";
    OCT_HOSTDEV static constexpr uint32_t stackBytes(int /*depth*/) { return 0; }

    template <typename Ctx>
    OCT_HOSTDEV static void trace(Ctx& ctx) {
        const OctreeLayout& l = ctx.layout();
        const int leafLevel = l.depth - 1;
        NodeRef node{0, {0, 0, 0}};
        Event<typename Ctx::Scalar> e = ctx.grid.entry;  // tCurrent
        MacroCellRun<typename Ctx::Scalar> run;  // consecutive leaves share one cell walk
        if (!startAtRoot(ctx, node)) return;
        if (leafLevel > 0) {
            int axes[3];
            noteChildCrossings(ctx, midPlaneCrossings(ctx, NodeGeometry<Ctx>(ctx, 0, node.c), axes));
        }
        for (IterationGuard guard(l);;) {
            if (guard.exhausted(ctx)) return;
            if (node.level == leafLevel) {
                if (!ctx.walkMacroCellRun(run, node.c, e)) return;  // IntersectGrid
            } else if (enterNode(ctx, node, e)) {
                continue;
            }
            if (!moveUpwards(ctx, node, e)) return;
        }
    }

private:
    // EnterNodeSL + MoveToFirstNonEmptyChildSL: true when the traversal
    // descended into a non-empty child.
    template <typename Ctx>
    OCT_HOSTDEV static bool enterNode(Ctx& ctx, NodeRef& node, Event<typename Ctx::Scalar>& e) {
        NodeGeometry<Ctx> n(ctx, node.level, node.c);
        if (!ctx.grid.before(e, n.exit)) return false;  // tCurrent >= tOutCell
        ++ctx.counters.nodesEntered;
        if (!descendToFirstNonEmptyChild(ctx, n, node, childAt(ctx, n, node.c, e), e)) return false;
        if (!ctx.layout().isLeafLevel(node.level)) {
            int axes[3];
            noteChildCrossings(ctx, midPlaneCrossings(ctx, NodeGeometry<Ctx>(ctx, node.level, node.c), axes));
        }
        return true;
    }

    // MoveUpwardsSL: the current event moves to the node's exit, then one
    // level up; false when the ray has left the data or the root.
    template <typename Ctx>
    OCT_HOSTDEV static bool moveUpwards(Ctx& ctx, NodeRef& node, Event<typename Ctx::Scalar>& e) {
        e = nodeExit(ctx, node.level, node.c);
        if (!ctx.grid.before(e, ctx.grid.exit) || node.level == 0) return false;
        ++ctx.counters.upMoves;
        node = {node.level - 1, parentOf(node.c)};
        return true;
    }
};

}  // namespace oct
