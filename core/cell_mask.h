// Occupancy masks (issue 31; beyond the thesis): per isovalue, one bit per
// trilinear cell that says whether the canonical per-cell processing
// (core/render.h) would build that cell's cubic, so that a walk learns a cell
// is empty from one bit instead of eight corner fetches.
//
// Layout: bricks of 4x4x4 cells, one 64-bit word each, bit
// (x & 3) | (y & 3) << 2 | (z & 3) << 4, bricks in x-fastest order over
// ceil(cells / 4) per axis. With 3-level macro cells (4^3 cells, the
// default) a brick is a macro cell, so the leaf test is the word != 0 and
// the cells' bits are that one word; 2-level macro cells are 8 of a word's
// bits; 4- and 5-level ones span 8 and 64 words (their leaf test stays the
// tree's). Dense, not sparse: 1 bit per cell is 1/8 byte per voxel of
// uint8 data (engine 256x256x128: 1 MiB; 2048^3: 1 GiB), and a sparse form
// indexed per macro cell needs a 4-byte offset beside each 8-byte word,
// which saves memory only where fewer than half the macro cells hold the
// isovalue and costs every leaf a second dependent load (docs/design.md).
//
// Bit of cell c = the leaf test of c's macro cell (the tree's min/max) AND
// c's own corner test, both by the very predicates the walk uses. Why the
// image cannot change: without masks a cell's cubic is built iff the
// traversal reaches its leaf, the leaf passes its min/max test and the
// cell's corners hold the isovalue; with masks the traversal reaches the same
// leaves in the same order (no traversal's next leaf depends on whether the
// last one was empty), the leaf test is "some bit of it is set" and a cell
// is processed iff its bit is set: the same cells, in the same order, with
// the same events, so the same pixels. Cells and leaves skipped only ever
// held no crossing. tests/cell_mask_test.cpp proves it per ray.
#pragma once

#include "core/math.h"
#include "core/octree.h"
#include "core/volume.h"

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace oct {

constexpr int kMaskBrickLog2 = 2;
constexpr int kMaskBrick = 1 << kMaskBrickLog2;  // cells per brick side

// The per-cell empty test of core/render.h's processCell, on the corners as
// stored: false when the trilinear field cannot take the value iso inside
// the cell (it stays within its corner range). Comparisons in float: the
// converted corners and iso are floats, so double arithmetic decides the
// same. A NaN corner range or isovalue holds (no comparison is true).
template <typename V>
OCT_HOSTDEV OCT_INLINE bool cornersHoldIso(const CellVoxels<V>& v, float iso) {
    const bool below = iso < float(v.lo()), above = iso > float(v.hi());
    return !(below | above);
}

// Bricks per axis for a grid of `cells` trilinear cells.
OCT_HOSTDEV OCT_INLINE Int3 cellMaskBricks(Int3 cells) {
    return {(cells.x + kMaskBrick - 1) >> kMaskBrickLog2, (cells.y + kMaskBrick - 1) >> kMaskBrickLog2,
            (cells.z + kMaskBrick - 1) >> kMaskBrickLog2};
}
inline uint64_t cellMaskWordCount(Int3 cells) {
    const Int3 b = cellMaskBricks(cells);
    return uint64_t(b.x) * uint64_t(b.y) * uint64_t(b.z);
}
// Word indices are 32-bit arithmetic on the GPU: at most 2^32 words (32 GiB).
constexpr uint64_t kMaxCellMaskWords = uint64_t(1) << 32;

// The bricks' words are the leaves of a 64-ary occupancy tree (issue 32's
// `wide`, variants/wide/): word level 0 is the bricks, and a word of level
// k >= 1 has one bit per 4x4x4 block of level k - 1, set iff that block's
// word is non-zero (so a clear bit at any level means no cell under it has
// its bit set). Level k has ceil(cells / 4^(k+1)) words per axis, in the
// same x-fastest order, stored after level k - 1; the top level is one word.
// The levels above the bricks add under 1/63 of the bricks' words.
// The deepest tree is 16 << 9 = 8192 cells a side (kMaxTreeDepth, 5-level
// macro cells): 2048 bricks, then 512, ..., 2, 1: seven levels.
constexpr int kMaxMaskLevels = 7;

// Words per axis of each level for a grid of `cells` trilinear cells, and the
// level count: what CellMaskView holds.
struct CellMaskLevels {
    int levels = 1;
    Int3 dims[kMaxMaskLevels] = {};
    uint32_t offset[kMaxMaskLevels] = {};
    uint64_t totalWords = 0;
};
inline CellMaskLevels cellMaskLevels(Int3 cells) {
    CellMaskLevels l;
    Int3 d{(cells.x + 3) >> 2, (cells.y + 3) >> 2, (cells.z + 3) >> 2};
    uint64_t at = 0;
    for (int k = 0;; ++k) {
        l.dims[k] = d;
        l.offset[k] = uint32_t(at);
        at += uint64_t(d.x) * uint64_t(d.y) * uint64_t(d.z);
        if ((d.x == 1 && d.y == 1 && d.z == 1) || k + 1 == kMaxMaskLevels) {
            l.levels = k + 1;
            break;
        }
        d = {(d.x + 3) >> 2, (d.y + 3) >> 2, (d.z + 3) >> 2};
    }
    l.totalWords = at;
    return l;
}

// What a walk reads: the words of one isovalue (device or host memory).
// words == nullptr: no masks; every decision reads the corners and the tree.
struct CellMaskView {
    const uint64_t* words = nullptr;
    Int3 bricks{0, 0, 0};
    // The tree's levels (makeCellMaskView); levels 1: the bricks alone.
    int levels = 1;
    Int3 dims[kMaxMaskLevels] = {};
    uint32_t offset[kMaxMaskLevels] = {};

    OCT_HOSTDEV bool enabled() const { return words != nullptr; }
    // The word of node n of level k (n in words of that level).
    OCT_HOSTDEV uint64_t nodeWord(int k, Int3 n) const {
        const Int3 d = dims[k];
        return word(offset[k] + (uint32_t(n.z) * uint32_t(d.y) + uint32_t(n.y)) * uint32_t(d.x) + uint32_t(n.x));
    }
    OCT_HOSTDEV uint32_t wordIndex(Int3 c) const {
        return (uint32_t(c.z >> kMaskBrickLog2) * uint32_t(bricks.y) + uint32_t(c.y >> kMaskBrickLog2)) *
                   uint32_t(bricks.x) +
               uint32_t(c.x >> kMaskBrickLog2);
    }
    OCT_HOSTDEV static int bitIndex(Int3 c) { return (c.x & 3) | ((c.y & 3) << 2) | ((c.z & 3) << 4); }
    OCT_HOSTDEV uint64_t word(uint32_t i) const {
#ifdef __CUDA_ARCH__
        return __ldg(reinterpret_cast<const unsigned long long*>(words) + i);
#else
        return words[i];
#endif
    }
    // The bits of leaf (macro cell) m of side macroSize <= kMaskBrick cells:
    // its cells' bits within its brick's word.
    OCT_HOSTDEV uint64_t leafBits(Int3 m, int macroSize) const {
        const Int3 c{m.x * macroSize, m.y * macroSize, m.z * macroSize};
        const uint64_t w = word(wordIndex(c));
        if (macroSize == kMaskBrick) return w;
        // macroSize 2: the 2x2x2 block at c's offset in the brick.
        return w & (uint64_t(0x330033) << bitIndex(c));
    }
};

// The view of a build's words (every level, cellMaskLevels(cells).totalWords).
inline CellMaskView makeCellMaskView(const uint64_t* words, Int3 cells) {
    const CellMaskLevels l = cellMaskLevels(cells);
    CellMaskView v;
    v.words = words;
    v.bricks = l.dims[0];
    v.levels = l.levels;
    for (int k = 0; k < kMaxMaskLevels; ++k) v.dims[k] = l.dims[k], v.offset[k] = l.offset[k];
    return v;
}

// The word of node n of level k >= 1 from level k - 1's words (v's layout;
// v.words holds level k - 1): bit i | j << 2 | l << 4 set iff child
// 4n + (i, j, l) exists and its word is non-zero.
OCT_HOSTDEV inline uint64_t cellMaskNodeWord(const CellMaskView& v, int k, Int3 n) {
    const Int3 d = v.dims[k - 1];
    uint64_t w = 0;
    for (int l = 0; l < 4; ++l)
        for (int j = 0; j < 4; ++j)
            for (int i = 0; i < 4; ++i) {
                const Int3 c{4 * n.x + i, 4 * n.y + j, 4 * n.z + l};
                if (c.x < d.x && c.y < d.y && c.z < d.z && v.nodeWord(k - 1, c) != 0)
                    w |= uint64_t(1) << (i | (j << 2) | (l << 4));
            }
    return w;
}

// Fills the levels above the bricks of `words` (laid out as v, whose words
// are these): the host builds' last step; the device runs cellMaskNodeWord
// per node (gpu/cell_mask.cu).
inline void cellMaskUpperLevels(const CellMaskView& v, uint64_t* words) {
    for (int k = 1; k < v.levels; ++k) {
        const Int3 d = v.dims[k];
        for (int z = 0; z < d.z; ++z)
            for (int y = 0; y < d.y; ++y)
                for (int x = 0; x < d.x; ++x)
                    words[v.offset[k] + (uint64_t(z) * uint64_t(d.y) + uint64_t(y)) * uint64_t(d.x) + uint64_t(x)] =
                        cellMaskNodeWord(v, k, Int3{x, y, z});
    }
}

// Whether a tree of this layout's leaf test can be read from the mask
// (a leaf lies inside one brick).
OCT_HOSTDEV OCT_INLINE bool maskDecidesLeaves(const OctreeLayout& l) { return l.macroSize <= kMaskBrick; }

// The word of brick b: per cell, the leaf test of its macro cell (tree) and
// its corner test (vol), both as the walk makes them. The brick's 5x5x5
// voxels are read once, slice by slice (clamped to the data; bits of cells
// outside it stay 0), into registers: the same stored values the walk's
// cornerVoxels reads, in the same corner order, so the same decision.
template <typename Vol, typename Tree>
OCT_HOSTDEV uint64_t cellMaskWord(const Vol& vol, const Tree& tree, Int3 b, float iso) {
    using V = typename Vol::Voxel;
    const OctreeLayout& l = tree.layout;
    const Int3 cells = vol.cells();
    const Int3 o{b.x * kMaskBrick, b.y * kMaskBrick, b.z * kMaskBrick};
    const int leafLevel = l.depth - 1, leafShift = l.macroLevels - 1;
    // The leaf tests of the brick's cells: one leaf (macroSize >= 4) or a
    // 2x2x2 block of leaves (macroSize 2), bit i + 2j + 4k.
    unsigned leafOk = 0;
    OCT_UNROLL for (int k = 0; k < 2; ++k)
        OCT_UNROLL for (int j = 0; j < 2; ++j)
            OCT_UNROLL for (int i = 0; i < 2; ++i) {
                const Int3 c{minOf(o.x + 2 * i, cells.x - 1), minOf(o.y + 2 * j, cells.y - 1),
                             minOf(o.z + 2 * k, cells.z - 1)};
                const Int3 m{c.x >> leafShift, c.y >> leafShift, c.z >> leafShift};
                if (holds(tree.node(leafLevel, m), iso)) leafOk |= 1u << (i + 2 * j + 4 * k);
            }
    if (leafOk == 0) return 0;
    const Int3 last{vol.dims.x - 1, vol.dims.y - 1, vol.dims.z - 1};
    V a[25], n[25];  // voxel slices z and z + 1 of the brick, [y * 5 + x]
    auto load = [&](V* s, int z) {
        z = minOf(z, last.z);
        OCT_UNROLL for (int j = 0; j < 5; ++j)
            OCT_UNROLL for (int i = 0; i < 5; ++i) s[j * 5 + i] = vol.voxel(minOf(o.x + i, last.x), minOf(o.y + j, last.y), z);
    };
    load(a, o.z);
    uint64_t w = 0;
    OCT_UNROLL for (int k = 0; k < kMaskBrick; ++k) {
        load(n, o.z + k + 1);
        OCT_UNROLL for (int j = 0; j < kMaskBrick; ++j)
            OCT_UNROLL for (int i = 0; i < kMaskBrick; ++i) {
                const CellVoxels<V> v{{a[j * 5 + i], a[j * 5 + i + 1], a[(j + 1) * 5 + i], a[(j + 1) * 5 + i + 1],
                                       n[j * 5 + i], n[j * 5 + i + 1], n[(j + 1) * 5 + i], n[(j + 1) * 5 + i + 1]}};
                const bool inside = o.x + i < cells.x && o.y + j < cells.y && o.z + k < cells.z;
                const bool leaf = (leafOk >> ((i >> 1) + 2 * (j >> 1) + 4 * (k >> 1))) & 1u;
                if (inside && leaf && cornersHoldIso(v, iso)) w |= uint64_t(1) << (i | (j << 2) | (k << 4));
            }
        OCT_UNROLL for (int s = 0; s < 25; ++s) a[s] = n[s];
    }
    return w;
}

// The words of brick slice bz (bricks (x, y, bz), x fastest) into
// words[bz * bricks.x * bricks.y ...]: the host builds' loop
// (PreparedVolume::cellMask over slices in parallel, the stability suite's
// TestVolume); the device runs cellMaskWord per brick (gpu/cell_mask.cu).
template <typename Vol, typename Tree>
void cellMaskSlice(const Vol& vol, const Tree& tree, float iso, int bz, uint64_t* words) {
    const Int3 b = cellMaskBricks(vol.cells());
    uint64_t* out = words + uint64_t(bz) * uint64_t(b.x) * uint64_t(b.y);
    for (int y = 0; y < b.y; ++y)
        for (int x = 0; x < b.x; ++x) out[std::size_t(y) * std::size_t(b.x) + std::size_t(x)] = cellMaskWord(vol, tree, Int3{x, y, bz}, iso);
}

// The key masks are kept by: the isovalue's bits (-0.0 and +0.0 apart, every
// NaN of one pattern one key), as every cache of them compares.
inline uint32_t cellMaskKey(float iso) {
    uint32_t k;
    std::memcpy(&k, &iso, sizeof k);
    return k;
}

}  // namespace oct
