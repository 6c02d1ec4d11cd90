// Skip-storing stack traversal, counter-only variant (thesis 3.2.1, 4.2,
// listing 4.2). The stack holds only 4-bit skip counters, two per byte: for
// each inner node the ray crosses more than one child of, the number of
// levels from the previously stored node. Moving up shifts the coordinates by
// that many levels at once; the parent and the next child are recomputed
// from the current event (5 B at 10 levels).
#pragma once

#include "core/traversal.h"

namespace oct {

struct SkipStoreTraversal {
    static constexpr const char* kName = "skipstore";
    OCT_HOSTDEV static constexpr uint32_t stackBytes(int depth) { return uint32_t(depth - 1 + 1) / 2; }

    template <typename Ctx>
    OCT_HOSTDEV static void trace(Ctx& ctx) {
        State<typename Ctx::Scalar, Ctx::kMaxDepth - 1> s;
        const OctreeLayout& l = ctx.layout();
        s.e = ctx.grid.entry;
        MacroCellRun<typename Ctx::Scalar> run;  // consecutive leaves share one cell walk
        if (!startAtRoot(ctx, s.node)) return;
        for (IterationGuard guard(l);;) {
            if (guard.exhausted(ctx)) return;
            bool haveChild = false;
            Int3 child{0, 0, 0};
            if (l.isLeafLevel(s.node.level)) {
                if (!ctx.walkMacroCellRun(run, s.node.c, s.e)) return;  // IntersectGrid
            } else {
                NodeGeometry<Ctx> n(ctx, s.node.level, s.node.c);
                if (s.down) {
                    s.enterNodeDown(ctx, n);  // enter a node for the first time
                    haveChild = true;
                } else if (ctx.grid.before(s.e, n.exit)) {
                    ++ctx.counters.nodesEntered;  // re-enter a node from below
                    haveChild = true;
                }
                if (haveChild) {
                    child = childAt(ctx, n, s.node.c, s.e);  // GetChildFromT(tCurrent)
                    haveChild = descendToFirstNonEmptyChild(ctx, n, s.node, child, s.e);
                    if (haveChild) {
                        s.down = true;
                        ++s.sinceTop;
                    }
                }
            }
            if (!haveChild && !s.moveUpwards(ctx)) return;
        }
    }

private:
    // Capacity counters, one per inner level (none for leaves), sized by the
    // spec (core/spec.h).
    template <typename T, int Capacity>
    struct State {
        uint8_t stack[(Capacity + 1) / 2];
        int top = 0;       // counters on the stack
        int sinceTop = 0;  // levels from the top stored node down to the current node
        NodeRef node{0, {0, 0, 0}};
        bool down = true;
        Event<T> e;  // tCurrent

        template <typename Ctx>
        OCT_HOSTDEV void push(Ctx& ctx, int counter) {
            uint8_t& b = stack[top >> 1];
            b = (top & 1) ? uint8_t((b & 0x0f) | (counter << 4)) : uint8_t(counter);
            ++top;
            ++ctx.counters.pushes;
            ctx.counters.noteStackDepth(uint32_t(top));
        }
        template <typename Ctx>
        OCT_HOSTDEV int pop(Ctx& ctx) {
            --top;
            ++ctx.counters.pops;
            return (stack[top >> 1] >> ((top & 1) * 4)) & 0x0f;
        }

        // EnterNodeSSDown: a node the ray crosses more than one child of is
        // stored with its distance from the previously stored node.
        template <typename Ctx>
        OCT_HOSTDEV void enterNodeDown(Ctx& ctx, const NodeGeometry<Ctx>& n) {
            ++ctx.counters.nodesEntered;
            int axes[3];
            int crossings = midPlaneCrossings(ctx, n, axes);
            noteChildCrossings(ctx, crossings);
            if (crossings > 0) {
                push(ctx, sinceTop);
                sinceTop = 0;
            }
        }

        // MoveUpwardsSS: the current event moves to the finished node's exit;
        // then up to the nearest stored ancestor, skipping the levels between.
        template <typename Ctx>
        OCT_HOSTDEV bool moveUpwards(Ctx& ctx) {
            e = nodeExit(ctx, node.level, node.c);
            if (!ctx.grid.before(e, ctx.grid.exit) || top == 0) return false;
            int up = sinceTop;
            if (up == 0) {  // the finished node is the stored one: drop it
                up = pop(ctx);
                if (top == 0) return false;
            }
            node = {node.level - up, parentOf(node.c, up)};
            sinceTop = 0;
            down = false;
            ++ctx.counters.upMoves;
            return true;
        }
    };
};

}  // namespace oct
