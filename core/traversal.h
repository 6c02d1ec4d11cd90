// What the octree traversals share (thesis 4, 5.4.2): node boxes, their
// entry and exit events, mid-plane crossings, the child under an event, node
// records, and the main-loop iteration cap. A variant (variants/<name>/)
// adds only its stack record and how it moves down and up.
//
// All decisions use the exact event order of core/grid.h: a node's children
// are visited in the order the continuous cell walk enters them, so every
// variant enters the same macro cells as the reference renderer.
#pragma once

#include "core/render.h"

namespace oct {

// The node the traversal stands on.
struct NodeRef {
    int level;
    Int3 c;
};

OCT_HOSTDEV OCT_INLINE Int3 parentOf(Int3 c, int levels = 1) { return {c.x >> levels, c.y >> levels, c.z >> levels}; }

// Loop bound for a traversal: every iteration enters a node, walks a leaf or
// moves up, and a ray meets at most 3*(side/M)+1 leaves, each with at most
// `depth` ancestors. Reaching the cap is a bug: counted and reported.
OCT_HOSTDEV OCT_INLINE uint32_t iterationCap(const OctreeLayout& l) {
    return uint32_t(4 * l.depth) * uint32_t(3 * (l.side / l.macroSize) + 4) + 64;
}

// The guard at the top of every traversal's main loop.
struct IterationGuard {
    uint32_t left;
    OCT_HOSTDEV explicit IterationGuard(const OctreeLayout& l) : left(iterationCap(l)) {}
    OCT_HOSTDEV explicit IterationGuard(uint32_t cap) : left(cap) {}
    template <typename Ctx>
    OCT_HOSTDEV bool exhausted(Ctx& ctx) {
        if (left == 0) {
            ++ctx.counters.capHits;
            return true;
        }
        --left;
        return false;
    }
};

// The one min/max test of a child (5.4.2, "Searching for non-empty child"):
// steps onto it when it may hold the isovalue. Leaves count as visited.
template <typename Ctx>
OCT_HOSTDEV bool tryChild(Ctx& ctx, NodeRef& node, int childLevel, Int3 child) {
    if (ctx.layout().isLeafLevel(childLevel)) ++ctx.counters.macroCellsVisited;
    if (!ctx.mayContain(childLevel, child)) return false;
    node = {childLevel, child};
    return true;
}

// Every traversal starts at the root: false when even it excludes the isovalue.
template <typename Ctx>
OCT_HOSTDEV bool startAtRoot(Ctx& ctx, NodeRef& node) {
    return tryChild(ctx, node, 0, Int3{0, 0, 0});
}

template <typename Ctx>
struct NodeGeometry {
    using T = typename Ctx::Scalar;
    Int3 lo, hi;  // trilinear cells covered, clipped to the data
    Int3 mid;     // the mid-plane of each axis
    Event<T> entry, exit;

    OCT_HOSTDEV NodeGeometry(const Ctx& ctx, int level, Int3 c) {
        ctx.nodeCells(level, c, lo, hi);
        int half = ctx.layout().nodeSize(level) / 2;
        OCT_UNROLL for (int a = 0; a < 3; ++a) mid[a] = c[a] * 2 * half + half;
        entry = ctx.grid.boxEntry(lo, hi);
        exit = ctx.grid.boxExit(lo, hi);
    }
};

// The event at which the walk leaves node (level, c): the earliest of its
// box's exit planes, or the data's exit.
template <typename Ctx>
OCT_HOSTDEV Event<typename Ctx::Scalar> nodeExit(const Ctx& ctx, int level, Int3 c) {
    Int3 lo, hi;
    ctx.nodeCells(level, c, lo, hi);
    return ctx.grid.boxExit(lo, hi);
}

// The child of node (level, c) that the walk is in right after event e
// (GetNodeFromT of 5.4.2, made exact: the mid-plane test is the event order,
// not a point half-way between two t values).
// childUnder finds it, childAt also counts its three mid-plane tests.
template <typename Ctx, typename T>
OCT_HOSTDEV Int3 childUnder(const Ctx& ctx, const NodeGeometry<Ctx>& n, Int3 c, const Event<T>& e) {
    Int3 child;
    OCT_UNROLL for (int a = 0; a < 3; ++a) {
        bool crossed = ctx.grid.crossed(a, n.mid[a], e);
        // A negative direction starts in the upper half and crosses the
        // mid-plane downwards; a parallel axis is in the half holding o.
        bool upper = ctx.grid.step[a] < 0 ? !crossed : crossed;
        child[a] = 2 * c[a] + (upper ? 1 : 0);
    }
    return child;
}
template <typename Ctx, typename T>
OCT_HOSTDEV Int3 childAt(Ctx& ctx, const NodeGeometry<Ctx>& n, Int3 c, const Event<T>& e) {
    ctx.counters.midPlaneTests += 3u;
    return childUnder(ctx, n, c, e);
}

// The mid-planes the ray crosses strictly inside the node, in ray order:
// the children after the first are the first with these axes' bits flipped
// one by one (3.2.1: "sorted intersections ... determine which bit changes").
// A three-element sorting network (crossed planes first, then by event
// order; the order is total, so the result is unique) keeps every index a
// constant, so the events stay in GPU registers.
template <typename Ctx>
OCT_HOSTDEV int midPlaneCrossings(Ctx& ctx, const NodeGeometry<Ctx>& n, int axes[3]) {
    using T = typename Ctx::Scalar;
    const GridRay<T>& g = ctx.grid;
    Event<T> ev[3];
    bool inside[3];
    OCT_UNROLL for (int a = 0; a < 3; ++a) {
        axes[a] = a;
        ev[a] = g.plane(a, n.mid[a]);
        inside[a] = (g.step[a] != 0) & g.before(n.entry, ev[a]) & g.before(ev[a], n.exit);  // no short circuit
        if (g.step[a] != 0) ++ctx.counters.midPlaneTests;
    }
    auto order = [&](int i, int j) {  // compare-exchange slots i < j, by selects (core/grid.h: before)
        const bool swap = inside[j] & (!inside[i] | g.before(ev[j], ev[i]));
        const Event<T> ei = ev[i], ej = ev[j];
        ev[i] = g.pick(swap, ej, ei);
        ev[j] = g.pick(swap, ei, ej);
        const bool fi = inside[i], fj = inside[j];
        inside[i] = swap ? fj : fi;
        inside[j] = swap ? fi : fj;
        const int xi = axes[i], xj = axes[j];
        axes[i] = swap ? xj : xi;
        axes[j] = swap ? xi : xj;
    };
    order(0, 1);
    order(1, 2);
    order(0, 1);
    return (inside[0] ? 1 : 0) + (inside[1] ? 1 : 0) + (inside[2] ? 1 : 0);
}

// Called when a traversal descends into an inner node for the first time:
// counts the nodes whose ray crosses only one child (4.4 estimates <= 20% on
// average, up to 40% for some configurations).
template <typename Ctx>
OCT_HOSTDEV void noteChildCrossings(Ctx& ctx, int crossings) {
    ++ctx.counters.firstEntries;
    if (crossings == 0) ++ctx.counters.singleChildNodes;
}

}  // namespace oct

namespace oct {

// MoveToFirstNonEmptyChild (5.4.2, "Searching for non-empty child"), shared
// by the variants that locate children by event: starting from `child`,
// skip empty children along the ray. On success the traversal stands on the
// first non-empty child; otherwise e is the node's exit and false returns.
template <typename Ctx>
OCT_HOSTDEV bool descendToFirstNonEmptyChild(Ctx& ctx, const NodeGeometry<Ctx>& n, NodeRef& node, Int3 child,
                                             Event<typename Ctx::Scalar>& e) {
    const int childLevel = node.level + 1;
    for (;;) {
        if (tryChild(ctx, node, childLevel, child)) return true;
        e = nodeExit(ctx, childLevel, child);
        if (!ctx.grid.before(e, n.exit)) return false;
        child = childAt(ctx, n, node.c, e);
    }
}

// The child reached from `child` by crossing axis a's mid-plane.
OCT_HOSTDEV OCT_INLINE Int3 flipChild(Int3 child, int a) {
    child.set(a, child[a] ^ 1);
    return child;
}

}  // namespace oct
