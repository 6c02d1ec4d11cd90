// `octbench probe`'s report (harness/record/probe_report.h) on stamps made by
// hand: each event's cycles are those since the previous stamp less the
// ray's entry-stamp difference (never below 0), the kinds' statistics, the
// slowest ray, the warp model's costs from the means, the JSON, and the
// refusals of malformed rays. The stamps themselves are the GPU's
// (gpu_render_test ProbeStampsAreTheCpuEvents).
#include "harness/record/probe_report.h"

#include <gtest/gtest.h>

#include <stdexcept>

using namespace oct;

namespace {

ProbedRay ray(int x, int y, std::vector<std::pair<char, uint64_t>> stamps) {
    ProbedRay r;
    r.x = x, r.y = y;
    for (const auto& [k, c] : stamps) r.stamps.push_back({c, uint32_t(k), 0u});
    r.stampCount = int(r.stamps.size());
    return r;
}

// A hit ray: setup, an empty and a non-empty leaf, a holding cell without a
// crossing, an empty cell, a holding cell with one, its shading. Each gap is
// 118 cycles more than the event's cost below (the entry stamps' difference).
ProbedRay hitRay() {
    return ray(3, 4, {{'A', 1000}, {'A', 1118}, {'B', 3118}, {'m', 3918}, {'M', 4718}, {'N', 5518}, {'t', 5836},
                      {'E', 6536}, {'N', 7336}, {'T', 9036}, {'H', 11036}});
}
// A ray that misses the box: its entry stamps and its end, 100 cycles on.
ProbedRay missRay() { return ray(5, 6, {{'A', 0}, {'A', 118}, {'X', 218}}); }

}  // namespace

TEST(ProbeReport, EventsAreTheGapsLessTheStampsOwnCost) {
    const ProbeEvents e = probeEvents(hitRay());
    EXPECT_EQ(e.overhead, 118);
    EXPECT_EQ(e.kinds(), "BmMNtENTH");
    const double want[] = {1882, 682, 682, 682, 200, 582, 682, 1582, 1882};
    ASSERT_EQ(e.events.size(), 9u);
    for (std::size_t i = 0; i < 9; ++i) EXPECT_EQ(e.events[i].second, want[i]) << i;
    EXPECT_EQ(e.total, 8856);
    const ProbeEvents m = probeEvents(missRay());
    EXPECT_EQ(m.kinds(), "X");
    EXPECT_EQ(m.events[0].second, 0);  // 100 - 118: clamped, never negative
}

TEST(ProbeReport, KindsSlowestAndWarpModelCosts) {
    const ProbeReport r = summariseProbe({missRay(), hitRay()});
    EXPECT_EQ(r.overhead, 118);
    EXPECT_EQ(r.slowest.x, 3);
    EXPECT_EQ(r.slowest.total, 8856);
    ASSERT_EQ(r.kinds.count('N'), 1u);
    EXPECT_EQ(r.kinds.at('N').count, 2u);
    EXPECT_EQ(r.kinds.at('N').mean, 682);
    EXPECT_EQ(r.kinds.at('X').count, 1u);
    EXPECT_EQ(r.kinds.count('n'), 0u);
    // leaf m, enter M - m, node, cell E, exact N + t - E, search T - t, skip e, ray B + H.
    EXPECT_EQ(r.warpModelCosts, "leaf=682,enter=0,node=0,cell=582,exact=300,search=1382,skip=0,ray=3764");
    const nlohmann::json j = probeReportJson(r);
    EXPECT_EQ(j["slowest"]["events"], "BmMNtENTH");
    EXPECT_EQ(j["slowest"]["by_kind"]["N"]["count"], 2);
    EXPECT_EQ(j["kinds"]["T"]["name"], "exact test, crossing");
    EXPECT_EQ(j["rays"].size(), 2u);
    EXPECT_EQ(j["warp_model_costs"], r.warpModelCosts);
}

TEST(ProbeReport, QuantilesByNearestRank) {
    std::vector<ProbedRay> rays;
    for (int i = 0; i < 10; ++i)  // cell steps of 100, 200, ..., 1000 cycles (plus the stamp's 118)
        rays.push_back(ray(i, 0, {{'A', 0}, {'A', 118}, {'E', 118 + 118 + 100 * uint64_t(i + 1)}, {'X', 10000}}));
    const ProbeKindStats s = summariseProbe(rays).kinds.at('E');
    EXPECT_EQ(s.count, 10u);
    EXPECT_EQ(s.median, 600);  // rank round(0.5 * 9) = 5 (of 0..9)
    EXPECT_EQ(s.p90, 900);     // rank round(0.9 * 9) = 8
    EXPECT_EQ(s.mean, 550);
}

TEST(ProbeReport, MalformedRaysAreRefused) {
    EXPECT_THROW(summariseProbe({}), std::runtime_error);
    EXPECT_THROW(probeEvents(ray(0, 0, {{'A', 0}, {'X', 5}})), std::runtime_error);
    EXPECT_THROW(probeEvents(ray(0, 0, {{'B', 0}, {'A', 5}, {'X', 9}})), std::runtime_error);
    ProbedRay over = hitRay();
    over.stampCount = kMaxProbeStamps + 1;
    EXPECT_THROW(probeEvents(over), std::runtime_error);
}

// A warp traced together: from its first lane's entry to its last lane's end,
// whatever the lanes' order; rays that are not whole warps, or a lane with
// its events stamped (a lone ray's stamps), are refused.
TEST(ProbeReport, WarpsTogetherRunFromTheFirstEntryToTheLastEnd) {
    std::vector<ProbedRay> lanes;
    for (int i = 0; i < 64; ++i) {
        const uint64_t start = 1000 + uint64_t(i % 32) * 2, end = 5000 + uint64_t((i * 7) % 32) * 100;
        lanes.push_back(ray(i, 0, {{'A', start}, {'A', start + 118}, {i % 3 ? 'H' : 'X', end + uint64_t(i / 32) * 50}}));
    }
    const std::vector<double> w = warpsTogetherCycles(lanes);
    ASSERT_EQ(w.size(), 2u);
    EXPECT_EQ(w[0], 5000 + 31 * 100 - 1000);
    EXPECT_EQ(w[1], 5000 + 31 * 100 + 50 - 1000);
    lanes.pop_back();
    EXPECT_THROW(warpsTogetherCycles(lanes), std::runtime_error);
    lanes.resize(32);
    lanes[5] = hitRay();
    EXPECT_THROW(warpsTogetherCycles(lanes), std::runtime_error);
}
