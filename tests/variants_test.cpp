// The equivalence proof of the four octree traversals (issue 3): ray by ray,
// each enters exactly the non-empty macro cells the reference enters, in the
// same order, and gives the same colour; no ray reaches the iteration cap.
#include "harness/scenes.h"
#include "harness/check/verify.h"
#include "tests/shared_data.h"

#include <gtest/gtest.h>

#include <random>

using namespace oct;

namespace {

void expectEquivalent(const std::shared_ptr<HostVolume>& v, int L, float iso, uint64_t rays, float alpha,
                      const std::string& what) {
    auto pv = PreparedVolume::create(v, L);
    VerifyOptions o;
    o.rays = rays;
    o.seed = 42 + uint64_t(L);
    o.params.iso = iso;
    o.params.alpha = alpha;
    VerifyReport r = verifyRays(*pv, o);
    for (const VariantReport& vr : r.variants) {
        EXPECT_EQ(vr.sequenceMismatches, 0u) << what << " L=" << L << " " << rendererName(vr.kind);
        EXPECT_EQ(vr.colorMismatches, 0u) << what << " L=" << L << " " << rendererName(vr.kind);
        EXPECT_EQ(vr.capHits, 0u) << what << " L=" << L << " " << rendererName(vr.kind);
    }
    for (const std::string& e : r.examples) ADD_FAILURE() << what << " L=" << L << ": " << e;
    // The rays must exercise the traversal, not just miss the volume.
    EXPECT_GT(r.macroCellsEntered, rays / 4) << what << " L=" << L;
}

std::shared_ptr<HostVolume> blobVolume(Int3 dims, uint32_t seed, float density) {
    auto v = std::make_shared<HostVolume>();
    v->dims[0] = dims.x, v->dims[1] = dims.y, v->dims[2] = dims.z;
    v->type = VoxelType::U8;
    v->spacing[0] = 1.0, v->spacing[1] = 1.3, v->spacing[2] = 0.6;
    v->source = "blobs";
    v->data.assign(v->byteSize(), 0);
    std::mt19937 rng(seed);
    // Sparse random blobs: lots of empty macro cells next to full ones.
    int blobs = std::max(1, int(density * dims.x * dims.y * dims.z / 64));
    for (int b = 0; b < blobs; ++b) {
        Int3 c{int(rng() % dims.x), int(rng() % dims.y), int(rng() % dims.z)};
        int r = 1 + int(rng() % 3);
        for (int z = std::max(0, c.z - r); z <= std::min(dims.z - 1, c.z + r); ++z)
            for (int y = std::max(0, c.y - r); y <= std::min(dims.y - 1, c.y + r); ++y)
                for (int x = std::max(0, c.x - r); x <= std::min(dims.x - 1, c.x + r); ++x)
                    v->data[(std::size_t(z) * dims.y + y) * dims.x + x] = uint8_t(100 + rng() % 156);
    }
    return v;
}

}  // namespace

TEST(Variants, StackBytesAreTheThesisFigures) {
    // 3.2.1 at 10 levels: 108 B, 45 B, 5 B and none.
    EXPECT_EQ(stackBytes(kRendererOf<FullStackTraversal>, 10), 108u);
    EXPECT_EQ(stackBytes(kRendererOf<ParentStoreTraversal>, 10), 45u);
    EXPECT_EQ(stackBytes(kRendererOf<SkipStoreTraversal>, 10), 5u);
    EXPECT_EQ(stackBytes(kRendererOf<StacklessTraversal>, 10), 0u);
    EXPECT_EQ(stackBytes(kRendererOf<FullStackTraversal>, 5), 48u);
    EXPECT_EQ(stackBytes(kRendererOf<SkipStoreTraversal>, 5), 2u);
}

TEST(Variants, BuckyEveryMacroSize100kRays) {
    auto v = std::make_shared<HostVolume>(loadVolume(oct::repositoryRoot() + "/tests/data/bucky.nrrd"));
    for (int L = kMinMacroLevels; L <= kMaxMacroLevels; ++L) expectEquivalent(v, L, 128, 30000, 0.001f, "bucky");
    expectEquivalent(v, 2, 128, 20000, 1.0f, "bucky opaque");
}

TEST(Variants, RandomSparseVolumesNonPowerOfTwo) {
    uint32_t seed = 7;
    for (Int3 dims : {Int3{37, 21, 50}, Int3{64, 65, 9}, Int3{3, 90, 17}})
        for (int L = kMinMacroLevels; L <= kMaxMacroLevels; ++L)
            expectEquivalent(blobVolume(dims, seed++, 0.15f), L, 120, 6000, 0.001f, "blobs");
}

TEST(Variants, EmbeddedScene) {
    auto v = std::make_shared<HostVolume>(makeMarschnerLobb(41));
    for (int L = kMinMacroLevels; L <= kMaxMacroLevels; ++L)
        expectEquivalent(v, L, kMarschnerLobbIso, 8000, 0.001f, "marschner-lobb");
}

TEST(Variants, DeepestTree1024WideSparseVolume) {
    // Side 1024 with 2-level macro cells: the full 10-level tree of 3.2.1.
    auto v = blobVolume({1024, 24, 20}, 99, 0.05f);
    auto pv = PreparedVolume::create(v, 2);
    ASSERT_EQ(pv->layout().depth, kMaxTreeDepth);
    expectEquivalent(v, 2, 120, 20000, 0.001f, "deep");
    expectEquivalent(v, 3, 120, 10000, 0.001f, "deep");
}

TEST(Variants, SharedDataEveryVolume) {
    const std::string dir = dataDirectory();
    auto sets = loadSharedDatasets(dir);
    if (sets.empty()) GTEST_SKIP() << dir << " not found: skipping the real-volume tests";
    for (const auto& [d, v] : sets)  // a macro-cell size per volume, 2..5
        expectEquivalent(v, 2 + int(std::string(d.file).size() % 4), d.iso, 4000, 0.001f, d.file);
}

TEST(Variants, ThesisThresholdStacklessLosesSurfaceButStops) {
    // 5.4.2: the thesis' kernel skips children near mid-planes to escape its
    // infinite cycle, and so loses macro cells (figures 5.3, 5.4). The option
    // renderer stackless-thesis exists to measure that; every ray still ends
    // (the cap counts cycles), and its mismatches do not fail verification.
    auto v = std::make_shared<HostVolume>(loadVolume(oct::repositoryRoot() + "/tests/data/bucky.nrrd"));
    auto pv = PreparedVolume::create(v, 2);
    VerifyOptions o;
    o.rays = 20000;
    o.params.iso = 128;
    o.params.alpha = 1.0f;
    o.params.stacklessThreshold = 0.05f;
    o.kinds = {kRendererOf<StacklessThesisTraversal>};
    VerifyReport r = verifyRays(*pv, o);
    ASSERT_EQ(r.variants.size(), 1u);
    EXPECT_GT(r.variants[0].colorMismatches, 0u);
    EXPECT_LT(r.variants[0].colorMismatches, r.hitRays / 2);
    EXPECT_TRUE(r.clean());
    // The exact stackless kernel ignores the threshold.
    o.kinds = {kRendererOf<StacklessTraversal>};
    VerifyReport exact = verifyRays(*pv, o);
    EXPECT_EQ(exact.variants[0].colorMismatches + exact.variants[0].sequenceMismatches, 0u);
}
