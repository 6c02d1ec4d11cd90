// The exact, path-independent DDA (core/grid.h) and the robust slab test.
#include "core/grid.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

using namespace oct;

namespace {

// World = cell space here (unit spacing, no offset) unless a test says so.
GridRay<float> cellRay(Vec3<float> o, Vec3<float> d, Int3 cells) {
    return makeGridRay<float>({o, d}, {1, 1, 1}, {0, 0, 0}, cells);
}

std::vector<Int3> walkAll(const GridRay<float>& g) {
    std::vector<Int3> out;
    if (!g.hit) return out;
    GridWalker<float> w;
    w.start(g, g.entry, {0, 0, 0}, {g.cells.x - 1, g.cells.y - 1, g.cells.z - 1}, 0);
    do {
        out.push_back(w.cell);
        if (out.size() > 100000) break;
    } while (w.advance(g));
    return out;
}

}  // namespace

TEST(RayBox, ZeroComponentsBothSigns) {
    Vec3<float> lo{0, 0, 0}, hi{4, 4, 4};
    for (float z : {0.0f, -0.0f}) {
        auto h = intersectBox<float>({{-1, 2, 2}, {1, z, z}}, lo, hi, 0, 1e30f);
        EXPECT_TRUE(h.hit);
        EXPECT_FLOAT_EQ(h.t0, 1.0f);
        EXPECT_GE(h.t1, 5.0f);
        // On the slab plane: 0 * inf = NaN must not poison t0/t1.
        h = intersectBox<float>({{-1, 0, 4}, {1, z, z}}, lo, hi, 0, 1e30f);
        EXPECT_TRUE(h.hit);
        EXPECT_FLOAT_EQ(h.t0, 1.0f);
        // Outside a slab and parallel to it: a miss.
        EXPECT_FALSE((intersectBox<float>({{-1, 5, 2}, {1, z, z}}, lo, hi, 0, 1e30f).hit));
    }
    // Touching an edge of the box at one point: t0 == t1 is a hit.
    auto h = intersectBox<float>({{-1, 1, 2}, {1, -1, 0}}, lo, hi, 0, 1e30f);
    EXPECT_TRUE(h.hit);
    EXPECT_FLOAT_EQ(h.t0, 1.0f);
}

TEST(Dda, AxisParallelRaysBothDirectionsAndSignedZeros) {
    Int3 cells{5, 6, 7};
    for (int axis = 0; axis < 3; ++axis)
        for (int sign : {1, -1})
            for (float zero : {0.0f, -0.0f}) {
                Vec3<float> o{2.5f, 3.5f, 4.5f}, d{zero, zero, zero};
                o[axis] = sign > 0 ? -3.0f : float(cells[axis]) + 3.0f;
                d[axis] = float(sign);
                auto cellsSeen = walkAll(cellRay(o, d, cells));
                ASSERT_EQ(int(cellsSeen.size()), cells[axis]) << "axis " << axis << " sign " << sign;
                for (int i = 0; i < cells[axis]; ++i) {
                    Int3 want{2, 3, 4};
                    want[axis] = sign > 0 ? i : cells[axis] - 1 - i;
                    EXPECT_EQ(cellsSeen[i], want);
                }
            }
}

TEST(Dda, SignedZeroAndTinyComponentsGiveIdenticalSteps) {
    // NanoVDB's "notorious +-0 issue": 0.0, -0.0 and tiny components must
    // walk the same cells when the ray does not actually reach a plane.
    Int3 cells{8, 8, 8};
    auto ref = walkAll(cellRay({-1, 2.5f, 3.5f}, {1, 0.0f, 0.0f}, cells));
    for (float y : {-0.0f, 1e-9f, -1e-9f, 1e-38f, -1e-38f, 1e-45f, -1e-45f})
        for (float z : {0.0f, -0.0f, 1e-9f, -1e-30f}) {
            auto got = walkAll(cellRay({-1, 2.5f, 3.5f}, {1, y, z}, cells));
            EXPECT_EQ(got, ref) << "y=" << y << " z=" << z;
        }
    // A ray lying in the plane y = 3 belongs to cell 3 (half-open cells);
    // one lying in the top face plane misses.
    auto onPlane = walkAll(cellRay({-1, 3.0f, 3.5f}, {1, -0.0f, 0}, cells));
    ASSERT_FALSE(onPlane.empty());
    EXPECT_EQ(onPlane[0].y, 3);
    EXPECT_TRUE(walkAll(cellRay({-1, 8.0f, 3.5f}, {1, 0, 0}, cells)).empty());
    EXPECT_EQ(walkAll(cellRay({-1, 0.0f, 3.5f}, {1, 0, 0}, cells)).size(), 8u);
}

// Brute force: every cell whose slab interval (in long double) overlaps the
// ray by more than eps, sorted by entry t.
struct Span {
    Int3 c;
    long double t0, t1;
};
static std::vector<Span> bruteForce(Vec3<float> o, Vec3<float> d, Int3 cells) {
    std::vector<Span> out;
    for (int z = 0; z < cells.z; ++z)
        for (int y = 0; y < cells.y; ++y)
            for (int x = 0; x < cells.x; ++x) {
                long double t0 = 0, t1 = 1e30L;
                Int3 c{x, y, z};
                bool ok = true;
                for (int a = 0; a < 3; ++a) {
                    long double oa = o[a], da = d[a];
                    if (da == 0) {
                        if (oa < c[a] || oa >= c[a] + 1) ok = false;
                        continue;
                    }
                    long double u = (c[a] - oa) / da, v = (c[a] + 1 - oa) / da;
                    if (u > v) std::swap(u, v);
                    t0 = std::max(t0, u);
                    t1 = std::min(t1, v);
                }
                if (ok && t1 > t0) out.push_back({c, t0, t1});
            }
    std::sort(out.begin(), out.end(), [](const Span& a, const Span& b) { return a.t0 < b.t0; });
    return out;
}

TEST(Dda, RandomRaysMatchBruteForceEnumeration) {
    std::mt19937 rng(12345);
    std::uniform_real_distribution<float> u(-1, 1);
    int tested = 0;
    for (int i = 0; i < 3000; ++i) {
        Int3 cells{1 + int(rng() % 12), 1 + int(rng() % 12), 1 + int(rng() % 12)};
        Vec3<float> o{u(rng) * 20 + cells.x / 2.0f, u(rng) * 20 + cells.y / 2.0f, u(rng) * 20 + cells.z / 2.0f};
        if (i % 4 == 0) o = {(u(rng) + 1) * cells.x / 2, (u(rng) + 1) * cells.y / 2, (u(rng) + 1) * cells.z / 2};
        Vec3<float> target{(u(rng) + 1) * cells.x / 2, (u(rng) + 1) * cells.y / 2, (u(rng) + 1) * cells.z / 2};
        Vec3<float> d = normalize(target - o);
        auto got = walkAll(cellRay(o, d, cells));
        auto want = bruteForce(o, d, cells);
        // Every cell the ray crosses by more than a rounding error must be
        // walked, in order; extra cells may only be ones the ray grazes.
        const long double eps = 1e-4L;
        std::size_t j = 0;
        for (const Span& s : want) {
            if (s.t1 - s.t0 < eps) continue;
            while (j < got.size() && got[j] != s.c) {
                auto it = std::find_if(want.begin(), want.end(), [&](const Span& w) { return w.c == got[j]; });
                ASSERT_TRUE(it == want.end() || it->t1 - it->t0 < eps) << "ray " << i << " walked an out-of-order cell";
                ++j;
            }
            ASSERT_LT(j, got.size()) << "ray " << i << " missed cell " << s.c.x << "," << s.c.y << "," << s.c.z;
            ++j;
        }
        // No duplicates, and every step moves to a face neighbour.
        for (std::size_t k = 1; k < got.size(); ++k) {
            int dist = std::abs(got[k].x - got[k - 1].x) + std::abs(got[k].y - got[k - 1].y) +
                       std::abs(got[k].z - got[k - 1].z);
            ASSERT_EQ(dist, 1);
        }
        ++tested;
    }
    EXPECT_EQ(tested, 3000);
}

TEST(Dda, PathIndependentRestartAtEveryMacroCell) {
    // The macro-cell walk followed by a fresh cell walk inside each macro cell
    // gives exactly the continuous cell walk, for every macro size.
    std::mt19937 rng(777);
    std::uniform_real_distribution<float> u(-1, 1);
    for (int i = 0; i < 2000; ++i) {
        Int3 cells{2 + int(rng() % 40), 2 + int(rng() % 40), 2 + int(rng() % 40)};
        Vec3<float> o{u(rng) * 80, u(rng) * 80, u(rng) * 80};
        Vec3<float> target{(u(rng) + 1) * cells.x / 2, (u(rng) + 1) * cells.y / 2, (u(rng) + 1) * cells.z / 2};
        if (i % 5 == 0) target = {float(rng() % cells.x), float(rng() % cells.y), o.z};  // through lattice lines
        if (i % 7 == 0) o = {float(rng() % cells.x), float(rng() % cells.y), float(rng() % cells.z)};  // on corners
        Vec3<float> d = normalize(target - o);
        if (i % 11 == 0) d[rng() % 3] = (rng() & 1) ? 0.0f : -0.0f;
        GridRay<float> g = cellRay(o, d, cells);
        auto cont = walkAll(g);
        for (int shift : {1, 2, 3, 4}) {
            const int m = 1 << shift;
            std::vector<Int3> pieced;
            if (g.hit) {
                Int3 leaves{(cells.x + m - 1) / m, (cells.y + m - 1) / m, (cells.z + m - 1) / m};
                GridWalker<float> macro;
                macro.start(g, g.entry, {0, 0, 0}, {leaves.x - 1, leaves.y - 1, leaves.z - 1}, shift);
                do {
                    Int3 lo, hi;
                    for (int a = 0; a < 3; ++a) {
                        lo[a] = macro.cell[a] * m;
                        hi[a] = std::min(lo[a] + m, cells[a]) - 1;
                    }
                    // The entry event from the walk and the one recomputed
                    // from the box alone are the same event.
                    Event<float> e = g.boxEntry(lo, hi);
                    ASSERT_EQ(e.axis, macro.current.axis);
                    ASSERT_EQ(e.t, macro.current.t);
                    GridWalker<float> w;
                    w.start(g, e, lo, hi, 0);
                    do pieced.push_back(w.cell);
                    while (w.advance(g));
                } while (macro.advance(g));
            }
            ASSERT_EQ(pieced, cont) << "ray " << i << " macro " << m;
        }
    }
}

TEST(Dda, SteppingIntoTheNextMacroCellIsARestart) {
    // GridWalker::stepInto (the runs of RayContext::walkMacroCellRun): where
    // the cell walk of one macro cell left it through the event that enters
    // the next, stepping on gives the state a fresh start there gives, field
    // for field, and a macro cell entered through another event is refused
    // by the event comparison the runs make.
    std::mt19937 rng(4242);
    std::uniform_real_distribution<float> u(-1, 1);
    int stepped = 0;
    for (int i = 0; i < 2000; ++i) {
        Int3 cells{2 + int(rng() % 40), 2 + int(rng() % 40), 2 + int(rng() % 40)};
        Vec3<float> o{u(rng) * 80, u(rng) * 80, u(rng) * 80};
        Vec3<float> target{(u(rng) + 1) * cells.x / 2, (u(rng) + 1) * cells.y / 2, (u(rng) + 1) * cells.z / 2};
        if (i % 7 == 0) o = {float(rng() % cells.x), float(rng() % cells.y), float(rng() % cells.z)};
        Vec3<float> d = normalize(target - o);
        if (i % 11 == 0) d[rng() % 3] = (rng() & 1) ? 0.0f : -0.0f;
        if (i % 13 == 0) d[rng() % 3] = 1e-39f;  // a tiny component: 1/d is not finite, no events
        GridRay<float> g = cellRay(o, d, cells);
        if (!g.hit) continue;
        for (int shift : {1, 2, 3}) {
            const int m = 1 << shift;
            Int3 leaves{(cells.x + m - 1) / m, (cells.y + m - 1) / m, (cells.z + m - 1) / m};
            GridWalker<float> macro;
            macro.start(g, g.entry, {0, 0, 0}, {leaves.x - 1, leaves.y - 1, leaves.z - 1}, shift);
            GridWalker<float, true> run;
            Event<float> left{0, kStartAxis, 0};
            bool live = false;
            do {
                Int3 lo, hi;
                for (int a = 0; a < 3; ++a) {
                    lo[a] = macro.cell[a] * m;
                    hi[a] = std::min(lo[a] + m, cells[a]) - 1;
                }
                GridWalker<float, true> fresh;
                fresh.start(g, macro.current, lo, hi, 0);
                const bool same = live && left.t == macro.current.t && left.axis == macro.current.axis &&
                                  left.rank == macro.current.rank;
                // Consecutive macro cells: the walk left the one through the event entering the other.
                if (live) {
                    ASSERT_TRUE(same) << "ray " << i;
                }
                if (same && run.stepInto(g, left, lo, hi)) {
                    ++stepped;
                    ASSERT_EQ(run.cell, fresh.cell) << "ray " << i;
                    ASSERT_EQ(run.lo, fresh.lo);
                    ASSERT_EQ(run.hi, fresh.hi);
                    ASSERT_EQ(run.shift, fresh.shift);
                    ASSERT_EQ(run.current.t, fresh.current.t);
                    ASSERT_EQ(run.current.axis, fresh.current.axis);
                    ASSERT_EQ(run.current.rank, fresh.current.rank);
                    for (int a = 0; a < 3; ++a) ASSERT_EQ(run.tNext[a], fresh.tNext[a]) << "ray " << i << " axis " << a;
                } else {
                    run = fresh;
                }
                // Walk the macro cell; a quarter of them are "skipped" (the
                // run is dropped, as a traversal does for an empty one).
                if (rng() % 4 == 0) {
                    live = false;
                    continue;
                }
                do left = run.nextEvent(g);
                while (run.advanceTo(g, left));
                live = true;
            } while (macro.advance(g));
        }
    }
    EXPECT_GT(stepped, 10000);
}
