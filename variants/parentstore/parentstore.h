// Parent-storing stack traversal, mid-planes variant (thesis 3.2.1, 4.1,
// listing 4.1). A record per inner node that still has children to visit:
// the node's 32-bit coordinates, the axes of the mid-planes the ray crosses
// in it as three 2-bit indices in reversed order, and a 2-bit local stack
// index saying how many of them are left (40 bits, 5 B). The next child is
// the last visited one with the popped mid-plane's bit flipped.
#pragma once

#include "core/traversal.h"

namespace oct {

struct ParentStoreTraversal {
    static constexpr const char* kName = "parentstore";
    static constexpr int kRecordBytes = 5;  // 32 + 3 x 2 + 2 bits
    // No records for leaves: 9 x 5 = 45 B at 10 levels.
    OCT_HOSTDEV static constexpr uint32_t stackBytes(int depth) { return uint32_t(depth - 1) * kRecordBytes; }

    template <typename Ctx>
    OCT_HOSTDEV static void trace(Ctx& ctx) {
        State<Ctx::kMaxDepth> s;
        const OctreeLayout& l = ctx.layout();
        MacroCellRun<typename Ctx::Scalar> run;  // consecutive leaves share one cell walk
        if (!startAtRoot(ctx, s.node)) return;
        for (IterationGuard guard(l);;) {
            if (guard.exhausted(ctx)) return;
            if (l.isLeafLevel(s.node.level)) {
                // Process a macro cell
                if (!ctx.walkMacroCellRun(run, s.node.c) || !s.moveUpwards(ctx)) return;
                continue;
            } else if (s.down) {
                s.enterNodeDown(ctx);  // enter the node for the first time
            } else if (!s.enterNodeUp(ctx)) {  // re-enter the node from below
                if (!s.moveUpwards(ctx)) return;
                continue;
            }
            if (!s.moveToFirstNonEmptyChild(ctx) && !s.moveUpwards(ctx)) return;
        }
    }

private:
    template <int MaxDepth>  // stacks sized by the spec (core/spec.h)
    struct State {
        uint8_t stack[(MaxDepth - 1) * kRecordBytes];
        int top = 0;  // records on the stack
        NodeRef node{0, {0, 0, 0}};
        bool down = true;  // traversal direction
        Int3 child{0, 0, 0};  // the child being considered, one level below node

        OCT_HOSTDEV PackedNode recordNode(int r) const {
            const uint8_t* p = stack + r * kRecordBytes;
            return {uint32_t(p[0]) | (uint32_t(p[1]) << 8) | (uint32_t(p[2]) << 16) | (uint32_t(p[3]) << 24)};
        }
        OCT_HOSTDEV uint8_t& recordPlanes(int r) { return stack[r * kRecordBytes + 4]; }

        template <typename Ctx>
        OCT_HOSTDEV void push(Ctx& ctx, const int axes[3], int count) {
            uint8_t* p = stack + top * kRecordBytes;
            uint32_t bits = PackedNode::pack(node.level, node.c).bits;
            for (int i = 0; i < 4; ++i) p[i] = uint8_t(bits >> (8 * i));
            // Reversed order: the next mid-plane sits at index count-1.
            uint8_t planes = uint8_t(count << 6);
            OCT_UNROLL for (int j = 0; j < 3; ++j)  // axes[j] goes to slot count-1-j; constant index
                if (j < count) planes |= uint8_t(axes[j] << (2 * (count - 1 - j)));
            p[4] = planes;
            ++top;
            ++ctx.counters.pushes;
            ctx.counters.noteStackDepth(uint32_t(top));
        }

        // Takes the next mid-plane of the top record; the record goes once
        // its last mid-plane is taken (the last child needs no record).
        template <typename Ctx>
        OCT_HOSTDEV int popPlane(Ctx& ctx) {
            uint8_t& planes = recordPlanes(top - 1);
            int index = planes >> 6;
            int axis = (planes >> (2 * (index - 1))) & 3;
            planes = uint8_t((planes & 0x3f) | ((index - 1) << 6));
            if (index == 1) {
                --top;
                ++ctx.counters.pops;
            }
            return axis;
        }

        OCT_HOSTDEV bool topIsNode() const {
            return top > 0 && recordNode(top - 1).bits == PackedNode::pack(node.level, node.c).bits;
        }

        // EnterNodePSDown: the first child from the node's entry event, and a
        // record of the crossed mid-planes if there is more than one child.
        template <typename Ctx>
        OCT_HOSTDEV void enterNodeDown(Ctx& ctx) {
            ++ctx.counters.nodesEntered;
            NodeGeometry<Ctx> n(ctx, node.level, node.c);
            int axes[3];
            int count = midPlaneCrossings(ctx, n, axes);
            noteChildCrossings(ctx, count);
            child = childAt(ctx, n, node.c, n.entry);
            if (count > 0) push(ctx, axes, count);
        }

        // EnterNodePSUp: the next child from the record's next mid-plane.
        template <typename Ctx>
        OCT_HOSTDEV bool enterNodeUp(Ctx& ctx) {
            if (!topIsNode()) return false;
            ++ctx.counters.nodesEntered;
            child = flipChild(child, popPlane(ctx));
            return true;
        }

        // MoveToFirstNonEmptyChildPS: skips empty children through the
        // record's mid-planes; descends into the first non-empty one.
        template <typename Ctx>
        OCT_HOSTDEV bool moveToFirstNonEmptyChild(Ctx& ctx) {
            for (;;) {
                if (tryChild(ctx, node, node.level + 1, child)) {
                    down = true;
                    return true;
                }
                if (!topIsNode()) return false;
                child = flipChild(child, popPlane(ctx));
            }
        }

        // MoveUpwardsPS: straight to the node of the top record; `child`
        // becomes that node's child on the path just finished.
        template <typename Ctx>
        OCT_HOSTDEV bool moveUpwards(Ctx& ctx) {
            if (top == 0) return false;
            PackedNode r = recordNode(top - 1);
            child = parentOf(node.c, node.level - (r.level() + 1));
            node = {r.level(), r.coords()};
            down = false;
            ++ctx.counters.upMoves;
            return true;
        }
    };
};

}  // namespace oct
