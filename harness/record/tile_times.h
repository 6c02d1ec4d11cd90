// The timeline of one timed launch (issue 9: "the distribution of per-tile
// durations against the frame time"): the kernels record when each warp
// (blocks and spread schedules) or tile (persistent schedule) starts and ends
// (gpu/tile_time.h); this summarises those records on the host.
//
//   span         first start to last end (%globaltimer, one clock for all SMs)
//   duration     end - start of one record; mean and quantiles
//   sm_busy      per SM, the time covered by at least one of its records,
//                over the span; mean over all SMs of the device (an SM that
//                ran nothing counts 0). It estimates Nsight Compute's
//                sm__cycles_active / sm__cycles_elapsed.
//   tail_share   the part of the span after 90% of the records had ended:
//                how long the frame waits for its slowest tenth
//   longest_share  the longest record over the span: near 1 means one
//                warp's serial path is the frame
// Durations per block (blocks and spread schedules: its warps' first start to last end)
// are summarised the same way.
#pragma once

#include "gpu/launch_config.h"
#include "gpu/tile_time.h"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace oct {

struct DurationStats {
    std::size_t count = 0;
    double meanUs = 0, p50Us = 0, p90Us = 0, p99Us = 0, maxUs = 0;
};

struct TileTimeSummary {
    std::size_t records = 0;
    int smCount = 0;    // of the device
    int smsUsed = 0;    // SMs that ran at least one record
    double spanUs = 0;
    DurationStats perRecord, perBlock;  // perBlock: blocks and spread schedules only (count 0 otherwise)
    double smBusy = 0;
    double tailShare = 0;
    double longestShare = 0;
    double cyclesPerNs = 0;  // clock64 over %globaltimer of the longest record: the SM clock it ran at, in GHz
};

// Throws std::invalid_argument for no records, a record never stamped (a
// zero time), one that ends before it starts, an SM index >= smCount, or
// smCount < 1.
TileTimeSummary summariseTileTimes(const std::vector<TileTime>& records, int smCount, bool perBlock);

nlohmann::json tileTimesJson(const TileTimeSummary& s);
// One line: "span 231.0 us, warp p50 12.3 / p99 80.1 / max 190.2 us, SMs busy 33%, last 10% of warps 41%
// of the span"; unit names a record ("warp" or "tile").
std::string tileTimesLine(const TileTimeSummary& s, const char* unit);
// The records a launch of `launch` over a width x height image writes: one
// per warp of every block (blocks and spread schedules), or one per kTileW x kTileH tile
// (persistent schedule).
std::size_t tileRecordCount(const LaunchConfig& launch, int width, int height);

// Pixels [x0, x1) x [y0, y1).
struct PixelRect {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};
// The pixels record i stands for, as the kernels number them
// (gpu/kernels.cuh): blocks schedule, the bounding box of warp i %
// warpsPerBlock of block i / warpsPerBlock (blocks row-major, threads x
// fastest); persistent, tile i (row-major); spread, the bounding box of warp
// i's 32 pixels (gpu/launch_config.h spreadPixel). Clipped to the image; empty for a
// warp wholly outside it. Throws std::out_of_range for i >= tileRecordCount.
PixelRect tileRegion(const LaunchConfig& launch, int width, int height, std::size_t record);

// The records as CSV (start_ns relative to the first start): record, sm, block,
// start_ns, end_ns, cycles, and the record's pixels x0, y0, x1, y1 (tileRegion).
// Throws std::invalid_argument when the records do not fit the launch and
// std::runtime_error when the file cannot be written.
void writeTileTimesCsv(const std::string& path, const std::vector<TileTime>& records, const LaunchConfig& launch,
                       int width, int height);

}  // namespace oct
