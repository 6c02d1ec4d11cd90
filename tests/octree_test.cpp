// The implicit min/max octree (thesis 3.2, 5.2, 5.3).
#include "core/octree_build.h"
#include "core/volume.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <set>
#include <vector>

using namespace oct;

TEST(OctreeLayout, FootprintFormulaOfThesis52) {
    // 5.2: an 8-bit 1024^3 dataset with 3-level macro cells: 38,347,922 bytes.
    OctreeLayout l;
    ASSERT_TRUE(makeOctreeLayout({1024, 1024, 1024}, 3, l));
    EXPECT_EQ(l.side, 1024);
    EXPECT_EQ(l.macroSize, 4);
    EXPECT_EQ(l.depth, 9);
    EXPECT_EQ(octreeFootprintBytes(l, 1), 38347922u);
    // "If we reduce macro cells size by one level the size of the tree will
    // jump cca eight times up to approximately 290 MB."
    ASSERT_TRUE(makeOctreeLayout({1024, 1024, 1024}, 2, l));
    EXPECT_EQ(octreeFootprintBytes(l, 1), 2 * ((uint64_t(1) << 30) - 1) / 7);
    EXPECT_NEAR(double(octreeFootprintBytes(l, 1)) / (1 << 20), 292.6, 0.1);
}

TEST(OctreeLayout, SideAndDepthFollowTheLargestDimension) {
    OctreeLayout l;
    ASSERT_TRUE(makeOctreeLayout({103, 94, 161}, 2, l));  // tooth
    EXPECT_EQ(l.side, 256);
    EXPECT_EQ(l.macroSize, 2);
    EXPECT_EQ(l.depth, 8);
    EXPECT_EQ(l.leaves.x, 51);  // ceil(102 / 2)
    EXPECT_EQ(l.leaves.z, 80);
    ASSERT_TRUE(makeOctreeLayout({3, 3, 3}, 5, l));  // smaller than one macro cell
    EXPECT_EQ(l.side, 16);
    EXPECT_EQ(l.depth, 1);
    EXPECT_FALSE(makeOctreeLayout({1, 8, 8}, 3, l));
    EXPECT_FALSE(makeOctreeLayout({8, 8, 8}, 1, l));
    EXPECT_FALSE(makeOctreeLayout({8, 8, 8}, 6, l));
}

TEST(OctreeLayout, LinearAnd2DIndicesAreBijective) {
    for (int L = kMinMacroLevels; L <= kMaxMacroLevels; ++L) {
        OctreeLayout l;
        ASSERT_TRUE(makeOctreeLayout({70, 33, 9}, L, l));
        std::vector<char> seen(l.nodeCount(), 0);
        std::set<std::pair<uint32_t, uint32_t>> seen2D;
        for (int level = 0; level < l.depth; ++level) {
            int s = 1 << level;
            for (int z = 0; z < s; ++z)
                for (int y = 0; y < s; ++y)
                    for (int x = 0; x < s; ++x) {
                        const uint32_t i = l.linearIndex(level, {x, y, z});
                        ASSERT_LT(i, l.nodeCount());
                        ASSERT_FALSE(seen[i]) << "level " << level;
                        seen[i] = 1;
                        auto p = l.index2D(i);
                        ASSERT_LT(p.x, l.width2D);
                        ASSERT_EQ(l.linearFrom2D(p), i);
                        ASSERT_TRUE(seen2D.insert({p.x, p.y}).second);
                    }
        }
        EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](char c) { return c; }));
        // k = the smallest power of two >= ceil(sqrt(node count)).
        uint64_t k = l.width2D;
        EXPECT_GE(k * k, l.nodeCount());
        EXPECT_TRUE(k == 1 || (k / 2) * (k / 2) < l.nodeCount());
        EXPECT_EQ(uint64_t(1) << l.width2DLog2, k);
    }
}

// The 32-bit shift forms against the textbook formulas (5.2.1), at every
// level a tree can have and for the deepest tree's extreme coordinates.
TEST(OctreeLayout, IndicesEqualTheFormulas) {
    for (int level = 0; level <= kMaxTreeDepth; ++level)
        EXPECT_EQ(uint64_t(OctreeLayout::levelOffset(level)), ((uint64_t(1) << (3 * level)) - 1) / 7) << level;
    OctreeLayout l;
    ASSERT_TRUE(makeOctreeLayout({1025, 1025, 1025}, 3, l));  // 1024 cells, M = 4: 9 levels
    for (int level = 0; level < l.depth; ++level) {
        const int s = 1 << level;
        for (Int3 c : {Int3{0, 0, 0}, Int3{s - 1, s - 1, s - 1}, Int3{s / 2, 0, s - 1}, Int3{1 % s, s - 1, 0}}) {
            const uint64_t i = ((uint64_t(OctreeLayout::levelOffset(level)) + uint64_t(c.z) * uint64_t(s) * s) +
                                uint64_t(c.y) * uint64_t(s)) + uint64_t(c.x);
            ASSERT_EQ(uint64_t(l.linearIndex(level, c)), i) << level;
            const auto p = l.index2D(uint32_t(i));
            EXPECT_EQ(uint64_t(p.x), i % l.width2D);
            EXPECT_EQ(uint64_t(p.y), i / l.width2D);
        }
    }
}

template <typename V>
void checkBrackets(Int3 dims, uint32_t seed) {
    std::mt19937 rng(seed);
    std::vector<V> data(std::size_t(dims.x) * dims.y * dims.z);
    std::uniform_int_distribution<int> dist(0, 1000);
    for (auto& v : data) v = V(dist(rng) - (std::is_signed<V>::value ? 500 : 0));
    VolumeView<V> vol;
    vol.data = data.data();
    vol.dims = dims;
    for (int L = kMinMacroLevels; L <= kMaxMacroLevels; ++L) {
        OctreeLayout l;
        ASSERT_TRUE(makeOctreeLayout(dims, L, l));
        HostOctree<V> tree(vol, l);
        OctreeView<V> t = tree.view();
        // Every cell's 8 corners lie inside the range of every node above it.
        for (int z = 0; z < dims.z - 1; ++z)
            for (int y = 0; y < dims.y - 1; ++y)
                for (int x = 0; x < dims.x - 1; ++x) {
                    CellCorners<float> c = vol.template corners<float>({x, y, z});
                    for (int level = 0; level < l.depth; ++level) {
                        int s = l.nodeSize(level);
                        MinMax<V> n = t.node(level, {x / s, y / s, z / s});
                        for (float v : c.v) {
                            ASSERT_LE(float(n.lo), v) << "L=" << L << " level " << level;
                            ASSERT_GE(float(n.hi), v) << "L=" << L << " level " << level;
                        }
                    }
                }
        // Leaves are tight: exactly the voxels their cells touch, boundary
        // voxels included (5.3); leaves without data are empty.
        int leafLevel = l.depth - 1, side = l.side / l.macroSize;
        for (int z = 0; z < side; ++z)
            for (int y = 0; y < side; ++y)
                for (int x = 0; x < side; ++x) {
                    MinMax<V> n = t.node(leafLevel, {x, y, z});
                    if (x >= l.leaves.x || y >= l.leaves.y || z >= l.leaves.z) {
                        ASSERT_GT(n.lo, n.hi);
                        continue;
                    }
                    V lo = std::numeric_limits<V>::max(), hi = std::numeric_limits<V>::lowest();
                    int m = l.macroSize;
                    for (int k = z * m; k <= std::min(z * m + m, dims.z - 1); ++k)
                        for (int j = y * m; j <= std::min(y * m + m, dims.y - 1); ++j)
                            for (int i = x * m; i <= std::min(x * m + m, dims.x - 1); ++i) {
                                V v = data[(std::size_t(k) * dims.y + j) * dims.x + i];
                                lo = std::min(lo, v);
                                hi = std::max(hi, v);
                            }
                    ASSERT_EQ(n.lo, lo);
                    ASSERT_EQ(n.hi, hi);
                }
        // An isovalue outside the data range passes no node.
        EXPECT_FALSE(t.mayContain(0, {0, 0, 0}, 1e9f));
    }
}

TEST(MinMaxOctree, BracketsEveryCellRandomVolumes) {
    checkBrackets<uint8_t>({2, 2, 2}, 1);
    checkBrackets<uint8_t>({5, 7, 9}, 2);
    checkBrackets<int16_t>({17, 3, 33}, 3);
    checkBrackets<uint16_t>({40, 13, 21}, 4);
    checkBrackets<float>({9, 31, 6}, 5);
}

namespace {

// The empty-cell test of core/render.h on CellVoxels' range against the
// test on the corners converted first (the form it replaced): the same
// outcome for every iso, and as<T>() the converted corners, for T = float
// and double.
template <typename V, typename T, typename Gen>
void checkCellVoxelRange(Gen voxel, int trials, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> isoDist(-40000.0f, 70000.0f);
    for (int n = 0; n < trials; ++n) {
        CellVoxels<V> c;
        for (V& v : c.v) v = voxel(rng);
        T lo = T(float(c.v[0])), hi = lo;
        for (int i = 1; i < 8; ++i) {
            lo = minOf(lo, T(float(c.v[i])));
            hi = maxOf(hi, T(float(c.v[i])));
        }
        const CellCorners<T> k = c.template as<T>();
        for (int i = 0; i < 8; ++i) {
            const T want = T(float(c.v[i]));
            ASSERT_TRUE(k.v[i] == want || (std::isnan(double(k.v[i])) && std::isnan(double(want))));
        }
        const T newLo = T(float(c.lo())), newHi = T(float(c.hi()));
        for (int j = 0; j < 4; ++j) {
            // Random isovalues, and the corners themselves (the boundary cases).
            const T iso = j < 2 ? T(isoDist(rng)) : T(float(c.v[rng() % 8]));
            const bool before = iso < lo || iso > hi;
            const bool after = (iso < newLo) | (iso > newHi);
            ASSERT_EQ(before, after) << "trial " << n << " iso " << double(iso);
        }
    }
}

}  // namespace

TEST(CellVoxels, EmptyTestEqualsTheConvertedCornersTest) {
    auto u8 = [](std::mt19937& r) { return uint8_t(r() % 4 == 0 ? (r() & 1) * 255 : r() % 256); };
    auto i16 = [](std::mt19937& r) {
        return int16_t(r() % 4 == 0 ? ((r() & 1) ? 32767 : -32768) : int(r() % 65536) - 32768);
    };
    auto u16 = [](std::mt19937& r) { return uint16_t(r() % 4 == 0 ? (r() & 1) * 65535 : r() % 65536); };
    auto f32 = [](std::mt19937& r) {
        const float special[] = {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                                 -std::numeric_limits<float>::infinity(), 0.0f, -0.0f,
                                 std::numeric_limits<float>::denorm_min(), 1e30f, -1e30f};
        if (r() % 5 == 0) return special[r() % 8];
        return std::uniform_real_distribution<float>(-1000.0f, 60000.0f)(r);
    };
    checkCellVoxelRange<uint8_t, float>(u8, 20000, 1);
    checkCellVoxelRange<int16_t, float>(i16, 20000, 2);
    checkCellVoxelRange<uint16_t, float>(u16, 20000, 3);
    checkCellVoxelRange<float, float>(f32, 20000, 4);
    checkCellVoxelRange<uint8_t, double>(u8, 5000, 5);
    checkCellVoxelRange<int16_t, double>(i16, 5000, 6);
    checkCellVoxelRange<float, double>(f32, 20000, 7);
}
