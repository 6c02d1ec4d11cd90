// What every renderer shares: the scene, the per-ray state, the canonical
// per-cell isosurface processing and the canonical cell walk inside a macro
// cell. A traversal (variants/<name>/) decides only which macro cells a ray
// enters and in which order; everything it does to a cell comes from here.
//
// Canonical per-cell processing: a cell's segment [tIn, tOut] is the
// intersection of the ray with that cell's own planes (and the data box), and
// its corner values are read from the volume; nothing depends on how the
// traversal got there. Any two traversals that visit the same non-empty
// cells in the same order therefore produce bit-identical pixels.
#pragma once

#include "core/beam_view.h"
#include "core/camera.h"
#include "core/cell_mask.h"
#include "core/grid.h"
#include "core/isosurface.h"
#include "core/octree.h"
#include "core/shading.h"
#include "core/spec.h"
#include "core/volume.h"

#include <cstdint>
#include <type_traits>

namespace oct {

struct RenderParams {
    float iso = 0.0f;
    IsoTest isoTest = IsoTest::Exact;
    float alpha = 1.0f;     // opacity of one isosurface crossing; 1 = opaque first hit
    float ertAlpha = 0.95f; // early ray termination threshold (5.4.2's EARLY_RAY_TERMINATION_ALPHA)
    // The safety threshold of the thesis' own stackless kernel, in cells
    // (renderer `stackless-thesis`, 5.4.2): children whose half-way point
    // lies this close to a mid-plane are skipped to escape the infinite-cycle
    // problem. Loses surface by design (figures 5.3, 5.4); no other renderer
    // reads it.
    float stacklessThreshold = 1e-3f;
    // Fixed-step ray marching (renderer `march`, variants/march/): the step
    // h in cells along the ray, the bisection steps k that refine a sign
    // change, and whether empty macro cells are skipped. No other renderer
    // reads them.
    float marchStep = 0.5f;
    int marchRefine = 4;
    bool marchSkipEmpty = false;
    // Per pixel (y * width + x), the packed macro cell of the first hit, or
    // kNoOracleLeaf: what the `oracle` renderer is told (variants/oracle/).
    // Host or device memory, as the renderer runs; null for every other one.
    const uint32_t* oracleLeaves = nullptr;
    // Occupancy masks (core/cell_mask.h, issue 31): `cellMasks` asks for
    // them (--cell-masks on); the harness then builds this isovalue's words
    // and points `cellMask` at them (host or device memory, as the renderer
    // runs) for every renderer but dda and march (usesCellMasks). The image
    // is the same either way; only the work to get it differs.
    bool cellMasks = false;
    CellMaskView cellMask;
    // The beam's per-tile starts (core/beam.h, issue 32; --beam N): where the
    // harness has computed them for this frame, every ray of a tile starts
    // at its tile's distance instead of at the eye. Same image.
    BeamView beam;
    ShadingParams shading;
};

constexpr uint32_t kNoOracleLeaf = 0xffffffffu;

// Per-ray counters, the research output of the traversal study: one list
// (field, JSON key, meaning) from which the struct, the names table and every
// loop over the counters (CPU totals, the GPU reduction, readback, JSON) are
// generated. Adding a counter = one line here. All are summed over a frame
// and reported per ray; max_stack_depth is also reduced by max (the deepest
// stack of any ray), and cap_hits must stay 0 (a bug detector).
#define OCT_RAY_COUNTERS(X)                                                                    \
    X(cellsStepped, "cells_stepped", "trilinear cells visited by the DDA")                      \
    X(isoTests, "iso_tests", "cells whose corner range holds iso (the cubic is built)")         \
    X(macroCellsVisited, "macro_cells_visited", "macro cells whose min/max was tested")         \
    X(macroCellsEntered, "macro_cells_entered", "non-empty macro cells walked")                 \
    X(nodesEntered, "nodes_entered", "inner octree nodes entered (first time or from below)")   \
    X(upMoves, "up_moves", "moves from a node to its parent")                                   \
    X(midPlaneTests, "mid_plane_tests", "ray/mid-plane intersections computed")                 \
    X(pushes, "stack_pushes", "stack records written")                                          \
    X(pops, "stack_pops", "stack records read back")                                            \
    X(maxStackDepth, "max_stack_depth", "deepest stack of the ray, in records")                 \
    X(firstEntries, "first_entries", "inner nodes entered for the first time (from above)")     \
    X(singleChildNodes, "single_child_nodes", "... of which the ray crosses only one child")    \
    X(samples, "samples", "trilinear samples taken by march")                                   \
    X(capHits, "cap_hits", "iteration cap reached (a bug detector; must stay 0)")

// C is uint32_t, or NoCount (core/spec.h) in a kernel that leaves the
// counters out: every increment then compiles to nothing.
template <typename C>
struct BasicRayCounters {
#define OCT_COUNTER_FIELD(field, key, doc) C field{};
    OCT_RAY_COUNTERS(OCT_COUNTER_FIELD)
#undef OCT_COUNTER_FIELD

    // Calls f(index, value) for every counter, in list order.
    template <typename F>
    OCT_HOSTDEV void forEach(F&& f) const {
        int i = 0;
#define OCT_COUNTER_VISIT(field, key, doc) f(i++, field);
        OCT_RAY_COUNTERS(OCT_COUNTER_VISIT)
#undef OCT_COUNTER_VISIT
    }

    OCT_HOSTDEV void noteStackDepth(uint32_t d) {
        if constexpr (std::is_same_v<C, uint32_t>) maxStackDepth = d > maxStackDepth ? d : maxStackDepth;
    }
};
using RayCounters = BasicRayCounters<uint32_t>;

#define OCT_COUNTER_ONE(field, key, doc) +1
constexpr int kRayCounterCount = 0 OCT_RAY_COUNTERS(OCT_COUNTER_ONE);
#undef OCT_COUNTER_ONE
#define OCT_COUNTER_KEY(field, key, doc) key,
constexpr const char* kRayCounterNames[kRayCounterCount] = {OCT_RAY_COUNTERS(OCT_COUNTER_KEY)};
#undef OCT_COUNTER_KEY
#define OCT_COUNTER_INDEX(field, key, doc) field,
// Index of each counter in forEach/kRayCounterNames order: RayCounterIndex::maxStackDepth.
struct RayCounterIndex {
    enum : int { OCT_RAY_COUNTERS(OCT_COUNTER_INDEX) };
};
#undef OCT_COUNTER_INDEX

// Vol and Tree are accessors: VolumeView/OctreeView over plain memory on the
// CPU, or their texture-backed twins on the GPU (same member functions).
// S is the kernel's compile-time spec (core/spec.h): the generic one, or a
// specialised one whose constants equal this scene's run-time values.
template <typename Vol, typename Tree, typename S = GenericSpec>
struct Scene {
    using Spec = S;
    Vol volume;
    Tree octree;
    Camera camera;
    RenderParams params;
};

// Observers see the macro cells a ray enters (equivalence tests record them),
// and each node test and cell step with its outcome: whether the node's or
// the cell's range holds the isovalue (`octbench steps` records them), and
// the cells a mask steps over without reading their corners (maskedCell;
// core/cell_mask.h); renderers use the no-op.
// The event probe (gpu/probe.cuh) also sees where a ray's setup ends
// (rayStart) and where a holding cell's exact test has its answer
// (cellTested), so that the stamps between them part setup, steps, exact
// tests and shading.
struct NullObserver {
    OCT_HOSTDEV void rayStart() {}
    OCT_HOSTDEV void macroCell(Int3) {}
    OCT_HOSTDEV void nodeTest(int /*level*/, bool /*holdsIso*/) {}
    OCT_HOSTDEV void cell(Int3 /*c*/, bool /*holdsIso*/) {}
    OCT_HOSTDEV void cellTested(bool /*crossing*/) {}
    OCT_HOSTDEV void maskedCell(Int3 /*c*/) {}
};

// A traversal's run of macro cells (RayContext::walkMacroCellRun): the cell
// walker of the last macro cell walked and the event through which it left
// it. The next macro cell continues the walk only when it is entered through
// that very event (nothing lies between the two), so a traversal keeps one
// run for the whole ray, whatever it skips or revisits in between.
template <typename T>
struct MacroCellRun {
    GridWalker<T, true> w;
    Event<T> left;
    bool live = false;
};

template <typename T, typename SceneT, typename Observer = NullObserver>
struct RayContext {
    using Scalar = T;
    using Spec = typename SceneT::Spec;
    // Stacks are sized for trees of this many levels (core/spec.h).
    static constexpr int kMaxDepth = Spec::kMaxDepth;
    const SceneT& scene;
    Ray<T> ray;    // world space
    GridRay<T> grid;  // cell space
    RGBA color{0, 0, 0, 0};
    bool anyHit = false;
    bool done = false;  // opaque hit or early ray termination
    Vec3<T> firstHit{0, 0, 0};  // the first shaded point, cell coordinates (when anyHit)
    BasicRayCounters<std::conditional_t<Spec::kCount, uint32_t, NoCount>> counters;
    Observer* observer = nullptr;
    int pixel = -1;  // y * width + x when rendering an image, else -1
    // An opaque hit found and not yet finished (finishHit; pending while
    // bracket.hit): its cubic, its bracket (unless `search`: the cell's
    // crossing is certain and its search left to finishHit), and the
    // segment's start and direction in cell coordinates.
    struct PendingHit {
        Cubic<T> f;
        IsoBracket<T> bracket;
        bool search;
        Vec3<T> q0, dq;
    };
    PendingHit hit{};

    // tStart: where the ray starts (core/beam.h; 0: at the eye).
    OCT_HOSTDEV RayContext(const SceneT& s, const Ray<T>& r, Observer* obs = nullptr, T tStart = T(0))
        : scene(s), ray(r), observer(obs) {
        Vec3<float> h = s.volume.halfExtent();
        grid = makeGridRay<T>(r, vcast<T>(s.volume.spacing), vcast<T>(h), s.volume.cells(), tStart);
    }

    OCT_HOSTDEV const OctreeLayout& layout() const { return scene.octree.layout; }
    // The min/max test of node (level, c); the observer sees it.
    // With masks (core/cell_mask.h), a leaf's test is whether any of its
    // cells' bits is set: the tree's own test and its cells' corner tests
    // in one word, which the walk then reads again from the cache.
    OCT_HOSTDEV bool mayContain(int level, Int3 c) const { return nodeHolds(level, c, readNode(level, c)); }

    // mayContain in two halves, for a traversal that works while the node's
    // texel is in flight: readNode reads the tree (always: a leaf that the
    // masks decide reads it too, unused), nodeHolds decides, from the masks
    // where they decide, and tells the observer. Together they are
    // mayContain, whatever runs between them.
    using NodeRange = MinMax<typename std::decay_t<decltype(SceneT::octree)>::Voxel>;
    OCT_HOSTDEV NodeRange readNode(int level, Int3 c) const { return scene.octree.node(level, c); }
    OCT_HOSTDEV bool nodeHolds(int level, Int3 c, const NodeRange& range) const {
        const CellMaskView& mask = scene.params.cellMask;
        const bool r = mask.enabled() && level == layout().depth - 1 && maskDecidesLeaves(layout())
                           ? mask.leafBits(c, layout().macroSize) != 0
                           : holds(range, scene.params.iso);
        if (observer) observer->nodeTest(level, r);
        return r;
    }

    // Box of trilinear cells covered by a level-`level` node, clipped to data.
    OCT_HOSTDEV void nodeCells(int level, Int3 c, Int3& lo, Int3& hi) const {
        int s = layout().nodeSize(level);
        OCT_UNROLL for (int a = 0; a < 3; ++a) {
            lo[a] = c[a] * s;
            hi[a] = minOf(lo[a] + s, grid.cells[a]) - 1;
        }
    }

    // Canonical per-cell processing of cell c, entered at event `in` and left
    // at event `out`; false once the ray is finished. The segment is
    // [in.t, out.t]: in is the latest of the cell's entry-plane events and
    // out the earliest of its exit-plane events in the order of core/grid.h,
    // whichever walk delivers them, so the segment is the cell's own (the
    // maximum/minimum of its planes' t, the data box included) and the pixel
    // depends only on the cells, never on the traversal.
    // voxels: c's corners as stored (the volume's cornerVoxels(c)).
    template <typename Voxels>
    OCT_HOSTDEV bool processCell(Int3 c, const Voxels& voxels, const Event<T>& in, const Event<T>& out) {
        ++counters.cellsStepped;
        const RenderParams& p = scene.params;
        // The empty test on the voxels as stored: two conversions instead of
        // eight, and the range in the voxel type's own min/max (integer
        // instructions for the integer types). Its bounds are those of the
        // converted corners exactly (CellVoxels). Both bounds are always
        // computed: no branch between them in the hottest loop.
        const bool holdsIso = cornersHoldIso(voxels, p.iso);  // core/cell_mask.h: the masks' predicate
        if (observer) observer->cell(c, holdsIso);
        if (!holdsIso) return true;  // the trilinear field stays inside its corner range
        ++counters.isoTests;
        const T iso = T(p.iso);
        const CellCorners<T> k = voxels.template as<T>();
        const T tIn = in.t, tOut = out.t;
        Vec3<T> cell{T(c.x), T(c.y), T(c.z)};
        Vec3<T> p0, p1;
        OCT_UNROLL for (int a = 0; a < 3; ++a) {
            p0[a] = clampTo(grid.o[a] + tIn * grid.d[a] - cell[a], T(0), T(1));
            p1[a] = clampTo(grid.o[a] + tOut * grid.d[a] - cell[a], T(0), T(1));
        }
        // The segment's ends lie exactly on the faces of the planes that
        // bound it. Computed as o + t*d - c, a face far from the eye misses
        // by an ulp of o (~6e-5 cell hundreds of cells away), so consecutive
        // cells' segments would leave a sliver between them whose crossing
        // belongs to neither cell. Set on those axes, they meet exactly.
        // (Unrolled with constant indices: a run-time index into grid.step
        // would take its address and put the whole context in local memory.)
        OCT_UNROLL for (int a = 0; a < 3; ++a) {
            if (a == in.axis) p0[a] = grid.step[a] > 0 ? T(0) : T(1);
            if (a == out.axis) p1[a] = grid.step[a] > 0 ? T(1) : T(0);
        }
        Cubic<T> f = segmentCubic(k, p0, p1, iso);
        // Opaque: the first crossing ends the ray (alpha 1 composites to 1,
        // at least ertAlpha, which validate keeps in (0, 1]).
        // A crossing that is certain from f's ends (certainCrossing) ends the
        // ray at once, its search left to finishHit with the rest.
        if (Spec::opaque(p.alpha)) {
            const bool certain = certainCrossing(f);
            const IsoBracket<T> h = certain ? IsoBracket<T>{true} : isoBracket(Spec::isoTest(p.isoTest), f);
            if (observer) observer->cellTested(h.hit);
            if (!h.hit) return true;
            hit = PendingHit{f, h, certain, cell + p0, p1 - p0};
            done = true;
            return false;
        }
        // Transparent: every crossing in the cell, front to back.
        T roots[3] = {};  // only [0, count) is read; set for the compiler's flow analysis
        const int count = isoRoots(Spec::isoTest(p.isoTest), f, roots);
        if (observer) observer->cellTested(count > 0);
        OCT_UNROLL for (int i = 0; i < 3; ++i) {  // constant indices: roots[] stays in registers
            if (i >= count) break;
            // A crossing exactly on the face shared with the previous cell
            // was composited there (at s = 1; intervals are closed).
            if (roots[i] == T(0) && tIn != grid.entry.t) continue;
            if (!shadeCrossing(cell + p0 + (p1 - p0) * roots[i])) return false;
        }
        return true;
    }

    // An opaque ray's crossing is decided in its cell (the bracket, or only
    // that there is one: certainCrossing) and finished after the traversal
    // (finishHit: the search where it was left, the root's refinement and the
    // shading), where a warp's lanes are together again: inside the walk,
    // every lane that hits at another step would run them alone while the
    // others wait. The same arithmetic on the same values, so the same pixel.
    OCT_HOSTDEV void finishHit() {
        if (!hit.bracket.hit) return;
        hit.bracket.hit = false;
        const IsoBracket<T> b = hit.search ? isoBracket(Spec::isoTest(scene.params.isoTest), hit.f) : hit.bracket;
        shadeCrossing(hit.q0 + hit.dq * b.root(hit.f));
    }

    // Shades the isosurface crossing at q (cell coordinates) and composites
    // it front to back (thesis 5.4.2); false once the ray is finished: an
    // opaque hit, or accumulated alpha past the early-termination threshold.
    // Every renderer's crossings end here, exact or marched.
    OCT_HOSTDEV bool shadeCrossing(Vec3<T> q) {
        const RenderParams& p = scene.params;
        // Flat: the surface colour, and no gradient read (--shading flat).
        const Vec3<T> c = Spec::lit(p.shading.lit) ? shadeHeadlight(scene.volume.gradient(q), ray.d, p.shading)
                                                   : vcast<T>(p.shading.color);
        compositeOver(color, c, Spec::alpha(p.alpha));
        if (!anyHit) firstHit = q;
        anyHit = true;
        if (color.a >= p.ertAlpha) {
            done = true;
            return false;
        }
        return true;
    }

    // A cell whose bit is clear, stepped over without reading its corners
    // (the decision processCell would make).
    OCT_HOSTDEV void maskedCell(Int3 c) {
        ++counters.cellsStepped;
        if (observer) observer->maskedCell(c);
    }

    // The canonical cell walk over the cells [lo, hi] (data cells: inside
    // [0, cells - 1], as GridWalker's kCells requires), entered at event e:
    // the very cells the continuous DDA visits there (core/grid.h), each
    // with its entry and exit event. False once the ray is finished.
    // No masks: this is dda's walk, the plain baseline.
    OCT_HOSTDEV bool walkCells(const Event<T>& e, Int3 lo, Int3 hi) {
        GridWalker<T, true> w;
        w.start(grid, e, lo, hi, 0);
        Event<T> left;
        return walkOn<false>(w, left);
    }

    // The canonical cell walk inside macro cell m, entered at event e (none:
    // a traversal that reaches leaf m without an entry event): the very
    // cells the continuous DDA visits there (core/grid.h). False once the ray
    // is finished.
    template <typename... Entry>
    OCT_HOSTDEV bool walkMacroCell(Int3 m, const Entry&... e) {
        static_assert(sizeof...(Entry) <= 1, "walkMacroCell(m) or walkMacroCell(m, entry event)");
        MacroCellRun<T> alone;
        return walkMacroCellRun(alone, m, e...);
    }

    // The cell walk of a run of macro cells the traversal enters one after
    // another in ray order (MacroCellRun): when the walk left the previous
    // one through the very event that enters m, it steps on instead of
    // starting again (GridWalker::stepInto: the state start would set, so
    // the cells, their events and the pixel are walkMacroCell's). False once
    // the ray is finished.
    OCT_HOSTDEV bool walkMacroCellRun(MacroCellRun<T>& run, Int3 m, const Event<T>& e) {
        Int3 lo, hi;
        nodeCells(layout().depth - 1, m, lo, hi);
        return walkMacroCellRun(run, m, e, lo, hi);
    }
    // The same, for a traversal that reaches leaf m without an entry event.
    OCT_HOSTDEV bool walkMacroCellRun(MacroCellRun<T>& run, Int3 m) {
        Int3 lo, hi;
        nodeCells(layout().depth - 1, m, lo, hi);
        return walkMacroCellRun(run, m, grid.boxEntry(lo, hi), lo, hi);
    }

private:
    // lo, hi: m's cells (nodeCells).
    OCT_HOSTDEV bool walkMacroCellRun(MacroCellRun<T>& run, Int3 m, const Event<T>& e, Int3 lo, Int3 hi) {
        ++counters.macroCellsEntered;
        if (observer) observer->macroCell(m);
        const Event<T>& left = run.left;
        const bool onward = run.live && left.t == e.t && left.axis == e.axis && left.rank == e.rank &&
                            run.w.stepInto(grid, left, lo, hi);
        if (!onward) run.w.start(grid, e, lo, hi, 0);
        run.live = true;
        return walkOn<true>(run.w, run.left);
    }

    // Walks w's cells from its current one until the ray is finished (false)
    // or leaves w's range (true); `left` is then the event that left it.
    // (Reading each cell's corners one step ahead, f8a1011-040bfbe, was
    // measured at 0.976-0.997 of this loop's FPS per renderer on an H200,
    // with 5-11 more registers: results/nvidia-h200/run-040bfbe/README.md.)
    // kMasked: with the scene's masks (core/cell_mask.h), a cell whose bit
    // is clear is stepped over without reading its corners (the decision
    // processCell would make). The brick's word is read once per brick.
    // Measured on an H200 (results/nvidia-h200/masks/): this loop 0.98-1.03
    // of the plain walk per renderer at 512^2 (geomeans over 11 pairs;
    // reference on spread lanes 1.13); the empty runs in a loop of their own
    // with a test at every cell for any set bit left ahead (83c4a98) 0.92-0.93,
    // that test once per walk (7393768) 0.98-1.03 with longer longest warps:
    // every instruction added to a step lengthens the slow warps more than
    // the skipped steps shorten them.
    template <bool kMasked>
    OCT_HOSTDEV bool walkOn(GridWalker<T, true>& w, Event<T>& left) {
        const CellMaskView& mask = scene.params.cellMask;
        if (kMasked && mask.enabled()) {
            uint32_t at = ~0u;
            uint64_t word = 0;
            for (;;) {
                const uint32_t i = mask.wordIndex(w.cell);  // the word first, as the corners below
                if (i != at) at = i, word = mask.word(i);
                left = w.nextEvent(grid);
                if ((word >> CellMaskView::bitIndex(w.cell)) & 1u) {
                    if (!processCell(w.cell, scene.volume.cornerVoxels(w.cell), w.current, left)) return false;
                } else {
                    maskedCell(w.cell);
                }
                if (!w.advanceTo(grid, left)) return true;
            }
        }
        for (;;) {
            // The corners first: their texels are in flight while the next
            // event is found (the same values in any order).
            const auto voxels = scene.volume.cornerVoxels(w.cell);
            left = w.nextEvent(grid);
            if (!processCell(w.cell, voxels, w.current, left)) return false;
            if (!w.advanceTo(grid, left)) return true;
        }
    }
};

template <typename T>
struct PixelResult {
    RGBA color;
    bool hit;
    RayCounters counters;
    Vec3<T> hitPoint;  // the first shaded point, cell coordinates (when hit)
};

// Traces one world-space ray with traversal `Traversal` (a struct with a
// static host/device `trace(ctx)`, see variants/): the one per-ray entry that
// rendering and ray-by-ray verification share. Rays that miss the data box
// end here (5.4.2, "Initialization"); the widened slab test only ever errs
// towards a hit, which the exact grid setup then settles.
// `pixel` (y * width + x, or -1) is what per-pixel inputs are indexed by;
// tStart is where the ray starts (the beam's, core/beam.h; 0: the eye).
template <typename Traversal, typename T, typename SceneT, typename Observer = NullObserver>
OCT_HOSTDEV PixelResult<T> traceRay(const SceneT& scene, const Ray<T>& r, Observer* obs = nullptr, int pixel = -1,
                                    T tStart = T(0)) {
    Vec3<T> h = vcast<T>(scene.volume.halfExtent());
    if (!intersectBox(r, -h, h, T(0), std::numeric_limits<T>::infinity()).hit) return {RGBA{0, 0, 0, 0}, false, {}, {0, 0, 0}};
    RayContext<T, SceneT, Observer> ctx(scene, r, obs, tStart);
    ctx.pixel = pixel;
    if (obs) obs->rayStart();
    if (ctx.grid.hit) Traversal::trace(ctx);
    ctx.finishHit();
    RayCounters n{};
    if constexpr (SceneT::Spec::kCount) n = ctx.counters;
    return {ctx.color, ctx.anyHit, n, ctx.firstHit};
}

// Renders pixel (x, y) of the scene's camera, from its tile's beam start.
template <typename Traversal, typename T, typename SceneT, typename Observer = NullObserver>
OCT_HOSTDEV PixelResult<T> renderPixel(const SceneT& scene, int x, int y, Observer* obs = nullptr) {
    return traceRay<Traversal, T>(scene, scene.camera.template ray<T>(x, y), obs, y * scene.camera.width + x,
                                  T(scene.params.beam.startAt(x, y)));
}

}  // namespace oct
