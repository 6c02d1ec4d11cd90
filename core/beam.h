// The beam (issue 32 item 3; Laine & Karras 2010, "Efficient Sparse Voxel
// Octrees", 4.2): a coarse pass over N x N pixel tiles that gives each tile
// a distance at which all of its rays may start, no later than the first
// non-empty macro cell any of them can enter. Every traversal then starts
// its rays there (makeGridRay's tStart) instead of at the eye.
//
// Exact by construction (docs/design.md, "The beam"):
//  - The tile's rays lie in a circular cone: a pinhole camera's unnormalised
//    directions are affine in the pixel coordinates (core/camera.h), so every
//    ray through a pixel centre of the tile is a convex combination of the
//    four corner pixels' rays, inside any convex cone that holds those four.
//  - A ray of the cone that enters a box B at t (directions are unit
//    vectors, t is the distance from the eye) has t >= dist(eye, B). The
//    start is the least such distance over the non-empty macro cells whose
//    boxes the cone may meet (a bounding-sphere test: it errs only towards
//    "may meet"), each box grown by one cell on every side, so the start
//    lies at least a cell short of every non-empty macro cell a ray of the
//    tile enters: far more than the rounding of any plane's t.
//  - A cell that holds the isovalue lies in a macro cell whose min/max holds
//    it (the tree's build, 5.3; the masks' words agree: core/cell_mask.h), so
//    everything a ray skips before its start is empty: the holding cells,
//    their entry and exit events (the same plane events, core/grid.h), the
//    non-empty macro cells and the pixel are the ones the ray has from the
//    eye. Only the empty steps in front go.
// No cone-box test, no distance and no float in here decides a pixel: they
// only move the start, always towards the eye. tests/beam_test.cpp holds
// every exact renderer to the same images, holding cells and macro cells
// with and without the beam.
#pragma once

#include "core/beam_view.h"
#include "core/camera.h"
#include "core/octree.h"

#include <limits>

namespace oct {

// The cone about the rays of tile (tx, ty): apex the eye, unit axis, and
// the cosine and sine of its half angle (widened by kBeamAngleSlack for
// the rounding of the directions, in float and in double alike).
struct BeamCone {
    Vec3<float> apex, axis;
    float cosHalf, sinHalf;
};

constexpr float kBeamAngleSlack = 1e-4f;  // radians

OCT_HOSTDEV inline BeamCone beamCone(const Camera& cam, int tile, int tx, int ty) {
    const int x0 = tx * tile, y0 = ty * tile;
    const int x1 = minOf(x0 + tile, cam.width) - 1, y1 = minOf(y0 + tile, cam.height) - 1;
    const Vec3<float> d[4] = {cam.ray<float>(x0, y0).d, cam.ray<float>(x1, y0).d, cam.ray<float>(x0, y1).d,
                              cam.ray<float>(x1, y1).d};
    BeamCone c;
    c.apex = cam.eye;
    c.axis = normalize(d[0] + d[1] + d[2] + d[3]);
    float cosMin = 1.0f;
    for (int i = 0; i < 4; ++i) cosMin = minOf(cosMin, dot(c.axis, d[i]));
    const float half = std::acos(clampTo(cosMin, -1.0f, 1.0f)) + kBeamAngleSlack;
    c.cosHalf = std::cos(half);
    c.sinHalf = std::sin(half);
    return c;
}

// Squared distance from p to the box [lo, hi] (0 inside).
OCT_HOSTDEV OCT_INLINE float boxDistance2(Vec3<float> p, Vec3<float> lo, Vec3<float> hi) {
    Vec3<float> e;
    OCT_UNROLL for (int a = 0; a < 3; ++a) e[a] = maxOf(maxOf(lo[a] - p[a], p[a] - hi[a]), 0.0f);
    return dot(e, e);
}

// May the cone meet the box [lo, hi]? Its bounding sphere (centre m, radius
// r) against the cone, in the plane of the axis and m: with a = m's
// distance along the axis and p its distance from the axis, m lies inside
// the cone when q = p cos(half) - a sin(half) <= 0; else the sphere meets
// the cone when it holds the apex, or when q (m's distance from the
// cone's side) is at most r where the side's nearest point is past the apex
// (a cos + p sin >= 0). One square root; a slack of 1e-5 of m's distance
// for the rounding. Errs only towards true.
OCT_HOSTDEV inline bool coneMayMeet(const BeamCone& c, Vec3<float> lo, Vec3<float> hi) {
    const Vec3<float> m = (lo + hi) * 0.5f - c.apex;
    const Vec3<float> h = (hi - lo) * 0.5f;
    const float r2 = dot(h, h), m2 = dot(m, m);
    if (!(m2 > r2)) return true;
    const float a = dot(m, c.axis), p = std::sqrt(maxOf(m2 - a * a, 0.0f));
    const float q = p * c.cosHalf - a * c.sinHalf - 1e-5f * (std::fabs(a) + p);
    if (q <= 0.0f) return true;
    return a * c.cosHalf + p * c.sinHalf >= 0.0f && q * q <= r2;
}

// The node expansions a tile's pre-pass may spend (below): each tests a
// node's eight children. Measured on an H100 (6b2435d, results/.../beam/):
// an exhaustive search took 188 us at 512^2 over 8x8 tiles, more than the
// frame it served, its slowest tile a cone along the silhouette.
constexpr int kBeamBudget = 16;

// The lanes that search one tile together (beamStart): kSize of them, each
// testing the children k with k % kSize == its rank and scanning every
// kSize-th frontier entry; from(v, lane) is lane's v, nearest() the group's
// least (distance, index) pair. Here one lane does it all (the CPU); the
// GPU's group of 8 is gpu/beam.cu's. Every lane holds the same frontier
// and decides the same, so any group size gives the same start.
struct SerialBeamLanes {
    static constexpr int kSize = 1;
    OCT_HOSTDEV int rank() const { return 0; }
    template <typename T>
    OCT_HOSTDEV T from(T v, int /*lane*/) const { return v; }
    OCT_HOSTDEV void nearest(float& /*d2*/, int& /*index*/) const {}
};

// The start of the cone's rays: no more than the least distance from the
// eye to a non-empty macro cell (a leaf whose min/max holds iso) that the
// cone may meet, each box grown by one cell; +inf when there is none (the
// tile's rays then meet no holding cell). A best-first search over the
// tree: the frontier holds the nodes (leaves too) that may hold iso and
// that the cone may meet, with their distances; the nearest (the lowest
// index among equals) is expanded next. Every candidate leaf lies under a
// frontier node, no nearer than it, so the nearest frontier distance is a
// lower bound at every step: exact when the nearest is a leaf, and what is
// returned when kBeamBudget expansions are spent (the slowest tile's cost
// is bounded, the start only earlier). A node's eight children are tested
// together, shared out among the lanes; their min/max reads are issued
// unconditionally, in flight at once.
// Tree: any tree accessor (mayContain). World box of cells [lo, hi + 1]:
// cell * spacing - halfExtent, as core/grid.h maps it.
template <typename Tree, typename Lanes = SerialBeamLanes>
OCT_HOSTDEV float beamStart(const Tree& tree, const BeamCone& cone, Vec3<float> spacing, Vec3<float> halfExtent,
                            float iso, const Lanes& lanes = {}) {
    constexpr int kLanes = Lanes::kSize, kMine = 8 / kLanes;  // the children each lane tests
    static_assert(8 % kLanes == 0, "the lanes share a node's eight children evenly");
    const OctreeLayout& l = tree.layout;
    // The frontier and its squared distances: one entry out and up to eight in per expansion.
    constexpr int kFrontier = 8 * kBeamBudget + 1;
    PackedNode node[kFrontier];
    float dist2[kFrontier];
    int n = 0;
    // A node's box grown by a cell: its squared distance, and whether the cone may meet it.
    auto test = [&](int level, Int3 c, float& d2) {
        const int size = l.nodeSize(level);
        Vec3<float> lo, hi;
        OCT_UNROLL for (int a = 0; a < 3; ++a) {
            const int cLo = c[a] * size, cHi = minOf(cLo + size, l.cells[a]);
            lo[a] = float(cLo - 1) * spacing[a] - halfExtent[a];
            hi[a] = float(cHi + 1) * spacing[a] - halfExtent[a];
        }
        d2 = boxDistance2(cone.apex, lo, hi);
        return coneMayMeet(cone, lo, hi);
    };
    float d0;
    if (test(0, Int3{0, 0, 0}, d0) && tree.mayContain(0, Int3{0, 0, 0}, iso))
        node[n] = PackedNode::pack(0, Int3{0, 0, 0}), dist2[n++] = d0;
    for (int spent = 0; n > 0; ++spent) {
        float bound = std::numeric_limits<float>::infinity();
        int m = kFrontier;  // the nearest frontier entry: this lane's share, then the group's
        for (int i = lanes.rank(); i < n; i += kLanes)
            if (dist2[i] < bound || m == kFrontier) bound = dist2[i], m = i;
        lanes.nearest(bound, m);
        const PackedNode top = node[m];
        if (l.isLeafLevel(top.level()) || spent == kBeamBudget) return std::sqrt(bound);
        --n;
        node[m] = node[n], dist2[m] = dist2[n];
        const int level = top.level() + 1;  // the children's
        const Int3 c = top.coords();
        const int size = l.nodeSize(level);
        bool mine[kMine];
        float mineD2[kMine];
        // No short-circuit: every child's read is issued whatever the others' tests say (a node
        // outside the data is in the full tree, empty: lo > hi).
        OCT_UNROLL for (int j = 0; j < kMine; ++j) {
            const int k = j * kLanes + lanes.rank();
            const Int3 child{2 * c.x + (k & 1), 2 * c.y + ((k >> 1) & 1), 2 * c.z + ((k >> 2) & 1)};
            const bool inside = child.x * size < l.cells.x && child.y * size < l.cells.y && child.z * size < l.cells.z;
            const bool may = tree.mayContain(level, child, iso);
            const bool meets = test(level, child, mineD2[j]);
            mine[j] = inside & meets & may;
        }
        OCT_UNROLL for (int k = 0; k < 8; ++k)  // every lane pushes every child the same way
            if (lanes.from(mine[k / kLanes], k % kLanes)) {
                node[n] = PackedNode::pack(level, Int3{2 * c.x + (k & 1), 2 * c.y + ((k >> 1) & 1), 2 * c.z + ((k >> 2) & 1)});
                dist2[n++] = lanes.from(mineD2[k / kLanes], k % kLanes);
            }
    }
    return std::numeric_limits<float>::infinity();  // no candidate: the cone meets no non-empty macro cell
}

// The start of every ray of tile (tx, ty) of the camera's image.
template <typename Tree, typename Lanes = SerialBeamLanes>
OCT_HOSTDEV float beamTileStart(const Tree& tree, const Camera& cam, int tile, int tx, int ty, Vec3<float> spacing,
                                Vec3<float> halfExtent, float iso, const Lanes& lanes = {}) {
    return beamStart(tree, beamCone(cam, tile, tx, ty), spacing, halfExtent, iso, lanes);
}

}  // namespace oct
