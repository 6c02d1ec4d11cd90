// Run-time launch parameters (thesis 6.1.3: threads per block and warp
// shape). Threads are numbered x fastest, so a warp covers
// min(blockX, 32) x (32 / blockX) pixels. Plain data, no CUDA.
#pragma once

#include "core/hostdev.h"

#include <cstdint>
#include <string>

namespace oct {

// How pixels reach threads: one thread per pixel in blocks tiling the image
// (the thesis' launch; block shape is its 6.1.3 axis); persistent warps that
// take 8x4-pixel tiles from a counter until none is left (Aila & Laine 2009);
// or one thread per pixel with each warp's 32 lanes spread over the image,
// ceil(width * height / 32) raster pixels apart (the same grid as blocks, in
// whole warps per block; issue 9: the slow rays of a silhouette then share
// their warps with fast ones). gpu/kernels.cuh has all three.
enum class Schedule : uint8_t { Blocks, Persistent, Spread };

// The spread schedule's mapping (gpu/kernels.cuh renderThread; the tile
// records, harness/record/tile_times.cpp): of a frame of `pixels` raster pixels,
// lane l of the launch's warp k renders pixel k + l * n with
// n = spreadWarpCount(pixels), where k < n and that pixel < pixels; every
// pixel has exactly one (k, l): k = p % n, l = p / n < 32. 32-bit
// arithmetic (a 64-bit division would cost the kernels a call frame):
// frames of at most kMaxSpreadPixels pixels, so k + 31 n < 2^32.
constexpr unsigned kMaxSpreadPixels = 1u << 31;
OCT_HOSTDEV OCT_INLINE unsigned spreadWarpCount(unsigned pixels) { return (pixels + 31u) / 32u; }
OCT_HOSTDEV OCT_INLINE unsigned spreadPixel(unsigned warp, unsigned lane, unsigned n) { return warp + lane * n; }

// A persistent warp's tile of pixels (gpu/kernels.cuh).
constexpr int kTileW = 8, kTileH = 4;
static_assert(kTileW * kTileH == 32, "a tile is one warp");

constexpr int kMaxBeamTile = 256;

struct LaunchConfig {
    int blockX = 16, blockY = 16;
    int maxRegisters = 0;  // one of kRegisterCaps (gpu/register_caps.h)
    Schedule schedule = Schedule::Blocks;
    // The top tree levels pre-cached in shared memory per block (thesis
    // 5.4.1, table 6.5): the specialised opaque exact kernels (core/spec.h).
    bool treeCache = false;
    // Cooperative slow rays (core/coop.h, issue 26): the non-empty macro
    // cells a ray walks alone before its warp shares the rest out among
    // lanes; -1 = off. Blocks and spread schedules, uncapped, whole warps,
    // opaque, the generic kernel on the default placement.
    int coopBudget = -1;
    // The beam (core/beam.h, issue 32): a pre-pass over beam x beam pixel
    // tiles gives each tile's rays a start no later than the first non-empty
    // macro cell any of them can enter; 0 = off. Every renderer, every
    // schedule; the pre-pass is part of the frame's time. Same image.
    int beam = 0;
    int threads() const { return blockX * blockY; }
};

// Why a launch cannot run, and the option that asks for it (`flag`); an
// empty reason when it can. The one home of the launch's and the
// cooperative mode's validity rules (issue 33): `cooperative` says whether
// the renderer has the mode (others ignore coopBudget), alpha is the
// compositing opacity. validate(RunSpec) (harness/run.h) is what the CLI
// reports, the bench skips a case by, and the GPU layer refuses with.
struct LaunchProblem {
    const char* flag = "";
    std::string reason;
    explicit operator bool() const { return !reason.empty(); }
};
inline LaunchProblem launchProblem(const LaunchConfig& l, bool cooperative, float alpha) {
    const bool warps = l.blockX >= 1 && l.blockY >= 1 && l.threads() % 32 == 0;
    if (l.blockX < 1 || l.blockY < 1 || l.threads() > 1024)
        return {"--block", "a block has 1..1024 threads, not " + std::to_string(l.blockX) + "x" + std::to_string(l.blockY)};
    if (l.schedule == Schedule::Persistent && (l.maxRegisters != 0 || !warps))
        return {"--schedule", "persistent needs --reg-cap 0 and whole warps per block"};
    if (l.schedule == Schedule::Spread && !warps)
        return {"--schedule", "spread needs whole warps per block (--block W x H a multiple of 32)"};
    if (cooperative && l.coopBudget >= 0) {
        if (l.schedule == Schedule::Persistent || l.maxRegisters != 0 || !warps)
            return {"--coop", "cooperative slow rays run uncapped (--reg-cap 0) on the blocks or spread schedule, in "
                              "whole warps per block"};
        if (alpha < 1.0f)
            return {"--coop", "cooperative slow rays are opaque only (not with --transparent: a transparent ray "
                              "composites in ray order)"};
    }
    if (l.beam < 0 || l.beam > kMaxBeamTile)
        return {"--beam", "a beam tile is 1.." + std::to_string(kMaxBeamTile) + " pixels wide, or 0 for none, not " +
                              std::to_string(l.beam)};
    return {};
}

inline const char* scheduleName(Schedule s) {
    return s == Schedule::Persistent ? "persistent" : (s == Schedule::Spread ? "spread" : "blocks");
}

// "blocks", "persistent" or "spread" to s; false for anything else.
inline bool parseSchedule(const std::string& name, Schedule& s) {
    for (Schedule c : {Schedule::Blocks, Schedule::Persistent, Schedule::Spread})
        if (name == scheduleName(c)) return s = c, true;
    return false;
}

// "256thr/16x16/reg0", with "/persistent" or "/spread" appended on those
// schedules, "/treecache" with the shared-memory tree pre-cache,
// "/coopN" with cooperative slow rays at budget N and "/beamN" with the
// beam over N x N tiles
inline std::string launchLabel(const LaunchConfig& c) {
    return std::to_string(c.threads()) + "thr/" + std::to_string(c.blockX) + "x" + std::to_string(c.blockY) + "/reg" +
           std::to_string(c.maxRegisters) + (c.schedule == Schedule::Blocks ? "" : std::string("/") + scheduleName(c.schedule)) +
           (c.treeCache ? "/treecache" : "") + (c.coopBudget >= 0 ? "/coop" + std::to_string(c.coopBudget) : "") +
           (c.beam > 0 ? "/beam" + std::to_string(c.beam) : "");
}

}  // namespace oct
