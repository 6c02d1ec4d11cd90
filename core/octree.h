// Implicit full min/max octree with macro cells (thesis 3.2, 5.2, 5.3).
//
// The tree is a full octree over a cube of `side` cells, side = the smallest
// power of two >= the largest volume dimension. Its leaves are macro cells of
// `macroLevels` levels, i.e. cubes of M = 2^(macroLevels-1) trilinear cells
// (5.2: "2^(macro cell levels - 1)"). Level 0 is the root; the leaves are
// level depth-1. Node addresses are implicit (5.2.1): a linear index = level
// offset (8^level - 1)/7 + level index (z*s + y)*s + x, optionally remapped
// to a 2D texture of width k (the power of two >= ceil(sqrt(node count))).
#pragma once

#include "core/math.h"

#include <cstdint>
#include <limits>

namespace oct {

constexpr int kMinMacroLevels = 2;
constexpr int kMaxMacroLevels = 5;
// 3.2.1: 1024 voxels per axis with 2-level macro cells give at most 10
// levels, the depth every stack is sized for; larger volumes need larger
// macro cells. Node coordinates then fit 9 bits per axis (PackedNode).
constexpr int kMaxTreeDepth = 10;
static_assert(kMaxTreeDepth == 10, "OctreeLayout::levelOffset's constant holds ten octal ones");

struct OctreeLayout {
    int depth = 1;        // levels, root included; leaves are macro cells
    int macroLevels = 3;  // L
    int macroSize = 4;    // M = 2^(L-1) trilinear cells per leaf side
    int side = 4;         // cells per tree side (power of two, >= M)
    Int3 cells{0, 0, 0};  // trilinear cells with data per axis (voxels - 1)
    Int3 leaves{0, 0, 0}; // leaves per axis that hold data: ceil(cells / M)
    uint32_t width2D = 1; // k of 5.2.1
    int width2DLog2 = 0;  // log2(k)

    // Node indices fit 32 bits: a tree of kMaxTreeDepth levels has
    // (8^10 - 1) / 7 < 2^28 nodes. Every index below is 32-bit arithmetic
    // with shifts for the powers of two: on the GPU a 64-bit index, or a
    // division by the run-time width2D, cost tens of instructions per node
    // test (issue 9's profile).
    //
    // (8^level - 1) / 7 = 1 + 8 + ... + 8^(level-1), in octal `level` ones:
    // the top digits of ten octal ones.
    OCT_HOSTDEV static constexpr uint32_t levelOffset(int level) {
        return 01111111111u >> (3 * (kMaxTreeDepth - level));
    }
    OCT_HOSTDEV uint64_t nodeCount() const { return levelOffset(depth); }
    // Side of a level-`level` node in trilinear cells.
    OCT_HOSTDEV int nodeSize(int level) const { return macroSize << (depth - 1 - level); }
    OCT_HOSTDEV uint32_t linearIndex(int level, Int3 c) const {
        return levelOffset(level) + (((uint32_t(c.z) << level) + uint32_t(c.y)) << level) + uint32_t(c.x);
    }
    struct Index2D {
        uint32_t x, y;
    };
    OCT_HOSTDEV Index2D index2D(uint32_t linear) const {
        // width2D is a power of two, so % and / are a mask and a shift (5.2.1).
        return {linear & (width2D - 1), linear >> width2DLog2};
    }
    OCT_HOSTDEV uint64_t linearFrom2D(Index2D i) const { return uint64_t(i.y) * width2D + i.x; }
    OCT_HOSTDEV bool isLeafLevel(int level) const { return level == depth - 1; }
};

// Bytes of the tree per 5.2: 2 values per node, `valueBytes` each.
inline uint64_t octreeFootprintBytes(const OctreeLayout& l, uint64_t valueBytes) {
    return 2 * l.nodeCount() * valueBytes;
}

// Returns false (and leaves `out` untouched) when the volume is unusable:
// a dimension below 2, macroLevels outside [2,5], or a tree deeper than
// kMaxTreeDepth.
inline bool makeOctreeLayout(Int3 dims, int macroLevels, OctreeLayout& out) {
    if (macroLevels < kMinMacroLevels || macroLevels > kMaxMacroLevels) return false;
    if (dims.x < 2 || dims.y < 2 || dims.z < 2) return false;
    OctreeLayout l;
    l.macroLevels = macroLevels;
    l.macroSize = 1 << (macroLevels - 1);
    int largest = maxOf(dims.x, maxOf(dims.y, dims.z));
    int side = 1;
    while (side < largest) side <<= 1;
    if (side < l.macroSize) side = l.macroSize;
    l.side = side;
    int depth = 1;
    while ((l.macroSize << (depth - 1)) < side) ++depth;
    if (depth > kMaxTreeDepth) return false;
    l.depth = depth;
    for (int a = 0; a < 3; ++a) {
        l.cells[a] = dims[a] - 1;
        l.leaves[a] = (l.cells[a] + l.macroSize - 1) / l.macroSize;
    }
    uint64_t n = l.nodeCount();
    uint64_t k = 1;
    int log2k = 0;
    while (k * k < n) k <<= 1, ++log2k;  // smallest power of two with k >= ceil(sqrt(n))
    l.width2D = uint32_t(k);
    l.width2DLog2 = log2k;
    out = l;
    return true;
}

// Node coordinates packed into 32 bits: 9 bits per axis and 5 bits of level
// (kMaxTreeDepth = 10 means levels 0..9, coordinates < 512). The thesis'
// stack records use "32-bit coordinates for nodes" (3.2.1).
struct PackedNode {
    uint32_t bits;

    OCT_HOSTDEV static PackedNode pack(int level, Int3 c) {
        return {uint32_t(c.x) | (uint32_t(c.y) << 9) | (uint32_t(c.z) << 18) | (uint32_t(level) << 27)};
    }
    OCT_HOSTDEV int level() const { return int(bits >> 27); }
    OCT_HOSTDEV Int3 coords() const { return {int(bits & 511u), int((bits >> 9) & 511u), int((bits >> 18) & 511u)}; }
};
static_assert(kMaxTreeDepth <= 10, "PackedNode holds 9-bit coordinates");

// One node: min and max of every voxel that any trilinear cell under the node
// touches, boundary voxels included (5.3). Empty nodes (no data under them)
// hold lo > hi, so no isovalue passes the test.
template <typename V>
struct MinMax {
    V lo, hi;
};

// The min/max test of a node (thesis 5.4.2, "Searching for non-empty
// child"): may the trilinear field under it take the value iso? Every tree
// accessor's mayContain compares by this.
template <typename V>
OCT_HOSTDEV OCT_INLINE bool holds(const MinMax<V>& n, float iso) {
    return float(n.lo) <= iso && iso <= float(n.hi);
}

template <typename V>
struct OctreeView {
    using Voxel = V;
    OctreeLayout layout;
    const MinMax<V>* nodes = nullptr;  // linear index order

    OCT_HOSTDEV MinMax<V> node(int level, Int3 c) const { return nodes[layout.linearIndex(level, c)]; }
    // The one place a traversal reads the tree (thesis 5.4.2, "Searching for
    // non-empty child").
    OCT_HOSTDEV bool mayContain(int level, Int3 c, float iso) const { return holds(node(level, c), iso); }
};

// The top levels of the tree pre-cached (thesis 5.4.1, table 6.5: depth 3,
// 1 + 8 + 64 = 73 nodes): on the GPU in shared memory, filled by each block
// before its rays start (gpu/kernels.cuh); the deeper levels are read from
// the tree as always. The cached values are the tree's own, so every
// decision, and the image, is unchanged.
constexpr int kCachedTopLevels = 3;
constexpr int kCachedTopNodes = 73;

// Nodes in the cache: the top min(kCachedTopLevels, depth) levels.
OCT_HOSTDEV inline int cachedTopNodeCount(const OctreeLayout& l) {
    return int(OctreeLayout::levelOffset(l.depth < kCachedTopLevels ? l.depth : kCachedTopLevels));
}

// Level and coordinates of node i (linear index order) of the top levels.
OCT_HOSTDEV inline void cachedTopNode(int i, int& level, Int3& c) {
    level = i < 1 ? 0 : i < 9 ? 1 : 2;
    const int j = i - int(OctreeLayout::levelOffset(level)), s = 1 << level;
    c = {j % s, (j / s) % s, j / (s * s)};
}

// Fills top[0 .. cachedTopNodeCount) from `tree`, threads `first`, first +
// stride, ... (a block's threads on the GPU; 0 and 1 on the CPU).
template <typename Tree, typename V>
OCT_HOSTDEV void fillCachedTop(const Tree& tree, MinMax<V>* top, int first, int stride) {
    const int n = cachedTopNodeCount(tree.layout);
    for (int i = first; i < n; i += stride) {
        int level;
        Int3 c;
        cachedTopNode(i, level, c);
        top[i] = tree.node(level, c);
    }
}

// A tree accessor whose top levels come from `top` (fillCachedTop) and the
// rest from `tree`: the same members as OctreeView, so Scene and every
// traversal take it unchanged.
template <typename Tree, typename V>
struct TopCachedTree {
    using Voxel = V;
    OctreeLayout layout;
    Tree tree;
    const MinMax<V>* top = nullptr;

    OCT_HOSTDEV MinMax<V> node(int level, Int3 c) const {
        return level < kCachedTopLevels ? top[layout.linearIndex(level, c)] : tree.node(level, c);
    }
    OCT_HOSTDEV bool mayContain(int level, Int3 c, float iso) const { return holds(node(level, c), iso); }
};

template <typename V>
constexpr MinMax<V> emptyMinMax() {
    return {std::numeric_limits<V>::has_infinity ? std::numeric_limits<V>::infinity() : std::numeric_limits<V>::max(),
            std::numeric_limits<V>::has_infinity ? -std::numeric_limits<V>::infinity()
                                                 : std::numeric_limits<V>::lowest()};
}

}  // namespace oct
