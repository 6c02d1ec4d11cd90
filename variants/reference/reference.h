// Reference renderer: a DDA over the macro-cell grid visits every macro cell
// along the ray, skips those whose [min, max] excludes the isovalue, and
// walks the others cell by cell. It touches only the octree's leaves, so it
// is the oracle every octree traversal must match macro cell for macro cell.
// One loop with one walker for both grids (NanoVDB's HDDA shape, 84f2ae8:
// each iteration a macro cell's test or one cell's step, so that lanes on
// different grids would share the step) measured 0.84 of this nested walk
// (geomean, 0.71-0.98; H200, one call): its slowest warps grew by 21-31%, as
// if the lanes on each grid ran their iterations apart (the flat model),
// not together (results/nvidia-h200/baseline/certain-303f5a4/).
#pragma once

#include "core/render.h"

namespace oct {

struct ReferenceTraversal {
    static constexpr const char* kName = "reference";
    OCT_HOSTDEV static constexpr uint32_t stackBytes(int /*depth*/) { return 0; }

    template <typename Ctx>
    OCT_HOSTDEV static void trace(Ctx& ctx) {
        const OctreeLayout& l = ctx.layout();
        const int leaf = l.depth - 1;
        GridWalker<typename Ctx::Scalar> w;
        w.start(ctx.grid, ctx.grid.entry, Int3{0, 0, 0}, Int3{l.leaves.x - 1, l.leaves.y - 1, l.leaves.z - 1}, l.macroLevels - 1);
        // Consecutive non-empty macro cells share one cell walk.
        MacroCellRun<typename Ctx::Scalar> run;
        // The macro cell's min/max is in flight while the walk finds its next
        // event (the cell walk leaves w alone, so the event is the same).
        for (;;) {
            ++ctx.counters.macroCellsVisited;
            const auto range = ctx.readNode(leaf, w.cell);
            const Event<typename Ctx::Scalar> next = w.nextEvent(ctx.grid);
            if (ctx.nodeHolds(leaf, w.cell, range) && !ctx.walkMacroCellRun(run, w.cell, w.current)) return;
            if (!w.advanceTo(ctx.grid, next)) return;
        }
    }
};

}  // namespace oct
