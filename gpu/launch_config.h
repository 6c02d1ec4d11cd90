// Run-time launch parameters (thesis 6.1.3: threads per block and warp
// shape). Threads are numbered x fastest, so a warp covers
// min(blockX, 32) x (32 / blockX) pixels. Plain data, no CUDA.
#pragma once

#include <cstdint>
#include <string>

namespace oct {

// How pixels reach threads: one thread per pixel in blocks tiling the image
// (the thesis' launch; block shape is its 6.1.3 axis), or persistent warps
// that take 8x4-pixel tiles from a counter until none is left (Aila & Laine
// 2009; gpu/kernels.cuh), in blocks of blockX * blockY threads.
enum class Schedule : uint8_t { Blocks, Persistent };

// A persistent warp's tile of pixels (gpu/kernels.cuh).
constexpr int kTileW = 8, kTileH = 4;
static_assert(kTileW * kTileH == 32, "a tile is one warp");

struct LaunchConfig {
    int blockX = 16, blockY = 16;
    int maxRegisters = 0;  // one of kRegisterCaps (gpu/register_caps.h)
    Schedule schedule = Schedule::Blocks;
    // The top tree levels pre-cached in shared memory per block (thesis
    // 5.4.1, table 6.5): the specialised opaque exact kernels (core/spec.h).
    bool treeCache = false;
    int threads() const { return blockX * blockY; }
};

inline const char* scheduleName(Schedule s) { return s == Schedule::Persistent ? "persistent" : "blocks"; }

// "256thr/16x16/reg0", with "/persistent" appended on that schedule and
// "/treecache" with the shared-memory tree pre-cache
inline std::string launchLabel(const LaunchConfig& c) {
    return std::to_string(c.threads()) + "thr/" + std::to_string(c.blockX) + "x" + std::to_string(c.blockY) + "/reg" +
           std::to_string(c.maxRegisters) + (c.schedule == Schedule::Persistent ? "/persistent" : "") +
           (c.treeCache ? "/treecache" : "");
}

}  // namespace oct
