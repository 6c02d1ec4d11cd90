// What a renderer reads of the beam (core/beam.h, issue 32): the per-tile
// starts the pre-pass wrote. Apart from the pre-pass itself so that
// core/render.h, and every kernel, depends on this alone.
#pragma once

#include "core/hostdev.h"

namespace oct {

// The beam's starts as a renderer reads them (RenderParams::beam): one per
// tile of `tile` x `tile` pixels, row-major, `tilesX` to a row; host or
// device memory, as the renderer runs. No starts: every ray from the eye.
// (x, y): a pixel of the frame.
struct BeamView {
    const float* starts = nullptr;
    int tile = 0;
    int tilesX = 0;

    OCT_HOSTDEV float startAt(int x, int y) const {
        return starts != nullptr ? starts[(y / tile) * tilesX + x / tile] : 0.0f;
    }
};

OCT_HOSTDEV OCT_INLINE int beamTiles(int pixels, int tile) { return (pixels + tile - 1) / tile; }

}  // namespace oct
