// Ray/isosurface tests inside one trilinear cell, written once for host and
// device. The field along a segment through the cell is a cubic (Parker et
// al., "Interactive ray tracing for isosurface rendering", 1998); the exact
// test splits the segment at the cubic's extrema so each piece is monotone
// and refines the first bracketing piece (Marmitt, Kleer, Wald, Friedrich,
// Slusallek, "Fast and accurate ray-voxel intersection techniques for
// iso-surface ray tracing", VMV 2004). The linear test is Marmitt's
// "Neubauer" variant: it looks only at the segment's end values.
//
// Rules (the tests in tests/isosurface_test.cpp pin each one down):
// - Intervals are closed: an end value exactly equal to iso (f == 0 at s = 0,
//   s = sBegin or s = 1) is a hit there. A crossing exactly on a shared face
//   can thus be reported by both cells (s = 1 here, s = 0 in the next); a
//   caller that counts crossings must drop one. Near-zero end values get no
//   tolerance: a grazing touch just outside the cell belongs to the cell
//   that holds the extremum.
// - A root at an interior extremum is reported once (a tangent, double root)
//   when f there is exactly 0, or when |f| <= 16 eps (|d3|+|d2|+|d1|+|d0|)
//   -- about the evaluation error of f -- and no root lies beside it (both
//   neighbouring breakpoints have its strict sign): the ray grazes the
//   surface and rounding may have put f on the wrong side. The tolerance
//   only adds such touches; it never moves or removes a crossing the signs
//   show, so a shallow dip below iso still gives its two crossings (keeping
//   the inside/outside parity), and a true tangent whose f(extremum) rounds
//   to the far side gives two roots within ~sqrt(tolerance / f'') of it, as
//   far as its precision allows.
// - A cubic that is identically zero (segment lies in the surface, e.g. a
//   constant cell equal to iso) has one root: the first point, sBegin.
// - Refinement is regula falsi with the Illinois modification (Dowell &
//   Jarratt 1971): plain repeated linear interpolation keeps one end fixed
//   on convex pieces and converges linearly; halving the retained end's
//   value restores superlinear convergence, so a bracket-width stop
//   (|b - a| < 1e-6 float, 1e-12 double) is reached in a few steps. The cap
//   (32 / 64) only bounds pathological inputs. The two end values always
//   have strictly opposite signs, so f1 - f0 never cancels.
// Everything is a pure function of its arguments (no state, the iteration
// count depends only on the inputs), so equal inputs give bit-identical
// outputs on one platform. Host and device may differ in the last bits
// because nvcc contracts a*b+c into FMA.
#pragma once

#include "core/hostdev.h"
#include "core/math.h"

#include <cmath>
#include <cstdint>

namespace oct {

enum class IsoTest : uint8_t { Exact, Linear };

// v[i + 2*j + 4*k] = rho_ijk, i along x.
template <typename T>
struct CellCorners {
    T v[8];
};

// t in [0,1] along the segment p0 -> p1 (meaningless when !hit).
template <typename T>
struct IsoHit {
    bool hit;
    T t;
};

// f(s) = d3 s^3 + d2 s^2 + d1 s + d0 (iso already subtracted from d0).
template <typename T>
struct Cubic {
    T d3, d2, d1, d0;
    // f(1), the value at the segment's far end. segmentCubic sets it to the
    // trilinear field there, computed like the next cell's d0: on a face the
    // trilinear lerp reduces exactly to the face's bilinear interpolant, so
    // two cells sharing a face see the same value there and cannot disagree
    // on its sign (a crossing within an ulp of the face is found in exactly
    // one of them). For a cubic given by its coefficients it is the
    // polynomial's value.
    T f1;

    Cubic() = default;
    OCT_HOSTDEV Cubic(T c3, T c2, T c1, T c0) : d3(c3), d2(c2), d1(c1), d0(c0), f1(((c3 + c2) + c1) + c0) {}
    OCT_HOSTDEV Cubic(T c3, T c2, T c1, T c0, T at1) : d3(c3), d2(c2), d1(c1), d0(c0), f1(at1) {}
    OCT_HOSTDEV OCT_INLINE T operator()(T s) const { return ((d3 * s + d2) * s + d1) * s + d0; }
    // The value at a breakpoint: s = 0 is d0 exactly, s = 1 is f1.
    OCT_HOSTDEV OCT_INLINE T at(T s) const { return s == T(1) ? f1 : (*this)(s); }
};

// Precision-dependent constants; functions rather than numeric_limits so
// device code needs no --expt-relaxed-constexpr.
template <typename T>
struct IsoTraits;
template <>
struct IsoTraits<float> {
    OCT_HOSTDEV static constexpr float eps() { return 1.1920929e-7f; }
    OCT_HOSTDEV static constexpr float refineTol() { return 1e-6f; }
    OCT_HOSTDEV static constexpr int maxRefine() { return 32; }
};
template <>
struct IsoTraits<double> {
    OCT_HOSTDEV static constexpr double eps() { return 2.220446049250313e-16; }
    OCT_HOSTDEV static constexpr double refineTol() { return 1e-12; }
    OCT_HOSTDEV static constexpr int maxRefine() { return 64; }
};

namespace detail {

// (1-t)a + tb rather than a + t(b-a): exact at both ends, so trilinear()
// returns the corner values at the corners.
template <typename T>
OCT_HOSTDEV OCT_INLINE T isoLerp(T a, T b, T t) { return (T(1) - t) * a + t * b; }

template <typename T>
OCT_HOSTDEV OCT_INLINE T bilerp(T v00, T v10, T v01, T v11, T u, T w) {
    return isoLerp(isoLerp(v00, v10, u), isoLerp(v01, v11, u), w);
}

template <typename T>
OCT_HOSTDEV OCT_INLINE bool oppositeSigns(T a, T b) { return (a < T(0) && b > T(0)) || (a > T(0) && b < T(0)); }
template <typename T>
OCT_HOSTDEV OCT_INLINE bool sameSign(T a, T b) { return (a < T(0) && b < T(0)) || (a > T(0) && b > T(0)); }

// Root of f in (a, b) given f(a) = fa, f(b) = fb of strictly opposite signs.
// Regula falsi + Illinois; see the header comment for why.
template <typename T>
OCT_HOSTDEV OCT_INLINE T refineRoot(const Cubic<T>& f, T a, T b, T fa, T fb) {
    T s = a + (b - a) * T(0.5);
    int kept = 0;  // +1: last step moved b (a kept), -1: last step moved a
    for (int it = 0; it < IsoTraits<T>::maxRefine(); ++it) {
        T den = fa - fb;  // |fa| + |fb| > 0 by the sign invariant
        T r = den != T(0) ? fa / den : T(0.5);
        s = clampTo(a + (b - a) * r, a, b);
        T fs = f.at(s);
        if (fs == T(0)) return s;
        if ((fs < T(0)) == (fa < T(0))) {
            a = s;
            fa = fs;
            if (kept == -1) fb *= T(0.5);
            kept = -1;
        } else {
            b = s;
            fb = fs;
            if (kept == 1) fa *= T(0.5);
            kept = 1;
        }
        if (b - a < IsoTraits<T>::refineTol()) break;
    }
    return s;
}

// Extrema of f strictly inside (lo, 1), increasing; returns how many (0-2).
// Roots of f' = A s^2 + B s + C by the cancellation-free form q = -(B +
// sign(B) sqrt(disc))/2, roots q/A and C/q (Numerical Recipes 5.6). Each
// quotient is formed only when its magnitude is < 1, so nothing is ever
// divided by ~0: as d3 -> 0 the root q/A leaves [0,1] and C/q tends to the
// quadratic's -C/B; with d3 = d2 = 0 (f linear) disc = 0 and there are none.
template <typename T>
OCT_HOSTDEV OCT_INLINE int cubicExtrema(const Cubic<T>& f, T lo, T e[2]) {
    T A = T(3) * f.d3, B = T(2) * f.d2, C = f.d1;
    T disc = B * B - T(4) * A * C;  // = 4 (d2^2 - 3 d1 d3), Marmitt step 2
    if (!(disc > T(0))) return 0;   // monotone (or an inflection with f' = 0)
    T sq = std::sqrt(disc);
    T q = T(-0.5) * (B < T(0) ? B - sq : B + sq);
    // Both candidates are kept in scalars and ordered by min/max, so nothing
    // is indexed at run time (GPU registers, no local memory).
    T r0 = T(0), r1 = T(0);
    bool has0 = false, has1 = false;
    if (std::fabs(q) < std::fabs(A)) {
        r0 = q / A;
        has0 = r0 > lo && r0 < T(1);
    }
    if (std::fabs(C) < std::fabs(q)) {
        r1 = C / q;
        has1 = r1 > lo && r1 < T(1);
    }
    int n = (has0 ? 1 : 0) + (has1 ? 1 : 0);
    if (n == 2) {
        e[0] = minOf(r0, r1);
        e[1] = maxOf(r0, r1);
        if (r0 == r1) n = 1;
    } else {
        e[0] = has0 ? r0 : r1;
    }
    return n;
}

// a_k for k in 0..3 by selects, never an index into memory (see
// exactRootsSearch).
template <typename T>
OCT_HOSTDEV OCT_INLINE T pick4(int k, T a0, T a1, T a2, T a3) {
    return k == 0 ? a0 : (k == 1 ? a1 : (k == 2 ? a2 : a3));
}

// Writes v to roots[i] through constant indices only (see cubicExtrema).
template <int MaxRoots, typename T>
OCT_HOSTDEV OCT_INLINE void storeRoot(T* roots, int i, T v) {
    OCT_UNROLL for (int j = 0; j < MaxRoots; ++j)
        if (j == i) roots[j] = v;
}

// True only when the exact test below finds no root of f anywhere in [0, 1]:
// a cheap proof from the Bernstein form, which skips the extrema (a square
// root and two divisions), the four evaluations and the sign logic for most
// cells whose corner range holds iso but whose segment crosses no surface
// (54-82% of the exact tests on the shipped volumes). On [0, 1],
// p(s) = sum_i B_i(s) beta_i with B_i >= 0, sum B_i = 1 and beta = (d0,
// d0 + d1/3, d0 + (2 d1 + d2)/3, d0 + d1 + d2 + d3), so p >= min beta_i. The
// betas are checked in their scaled forms (3 beta_1 = 3 d0 + d1, ...)
// against a margin M = 64 eps S, S = sum |d_i|: each computed form errs by at
// most gamma_3 times 3S (gamma_n = n u / (1 - n u), u = eps / 2), so every
// beta_i > M - gamma_3 S, and Horner's value at any float s in [0, 1) errs by
// at most gamma_6 S, so it is above (64 - 1.5 - 3) eps S, far above the
// grazing tolerance 16 eps S the test applies; f.at(1) is f1 itself, checked
// for the same strict sign. So every breakpoint value has that sign and is
// neither zero nor within the tolerance: no sign change, no touch, no root,
// exactly what the test computes (the same for negative values). M at least
// 2^-100 keeps underflow out of the error bounds; NaN or infinite
// coefficients fail the comparisons and go to the test.
template <typename T>
OCT_HOSTDEV OCT_INLINE bool provablyNoRoot(const Cubic<T>& f) {
    const T S = std::fabs(f.d3) + std::fabs(f.d2) + std::fabs(f.d1) + std::fabs(f.d0);
    const T M = T(64) * IsoTraits<T>::eps() * S;
    const T b1 = T(3) * f.d0 + f.d1, b2 = T(3) * f.d0 + T(2) * f.d1 + f.d2, b3 = ((f.d0 + f.d1) + f.d2) + f.d3;
    const T M3 = T(3) * M;
    const bool above = f.d0 > M && b1 > M3 && b2 > M3 && b3 > M && f.f1 > T(0);
    const bool below = f.d0 < -M && b1 < -M3 && b2 < -M3 && b3 < -M && f.f1 < T(0);
    return (above || below) && M >= T(0x1p-100);
}

// The search itself: breakpoints, values, signs. Each root goes to the sink
// in increasing order, as sink.exact(s) where f is zero (or touches) at the
// breakpoint s, or as sink.bracket(a, b, fa, fb) for a piece whose end
// values fa = f(a), fb = f(b) have strictly opposite signs (its one root is
// refineRoot's); either returns true once the sink wants no more roots.
template <typename T, typename Sink>
OCT_HOSTDEV OCT_INLINE void searchRoots(const Cubic<T>& f, T lo, Sink& sink) {
    if (!(lo <= T(1))) return;  // also rejects NaN
    lo = maxOf(lo, T(0));
    if (f.d3 == T(0) && f.d2 == T(0) && f.d1 == T(0)) {
        if (f.d0 == T(0)) sink.exact(lo);
        return;
    }
    // Breakpoints lo, the extrema inside, 1, and f there, in scalars: the
    // loop below runs over all four slots (k < n guards them) and picks them
    // by selects (pick4), so they stay in registers whether or not the loop
    // is unrolled (an array here went to local memory once a caller's loop
    // grew).
    T e[2];
    const int extrema = cubicExtrema(f, lo, e);
    const T b0 = lo, b1 = extrema > 0 ? e[0] : T(1), b2 = extrema > 1 ? e[1] : T(1), b3 = T(1);
    const int n = 1 + extrema + (lo < T(1) ? 1 : 0);
    const T F0 = f.at(b0), F1 = f.at(b1), F2 = f.at(b2), F3 = f.at(b3);
    const auto b = [&](int k) { return pick4(k, b0, b1, b2, b3); };
    const auto F = [&](int k) { return pick4(k, F0, F1, F2, F3); };
    T tol = T(16) * IsoTraits<T>::eps() *
            (std::fabs(f.d3) + std::fabs(f.d2) + std::fabs(f.d1) + std::fabs(f.d0));
    OCT_UNROLL for (int k = 0; k < 4; ++k) {
        if (k >= n) break;
        bool zero = F(k) == T(0);
        if (!zero && k > 0 && k + 1 < n && std::fabs(F(k)) <= tol)  // grazing touch, see the header
            zero = sameSign(F(k - 1), F(k)) && sameSign(F(k), F(k + 1));  // no root beside it
        if (zero && sink.exact(b(k))) return;
        if (k + 1 < n && oppositeSigns(F(k), F(k + 1)) && sink.bracket(b(k), b(k + 1), F(k), F(k + 1))) return;
    }
}

// searchRoots' sink that refines every root at once: up to MaxRoots of
// them, stored through constant indices.
template <int MaxRoots, typename T>
struct RootList {
    const Cubic<T>& f;
    T* roots;
    int count = 0;
    OCT_HOSTDEV OCT_INLINE bool exact(T s) {
        storeRoot<MaxRoots>(roots, count++, s);
        return count == MaxRoots;
    }
    OCT_HOSTDEV OCT_INLINE bool bracket(T a, T b, T fa, T fb) { return exact(refineRoot(f, a, b, fa, fb)); }
};

// Up to MaxRoots roots of f on [lo, 1], increasing, refined.
template <int MaxRoots, typename T>
OCT_HOSTDEV OCT_INLINE int exactRootsSearch(const Cubic<T>& f, T lo, T* roots) {
    RootList<MaxRoots, T> sink{f, roots};
    searchRoots(f, lo, sink);
    return sink.count;
}

// Up to MaxRoots roots of f on [lo, 1], increasing, by the rules above:
// none when provablyNoRoot says so, else the search (the same result either
// way).
template <int MaxRoots, typename T>
OCT_HOSTDEV OCT_INLINE int exactRootsFrom(const Cubic<T>& f, T lo, T* roots) {
    if (provablyNoRoot(f)) return 0;  // no root in [0, 1], hence none in [lo, 1]
    return exactRootsSearch<MaxRoots>(f, lo, roots);
}

}  // namespace detail

// Trilinear interpolation at p in cell-local coordinates [0,1]^3.
template <typename T>
OCT_HOSTDEV OCT_INLINE T trilinear(const CellCorners<T>& c, Vec3<T> p) {
    const T* v = c.v;
    return detail::isoLerp(detail::bilerp(v[0], v[1], v[2], v[3], p.x, p.y),
                           detail::bilerp(v[4], v[5], v[6], v[7], p.x, p.y), p.z);
}

// The cubic of the trilinear interpolant along p(s) = p0 + s (p1 - p0),
// p0/p1 in cell-local coordinates (Marmitt step 1: local, well-scaled
// coefficients). Written as the Taylor expansion at p0 -- value, gradient,
// Hessian, third derivative -- with each term a lerp of corner differences,
// which is the Parker et al. 1998 expansion regrouped so that d0 is exactly
// trilinear(p0) - iso and no term grows with distance from corner 000.
template <typename T>
OCT_HOSTDEV OCT_INLINE Cubic<T> segmentCubic(const CellCorners<T>& c, Vec3<T> p0, Vec3<T> p1, T iso) {
    const T* v = c.v;
    Vec3<T> a = p0, b = p1 - p0;
    // Gradient at a: bilinear interpolation of the edge differences.
    T gx = detail::bilerp(v[1] - v[0], v[3] - v[2], v[5] - v[4], v[7] - v[6], a.y, a.z);
    T gy = detail::bilerp(v[2] - v[0], v[3] - v[1], v[6] - v[4], v[7] - v[5], a.x, a.z);
    T gz = detail::bilerp(v[4] - v[0], v[5] - v[1], v[6] - v[2], v[7] - v[3], a.x, a.y);
    // Mixed second derivatives at a: lerps of the face cross differences.
    T cxy0 = (v[3] - v[2]) - (v[1] - v[0]), cxy1 = (v[7] - v[6]) - (v[5] - v[4]);
    T cxz0 = (v[5] - v[4]) - (v[1] - v[0]), cxz1 = (v[7] - v[6]) - (v[3] - v[2]);
    T cyz0 = (v[6] - v[4]) - (v[2] - v[0]), cyz1 = (v[7] - v[5]) - (v[3] - v[1]);
    T hxy = detail::isoLerp(cxy0, cxy1, a.z);
    T hxz = detail::isoLerp(cxz0, cxz1, a.y);
    T hyz = detail::isoLerp(cyz0, cyz1, a.x);
    T cxyz = cxy1 - cxy0;
    return Cubic<T>(cxyz * (b.x * b.y * b.z), hxy * b.x * b.y + hxz * b.x * b.z + hyz * b.y * b.z,
                    gx * b.x + gy * b.y + gz * b.z, trilinear(c, a) - iso, trilinear(c, p1) - iso);
}

// The first root of f on [sBegin, 1] before its refinement: the decision
// (hit) and what the root needs, so that an opaque ray can stop at the cell
// and refine after its walk (core/render.h, RayContext::finishHit). Either
// the root itself (refine false: a breakpoint where f is zero or touches,
// root a) or a piece [a, b] whose end values fa, fb have strictly opposite
// signs (refine true). root(f) is what the search would have returned then.
template <typename T>
struct IsoBracket {
    bool hit = false;
    bool refine = false;
    T a = T(0), b = T(0), fa = T(0), fb = T(0);
    OCT_HOSTDEV OCT_INLINE bool exact(T s) {
        hit = true;
        a = s;
        return true;
    }
    OCT_HOSTDEV OCT_INLINE bool bracket(T lo, T hi, T flo, T fhi) {
        hit = refine = true;
        a = lo, b = hi, fa = flo, fb = fhi;
        return true;
    }
    OCT_HOSTDEV OCT_INLINE T root(const Cubic<T>& f) const { return refine ? detail::refineRoot(f, a, b, fa, fb) : a; }
    OCT_HOSTDEV OCT_INLINE IsoHit<T> hitOf(const Cubic<T>& f) const { return {hit, hit ? root(f) : T(0)}; }
};

// Whether both tests find a crossing of f in [0, 1], known without running
// them: f's values at the segment's ends, the search's first and last
// breakpoint values (at(0), f1), have strictly opposite signs, f is not
// constant (the search's constant case looks at d0 alone), and sum |d_i| is
// far from overflow, so every breakpoint value the search computes inside
// (0, 1) (Horner's partial sums are bounded by it, times a few ulps) is
// finite and has a sign or is zero (f1, the field at the far end, may be
// infinite: it still has a sign). Then the search meets a zero (exact) before the sign
// changes or brackets the first piece where it does: exactIsoBracket(f).hit
// and linearIsoBracket(f).hit are true (tests/isosurface_test.cpp). An
// opaque ray's walk stops at such a cell and leaves the search to finishHit
// (core/render.h), where the lanes are together.
template <typename T>
OCT_HOSTDEV OCT_INLINE bool certainCrossing(const Cubic<T>& f) {
    const T S = std::fabs(f.d3) + std::fabs(f.d2) + std::fabs(f.d1) + std::fabs(f.d0);
    const bool varies = (f.d3 != T(0)) | (f.d2 != T(0)) | (f.d1 != T(0));
    return detail::oppositeSigns(f.at(T(0)), f.f1) & varies & (S < T(0x1p100));
}

// The exact test's first root in [sBegin, 1], unrefined: none when
// provablyNoRoot says so, else the search's first.
template <typename T>
OCT_HOSTDEV OCT_INLINE IsoBracket<T> exactIsoBracket(const Cubic<T>& f, T sBegin = T(0)) {
    IsoBracket<T> h;
    if (!detail::provablyNoRoot(f)) detail::searchRoots(f, sBegin, h);
    return h;
}

// First root in [sBegin, 1], refined. sBegin > 0 lets transparent compositing
// ask for the next crossing; the interval is closed, so pass a value past the
// last root (or use exactIsoRoots) to avoid finding a root exactly at sBegin
// twice.
template <typename T>
OCT_HOSTDEV OCT_INLINE IsoHit<T> exactIsoTest(const Cubic<T>& f, T sBegin = T(0)) { return exactIsoBracket(f, sBegin).hitOf(f); }

// Every root in [0,1], increasing (at most 3 for a non-zero cubic).
template <typename T>
OCT_HOSTDEV OCT_INLINE int exactIsoRoots(const Cubic<T>& f, T roots[3]) {
    return detail::exactRootsFrom<3>(f, T(0), roots);
}

// Neubauer (Marmitt et al. 2004): sign test on f(sBegin), f(1) only, then the
// same refinement. Misses two crossings inside one cell by design.
template <typename T>
OCT_HOSTDEV OCT_INLINE IsoBracket<T> linearIsoBracket(const Cubic<T>& f, T sBegin = T(0)) {
    IsoBracket<T> h;
    if (!(sBegin <= T(1))) return h;
    T lo = maxOf(sBegin, T(0));
    T f0 = f.at(lo), f1 = f.f1;
    if (f0 == T(0)) h.exact(lo);
    else if (f1 == T(0)) h.exact(T(1));
    else if (detail::oppositeSigns(f0, f1)) h.bracket(lo, T(1), f0, f1);
    return h;
}
template <typename T>
OCT_HOSTDEV OCT_INLINE IsoHit<T> linearIsoTest(const Cubic<T>& f, T sBegin = T(0)) { return linearIsoBracket(f, sBegin).hitOf(f); }

// 0 or 1 root; same signature as exactIsoRoots so callers can switch kinds.
template <typename T>
OCT_HOSTDEV OCT_INLINE int linearIsoRoots(const Cubic<T>& f, T roots[3]) {
    IsoHit<T> h = linearIsoTest(f, T(0));
    if (h.hit) roots[0] = h.t;
    return h.hit ? 1 : 0;
}

template <typename T>
OCT_HOSTDEV OCT_INLINE IsoBracket<T> isoBracket(IsoTest kind, const Cubic<T>& f, T sBegin = T(0)) {
    return kind == IsoTest::Exact ? exactIsoBracket(f, sBegin) : linearIsoBracket(f, sBegin);
}
template <typename T>
OCT_HOSTDEV OCT_INLINE IsoHit<T> isoTest(IsoTest kind, const Cubic<T>& f, T sBegin = T(0)) {
    return isoBracket(kind, f, sBegin).hitOf(f);
}

template <typename T>
OCT_HOSTDEV OCT_INLINE int isoRoots(IsoTest kind, const Cubic<T>& f, T roots[3]) {
    return kind == IsoTest::Exact ? exactIsoRoots(f, roots) : linearIsoRoots(f, roots);
}

}  // namespace oct
