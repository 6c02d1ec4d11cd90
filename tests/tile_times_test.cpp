// The launch timeline's summary (harness/record/tile_times.h) on hand-made records
// whose span, quantiles, SM coverage and tail are known.
#include "harness/record/tile_times.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace oct {
namespace {

TileTime rec(uint32_t sm, uint32_t block, uint64_t startNs, uint64_t endNs, uint64_t cycles = 0) {
    const uint64_t c0 = 1000000;
    return {startNs, endNs, c0, c0 + (cycles ? cycles : 2 * (endNs - startNs)), sm, block};
}

TEST(TileTimes, SpanQuantilesAndTail) {
    // Ten records on SM 0 from t = 1000 ns: nine of 1 us back to back, then
    // one of 91 us; the span is 100 us and the last 10% (the long one, which
    // ends last) waits 100 - 9 = 91 us after the ninth ended.
    std::vector<TileTime> r;
    for (uint32_t i = 0; i < 9; ++i) r.push_back(rec(0, i, 1000 + 1000 * i, 2000 + 1000 * i));
    r.push_back(rec(0, 9, 10000, 101000));
    const TileTimeSummary s = summariseTileTimes(r, 4, false);
    EXPECT_EQ(s.records, 10u);
    EXPECT_DOUBLE_EQ(s.spanUs, 100.0);
    EXPECT_DOUBLE_EQ(s.perRecord.p50Us, 1.0);
    EXPECT_DOUBLE_EQ(s.perRecord.p90Us, 1.0);
    EXPECT_DOUBLE_EQ(s.perRecord.maxUs, 91.0);
    EXPECT_DOUBLE_EQ(s.perRecord.meanUs, 10.0);
    EXPECT_DOUBLE_EQ(s.tailShare, 0.91);
    EXPECT_DOUBLE_EQ(s.longestShare, 0.91);
    // SM 0 is covered the whole span, the other three never: 1/4 busy.
    EXPECT_EQ(s.smsUsed, 1);
    EXPECT_DOUBLE_EQ(s.smBusy, 0.25);
    EXPECT_DOUBLE_EQ(s.cyclesPerNs, 2.0);
    EXPECT_EQ(s.perBlock.count, 0u);
}

TEST(TileTimes, OverlappingRecordsCountOnceAndBlocksGroupWarps) {
    // SM 0: two warps of block 0 overlapping in [0, 60] us; SM 1: block 1's
    // warps at [0, 10] and [50, 100] us, a gap between them.
    const uint64_t t0 = 7000000;
    std::vector<TileTime> r = {rec(0, 0, t0, t0 + 40000), rec(0, 0, t0 + 20000, t0 + 60000),
                               rec(1, 1, t0, t0 + 10000), rec(1, 1, t0 + 50000, t0 + 100000)};
    const TileTimeSummary s = summariseTileTimes(r, 2, true);
    EXPECT_DOUBLE_EQ(s.spanUs, 100.0);
    EXPECT_DOUBLE_EQ(s.smBusy, (0.6 + 0.6) / 2);
    ASSERT_EQ(s.perBlock.count, 2u);
    EXPECT_DOUBLE_EQ(s.perBlock.p50Us, 60.0);
    EXPECT_DOUBLE_EQ(s.perBlock.maxUs, 100.0);
    const nlohmann::json j = tileTimesJson(s);
    EXPECT_DOUBLE_EQ(j["sm_busy"].get<double>(), 0.6);
    EXPECT_EQ(j["per_block"]["count"].get<std::size_t>(), 2u);
    EXPECT_EQ(j["per_record"]["count"].get<std::size_t>(), 4u);
    EXPECT_NE(tileTimesLine(s, "warp").find("SMs busy 60%"), std::string::npos) << tileTimesLine(s, "warp");
}

TEST(TileTimes, RejectsRecordsThatCannotBeRight) {
    EXPECT_THROW(summariseTileTimes({}, 132, false), std::invalid_argument);
    EXPECT_THROW(summariseTileTimes({rec(0, 0, 5, 10)}, 0, false), std::invalid_argument);
    EXPECT_THROW(summariseTileTimes({rec(132, 0, 5, 10)}, 132, false), std::invalid_argument);
    TileTime backwards = rec(0, 0, 500, 100);
    EXPECT_THROW(summariseTileTimes({backwards}, 1, false), std::invalid_argument);
    TileTime unwritten{};  // a record the kernel never stamped
    EXPECT_THROW(summariseTileTimes({rec(0, 0, 100, 200), unwritten}, 1, false), std::invalid_argument);
}

TEST(TileTimes, CsvIsRelativeToTheFirstStartWithEachRecordsPixels) {
    const std::string path = ::testing::TempDir() + "tile_times_test.csv";
    // A 10x4 image in persistent 8x4 tiles: two records, the second clipped.
    LaunchConfig persistent;
    persistent.schedule = Schedule::Persistent;
    writeTileTimesCsv(path, {rec(3, 7, 5000, 9000, 123), rec(1, 2, 4000, 4500, 45)}, persistent, 10, 4);
    std::ifstream f(path);
    std::string header, a, b;
    std::getline(f, header);
    std::getline(f, a);
    std::getline(f, b);
    EXPECT_EQ(header, "record,sm,block,start_ns,end_ns,cycles,x0,y0,x1,y1");
    EXPECT_EQ(a, "0,3,7,1000,5000,123,0,0,8,4");
    EXPECT_EQ(b, "1,1,2,0,500,45,8,0,10,4");
    std::remove(path.c_str());
    EXPECT_THROW(writeTileTimesCsv(path, {rec(0, 0, 1, 2)}, persistent, 10, 4), std::invalid_argument);
    EXPECT_THROW(writeTileTimesCsv("/nonexistent-dir/x.csv", {rec(0, 0, 1, 2)}, persistent, 8, 4), std::runtime_error);
}

// The kernels' numbering (gpu/kernels.cuh): record = block * warpsPerBlock +
// warp, blocks row-major, threads x fastest.
TEST(TileTimes, RegionsFollowTheKernelsNumbering) {
    LaunchConfig blocks;  // 16x16: 8 warps of 16x2 pixels per block
    const int w = 40, h = 20;  // 3 x 2 blocks, the right and bottom ones clipped
    EXPECT_EQ(tileRecordCount(blocks, w, h), 3u * 2u * 8u);
    auto eq = [](PixelRect r, int x0, int y0, int x1, int y1) {
        return r.x0 == x0 && r.y0 == y0 && r.x1 == x1 && r.y1 == y1;
    };
    EXPECT_TRUE(eq(tileRegion(blocks, w, h, 0), 0, 0, 16, 2));
    EXPECT_TRUE(eq(tileRegion(blocks, w, h, 8 + 3), 16, 6, 32, 8));    // block (1, 0), warp 3
    EXPECT_TRUE(eq(tileRegion(blocks, w, h, 16 + 7), 32, 14, 40, 16)); // block (2, 0), warp 7: x clipped
    EXPECT_TRUE(eq(tileRegion(blocks, w, h, 24 + 1), 0, 18, 16, 20));  // block (0, 1), warp 1
    const PixelRect outside = tileRegion(blocks, w, h, 24 + 2);        // rows 20..21: below the image
    EXPECT_EQ(outside.x0, outside.x1);
    LaunchConfig wide;  // 64x2: a warp is half a row
    wide.blockX = 64, wide.blockY = 2;
    EXPECT_TRUE(eq(tileRegion(wide, 128, 4, 1), 32, 0, 64, 1));
    EXPECT_TRUE(eq(tileRegion(wide, 128, 4, 4 + 2), 64, 1, 96, 2));
    LaunchConfig odd;  // 24x2 = 48 threads: warp 0 is row 0 and 8 pixels of row 1, warp 1 the rest
    odd.blockX = 24, odd.blockY = 2;
    EXPECT_TRUE(eq(tileRegion(odd, 24, 2, 0), 0, 0, 24, 2));
    EXPECT_TRUE(eq(tileRegion(odd, 24, 2, 1), 8, 1, 24, 2));
    LaunchConfig persistent;
    persistent.schedule = Schedule::Persistent;
    EXPECT_TRUE(eq(tileRegion(persistent, 20, 9, 3 + 2), 16, 4, 20, 8));  // 3 tiles per row
    EXPECT_THROW(tileRegion(persistent, 20, 9, 9), std::out_of_range);
    LaunchConfig spread;  // 16x16 blocks as for blocks; warp k's lanes k + l * n apart
    spread.schedule = Schedule::Spread;
    EXPECT_EQ(tileRecordCount(spread, w, h), 3u * 2u * 8u);
    // 40 x 20 = 800 pixels, n = 25: warp 0 has pixels 0, 25, ..., 775 (x 0, 5, ..., 35 over
    // rows 0..19), warp 24 the last (24, 49, ..., 799).
    EXPECT_TRUE(eq(tileRegion(spread, w, h, 0), 0, 0, 36, 20));  // x = 5j mod 40
    EXPECT_TRUE(eq(tileRegion(spread, w, h, 1), 1, 0, 37, 20));
    const PixelRect idle = tileRegion(spread, w, h, 25);  // warps past n render nothing
    EXPECT_EQ(idle.x0, idle.x1);
    EXPECT_TRUE(eq(tileRegion(spread, 512, 512, 600), 88, 1, 89, 498));  // x 600 % 512, rows 1, 17, ..., 497
}

// The spread schedule's lanes cover every pixel exactly once, whatever the
// image's size (one not a multiple of 32 included), and no lane falls past it.
TEST(TileTimes, SpreadLanesCoverEveryPixelOnce) {
    for (unsigned pixels : {1u, 31u, 32u, 33u, 800u, 203u * 157u, 512u * 512u}) {
        const unsigned n = spreadWarpCount(pixels);
        std::vector<int> seen(pixels, 0);
        for (unsigned k = 0; k < n + 3; ++k)  // the grid may hold more warps than n
            for (unsigned l = 0; l < 32; ++l) {
                const unsigned p = spreadPixel(k, l, n);
                if (k < n && p < pixels) ++seen[p];
            }
        for (unsigned p = 0; p < pixels; ++p) ASSERT_EQ(seen[p], 1) << pixels << " pixels, pixel " << p;
    }
    // The largest frame's last warp and lane stay below 2^32 (no wrap-around in 32 bits).
    const unsigned n = spreadWarpCount(kMaxSpreadPixels);
    EXPECT_EQ(spreadPixel(n - 1, 31, n), kMaxSpreadPixels - 1);
    LaunchConfig spread;
    spread.schedule = Schedule::Spread;
    EXPECT_THROW(tileRegion(spread, 65536, 32769, 0), std::invalid_argument);  // 2^31 + 2^16 pixels
}

}  // namespace
}  // namespace oct
