// The launch timeline's summary (harness/tile_times.h) on hand-made records
// whose span, quantiles, SM coverage and tail are known.
#include "harness/tile_times.h"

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

TEST(TileTimes, CsvIsRelativeToTheFirstStart) {
    const std::string path = ::testing::TempDir() + "tile_times_test.csv";
    writeTileTimesCsv(path, {rec(3, 7, 5000, 9000, 123), rec(1, 2, 4000, 4500, 45)});
    std::ifstream f(path);
    std::string header, a, b;
    std::getline(f, header);
    std::getline(f, a);
    std::getline(f, b);
    EXPECT_EQ(header, "record,sm,block,start_ns,end_ns,cycles");
    EXPECT_EQ(a, "0,3,7,1000,5000,123");
    EXPECT_EQ(b, "1,1,2,0,500,45");
    std::remove(path.c_str());
    EXPECT_THROW(writeTileTimesCsv("/nonexistent-dir/x.csv", {}), std::runtime_error);
}

}  // namespace
}  // namespace oct
