// The thesis' own stackless kernel (5.4.2), kept as its own renderer to
// measure its artifacts and speed against the exact `stackless`: float
// tCurrent/tOutCell/tOutGlobal, the child from the point half-way between
// tCurrent and the next mid-plane hit (GetNodeFromT), epsilon-adjusted
// comparisons, and the safety threshold (RenderParams::stacklessThreshold,
// in cells) that skips children whose half-way point lies that close to a
// mid-plane, to escape the infinite-cycle problem. It loses surface by
// design (figures 5.3, 5.4) and is not guaranteed to terminate: the
// iteration cap stops (and counts) the cycles the threshold misses. Not an
// exact renderer: it sits outside the equivalence tests.
#pragma once

#include "core/traversal.h"
#include "variants/params.h"

namespace oct {

struct StacklessThesisTraversal {
    static constexpr const char* kName = "stackless-thesis";
    static constexpr bool kExact = false;
    static constexpr RendererParam kParams[] = {
        RendererParam::makeReal("stackless_threshold", "thr",
                                "cells: the child-skipping threshold of the thesis' own kernel (5.4.2), which "
                                "loses surface by design",
                                &RenderParams::stacklessThreshold, 0, 1e30),
    };
    OCT_HOSTDEV static constexpr uint32_t stackBytes(int /*depth*/) { return 0; }

    template <typename Ctx>
    OCT_HOSTDEV static void trace(Ctx& ctx) {
        traceWith(ctx, typename Ctx::Scalar(ctx.scene.params.stacklessThreshold));
    }

    template <typename Ctx, typename T>
    OCT_HOSTDEV static void traceWith(Ctx& ctx, T threshold) {
        const OctreeLayout& l = ctx.layout();
        const GridRay<T>& g = ctx.grid;
        const T eps = T(1e-5) * T(l.side);
        const T tOutGlobal = g.exit.t;
        T tCurrent = g.entry.t;
        NodeRef node{0, {0, 0, 0}};
        if (!startAtRoot(ctx, node)) return;
        T tOutCell = cellExitT(ctx, node);
        for (IterationGuard guard(l);;) {
            if (guard.exhausted(ctx)) return;
            if (l.isLeafLevel(node.level)) {
                if (!ctx.walkMacroCell(node.c)) return;
            } else if (tCurrent < tOutCell - eps) {
                ++ctx.counters.nodesEntered;
                NodeGeometry<Ctx> n(ctx, node.level, node.c);
                bool descended = false;
                for (;;) {  // EnterNodeSL + MoveToFirstNonEmptyChildSL
                    T childTOut = minOf(tOutCell, tOutGlobal);
                    for (int a = 0; a < 3; ++a)
                        if (g.step[a] != 0) {
                            ++ctx.counters.midPlaneTests;
                            T tm = g.planeT(a, n.mid[a]);
                            if (tm > tCurrent + eps && tm < childTOut) childTOut = tm;
                        }
                    T tm = T(0.5) * (tCurrent + childTOut);  // GetNodeFromT
                    Int3 child;
                    bool tooClose = false;
                    for (int a = 0; a < 3; ++a) {
                        T p = g.o[a] + tm * g.d[a];
                        child[a] = 2 * node.c[a] + (p >= T(n.mid[a]) ? 1 : 0);
                        tooClose = tooClose || std::fabs(p - T(n.mid[a])) < threshold;
                    }
                    const bool leaf = l.isLeafLevel(node.level + 1);
                    if (leaf && !tooClose) ++ctx.counters.macroCellsVisited;
                    if (!tooClose && ctx.mayContain(node.level + 1, child)) {
                        node = {node.level + 1, child};
                        tOutCell = childTOut;
                        descended = true;
                        break;
                    }
                    tCurrent = childTOut;
                    if (tCurrent >= tOutCell - eps || tCurrent >= tOutGlobal - eps) break;
                }
                if (descended) continue;
            }
            // MoveUpwardsSL
            tCurrent = tOutCell;
            if (tCurrent >= tOutGlobal - eps || node.level == 0) return;
            ++ctx.counters.upMoves;
            node = {node.level - 1, parentOf(node.c)};
            tOutCell = cellExitT(ctx, node);
        }
    }

private:
    // The t where the ray leaves the node's box: the smallest of the larger
    // slab intersections (5.4.2, "Moving upwards").
    template <typename Ctx>
    OCT_HOSTDEV static typename Ctx::Scalar cellExitT(const Ctx& ctx, NodeRef node) {
        using T = typename Ctx::Scalar;
        int size = ctx.layout().nodeSize(node.level);
        T t = std::numeric_limits<T>::infinity();
        for (int a = 0; a < 3; ++a)
            if (ctx.grid.step[a] != 0)
                t = minOf(t, maxOf(ctx.grid.planeT(a, node.c[a] * size), ctx.grid.planeT(a, (node.c[a] + 1) * size)));
        return t;
    }

};

}  // namespace oct
