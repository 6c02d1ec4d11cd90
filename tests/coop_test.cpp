// Cooperative slow rays (core/coop.h, issue 26): every cooperative renderer's
// image, with any budget and any number of lanes per deferred ray, equals
// the reference's plain image bit for bit, and the rays really were shared
// (a test that deferred nothing would prove nothing).
#include "harness/cpu/cpu_render.h"
#include "harness/scenes.h"
#include "tests/random_volume.h"
#include "tests/shared_data.h"

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

using namespace oct;

namespace {

FrameSettings frame(float iso, float angle, int size = 72) {
    FrameSettings s;
    s.width = size + 5;  // not a multiple of 32: the CPU's last warp of a row is partial
    s.height = size;
    s.camera.angleDeg = angle;
    s.camera.elevationDeg = 17.0f;
    s.render.iso = iso;
    s.threads = 2;
    return s;
}

// Every cooperative renderer at `budget` with `lanes` per deferred ray
// (0: as the kernel sizes the groups) against the reference's plain image;
// returns the deferred rays of the last renderer.
uint64_t expectCoopIdentical(const PreparedVolume& pv, FrameSettings s, int budget, int lanes,
                             const std::string& what) {
    const Frame ref = pv.renderCpu(kReferenceRenderer, s);
    uint64_t deferred = 0;
    s.launch.coopBudget = budget;
    s.coopGroupLanes = lanes;
    s.coopDeferred = &deferred;
    for (RendererKind k : kAllRenderers) {
        if (!isCooperative(k)) continue;
        const Frame f = pv.renderCpu(k, s);
        const std::string tag = what + " " + rendererName(k) + " budget " + std::to_string(budget) + " lanes " +
                                std::to_string(lanes);
        if (isExact(k)) {
            EXPECT_EQ(f.hitPixels, ref.hitPixels) << tag;
            EXPECT_TRUE(f.rgba == ref.rgba) << tag << ": differs from the reference";
        } else {  // stackless-thesis: its own plain image
            FrameSettings plain = s;
            plain.launch.coopBudget = -1;
            plain.coopDeferred = nullptr;
            EXPECT_TRUE(f.rgba == pv.renderCpu(k, plain).rgba) << tag << ": differs from its plain image";
        }
        EXPECT_EQ(f.counters.capHits(), 0u) << tag;
    }
    return deferred;
}

}  // namespace

TEST(Coop, GroupLanesFillTheWarp) {
    EXPECT_EQ(coopGroupLanes(1), 32);
    EXPECT_EQ(coopGroupLanes(2), 16);
    EXPECT_EQ(coopGroupLanes(3), 8);
    EXPECT_EQ(coopGroupLanes(4), 8);
    EXPECT_EQ(coopGroupLanes(5), 4);
    EXPECT_EQ(coopGroupLanes(16), 2);
    EXPECT_EQ(coopGroupLanes(17), 1);
    EXPECT_EQ(coopGroupLanes(32), 1);
    for (int k = 1; k <= 32; ++k) EXPECT_LE(k * coopGroupLanes(k), 32) << k;
}

TEST(Coop, MarschnerLobbEveryBudgetAndGroupSize) {
    auto v = std::make_shared<HostVolume>(makeMarschnerLobb(41));
    for (int levels : {2, 3}) {
        auto pv = PreparedVolume::create(v, levels);
        for (float angle : {0.0f, 33.0f, 90.0f})
            for (int budget : {0, 1, 3})
                for (int lanes : {0, 1, 2, 3, 32}) {
                    const std::string what =
                        "marschner-lobb L" + std::to_string(levels) + " angle " + std::to_string(angle);
                    const uint64_t deferred = expectCoopIdentical(*pv, frame(kMarschnerLobbIso, angle), budget, lanes, what);
                    EXPECT_GT(deferred, 0u) << what << " budget " << budget << ": no ray was shared";
                }
    }
}

// A budget no ray reaches defers nothing and is the plain image.
TEST(Coop, LargeBudgetDefersNothing) {
    auto pv = PreparedVolume::create(std::make_shared<HostVolume>(makeMarschnerLobb(41)), 3);
    EXPECT_EQ(expectCoopIdentical(*pv, frame(kMarschnerLobbIso, 20.0f), 1 << 20, 0, "marschner-lobb"), 0u);
}

// Noise: most macro cells are non-empty and most cells hold the isovalue.
TEST(Coop, NoisyVolumesWithTheLinearTest) {
    for (uint32_t seed : {1u, 2u}) {
        auto pv = PreparedVolume::create(randomVolume({23, 17, 30}, seed, false), 2);
        for (IsoTest test : {IsoTest::Exact, IsoTest::Linear}) {
            FrameSettings s = frame(200.0f + 20.0f * float(seed), 40.0f * float(seed), 48);
            s.render.isoTest = test;
            EXPECT_GT(expectCoopIdentical(*pv, s, 1, 0, "noisy " + std::to_string(seed)), 0u);
        }
    }
}

TEST(Coop, SharedDatasets) {
    const auto sets = loadSharedDatasets(dataDirectory());
    if (sets.empty()) GTEST_SKIP() << dataDirectory() << " is not a directory";
    for (const auto& [d, v] : sets) {
        auto pv = PreparedVolume::create(v, 3);
        const std::string what = std::string(d.file) + " iso " + std::to_string(d.iso);
        EXPECT_GT(expectCoopIdentical(*pv, frame(d.iso, 30.0f, 96), 2, 0, what), 0u) << what;
    }
}

TEST(Coop, PlainWhereNothingIsShared) {
    auto pv = PreparedVolume::create(std::make_shared<HostVolume>(makeMarschnerLobb(17)), 2);
    FrameSettings s = frame(kMarschnerLobbIso, 0.0f, 16);
    s.launch.coopBudget = 1;
    uint64_t deferred = 99;
    s.coopDeferred = &deferred;
    FrameSettings plain = s;
    plain.launch.coopBudget = -1;
    EXPECT_TRUE(pv->renderCpu(kDdaRenderer, s).rgba == pv->renderCpu(kDdaRenderer, plain).rgba);
    EXPECT_EQ(deferred, 99u);  // dda walks no macro cells: rendered plainly, nothing counted
    s.render.alpha = 0.5f;
    EXPECT_THROW(pv->renderCpu(kReferenceRenderer, s), std::invalid_argument);  // transparent
    s.render.alpha = 1.0f;
    s.coopGroupLanes = 33;
    EXPECT_THROW(pv->renderCpu(kReferenceRenderer, s), std::invalid_argument);
}
