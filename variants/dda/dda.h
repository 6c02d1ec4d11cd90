// Plain DDA (the thesis' original WisS algorithm, 5.4): every trilinear cell
// along the ray is processed. The baseline all speed-ups are measured against.
#pragma once

#include "core/render.h"

namespace oct {

struct DdaTraversal {
    static constexpr const char* kName = "dda";
    static constexpr bool kCooperative = false;  // walks cells, not macro cells (core/coop.h)
    static constexpr bool kCellMasks = false;    // the plain baseline: every cell's corners (core/cell_mask.h)
    static constexpr bool kTreeLeaves = false;   // walks cells, not macro cells
    OCT_HOSTDEV static constexpr uint32_t stackBytes(int /*depth*/) { return 0; }

    template <typename Ctx>
    OCT_HOSTDEV static void trace(Ctx& ctx) {
        Int3 hi{ctx.grid.cells.x - 1, ctx.grid.cells.y - 1, ctx.grid.cells.z - 1};
        ctx.walkCells(ctx.grid.entry, Int3{0, 0, 0}, hi);
    }
};

}  // namespace oct
