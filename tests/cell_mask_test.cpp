// Occupancy masks (issue 31, core/cell_mask.h): the words are the corner and
// leaf tests they stand for, and every renderer decides the same with and
// without them: per ray the same cells whose cubic is built, in the same
// order, the same colour, hit point and counters of those cells; per image
// the same bits, on every voxel type and macro size, the shared volumes too.
#include "core/cell_mask.h"
#include "harness/check/verify.h"
#include "harness/scenes.h"
#include "tests/shared_data.h"
#include "tests/test_volumes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

using namespace oct;
using namespace oct::test;

namespace {

// Records the cells whose cubic is built (N), in order, with their events'
// effect folded into the colour the test compares.
struct NCellObserver : NullObserver {
    std::vector<Int3>* cells = nullptr;
    int masked = 0;
    void cell(Int3 c, bool holds) {
        if (holds) cells->push_back(c);
    }
    void maskedCell(Int3) { ++masked; }
};

// The occupancy tree above the bricks (issue 32's wide): a bit of level k
// >= 1 is set iff some cell under its block has its bit set, counted from the
// cells' bits themselves; the top level is one word.
void expectTreeAboveBricks(const CellMaskView& v, Int3 cells, const std::string& what) {
    ASSERT_EQ(v.dims[v.levels - 1].x * v.dims[v.levels - 1].y * v.dims[v.levels - 1].z, 1) << what;
    for (int k = 1; k < v.levels; ++k) {
        const int side = 1 << (2 * k);  // cells per side of a level-(k-1) node, the blocks of level k's bits
        for (int z = 0; z < v.dims[k].z; ++z)
            for (int y = 0; y < v.dims[k].y; ++y)
                for (int x = 0; x < v.dims[k].x; ++x) {
                    const uint64_t w = v.nodeWord(k, {x, y, z});
                    for (int bit = 0; bit < 64; ++bit) {
                        const Int3 child{4 * x + (bit & 3), 4 * y + ((bit >> 2) & 3), 4 * z + (bit >> 4)};
                        bool any = false;
                        for (int cz = child.z * side; cz < std::min((child.z + 1) * side, cells.z) && !any; ++cz)
                            for (int cy = child.y * side; cy < std::min((child.y + 1) * side, cells.y) && !any; ++cy)
                                for (int cx = child.x * side; cx < std::min((child.x + 1) * side, cells.x) && !any; ++cx) {
                                    const Int3 c{cx, cy, cz};
                                    any = (v.word(v.wordIndex(c)) >> CellMaskView::bitIndex(c)) & 1u;
                                }
                        ASSERT_EQ(((w >> bit) & 1u) != 0, any) << what << " level " << k << " node " << x << " " << y
                                                                << " " << z << " bit " << bit;
                    }
                }
    }
}

template <typename V>
void expectWordsAreTheTests(const PreparedVolume& pv, float iso, const std::string& what) {
    const HostVolume& hv = pv.volume();
    VolumeView<V> vol;
    vol.data = reinterpret_cast<const V*>(hv.data.data());
    vol.dims = {int(hv.dims[0]), int(hv.dims[1]), int(hv.dims[2])};
    const OctreeView<V> tree{pv.layout(), static_cast<const MinMax<V>*>(pv.octreeNodes())};
    const CellMaskBuild m = pv.cellMask(iso);
    const Int3 cells = vol.cells(), b = m.view.bricks;
    ASSERT_EQ(b.x, (cells.x + 3) / 4);
    ASSERT_EQ(m.bytes, cellMaskLevels(cells).totalWords * 8);
    const int shift = pv.layout().macroLevels - 1;
    uint64_t set = 0;
    for (int z = 0; z < b.z * 4; ++z)
        for (int y = 0; y < b.y * 4; ++y)
            for (int x = 0; x < b.x * 4; ++x) {
                const Int3 c{x, y, z};
                const bool bit = (m.view.word(m.view.wordIndex(c)) >> CellMaskView::bitIndex(c)) & 1u;
                bool want = false;
                if (x < cells.x && y < cells.y && z < cells.z)
                    want = holds(tree.node(pv.layout().depth - 1, {x >> shift, y >> shift, z >> shift}), iso) &&
                           cornersHoldIso(vol.cornerVoxels(c), iso);
                ASSERT_EQ(bit, want) << what << " cell " << x << " " << y << " " << z;
                set += bit;
            }
    if (maskDecidesLeaves(pv.layout()))  // the leaf test from the words: any of its cells' bits
        for (int z = 0; z < pv.layout().leaves.z; ++z)
            for (int y = 0; y < pv.layout().leaves.y; ++y)
                for (int x = 0; x < pv.layout().leaves.x; ++x) {
                    const int s = pv.layout().macroSize;
                    bool any = false;
                    for (int k = 0; k < s; ++k)
                        for (int j = 0; j < s; ++j)
                            for (int i = 0; i < s; ++i) {
                                const Int3 c{x * s + i, y * s + j, z * s + k};
                                any = any || ((m.view.word(m.view.wordIndex(c)) >> CellMaskView::bitIndex(c)) & 1u);
                            }
                    ASSERT_EQ(m.view.leafBits({x, y, z}, s) != 0, any) << what << " leaf " << x << " " << y << " " << z;
                }
    expectTreeAboveBricks(m.view, cells, what);
    EXPECT_EQ(pv.cellMask(iso).view.words, m.view.words) << what << ": kept, not rebuilt";
    (void)set;
}

// Every renderer that reads masks, ray by ray: the N cells in order, the
// colour and hit point bit for bit, the counters but for cells stepped and
// leaves (the skipped empty ones). T: float and double rays.
template <typename V, typename T>
void expectSameDecisions(const PreparedVolume& pv, float iso, float alpha, uint64_t rays, const std::string& what) {
    const HostVolume& hv = pv.volume();
    VolumeView<V> vol;
    vol.data = reinterpret_cast<const V*>(hv.data.data());
    vol.dims = {int(hv.dims[0]), int(hv.dims[1]), int(hv.dims[2])};
    vol.spacing = {float(hv.spacing[0]), float(hv.spacing[1]), float(hv.spacing[2])};
    const OctreeView<V> tree{pv.layout(), static_cast<const MinMax<V>*>(pv.octreeNodes())};
    RenderParams plain;
    plain.iso = iso;
    plain.alpha = alpha;
    RenderParams masked = plain;
    masked.cellMask = pv.cellMask(iso).view;
    const Scene<VolumeView<V>, OctreeView<V>> a{vol, tree, Camera{}, plain}, b{vol, tree, Camera{}, masked};
    uint64_t nCells = 0, skipped = 0, fewerSteps = 0, hits = 0;
    for (RendererKind k : kAllRenderers) {
        if (!usesCellMasks(k) || needsCellMasks(k) || needsOracleHints(k)) continue;  // wide: never without
        withTraversal(k, [&](auto t) {
            using Tr = decltype(t);
            for (uint64_t i = 0; i < rays; ++i) {
                const Ray<float> rf = verificationRay(pv, 7, i);
                const Ray<T> r{vcast<T>(rf.o), vcast<T>(rf.d)};
                std::vector<Int3> ca, cb;
                NCellObserver oa, ob;
                oa.cells = &ca;
                ob.cells = &cb;
                const PixelResult<T> pa = oct::traceRay<Tr, T>(a, r, &oa), pb = oct::traceRay<Tr, T>(b, r, &ob);
                const std::string who = what + " " + Tr::kName + " ray " + std::to_string(i);
                ASSERT_EQ(ca.size(), cb.size()) << who;
                for (std::size_t j = 0; j < ca.size(); ++j) ASSERT_EQ(ca[j], cb[j]) << who << " N cell " << j;
                ASSERT_EQ(std::memcmp(&pa.color, &pb.color, sizeof pa.color), 0) << who;
                ASSERT_EQ(pa.hit, pb.hit) << who;
                ASSERT_EQ(std::memcmp(&pa.hitPoint, &pb.hitPoint, sizeof pa.hitPoint), 0) << who;
                ASSERT_EQ(pa.counters.isoTests, pb.counters.isoTests) << who;
                ASSERT_EQ(pb.counters.capHits, pa.counters.capHits) << who;  // 0 but for stackless-thesis's cycles
                ASSERT_EQ(oa.masked, 0) << who;
                ASSERT_LE(pb.counters.cellsStepped, pa.counters.cellsStepped) << who;
                ASSERT_LE(pb.counters.macroCellsEntered, pa.counters.macroCellsEntered) << who;
                nCells += ca.size();
                skipped += uint64_t(ob.masked);
                fewerSteps += pa.counters.cellsStepped - pb.counters.cellsStepped;
                hits += pa.hit;
            }
        });
    }
    // Not vacuous: the rays built cubics, and the masks skipped cells.
    EXPECT_GT(nCells, rays) << what;
    EXPECT_GT(skipped + fewerSteps, 0u) << what;
    (void)hits;
}

template <typename F>
void forVolumes(F&& f) {
    f(blobsU8({37, 21, 50}, 3), 120.0f, "blobs u8");
    f(blobsU8({64, 65, 9}, 4), 120.0f, "blobs u8 flat");
    f(trickyFloat({19, 23, 17}, 5), 2.0f, "float NaN/Inf/-0");
    f(rampI16({21, 18, 13}), 7.0f, "ramp i16");
    f(std::make_shared<HostVolume>(makeMarschnerLobb(41)), kMarschnerLobbIso, "marschner-lobb");
}

}  // namespace

TEST(CellMask, LayoutAndLeafBits) {
    const CellMaskView v{nullptr, {3, 2, 5}};
    EXPECT_EQ(v.wordIndex({0, 0, 0}), 0u);
    EXPECT_EQ(v.wordIndex({4, 0, 0}), 1u);
    EXPECT_EQ(v.wordIndex({0, 4, 0}), 3u);
    EXPECT_EQ(v.wordIndex({11, 7, 19}), uint32_t((4 * 2 + 1) * 3 + 2));
    EXPECT_EQ(CellMaskView::bitIndex({1, 2, 3}), 1 + 8 + 48);
    EXPECT_EQ(cellMaskBricks({5, 4, 1}).x, 2);
    EXPECT_EQ(cellMaskBricks({5, 4, 1}).y, 1);
    EXPECT_EQ(cellMaskWordCount({9, 4, 8}), 6u);
    // A 2-cell leaf's bits within its brick: the 2x2x2 block at its offset.
    const uint64_t all = ~uint64_t(0);
    const CellMaskView w{&all, {1, 1, 1}};
    EXPECT_EQ(w.leafBits({1, 0, 1}, 2), uint64_t(0x330033) << (2 + 32));
    EXPECT_EQ(w.leafBits({0, 0, 0}, 4), all);
}

TEST(CellMask, TreeLevelsAboveTheBricks) {
    // engine's 255 x 255 x 127 cells: 64 x 64 x 32 bricks, then 16 x 16 x 8, 4 x 4 x 2, one word.
    const CellMaskLevels e = cellMaskLevels({255, 255, 127});
    ASSERT_EQ(e.levels, 4);
    EXPECT_EQ(e.dims[1].x, 16);
    EXPECT_EQ(e.dims[1].z, 8);
    EXPECT_EQ(e.dims[2].z, 2);
    EXPECT_EQ(e.offset[1], 64u * 64u * 32u);
    EXPECT_EQ(e.offset[2], 64u * 64u * 32u + 16u * 16u * 8u);
    EXPECT_EQ(e.totalWords, 64u * 64u * 32u + 16u * 16u * 8u + 32u + 1u);
    const CellMaskLevels one = cellMaskLevels({3, 1, 4});  // one brick: it is the top
    EXPECT_EQ(one.levels, 1);
    EXPECT_EQ(one.totalWords, 1u);
    // The largest tree (8192 cells a side) ends in one word within the levels' bound.
    const CellMaskLevels big = cellMaskLevels({8192, 8192, 8192});
    EXPECT_EQ(big.levels, kMaxMaskLevels);
    EXPECT_EQ(big.dims[big.levels - 1].x * big.dims[big.levels - 1].y * big.dims[big.levels - 1].z, 1);
}

TEST(CellMask, CornerPredicateMatchesTheFloatComparisons) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    CellVoxels<float> v{{1, 2, 3, 4, 5, 6, 7, 8}};
    EXPECT_TRUE(cornersHoldIso(v, 1.0f));
    EXPECT_TRUE(cornersHoldIso(v, 8.0f));
    EXPECT_FALSE(cornersHoldIso(v, 8.5f));
    EXPECT_FALSE(cornersHoldIso(v, 0.5f));
    EXPECT_TRUE(cornersHoldIso(v, nan));  // no comparison is true: the cubic decides
    CellVoxels<float> z{{-0.0f, 0.0f, -0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 0.0f}};
    EXPECT_TRUE(cornersHoldIso(z, 0.0f));
    EXPECT_TRUE(cornersHoldIso(z, -0.0f));
    CellVoxels<uint8_t> u{{3, 3, 3, 3, 3, 3, 3, 3}};
    EXPECT_TRUE(cornersHoldIso(u, 3.0f));
    EXPECT_FALSE(cornersHoldIso(u, 3.0001f));
}

TEST(CellMask, WordsAreTheLeafAndCornerTests) {
    forVolumes([](const std::shared_ptr<HostVolume>& v, float iso, const std::string& what) {
        for (int L = kMinMacroLevels; L <= kMaxMacroLevels; ++L) {
            auto pv = PreparedVolume::create(v, L);
            withVoxelType(v->type, [&](auto tag) {
                expectWordsAreTheTests<decltype(tag)>(*pv, iso, what + " L" + std::to_string(L));
                expectWordsAreTheTests<decltype(tag)>(*pv, iso + 1.0f, what + " L" + std::to_string(L) + " iso+1");
            });
        }
    });
}

TEST(CellMask, EveryRendererSameDecisionsRayByRay) {
    forVolumes([](const std::shared_ptr<HostVolume>& v, float iso, const std::string& what) {
        for (int L = kMinMacroLevels; L <= kMaxMacroLevels; ++L) {
            auto pv = PreparedVolume::create(v, L);
            const std::string w = what + " L" + std::to_string(L);
            withVoxelType(v->type, [&](auto tag) {
                using V = decltype(tag);
                expectSameDecisions<V, float>(*pv, iso, 0.001f, 600, w + " transparent");
                expectSameDecisions<V, float>(*pv, iso, 1.0f, 300, w + " opaque");
                if (L == 3) expectSameDecisions<V, double>(*pv, iso, 0.001f, 200, w + " double");
            });
        }
    });
}

// Whole images through renderCpu, the path render, run and the bench take:
// every renderer (the oracle and the cooperative mode too), bit for bit.
TEST(CellMask, ImagesBitIdenticalEveryRenderer) {
    forVolumes([](const std::shared_ptr<HostVolume>& v, float iso, const std::string& what) {
        auto pv = PreparedVolume::create(v, 3);
        for (float alpha : {1.0f, 0.3f}) {
            FrameSettings s;
            s.width = s.height = 48;
            s.camera.angleDeg = 35;
            s.camera.elevationDeg = 20;
            s.render.iso = iso;
            s.render.alpha = alpha;
            FrameSettings m = s;
            m.render.cellMasks = true;
            for (RendererKind k : kAllRenderers) {
                if (needsOracleHints(k) && alpha < 1.0f) continue;
                const Frame a = pv->renderCpu(k, s), b = pv->renderCpu(k, m);
                EXPECT_EQ(a.rgba, b.rgba) << what << " " << rendererName(k) << " alpha " << alpha;
                EXPECT_EQ(a.counters.sum[RayCounterIndex::isoTests], b.counters.sum[RayCounterIndex::isoTests])
                    << what << " " << rendererName(k);
                if (!usesCellMasks(k)) {
                    EXPECT_EQ(a.counters.sum, b.counters.sum) << rendererName(k) << " reads no masks";
                }
            }
            if (alpha == 1.0f) {
                m.launch.coopBudget = s.launch.coopBudget = 2;
                for (RendererKind k : kAllRenderers) {
                    if (!isCooperative(k)) continue;
                    EXPECT_EQ(pv->renderCpu(k, s).rgba, pv->renderCpu(k, m).rgba) << what << " coop " << rendererName(k);
                }
            }
        }
    });
}

TEST(CellMask, SharedDataEveryVolume) {
    const std::string dir = dataDirectory();
    auto sets = loadSharedDatasets(dir);
    if (sets.empty()) GTEST_SKIP() << dir << " not found: skipping the real-volume tests";
    for (const auto& [d, v] : sets) {
        const int L = 2 + int(std::string(d.file).size() % 4);
        auto pv = PreparedVolume::create(v, L);
        withVoxelType(v->type, [&](auto tag) {
            expectSameDecisions<decltype(tag), float>(*pv, d.iso, 0.001f, 300, std::string(d.file) + " L" + std::to_string(L));
        });
        FrameSettings s;
        s.width = s.height = 64;
        s.render.iso = d.iso;
        FrameSettings m = s;
        m.render.cellMasks = true;
        for (RendererKind k : kAllRenderers)
            EXPECT_EQ(pv->renderCpu(k, s).rgba, pv->renderCpu(k, m).rgba) << d.file << " " << rendererName(k);
    }
}
