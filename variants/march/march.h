// Fixed-step ray marching (issue #12): what most volume renderers do instead
// of an exact cell test (NVIDIA's volumeRender sample, and the iso mode of
// most GPU volume renderers). It samples the trilinear field every h cells
// along the ray inside the data box, takes the first pair of consecutive
// samples whose f - iso differ in sign, refines that bracket by k bisection
// steps and shades the point the final bracket's linear interpolation gives
// (k = 0: the interpolation between the two samples). Knobs:
// RenderParams::marchStep (h), marchRefine (k), marchSkipEmpty.
//
// Bisection, not the secant: it keeps a bracket whatever the field does
// (the secant can leave the bracket, or stall at one end on a convex piece,
// as core/isosurface.h's header explains for regula falsi), so k samples buy
// a known 2^-k of the step, and one interpolation at the end, which costs no
// sample, gives most of what the secant would.
//
// Sample positions are a fixed lattice of the ray parameter from the data
// box entry, t_i = t_entry + i * dt with dt = h / |d| in cells (|d| the cell-
// space length of the direction), so skipping empty space cannot move them:
// with marchSkipEmpty the walk over the macro-cell grid (as `reference`
// does) marches only the lattice points inside non-empty macro cells, and
// on entering one after a skipped stretch it also takes the lattice point
// before it, the sample the full march would compare the first one with.
// The empty macro cells' samples all lie on one side of iso (their min/max
// excludes it), so the two marches see the same sign changes and give the
// same image (tested), with fewer samples. (The one exception is a sample
// that the macro walk assigns to an empty cell by its t while o + t d
// rounds into the neighbouring one: it needs iso within rounding of the
// empty cell's range.)
//
// It finds what the samples show: a surface thinner than h, or one the ray
// enters and leaves between two samples, is missed; that is the error the
// `error` command measures. Not an exact renderer (kExact = false): it sits
// outside the equivalence tests. Counter: `samples` (trilinear samples taken
// by the march, refinement included; shading's gradient is not counted).
#pragma once

#include "core/render.h"
#include "variants/params.h"

namespace oct {

struct MarchTraversal {
    static constexpr const char* kName = "march";
    static constexpr bool kExact = false;
    static constexpr bool kCooperative = false;  // samples, walks no macro cells (core/coop.h)
    // It samples the field at fixed steps: no iso test to choose, no cells
    // to record (variants.h samplesField).
    static constexpr bool kSamples = true;
    static constexpr bool kCellMasks = false;  // samples the field: no cell decisions to read (core/cell_mask.h)
    static constexpr RendererParam kParams[] = {
        RendererParam::makeReal("march_step", "march_step", "sampling step h, in cells along the ray",
                                &RenderParams::marchStep, 1e-4, 64, true),
        RendererParam::makeInteger("march_refine", "march_refine", "bisection steps k refining a sign change",
                                   &RenderParams::marchRefine, 0, 64, true),
        RendererParam::makeFlag("march_skip_empty", "march_skip_empty",
                                "skip macro cells whose min/max excludes iso (same sample lattice, same image)",
                                &RenderParams::marchSkipEmpty, true),
    };
    OCT_HOSTDEV static constexpr uint32_t stackBytes(int /*depth*/) { return 0; }

    template <typename Ctx>
    OCT_HOSTDEV static void trace(Ctx& ctx) {
        using T = typename Ctx::Scalar;
        const RenderParams& p = ctx.scene.params;
        const GridRay<T>& g = ctx.grid;
        const T len = length(g.d);  // cells per unit of t
        const T h = T(p.marchStep);
        if (!(h > T(0)) || !(len > T(0))) return;
        // The lattice starts at the data box entry, wherever the ray starts
        // (a beam start lies before every non-empty macro cell: core/beam.h).
        Marcher<Ctx> m{ctx, dataEntryT(g), h / len, T(p.iso)};
        // The last lattice point inside the box: floor((exit - entry) / dt).
        const T span = (g.exit.t - m.t0) / m.dt;
        const int last = span < T(1 << 30) ? int(std::floor(span)) : (1 << 30);
        // The lattice points before the ray's start lie in empty macro cells,
        // on one side of iso: starting one before the first past the start
        // compares the same signs the march from the entry does.
        const T skipped = (g.entry.t - m.t0) / m.dt;
        const int first = skipped > T(1) ? int(minOf(std::floor(skipped) - T(1), T(last + 1))) : 0;
        if (!p.marchSkipEmpty) {
            m.march(first, last);
            return;
        }
        const OctreeLayout& l = ctx.layout();
        const int leaf = l.depth - 1;
        GridWalker<T> w;
        w.start(g, g.entry, Int3{0, 0, 0}, Int3{l.leaves.x - 1, l.leaves.y - 1, l.leaves.z - 1}, l.macroLevels - 1);
        int next = first;  // the first lattice point not yet assigned to a macro cell
        do {
            ++ctx.counters.macroCellsVisited;
            // Lattice points with t <= the macro cell's exit belong to it.
            const T out = w.nextEvent(g).t;
            const T rel = (out - m.t0) / m.dt;
            const int end = rel < T(last) ? int(std::floor(rel)) : last;
            if (end >= next && ctx.mayContain(leaf, w.cell)) {
                ++ctx.counters.macroCellsEntered;
                if (ctx.observer) ctx.observer->macroCell(w.cell);
                if (!m.march(next, end)) return;
            } else if (end >= next) {
                // Skipped. Its first lattice point is still compared with the
                // last one marched: a crossing between them lies in the cell
                // before (the full march finds it there too).
                if (m.havePrev && m.prevIndex == next - 1 && !m.march(next, next)) return;
                m.havePrev = false;  // no sample to compare the next stretch with
            }
            next = maxOf(next, end + 1);
            if (next > last) return;
        } while (w.advance(g));
    }

private:
    // The t of the data box entry: g's entry had the ray started at the eye
    // (makeGridRay with tStart 0), bit for bit.
    template <typename T>
    OCT_HOSTDEV static T dataEntryT(const GridRay<T>& g) {
        T t = T(0);
        OCT_UNROLL for (int a = 0; a < 3; ++a)
            if (g.step[a] != 0) t = maxOf(t, g.planeT(a, g.entryPlane(a, 0, g.cells[a] - 1)));
        return t;
    }

    // The march over lattice points [i0, i1], continuing from the previous
    // sample when it is the lattice point i0 - 1.
    template <typename Ctx>
    struct Marcher {
        using T = typename Ctx::Scalar;
        Ctx& ctx;
        T t0, dt, iso;
        bool havePrev = false;
        int prevIndex = -1;
        T prevF = T(0);

        OCT_HOSTDEV T tAt(int i) const { return t0 + T(i) * dt; }
        OCT_HOSTDEV T f(T t) {
            ++ctx.counters.samples;
            const GridRay<T>& g = ctx.grid;
            return ctx.scene.volume.template sample<T>(g.o + g.d * t) - iso;
        }

        // False once the ray is finished (opaque hit or early termination).
        OCT_HOSTDEV bool march(int i0, int i1) {
            if (i1 < i0) return true;
            if (!havePrev || prevIndex != i0 - 1) {
                havePrev = i0 > 0;
                if (havePrev) prevF = f(tAt(i0 - 1));
            }
            for (int i = i0; i <= i1; ++i) {
                const T fi = f(tAt(i));
                if (havePrev && (prevF < T(0)) != (fi < T(0)) && !crossing(tAt(i - 1), prevF, tAt(i), fi)) {
                    prevIndex = i;
                    prevF = fi;
                    return false;
                }
                havePrev = true;
                prevIndex = i;
                prevF = fi;
            }
            return true;
        }

        // f changes sign between a and b: k bisection steps, then the final
        // bracket's linear interpolation; shades the point.
        OCT_HOSTDEV bool crossing(T a, T fa, T b, T fb) {
            const int k = ctx.scene.params.marchRefine;
            for (int s = 0; s < k; ++s) {
                const T m = T(0.5) * (a + b);
                const T fm = f(m);
                if ((fm < T(0)) == (fa < T(0))) {
                    a = m;
                    fa = fm;
                } else {
                    b = m;
                    fb = fm;
                }
            }
            const T den = fa - fb;  // nonzero: fa and fb lie on opposite sides of 0 (one may be 0)
            const T r = den != T(0) ? clampTo(fa / den, T(0), T(1)) : T(0.5);
            const T t = a + (b - a) * r;
            const GridRay<T>& g = ctx.grid;
            return ctx.shadeCrossing(g.o + g.d * t);
        }
    };
};

}  // namespace oct
