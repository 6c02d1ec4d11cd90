// The oracle (issue 9; Aila & Laine 2009 measure their BVH traversals against
// such an upper bound): told, per pixel, the macro cell that holds the first
// hit, it walks only that one. A pre-pass of the reference renderer records
// those cells (untimed); the oracle then does what every traversal must do
// at least — ray setup, one macro cell's cells, the isosurface test and the
// shading of the hit — so its frame time is what no traversal can beat, and
// every renderer is reported as a ratio to it. Opaque mode only: with
// transparency there is no single macro cell to name. Its image equals the
// reference's (same canonical cell walk, tested), but it needs the per-pixel
// hints, so it is not one of the renderers a lone ray can be traced with.
#pragma once

#include "core/traversal.h"

namespace oct {

struct OracleTraversal {
    static constexpr const char* kName = "oracle";
    static constexpr bool kNeedsOracleHints = true;
    static constexpr bool kCooperative = false;  // one macro cell a ray: nothing to share (core/coop.h)
    OCT_HOSTDEV static constexpr uint32_t stackBytes(int /*depth*/) { return 0; }

    template <typename Ctx>
    OCT_HOSTDEV static void trace(Ctx& ctx) {
        const uint32_t* hints = ctx.scene.params.oracleLeaves;
        if (hints == nullptr || ctx.pixel < 0) return;
        uint32_t m = hints[ctx.pixel];
        if (m == kNoOracleLeaf) return;
        ++ctx.counters.macroCellsVisited;
        ctx.walkMacroCell(PackedNode{m}.coords());
    }
};

// The pre-pass observer: the last macro cell a ray entered, which for an
// opaque reference ray that hits is the one holding the hit.
struct LastMacroCellObserver : NullObserver {
    uint32_t leaf = kNoOracleLeaf;
    OCT_HOSTDEV void macroCell(Int3 c) { leaf = PackedNode::pack(0, c).bits; }
};

}  // namespace oct
