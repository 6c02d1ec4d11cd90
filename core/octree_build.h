// Host-side octree build (thesis 5.3): leaves from the voxels, boundary
// voxels shared by neighbouring macro cells included, then inner nodes
// bottom-up from their eight children. Host only: owns its storage.
#pragma once

#include "core/octree.h"
#include "core/parallel.h"
#include "core/volume.h"

#include <algorithm>
#include <vector>

namespace oct {

template <typename V>
class HostOctree {
public:
    HostOctree(const VolumeView<V>& vol, const OctreeLayout& layout) : mLayout(layout) {
        mNodes.assign(layout.nodeCount(), emptyMinMax<V>());
        buildLeaves(vol);
        for (int level = layout.depth - 2; level >= 0; --level) buildLevel(level);
    }

    OctreeView<V> view() const { return {mLayout, mNodes.data()}; }
    const OctreeLayout& layout() const { return mLayout; }
    const std::vector<MinMax<V>>& nodes() const { return mNodes; }

private:
    // f(i) for every i in [0, n) on every hardware thread (core/parallel.h).
    template <typename F>
    static void parallelFor(int n, F f) {
        parallelChunks(threadCount(0), n, 1, [&](int, int64_t i, int64_t) { f(int(i)); });
    }

    void buildLeaves(const VolumeView<V>& vol) {
        const OctreeLayout& l = mLayout;
        const int leafLevel = l.depth - 1, m = l.macroSize;
        parallelFor(l.leaves.z, [&](int z) {
            for (int y = 0; y < l.leaves.y; ++y)
                for (int x = 0; x < l.leaves.x; ++x) {
                    Int3 c{x, y, z}, lo, hi;
                    for (int a = 0; a < 3; ++a) {
                        lo[a] = c[a] * m;                         // first voxel of the first cell
                        hi[a] = std::min(lo[a] + m, l.cells[a]);  // last voxel of the last cell
                    }
                    V mn = vol.data[0], mx = vol.data[0];
                    bool first = true;
                    for (int k = lo.z; k <= hi.z; ++k)
                        for (int j = lo.y; j <= hi.y; ++j) {
                            const V* row = vol.data + (std::size_t(k) * vol.dims.y + j) * vol.dims.x;
                            for (int i = lo.x; i <= hi.x; ++i) {
                                V v = row[i];
                                if (first) mn = mx = v, first = false;
                                mn = v < mn ? v : mn;
                                mx = v > mx ? v : mx;
                            }
                        }
                    mNodes[l.linearIndex(leafLevel, c)] = {mn, mx};
                }
        });
    }

    // Only nodes over data are visited: the rest stay empty, so sparse deep
    // trees (a 1024-wide volume with 2-level macro cells) build in O(data).
    void buildLevel(int level) {
        const OctreeLayout& l = mLayout;
        const int shift = l.depth - 1 - level;
        Int3 extent;
        for (int a = 0; a < 3; ++a) extent[a] = (l.leaves[a] + (1 << shift) - 1) >> shift;
        parallelFor(extent.z, [&](int z) {
            for (int y = 0; y < extent.y; ++y)
                for (int x = 0; x < extent.x; ++x) {
                    MinMax<V> r = emptyMinMax<V>();
                    for (int child = 0; child < 8; ++child) {
                        Int3 c{2 * x + (child & 1), 2 * y + ((child >> 1) & 1), 2 * z + (child >> 2)};
                        MinMax<V> n = mNodes[l.linearIndex(level + 1, c)];
                        if (n.lo > n.hi) continue;  // empty child
                        r.lo = n.lo < r.lo ? n.lo : r.lo;
                        r.hi = n.hi > r.hi ? n.hi : r.hi;
                    }
                    mNodes[l.linearIndex(level, Int3{x, y, z})] = r;
                }
        });
    }

    OctreeLayout mLayout;
    std::vector<MinMax<V>> mNodes;
};

}  // namespace oct
