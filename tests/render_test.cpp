// Every renderer gives the same image as the reference, bit for bit.
#include "harness/cpu/cpu_render.h"
#include "harness/scenes.h"
#include "tests/random_volume.h"
#include "tests/shared_data.h"

#include <gtest/gtest.h>

#include <random>

using namespace oct;

namespace {

FrameSettings smallFrame(float iso, float angle, float alpha = 1.0f, IsoTest test = IsoTest::Exact) {
    FrameSettings s;
    s.width = 72;
    s.height = 64;
    s.camera.angleDeg = angle;
    s.camera.elevationDeg = 17.0f;
    s.render.iso = iso;
    s.render.alpha = alpha;
    s.render.isoTest = test;
    return s;
}

// Renders with every exact renderer (the oracle in opaque mode: it names one
// macro cell per pixel) and expects each image to equal the reference's
// exactly; returns the reference's hit pixels.
uint64_t expectAllIdentical(const PreparedVolume& pv, const FrameSettings& s, const std::string& what) {
    Frame ref = pv.renderCpu(kReferenceRenderer, s);
    for (RendererKind k : kAllRenderers) {
        if (!isExact(k) || (needsOracleHints(k) && s.render.alpha < 1.0f)) continue;
        Frame f = pv.renderCpu(k, s);
        EXPECT_EQ(f.hitPixels, ref.hitPixels) << what << " " << rendererName(k);
        EXPECT_TRUE(f.rgba == ref.rgba) << what << ": " << rendererName(k) << " differs from reference";
        EXPECT_EQ(f.counters.capHits(), 0u) << what << " " << rendererName(k);
    }
    return ref.hitPixels;
}

}  // namespace

TEST(Render, EmbeddedSceneAllRenderersIdentical) {
    auto v = std::make_shared<HostVolume>(makeMarschnerLobb(41));
    for (int L = kMinMacroLevels; L <= kMaxMacroLevels; ++L) {
        auto pv = PreparedVolume::create(v, L);
        for (float angle : {0.0f, 33.0f, 90.0f, 211.0f})
            EXPECT_GT(expectAllIdentical(*pv, smallFrame(kMarschnerLobbIso, angle), "ML L=" + std::to_string(L)), 0u);
    }
}

TEST(Render, TransparentAndLinearModesIdentical) {
    auto v = std::make_shared<HostVolume>(makeMarschnerLobb(41));
    auto pv = PreparedVolume::create(v, 2);
    EXPECT_GT(expectAllIdentical(*pv, smallFrame(0.5f, 20.0f, 0.3f), "transparent"), 0u);
    EXPECT_GT(expectAllIdentical(*pv, smallFrame(0.5f, 20.0f, 1.0f, IsoTest::Linear), "linear"), 0u);
    EXPECT_GT(expectAllIdentical(*pv, smallFrame(0.5f, 20.0f, 0.4f, IsoTest::Linear), "transparent linear"), 0u);
}

TEST(Render, RandomVolumesNonPowerOfTwoDims) {
    int n = 0;
    for (Int3 dims : {Int3{19, 7, 33}, Int3{40, 41, 9}, Int3{2, 2, 2}, Int3{65, 3, 17}})
        for (bool smooth : {true, false}) {
            auto v = randomVolume(dims, 100u + n++, smooth);
            for (int L = kMinMacroLevels; L <= kMaxMacroLevels; ++L) {
                auto pv = PreparedVolume::create(v, L);
                for (float angle : {0.0f, 45.0f, 137.0f})
                    expectAllIdentical(*pv, smallFrame(smooth ? 150.0f : 128.0f, angle, smooth ? 1.0f : 0.5f),
                                       "random " + std::to_string(dims.x) + "x" + std::to_string(dims.y) + "x" +
                                           std::to_string(dims.z) + " L=" + std::to_string(L));
            }
        }
}

TEST(Render, TestDataBucky) {
    auto v = std::make_shared<HostVolume>(loadVolume(oct::repositoryRoot() + "/tests/data/bucky.nrrd"));
    for (int L = kMinMacroLevels; L <= kMaxMacroLevels; ++L) {
        auto pv = PreparedVolume::create(v, L);
        EXPECT_GT(expectAllIdentical(*pv, smallFrame(128, 30), "bucky L=" + std::to_string(L)), 0u);
    }
}

TEST(Render, SharedDataAllRenderersIdentical) {
    const std::string dir = dataDirectory();
    auto sets = loadSharedDatasets(dir);
    if (sets.empty()) GTEST_SKIP() << dir << " not found: skipping the real-volume tests";
    for (const auto& [d, v] : sets) {
        auto pv = PreparedVolume::create(v, 3);
        for (float angle : {0.0f, 120.0f})
            EXPECT_GT(expectAllIdentical(*pv, smallFrame(d.iso, angle), std::string(d.file) + " iso " +
                                                                          std::to_string(d.iso)),
                      0u)
                << d.file << ": empty image at the suggested isovalue";
    }
}
