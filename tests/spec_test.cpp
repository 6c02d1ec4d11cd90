// Kernel specialisation (core/spec.h, issue 10): the choice follows the
// scene, every specialised kernel gives the generic kernel's image bit for
// bit, and a spec without counters counts nothing.
#include "core/octree_build.h"
#include "core/scene.h"
#include "core/spec.h"
#include "harness/cpu/cpu_render.h"
#include "harness/scenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

using namespace oct;

namespace {

// A blob with noise, of voxel type `type` (u8 or i16 values alike), dims
// chosen by the test so the tree depth lands in a given spec bucket.
std::shared_ptr<HostVolume> blobVolume(Int3 dims, VoxelType type, uint32_t seed) {
    auto v = std::make_shared<HostVolume>();
    v->dims[0] = dims.x, v->dims[1] = dims.y, v->dims[2] = dims.z;
    v->type = type;
    v->spacing[0] = 1.0, v->spacing[1] = 0.8, v->spacing[2] = 1.5;
    v->source = "blob";
    v->data.resize(v->byteSize());
    std::mt19937 rng(seed);
    for (int z = 0; z < dims.z; ++z)
        for (int y = 0; y < dims.y; ++y)
            for (int x = 0; x < dims.x; ++x) {
                const float dx = float(x) / float(dims.x) - 0.5f, dy = float(y) / float(dims.y) - 0.45f,
                            dz = float(z) / float(dims.z) - 0.5f;
                const float r = std::sqrt(dx * dx + dy * dy + dz * dz);
                const int val = std::clamp(int(255.0f - 600.0f * r) + int(rng() % 50), 0, 255);
                const std::size_t i = (std::size_t(z) * dims.y + y) * dims.x + x;
                if (type == VoxelType::U8) {
                    v->data[i] = uint8_t(val);
                } else {
                    const int16_t s = int16_t(val * 8 - 900);
                    std::memcpy(&v->data[i * 2], &s, 2);
                }
            }
    return v;
}

FrameSettings frame(float iso, float alpha, IsoTest test, KernelRequest k) {
    FrameSettings s;
    s.width = 48;
    s.height = 40;
    s.camera.angleDeg = 33.0f;
    s.camera.elevationDeg = 21.0f;
    s.render.iso = iso;
    s.render.alpha = alpha;
    s.render.isoTest = test;
    s.kernel = k;
    s.threads = 2;
    return s;
}

}  // namespace

TEST(Spec, ChoiceFollowsTheScene) {
    SpecScene s{VoxelType::U8, 7, 1.0f, IsoTest::Exact, false, ""};
    KernelChoice c = chooseKernel(s, KernelRequest::Auto);
    EXPECT_TRUE(c.specialised);
    EXPECT_EQ(c.name, "opaque-exact-d7-nocount");
    EXPECT_EQ(c.leftOut.size(), 6u);
    EXPECT_FALSE(chooseKernel(s, KernelRequest::Generic).specialised);
    EXPECT_EQ(chooseKernel(s, KernelRequest::Generic).name, "generic");

    s.depth = 8;
    EXPECT_EQ(chooseKernel(s, KernelRequest::Auto).key.maxDepth, 9);
    s.depth = 10;  // deeper than the curated stacks
    c = chooseKernel(s, KernelRequest::Auto);
    EXPECT_FALSE(c.specialised);
    EXPECT_NE(c.reason.find("10 levels"), std::string::npos) << c.reason;

    s.depth = 7;
    s.type = VoxelType::F32;
    EXPECT_FALSE(chooseKernel(s, KernelRequest::Auto).specialised);
    s.type = VoxelType::I16;
    s.alpha = 0.5f;
    s.isoTest = IsoTest::Linear;  // transparent + linear: not curated
    c = chooseKernel(s, KernelRequest::Auto);
    EXPECT_FALSE(c.specialised);
    EXPECT_NE(c.reason.find("transparent-linear"), std::string::npos) << c.reason;
    s.isoTest = IsoTest::Exact;
    EXPECT_EQ(chooseKernel(s, KernelRequest::Auto).name, "transparent-exact-d7-nocount");
    s.alpha = 1.0f;
    s.lit = false;  // flat: curated for opaque exact only
    EXPECT_EQ(chooseKernel(s, KernelRequest::Auto).name, "opaque-exact-d7-flat-nocount");
    s.isoTest = IsoTest::Linear;
    c = chooseKernel(s, KernelRequest::Auto);
    EXPECT_FALSE(c.specialised);
    EXPECT_NE(c.reason.find("opaque-linear-d7-flat"), std::string::npos) << c.reason;
    s.extraReason = "placement global-linear runs the generic kernel";
    EXPECT_EQ(chooseKernel(s, KernelRequest::Auto).reason, s.extraReason);
}

// Every curated spec the dispatcher can name exists in the set.
TEST(Spec, EveryChosenSpecIsCompiled) {
    for (VoxelType t : {VoxelType::U8, VoxelType::I16})
        for (int depth = 1; depth <= kMaxTreeDepth; ++depth)
            for (float alpha : {1.0f, 0.4f})
                for (IsoTest test : {IsoTest::Exact, IsoTest::Linear})
                    for (bool count : {false, true})
                      for (bool lit : {true, false}) {
                        KernelChoice c =
                            chooseKernel({t, depth, alpha, test, count, "", false, lit}, KernelRequest::Auto);
                        if (!c.specialised) continue;
                        EXPECT_GE(c.key.maxDepth, depth);
                        EXPECT_TRUE(count ? withCuratedSpec<true>(c.key, [](auto) {})
                                          : withCuratedSpec<false>(c.key, [](auto) {}))
                            << c.name;
                    }
}

// The specialised kernel's image equals the generic kernel's, bit for bit,
// for every renderer, both specialised voxel types, both depth buckets,
// opaque and transparent, exact and linear; the counters too.
TEST(Spec, SpecialisedImagesEqualGeneric) {
    struct Case {
        Int3 dims;
        int levels;
        int depthBucket;
    };
    // 40^3 at L2 is depth 6 (bucket 7); 70x40x44 at L2: side 128, depth 7;
    // 130x20x24 at L2: side 256, depth 8 (bucket 9).
    const Case cases[] = {{{40, 40, 40}, 2, 7}, {{70, 40, 44}, 2, 7}, {{130, 20, 24}, 2, 9}};
    int specialised = 0;
    for (const Case& cs : cases)
        for (VoxelType type : {VoxelType::U8, VoxelType::I16}) {
            auto v = blobVolume(cs.dims, type, 7u + uint32_t(cs.dims.x));
            auto pv = PreparedVolume::create(v, cs.levels);
            const float iso = type == VoxelType::U8 ? 150.0f : 150.0f * 8 - 900;
            for (float alpha : {1.0f, 0.35f})
                for (IsoTest test : {IsoTest::Exact, IsoTest::Linear}) {
                    for (RendererKind k : kAllRenderers) {
                        if (needsOracleHints(k) && alpha < 1.0f) continue;
                        const Frame g = pv->renderCpu(k, frame(iso, alpha, test, KernelRequest::Generic));
                        const Frame a = pv->renderCpu(k, frame(iso, alpha, test, KernelRequest::Auto));
                        const std::string what = std::string(rendererName(k)) + " " + voxelTypeName(type) + " " +
                                                 a.kernel.name + " depth " + std::to_string(pv->layout().depth);
                        EXPECT_FALSE(g.kernel.specialised);
                        const bool curated = !(alpha < 1.0f && test == IsoTest::Linear);
                        EXPECT_EQ(a.kernel.specialised, curated) << what;
                        if (a.kernel.specialised) {
                            EXPECT_EQ(a.kernel.key.maxDepth, cs.depthBucket) << what;
                            ++specialised;
                        }
                        EXPECT_GT(g.hitPixels, 0u) << what;
                        EXPECT_TRUE(a.rgba == g.rgba) << what << ": specialised image differs from generic";
                        EXPECT_EQ(a.counters.sum, g.counters.sum) << what;
                        EXPECT_EQ(a.counters.deepestStack, g.counters.deepestStack) << what;
                    }
                }
        }
    EXPECT_GT(specialised, 100);
}

// A spec without counters traces the same ray and reports no counts; the
// CPU frames always count, so this instantiates the GPU's timed spec here.
TEST(Spec, NoCountSpecCountsNothing) {
    auto v = blobVolume({40, 40, 40}, VoxelType::U8, 3);
    auto pv = PreparedVolume::create(v, 3);
    const Frame counted = pv->renderCpu(kReferenceRenderer, frame(150.0f, 1.0f, IsoTest::Exact, KernelRequest::Auto));
    ASSERT_GT(counted.counters.sum[RayCounterIndex::cellsStepped], 0u);

    VolumeView<uint8_t> view;
    view.data = reinterpret_cast<const uint8_t*>(v->data.data());
    view.dims = {40, 40, 40};
    view.spacing = {1.0f, 0.8f, 1.5f};
    HostOctree<uint8_t> tree(view, pv->layout());
    const FrameSettings s = frame(150.0f, 1.0f, IsoTest::Exact, KernelRequest::Auto);
    auto counting = makeScene<KernelSpec<Compositing::Opaque, IsoChoice::Exact, 7, true>>(
        view, tree.view(), s.camera, s.width, s.height, s.render);
    auto silent = makeScene<KernelSpec<Compositing::Opaque, IsoChoice::Exact, 7, false>>(
        view, tree.view(), s.camera, s.width, s.height, s.render);
    uint64_t steps = 0;
    for (int y = 0; y < s.height; ++y)
        for (int x = 0; x < s.width; ++x) {
            PixelResult<float> a = renderPixel<FullStackTraversal, float>(counting, x, y);
            PixelResult<float> b = renderPixel<FullStackTraversal, float>(silent, x, y);
            ASSERT_EQ(a.hit, b.hit);
            ASSERT_EQ(std::memcmp(&a.color, &b.color, sizeof a.color), 0);
            steps += a.counters.cellsStepped;
            b.counters.forEach([&](int, uint32_t n) { EXPECT_EQ(n, 0u); });
        }
    EXPECT_EQ(steps, counted.counters.sum[RayCounterIndex::cellsStepped]);
}

// The top tree levels from a pre-filled copy (the GPU's shared memory,
// thesis 5.4.1): the cache holds the tree's own nodes in linear order, and
// the specialised kernels that read it give the generic image.
TEST(Spec, TopCacheHoldsTheTreesTopLevels) {
    for (int depth : {1, 2, 3, 7}) {
        OctreeLayout l;
        l.depth = depth;
        EXPECT_EQ(cachedTopNodeCount(l), depth >= 3 ? kCachedTopNodes : int(OctreeLayout::levelOffset(depth)));
    }
    OctreeLayout l;
    l.depth = 5;
    for (int i = 0; i < kCachedTopNodes; ++i) {
        int level;
        Int3 c;
        cachedTopNode(i, level, c);
        EXPECT_EQ(l.linearIndex(level, c), uint64_t(i)) << i;
    }
    auto v = blobVolume({70, 40, 44}, VoxelType::I16, 11);
    for (int levels : {2, 3, 5}) {
        auto pv = PreparedVolume::create(v, levels);
        for (RendererKind k : kAllRenderers) {
            FrameSettings s = frame(150.0f * 8 - 900, 1.0f, IsoTest::Exact, KernelRequest::Generic);
            const Frame g = pv->renderCpu(k, s);
            s.kernel = KernelRequest::Auto;
            s.launch.treeCache = true;
            const Frame c = pv->renderCpu(k, s);
            EXPECT_TRUE(c.kernel.key.topCache) << c.kernel.name;
            EXPECT_TRUE(c.rgba == g.rgba) << rendererName(k) << " L" << levels << ": the tree cache changed the image";
            EXPECT_EQ(c.counters.sum, g.counters.sum) << rendererName(k);
        }
    }
}

// Flat shading (ShadingParams::lit false, `--shading flat`): the specialised
// kernel that reads no gradient gives the generic kernel's flat image bit for
// bit, hits the same pixels as the lit image, and every opaque hit takes the
// surface colour exactly.
TEST(Spec, FlatShadingLeavesOutTheGradient) {
    auto v = blobVolume({70, 40, 44}, VoxelType::U8, 5);
    auto pv = PreparedVolume::create(v, 3);
    for (RendererKind k : kAllRenderers) {
        FrameSettings s = frame(150.0f, 1.0f, IsoTest::Exact, KernelRequest::Generic);
        const Frame lit = pv->renderCpu(k, s);
        s.render.shading.lit = false;
        const Frame g = pv->renderCpu(k, s);
        s.kernel = KernelRequest::Auto;
        const Frame a = pv->renderCpu(k, s);
        const std::string what = std::string(rendererName(k)) + " " + a.kernel.name;
        EXPECT_TRUE(a.kernel.specialised) << what;
        EXPECT_EQ(a.kernel.key.shading, ShadeChoice::Flat) << what;
        EXPECT_TRUE(a.rgba == g.rgba) << what << ": specialised flat image differs from generic";
        EXPECT_EQ(a.counters.sum, g.counters.sum) << what;
        ASSERT_GT(g.hitPixels, 0u) << what;
        EXPECT_EQ(g.hitPixels, lit.hitPixels) << what;
        const Vec3<float> c = s.render.shading.color;
        int differs = 0;
        for (std::size_t i = 0; i + 3 < g.rgba.size(); i += 4) {
            const float* p = &g.rgba[i];
            if (p[3] == 0.0f) continue;
            EXPECT_TRUE(p[0] == c.x && p[1] == c.y && p[2] == c.z && p[3] == 1.0f) << what << " pixel " << i / 4;
            differs += !(p[0] == lit.rgba[i]);
        }
        EXPECT_GT(differs, 0) << what << ": the flat image should not be the lit one";
    }
}
