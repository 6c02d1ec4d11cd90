// Reference renderer: a DDA over the macro-cell grid visits every macro cell
// along the ray, skips those whose [min, max] excludes the isovalue, and
// walks the others cell by cell. It touches only the octree's leaves, so it
// is the oracle every octree traversal must match macro cell for macro cell.
//
// One loop, one walker for both grids (NanoVDB's HDDA has this shape): each
// iteration is one step of the walker, over a macro cell (its min/max test)
// or over a cell of the macro cell it is in (processCell), so that the lanes
// of a warp that are on different grids share the step (the event and the
// advance) instead of waiting for each other's loop: as two nested loops,
// a lane that walks the cells of a non-empty macro cell made every lane that
// skips macro cells wait for its whole walk, and the other way round.
// The same cells with the same events as the nested walk (core/grid.h: both
// grids have the same planes and events): the walker descends into a
// non-empty macro cell at the event that entered it (GridWalker::start, or,
// when that is the event that left the previous macro cell walked, the cell
// across it, the state start would set: RayContext::walkMacroCellRun's run),
// and the event that leaves the macro cell's last cell is the macro walker's
// next event, through which it goes on at the macro level.
#pragma once

#include "core/render.h"

namespace oct {

struct ReferenceTraversal {
    static constexpr const char* kName = "reference";
    OCT_HOSTDEV static constexpr uint32_t stackBytes(int /*depth*/) { return 0; }

    template <typename Ctx>
    OCT_HOSTDEV static void trace(Ctx& ctx) {
        using T = typename Ctx::Scalar;
        const GridRay<T>& g = ctx.grid;
        const OctreeLayout& l = ctx.layout();
        const int leaf = l.depth - 1, macroShift = l.macroLevels - 1;
        const Int3 top{l.leaves.x - 1, l.leaves.y - 1, l.leaves.z - 1};
        const bool masked = ctx.scene.params.cellMask.enabled();
        GridWalker<T> w;
        w.start(g, g.entry, Int3{0, 0, 0}, top, macroShift);
        bool inCells = false;  // the walker's cells are the cells of macro cell m (else macro cells)
        Int3 m{0, 0, 0};
        // The cell behind the event that left the last macro cell walked, and
        // whether the walker's macro cell was entered through that event.
        Int3 across{0, 0, 0};
        bool onward = false;
        MaskCursor cursor;
        for (;;) {
            // What the step decides on, in flight while the next event is found.
            typename Ctx::NodeRange range{};
            decltype(ctx.scene.volume.cornerVoxels(w.cell)) voxels{};
            if (!inCells)
                range = ctx.readNode(leaf, w.cell);
            else if (!masked)
                voxels = ctx.scene.volume.cornerVoxels(w.cell);
            const Event<T> next = w.nextEvent(g);
            if (inCells) {
                if (!masked) {
                    if (!ctx.processCell(w.cell, voxels, w.current, next)) return;
                } else if (ctx.maskBit(cursor, w.cell)) {
                    if (!ctx.processCell(w.cell, ctx.scene.volume.cornerVoxels(w.cell), w.current, next)) return;
                } else {
                    ctx.maskedCell(w.cell);
                }
            } else {
                ++ctx.counters.macroCellsVisited;
                if (ctx.nodeHolds(leaf, w.cell, range)) {
                    const MacroCellEntry entry = ctx.enterMacroCell(w.cell, w.current);
                    if (entry == MacroCellEntry::kStop) return;
                    if (entry == MacroCellEntry::kWalk) {  // down: the first cell is this iteration's
                        m = w.cell;
                        Int3 lo, hi;
                        ctx.nodeCells(leaf, m, lo, hi);
                        if (onward)
                            w.moveTo(g, across, lo, hi, 0);
                        else
                            w.start(g, w.current, lo, hi, 0);
                        inCells = true;
                        continue;
                    }
                }
                onward = false;
            }
            if (!w.advanceTo(g, next)) {  // left m's cells (or the data): up, and across the same event
                if (!inCells || next.axis > 2) return;
                const Int3 last = w.cell;  // (const: a run-time index by selects, not local memory)
                across = last;
                across.set(next.axis, last[next.axis] + g.step[next.axis]);
                w.moveTo(g, m, Int3{0, 0, 0}, top, macroShift);
                inCells = false;
                if (!w.advanceTo(g, next)) return;
                onward = true;
            }
        }
    }
};

}  // namespace oct
