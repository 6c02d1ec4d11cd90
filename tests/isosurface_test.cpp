// Tests for core/isosurface.h: the cubic against trilinear interpolation, the
// exact test against a long-double reference on random cells, and named
// adversarial cases (Marmitt et al. 2004's numerical traps; shared/NOTES.md).
#include "core/isosurface.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

namespace {

using oct::CellCorners;
using oct::Cubic;
using oct::IsoHit;
using oct::Vec3;
using LD = long double;

// ---------------------------------------------------------------------------
// Long-double reference, independent of segmentCubic: the trilinear field
// (corner weights, not the cubic's coefficients) is evaluated at s = 0, 1/3,
// 2/3, 1 and the unique cubic through those values is used in Newton form. It
// is sampled at 4096 steps; discrete extrema are polished by golden-section
// search so a narrow double crossing between two samples is not missed; each
// bracket is bisected to 1e-15.

struct RefCell {
    LD y[4];  // Newton forward differences of the field at u = 0..3 (s = u/3)
    LD iso;
};

template <typename T>
RefCell toRef(const CellCorners<T>& c, Vec3<T> p0, Vec3<T> p1, T iso) {
    RefCell r;
    LD y[4];
    for (int n = 0; n < 4; ++n) {
        LD s = LD(n) / 3, p[3];
        for (int a = 0; a < 3; ++a) p[a] = LD(p0[a]) + s * (LD(p1[a]) - LD(p0[a]));
        if (n == 3)
            for (int a = 0; a < 3; ++a) p[a] = LD(p1[a]);
        LD sum = 0;
        for (int k = 0; k < 2; ++k)
            for (int j = 0; j < 2; ++j)
                for (int i = 0; i < 2; ++i) {
                    LD w = (i ? p[0] : 1 - p[0]) * (j ? p[1] : 1 - p[1]) * (k ? p[2] : 1 - p[2]);
                    sum += w * LD(c.v[i + 2 * j + 4 * k]);
                }
        y[n] = sum;
    }
    r.y[0] = y[0];
    r.y[1] = y[1] - y[0];
    r.y[2] = y[2] - 2 * y[1] + y[0];
    r.y[3] = y[3] - 3 * y[2] + 3 * y[1] - y[0];
    r.iso = LD(iso);
    return r;
}

LD refField(const RefCell& c, LD s, LD isoShift) {
    LD u = 3 * s;
    return c.y[0] + u * (c.y[1] + (u - 1) / 2 * (c.y[2] + (u - 2) / 3 * c.y[3])) - (c.iso + isoShift);
}

struct RefRoots {
    int n = 0;
    LD r[8];
    bool empty() const { return n == 0; }
    LD front() const { return r[0]; }
};

// All roots in [sBegin, 1], increasing.
RefRoots refRoots(const RefCell& c, LD sBegin, LD isoShift = 0) {
    constexpr int N = 4096;
    LD s[N + 1], g[N + 1];
    for (int i = 0; i <= N; ++i) {
        s[i] = i == N ? LD(1) : sBegin + (1 - sBegin) * LD(i) / LD(N);
        g[i] = refField(c, s[i], isoShift);
    }
    // Polished extrema, keyed by the sample index they follow.
    int extAfter[8];
    LD ext[8], gext[8];
    int ne = 0;
    for (int i = 1; i < N && ne < 8; ++i) {
        LD d0 = g[i] - g[i - 1], d1 = g[i + 1] - g[i];
        if (!((d0 > 0 && d1 < 0) || (d0 < 0 && d1 > 0))) continue;
        LD sign = d0 > 0 ? 1 : -1;  // maximise sign*g
        LD a = s[i - 1], b = s[i + 1];
        const LD phi = (std::sqrt(LD(5)) - 1) / 2;
        LD x1 = b - phi * (b - a), x2 = a + phi * (b - a);
        LD f1 = sign * refField(c, x1, isoShift), f2 = sign * refField(c, x2, isoShift);
        for (int it = 0; it < 80; ++it) {
            if (f1 > f2) {
                b = x2; x2 = x1; f2 = f1;
                x1 = b - phi * (b - a); f1 = sign * refField(c, x1, isoShift);
            } else {
                a = x1; x1 = x2; f1 = f2;
                x2 = a + phi * (b - a); f2 = sign * refField(c, x2, isoShift);
            }
        }
        LD e = (a + b) / 2;
        extAfter[ne] = e < s[i] ? i - 1 : i;
        ext[ne] = e;
        gext[ne++] = refField(c, e, isoShift);
    }
    RefRoots out;
    auto push = [&](LD r) {
        if (out.n < 8 && (out.n == 0 || out.r[out.n - 1] != r)) out.r[out.n++] = r;
    };
    auto bracket = [&](LD a, LD b, LD ga, LD gb) {
        if (ga == 0) push(a);
        if (!((ga < 0 && gb > 0) || (ga > 0 && gb < 0))) return;
        while (b - a > LD(1e-15)) {
            LD m = (a + b) / 2, gm = refField(c, m, isoShift);
            if (gm == 0) { a = b = m; break; }
            if ((gm < 0) == (ga < 0)) a = m; else b = m;
        }
        push((a + b) / 2);
    };
    int e = 0;
    for (int i = 0; i < N; ++i) {
        LD a = s[i], ga = g[i];
        for (; e < ne && extAfter[e] == i; ++e) {
            bracket(a, ext[e], ga, gext[e]);
            a = ext[e];
            ga = gext[e];
        }
        bracket(a, s[i + 1], ga, g[i + 1]);
    }
    if (g[N] == 0) push(s[N]);
    return out;
}

// ---------------------------------------------------------------------------
// Random cells.

template <typename T>
struct Case {
    CellCorners<T> c;
    Vec3<T> p0, p1;
    T iso;
};

template <typename T>
Vec3<T> randomInside(std::mt19937_64& rng) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    return {T(u(rng)), T(u(rng)), T(u(rng))};
}

// A point on a random face of [0,1]^3, as the traversal delivers them.
template <typename T>
Vec3<T> randomOnFace(std::mt19937_64& rng) {
    Vec3<T> p = randomInside<T>(rng);
    int axis = int(rng() % 3);
    p[axis] = (rng() & 1) ? T(1) : T(0);
    return p;
}

// mode 0: iso uniform in the corner range; 1: iso = the field at a random
// point of the segment (at least one crossing); 2: like 1 with face end
// points; 3: uint8-like integer corners and iso = k + 0.5 (exact zeros and
// cancellation as in real 8-bit data).
template <typename T>
Case<T> randomCase(std::mt19937_64& rng, int mode) {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Case<T> k;
    for (int i = 0; i < 8; ++i)
        k.c.v[i] = mode == 3 ? T(std::floor(u(rng) * 256)) : T(2 * u(rng) - 1);
    k.p0 = mode >= 2 ? randomOnFace<T>(rng) : randomInside<T>(rng);
    k.p1 = mode >= 2 ? randomOnFace<T>(rng) : randomInside<T>(rng);
    T lo = *std::min_element(k.c.v, k.c.v + 8), hi = *std::max_element(k.c.v, k.c.v + 8);
    if (mode == 0) {
        k.iso = T(lo + (hi - lo) * u(rng));
    } else if (mode == 3) {
        k.iso = T(std::floor(u(rng) * 255) + 0.5);
    } else {
        T s = T(u(rng));
        k.iso = oct::trilinear(k.c, k.p0 + s * (k.p1 - k.p0));
    }
    return k;
}

template <typename T>
T maxAbs(const Case<T>& k) {
    T m = std::fabs(k.iso);
    for (T v : k.c.v) m = std::max(m, std::fabs(v));
    return m;
}

template <typename T>
struct Tol;
template <>
struct Tol<float> {
    static constexpr double s = 1e-4, eps = 1.1920929e-7;
};
template <>
struct Tol<double> {
    static constexpr double s = 1e-9, eps = 2.220446049250313e-16;
};

struct Stats {
    long cells = 0, refHits = 0, rawAgree = 0, excusedEnd = 0, excusedTouch = 0, unexcused = 0;
    long sChecked = 0, sBad = 0, sExcused = 0;
    long rootsAgree = 0;
    double maxErr = 0, maxBackward = 0;  // backward error in units of eps (max|corner| + |iso|)
};

// Checks the first hit at/after sBegin against the reference. A disagreement
// is excused when it is backward stable: the reference for iso +- delta
// (delta = 64 eps (max|corner| + |iso|), the rounding already committed when
// building the cubic) gives the tested answer. Those are the crossings
// within rounding of an end point and the near-tangent touches.
template <typename T>
void checkFirst(const Case<T>& k, T sBegin, Stats& st) {
    Cubic<T> f = oct::segmentCubic(k.c, k.p0, k.p1, k.iso);
    IsoHit<T> h = oct::exactIsoTest(f, sBegin);
    RefCell rc = toRef(k.c, k.p0, k.p1, k.iso);
    RefRoots ref = refRoots(rc, LD(sBegin));
    ++st.cells;
    bool refHit = !ref.empty();
    st.refHits += refHit;
    LD delta = 64 * Tol<T>::eps * LD(maxAbs(k));
    auto nearEnd = [&](LD s) { return s - LD(sBegin) < 1e-4L || 1 - s < 1e-4L; };
    if (h.hit != refHit) {
        RefRoots lo = refRoots(rc, LD(sBegin), -delta), hi = refRoots(rc, LD(sBegin), delta);
        bool ok = (!lo.empty()) == h.hit || (!hi.empty()) == h.hit;
        LD where = h.hit ? LD(h.t) : ref.front();
        if (!ok) {
            ++st.unexcused;
            if (st.unexcused <= 5)
                std::printf("  unexcused: hit=%d t=%.9g ref=%d roots first=%.12Lg\n", int(h.hit),
                            double(h.t), ref.n, refHit ? ref.front() : -1.0L);
        } else if (nearEnd(where)) {
            ++st.excusedEnd;
        } else {
            ++st.excusedTouch;
        }
        return;
    }
    ++st.rawAgree;
    if (!h.hit) return;
    ++st.sChecked;
    st.maxBackward = std::max(st.maxBackward, double(std::fabs(refField(rc, LD(h.t), 0)) / (Tol<T>::eps * LD(maxAbs(k)))));
    LD err = std::fabs(LD(h.t) - ref.front());
    if (err < LD(Tol<T>::s)) {
        st.maxErr = std::max(st.maxErr, double(err));
        return;
    }
    // Ill-conditioned root (small slope, near-double root): accept it when
    // backward stable, i.e. h.t is an exact root for some iso within delta.
    LD backward = std::fabs(refField(rc, LD(h.t), 0));
    st.maxBackward = std::max(st.maxBackward, double(backward / (Tol<T>::eps * LD(maxAbs(k)))));
    if (backward <= delta) {
        ++st.sExcused;
    } else {
        ++st.sBad;
        if (st.sBad <= 5)
            std::printf("  s mismatch: t=%.12g ref=%.12Lg backward error %.3Lg\n", double(h.t), ref.front(),
                        backward);
    }
}

void report(const char* name, const Stats& st) {
    std::printf(
        "%s: %ld cells, %ld ref hits, raw agreement %.4f%% (excused near end %ld, near touch %ld, "
        "unexcused %ld); s checked %ld, max |s-s_ref| %.3g, excused %ld, bad %ld; max backward error %.3g eps\n",
        name, st.cells, st.refHits, 100.0 * st.rawAgree / st.cells, st.excusedEnd, st.excusedTouch,
        st.unexcused, st.sChecked, st.maxErr, st.sExcused, st.sBad, st.maxBackward);
}

template <typename T>
void runRandom(const char* name, int mode, long n, uint64_t seed, bool randomBegin) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Stats st;
    for (long i = 0; i < n; ++i) {
        Case<T> k = randomCase<T>(rng, mode);
        checkFirst(k, randomBegin ? T(u(rng)) : T(0), st);
    }
    report(name, st);
    EXPECT_GE(double(st.rawAgree) / st.cells, 0.999) << name;
    EXPECT_EQ(st.unexcused, 0) << name;
    EXPECT_EQ(st.sBad, 0) << name;
}

template <typename T>
CellCorners<T> cellFrom(T (*rho)(T, T, T)) {
    CellCorners<T> c;
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < 2; ++j)
            for (int i = 0; i < 2; ++i) c.v[i + 2 * j + 4 * k] = rho(T(i), T(j), T(k));
    return c;
}

// ---------------------------------------------------------------------------

template <typename T>
void checkSegmentCubic(T tol, uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    double worst = 0;
    for (int n = 0; n < 20000; ++n) {
        Case<T> k = randomCase<T>(rng, n % 4);
        Cubic<T> f = oct::segmentCubic(k.c, k.p0, k.p1, k.iso);
        ASSERT_EQ(f.d0, oct::trilinear(k.c, k.p0) - k.iso);  // Marmitt step 1: d0 is the entry value
        T scale = maxAbs(k);
        for (int m = 0; m < 16; ++m) {
            T s = T(u(rng));
            T want = oct::trilinear(k.c, k.p0 + s * (k.p1 - k.p0)) - k.iso;
            double err = std::fabs(double(f(s)) - double(want)) / double(scale);
            worst = std::max(worst, err);
            ASSERT_LE(err, double(tol)) << "s=" << s;
        }
    }
    std::printf("segmentCubic vs trilinear: worst relative error %.3g\n", worst);
}

TEST(SegmentCubic, MatchesTrilinearFloat) { checkSegmentCubic<float>(1e-5f, 1); }
TEST(SegmentCubic, MatchesTrilinearDouble) { checkSegmentCubic<double>(1e-12, 2); }

TEST(SegmentCubic, TrilinearAtCornersIsExact) {
    CellCorners<float> c{{0.1f, -2.f, 3.5f, 7.f, -1.f, 0.25f, 9.f, -4.f}};
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < 2; ++j)
            for (int i = 0; i < 2; ++i)
                EXPECT_EQ(oct::trilinear(c, Vec3<float>{float(i), float(j), float(k)}), c.v[i + 2 * j + 4 * k]);
}

// >= 10^5 random cells per precision in total (modes 0-3), plus sBegin > 0.
TEST(ExactVsReference, FloatRandomIso) { runRandom<float>("float mode0 iso in range", 0, 30000, 11, false); }
TEST(ExactVsReference, FloatCrossingInside) { runRandom<float>("float mode1 iso on segment", 1, 25000, 12, false); }
TEST(ExactVsReference, FloatFacePoints) { runRandom<float>("float mode2 face end points", 2, 25000, 13, false); }
TEST(ExactVsReference, FloatUint8Like) { runRandom<float>("float mode3 uint8 corners", 3, 20000, 14, false); }
TEST(ExactVsReference, FloatRandomBegin) { runRandom<float>("float mode1 random sBegin", 1, 10000, 15, true); }
TEST(ExactVsReference, DoubleRandomIso) { runRandom<double>("double mode0 iso in range", 0, 30000, 21, false); }
TEST(ExactVsReference, DoubleCrossingInside) { runRandom<double>("double mode1 iso on segment", 1, 25000, 22, false); }
TEST(ExactVsReference, DoubleFacePoints) { runRandom<double>("double mode2 face end points", 2, 25000, 23, false); }
TEST(ExactVsReference, DoubleUint8Like) { runRandom<double>("double mode3 uint8 corners", 3, 20000, 24, false); }
TEST(ExactVsReference, DoubleRandomBegin) { runRandom<double>("double mode1 random sBegin", 1, 10000, 25, true); }

// max |g| over [a, b] (a cubic: dense sampling suffices for the test's purpose).
LD maxAbsOn(const RefCell& c, LD a, LD b) {
    if (a > b) std::swap(a, b);
    LD m = 0;
    for (int i = 0; i <= 64; ++i) m = std::max(m, std::fabs(refField(c, a + (b - a) * LD(i) / 64, 0)));
    return m;
}

// exactIsoRoots enumerates the same roots as the reference (count and values).
// A disagreement is excused when every tested root is backward stable and
// every reference root is within 1e-4/1e-9 of a tested root, or joined to one
// (or to its neighbouring reference root: a dip shallower than rounding) by a
// stretch where |f| <= delta -- roots that precision T cannot tell apart.
template <typename T>
void checkAllRoots(uint64_t seed) {
    std::mt19937_64 rng(seed);
    long n = 20000, agree = 0, excused = 0, unexcused = 0;
    for (long i = 0; i < n; ++i) {
        Case<T> k = randomCase<T>(rng, int(i % 4));
        Cubic<T> f = oct::segmentCubic(k.c, k.p0, k.p1, k.iso);
        T roots[3];
        int m = oct::exactIsoRoots(f, roots);
        RefCell rc = toRef(k.c, k.p0, k.p1, k.iso);
        RefRoots ref = refRoots(rc, 0);
        for (int r = 1; r < m; ++r) ASSERT_LT(roots[r - 1], roots[r]);
        bool same = m == ref.n;
        for (int r = 0; same && r < m; ++r) same = std::fabs(LD(roots[r]) - ref.r[r]) < LD(Tol<T>::s);
        if (same) {
            ++agree;
            continue;
        }
        LD delta = 64 * Tol<T>::eps * LD(maxAbs(k));
        bool ok = true;
        for (int r = 0; r < m; ++r) ok = ok && std::fabs(refField(rc, LD(roots[r]), 0)) <= delta;
        for (int q = 0; ok && q < ref.n; ++q) {
            bool covered = false;
            for (int r = 0; r < m && !covered; ++r)
                covered = std::fabs(LD(roots[r]) - ref.r[q]) < LD(Tol<T>::s) || maxAbsOn(rc, ref.r[q], LD(roots[r])) <= delta;
            if (q > 0) covered = covered || maxAbsOn(rc, ref.r[q - 1], ref.r[q]) <= delta;
            if (q + 1 < ref.n) covered = covered || maxAbsOn(rc, ref.r[q], ref.r[q + 1]) <= delta;
            ok = covered;
        }
        if (ok) {
            ++excused;
        } else if (++unexcused <= 5) {
            std::printf("  unexcused: %d roots (%.9g %.9g %.9g), reference %d (%.9Lg %.9Lg %.9Lg)\n", m,
                        m > 0 ? double(roots[0]) : -1, m > 1 ? double(roots[1]) : -1,
                        m > 2 ? double(roots[2]) : -1, ref.n, ref.n > 0 ? ref.r[0] : -1, ref.n > 1 ? ref.r[1] : -1,
                        ref.n > 2 ? ref.r[2] : -1);
        }
    }
    std::printf("exactIsoRoots vs reference (%s): %.4f%% of %ld cells agree on every root; excused %ld, "
                "unexcused %ld\n",
                sizeof(T) == 4 ? "float" : "double", 100.0 * agree / n, n, excused, unexcused);
    EXPECT_GE(double(agree) / n, 0.999);
    EXPECT_EQ(unexcused, 0);
}
TEST(ExactVsReference, AllRootsFloat) { checkAllRoots<float>(31); }
TEST(ExactVsReference, AllRootsDouble) { checkAllRoots<double>(32); }

TEST(ExactVsReference, FloatAgreesWithDouble) {
    std::mt19937_64 rng(41);
    long n = 100000, hitAgree = 0, sAgree = 0, hits = 0;
    for (long i = 0; i < n; ++i) {
        Case<float> k = randomCase<float>(rng, int(i % 4));
        Case<double> kd;
        for (int j = 0; j < 8; ++j) kd.c.v[j] = k.c.v[j];
        kd.p0 = oct::vcast<double>(k.p0);
        kd.p1 = oct::vcast<double>(k.p1);
        kd.iso = k.iso;
        IsoHit<float> hf = oct::exactIsoTest(oct::segmentCubic(k.c, k.p0, k.p1, k.iso));
        IsoHit<double> hd = oct::exactIsoTest(oct::segmentCubic(kd.c, kd.p0, kd.p1, kd.iso));
        if (hf.hit != hd.hit) continue;
        ++hitAgree;
        if (!hf.hit) continue;
        ++hits;
        sAgree += std::fabs(double(hf.t) - hd.t) < 1e-4;
    }
    std::printf("float vs double: hit agreement %.4f%% of %ld, s within 1e-4 on %.4f%% of %ld hits\n",
                100.0 * hitAgree / n, n, 100.0 * sAgree / hits, hits);
    EXPECT_GE(double(hitAgree) / n, 0.999);
    EXPECT_GE(double(sAgree) / hits, 0.999);
}

// ---------------------------------------------------------------------------
// Named adversarial cases. The saddle cell rho = a + b (2x-1)(2y-1) along the
// xy diagonal at z = 1/2 gives f(s) = b (2s-1)^2 + a - iso exactly.

template <typename T>
CellCorners<T> saddle(T a, T b) {
    CellCorners<T> c;
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < 2; ++j)
            for (int i = 0; i < 2; ++i) c.v[i + 2 * j + 4 * k] = a + b * T(2 * i - 1) * T(2 * j - 1);
    return c;
}

template <typename T>
class IsoTyped : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(IsoTyped, Scalars);

TYPED_TEST(IsoTyped, DoubleCrossingExactFindsLinearMisses) {
    using T = TypeParam;
    Cubic<T> f = oct::segmentCubic(saddle<T>(0, 1), {0, 0, T(0.5)}, {1, 1, T(0.5)}, T(0.5));
    EXPECT_EQ(f(0), f(1));  // same sign at both ends: f1 - f0 = 0
    EXPECT_GT(f(0), 0);
    IsoHit<T> e = oct::exactIsoTest(f);
    ASSERT_TRUE(e.hit);
    EXPECT_NEAR(double(e.t), 0.5 - std::sqrt(0.125), 1e-6);
    EXPECT_FALSE(oct::linearIsoTest(f).hit);
    T roots[3];
    ASSERT_EQ(oct::exactIsoRoots(f, roots), 2);
    EXPECT_NEAR(double(roots[1]), 0.5 + std::sqrt(0.125), 1e-6);
    EXPECT_EQ(oct::linearIsoRoots(f, roots), 0);
    EXPECT_EQ(oct::isoTest(oct::IsoTest::Exact, f).t, e.t);
    EXPECT_FALSE(oct::isoTest(oct::IsoTest::Linear, f).hit);
}

TYPED_TEST(IsoTyped, TangentRootAtExtremum) {
    using T = TypeParam;
    // Exactly representable: f(0.5) == 0 exactly.
    Cubic<T> f = oct::segmentCubic(saddle<T>(0, 1), {0, 0, T(0.5)}, {1, 1, T(0.5)}, T(0));
    IsoHit<T> h = oct::exactIsoTest(f);
    ASSERT_TRUE(h.hit);
    EXPECT_EQ(h.t, T(0.5));
    T roots[3];
    ASSERT_EQ(oct::exactIsoRoots(f, roots), 1);  // a double root is reported once
    EXPECT_FALSE(oct::linearIsoTest(f).hit);
    // Scaled and offset: f(0.5) is zero only up to rounding. If it rounds to
    // iso's side the tolerance reports the touch at 0.5; if it rounds past,
    // the two crossings lie within sqrt(tolerance / f'') of 0.5 (the root of
    // a double root is determined to ~sqrt(eps) only).
    Cubic<T> g = oct::segmentCubic(saddle<T>(T(3.1), T(7.3)), {0, 0, T(0.5)}, {1, 1, T(0.5)}, T(3.1));
    h = oct::exactIsoTest(g);
    ASSERT_TRUE(h.hit);
    EXPECT_NEAR(double(h.t), 0.5, std::sqrt(64 * double(oct::IsoTraits<T>::eps())));
    // Cubic tangent: f = (s - 0.3)^2 (s + 1) touches at 0.3 with d3 != 0.
    Cubic<T> c{1, T(0.4), T(-0.51), T(0.09)};
    h = oct::exactIsoTest(c);
    ASSERT_TRUE(h.hit);
    EXPECT_NEAR(double(h.t), 0.3, 1e-6);
}

TYPED_TEST(IsoTyped, TangentToleranceBoundary) {
    using T = TypeParam;
    const T eps = oct::IsoTraits<T>::eps();
    // f = s^2 - s + 1/4 + gap; scale ~ 2.25, tolerance 16 eps scale = 36 eps.
    Cubic<T> touch{0, 1, -1, T(0.25) + T(8) * eps};
    EXPECT_TRUE(oct::exactIsoTest(touch).hit);  // within evaluation error: a touch
    Cubic<T> gap{0, 1, -1, T(0.25) + T(1e4) * eps};
    EXPECT_FALSE(oct::exactIsoTest(gap).hit);  // a clear miss
    Cubic<T> dip{0, 1, -1, T(0.25) - T(8) * eps};
    T roots[3];
    ASSERT_EQ(oct::exactIsoRoots(dip, roots), 2);  // a genuine shallow dip keeps both crossings
    EXPECT_LT(roots[0], T(0.5));
    EXPECT_GT(roots[1], T(0.5));
    // Snapped touches are reported once; an extremum touching from either side.
    ASSERT_EQ(oct::exactIsoRoots(touch, roots), 1);
    EXPECT_EQ(roots[0], T(0.5));
    Cubic<T> fromBelow{0, -1, 1, T(-0.25) - T(8) * eps};
    ASSERT_TRUE(oct::exactIsoTest(fromBelow).hit);
    EXPECT_EQ(oct::exactIsoTest(fromBelow).t, T(0.5));
}

TYPED_TEST(IsoTyped, AxisParallelIsLinear) {
    using T = TypeParam;
    CellCorners<T> c{{T(0.1), T(0.9), T(-0.3), T(0.7), T(0.2), T(-0.8), T(0.5), T(0.4)}};
    for (int axis = 0; axis < 3; ++axis) {
        Vec3<T> p0{T(0.3), T(0.6), T(0.7)}, p1 = p0;
        p0[axis] = 0;
        p1[axis] = 1;
        T iso = (oct::trilinear(c, p0) + oct::trilinear(c, p1)) / 2 + T(0.01);
        Cubic<T> f = oct::segmentCubic(c, p0, p1, iso);
        EXPECT_EQ(f.d3, T(0));
        EXPECT_EQ(f.d2, T(0));
        double want = (double(iso) - double(oct::trilinear(c, p0))) /
                      (double(oct::trilinear(c, p1)) - double(oct::trilinear(c, p0)));
        IsoHit<T> e = oct::exactIsoTest(f), l = oct::linearIsoTest(f);
        ASSERT_TRUE(e.hit);
        ASSERT_TRUE(l.hit);
        EXPECT_NEAR(double(e.t), want, 1e-6);
        EXPECT_EQ(e.t, l.t);  // no extrema: both tests refine the same bracket
    }
}

TYPED_TEST(IsoTyped, NoTrilinearTermIsQuadratic) {
    using T = TypeParam;
    CellCorners<T> c = cellFrom<T>([](T x, T y, T z) { return 1 + x + 2 * y - z + 3 * x * y - x * z; });
    Vec3<T> p0{0, T(0.25), 0}, p1{1, 1, T(0.5)};
    Cubic<T> f = oct::segmentCubic(c, p0, p1, T(3));
    EXPECT_EQ(f.d3, T(0));
    ASSERT_NE(f.d2, T(0));
    double a = f.d2, b = f.d1, cc = f.d0;
    double want = (-b + std::sqrt(b * b - 4 * a * cc)) / (2 * a);  // the root in [0,1] here
    ASSERT_GT(want, 0);
    ASSERT_LT(want, 1);
    IsoHit<T> h = oct::exactIsoTest(f);
    ASSERT_TRUE(h.hit);
    EXPECT_NEAR(double(h.t), want, 1e-6);
    // Nearly cubic-free coefficients must not divide by ~0.
    Cubic<T> tiny{T(1e-30), 1, -1, T(0.25) - T(0.01)};
    h = oct::exactIsoTest(tiny);
    ASSERT_TRUE(h.hit);
    EXPECT_NEAR(double(h.t), 0.4, 1e-6);
    Cubic<T> lin{T(1e-30), T(1e-30), 1, T(-0.5)};
    h = oct::exactIsoTest(lin);
    ASSERT_TRUE(h.hit);
    EXPECT_NEAR(double(h.t), 0.5, 1e-6);
}

TYPED_TEST(IsoTyped, ConstantCell) {
    using T = TypeParam;
    CellCorners<T> c;
    for (T& v : c.v) v = T(5);
    Cubic<T> f = oct::segmentCubic(c, {0, T(0.2), T(0.3)}, {1, T(0.9), T(0.4)}, T(5));
    IsoHit<T> h = oct::exactIsoTest(f);
    ASSERT_TRUE(h.hit);  // the segment lies in the surface: hit at its first point
    EXPECT_EQ(h.t, T(0));
    EXPECT_EQ(oct::exactIsoTest(f, T(0.3)).t, T(0.3));
    T roots[3];
    ASSERT_EQ(oct::exactIsoRoots(f, roots), 1);
    EXPECT_EQ(roots[0], T(0));
    EXPECT_TRUE(oct::linearIsoTest(f).hit);
    EXPECT_EQ(oct::linearIsoTest(f).t, T(0));
    Cubic<T> g = oct::segmentCubic(c, {0, T(0.2), T(0.3)}, {1, T(0.9), T(0.4)}, T(5.5));
    EXPECT_FALSE(oct::exactIsoTest(g).hit);
    EXPECT_FALSE(oct::linearIsoTest(g).hit);
    EXPECT_EQ(oct::exactIsoRoots(g, roots), 0);
}

TYPED_TEST(IsoTyped, EndValueExactlyIso) {
    using T = TypeParam;
    // Rule: closed interval, an end value exactly equal to iso is a hit there.
    CellCorners<T> c{{1, 2, 3, 4, 5, 6, 7, 8}};  // rho = 1 + x + 2y + 4z
    Cubic<T> atStart = oct::segmentCubic(c, {0, 0, 0}, {1, 1, T(0.5)}, T(1));
    EXPECT_EQ(atStart.d0, T(0));
    EXPECT_EQ(oct::exactIsoTest(atStart).t, T(0));
    EXPECT_TRUE(oct::exactIsoTest(atStart).hit);
    EXPECT_EQ(oct::linearIsoTest(atStart).t, T(0));
    Cubic<T> atEnd = oct::segmentCubic(c, {0, 0, 0}, {1, 1, 1}, T(8));
    IsoHit<T> e = oct::exactIsoTest(atEnd), l = oct::linearIsoTest(atEnd);
    ASSERT_TRUE(e.hit);
    ASSERT_TRUE(l.hit);
    EXPECT_EQ(e.t, T(1));
    EXPECT_EQ(l.t, T(1));
    // Both ends on the surface: each end is a root, the dip between is not.
    Cubic<T> both{0, 4, -4, 0};  // f = 4 s (s - 1)
    T roots[3];
    ASSERT_EQ(oct::exactIsoRoots(both, roots), 2);
    EXPECT_EQ(roots[0], T(0));
    EXPECT_EQ(roots[1], T(1));
    // No tolerance at end points: just above iso and moving away -> miss.
    Cubic<T> graze{0, 0, 1, T(1e-3) * oct::IsoTraits<T>::eps()};
    EXPECT_FALSE(oct::exactIsoTest(graze).hit);
}

TYPED_TEST(IsoTyped, EqualEndValues) {
    using T = TypeParam;
    // f1 - f0 = 0 with no crossing, with a crossing pair, and constant-slope-free.
    Cubic<T> flat{0, 4, -4, T(2)};  // f(0) = f(1) = 2, min 1: no root
    EXPECT_FALSE(oct::exactIsoTest(flat).hit);
    EXPECT_FALSE(oct::linearIsoTest(flat).hit);
    Cubic<T> neg{0, 4, -4, T(-2)};  // f(0) = f(1) = -2, stays negative
    EXPECT_FALSE(oct::exactIsoTest(neg).hit);
    // f = s (2s - 1)(s - 1) - 0.05: f(0) = f(1) = -0.05, local max ~0.046 at s ~ 0.21.
    Cubic<T> sym{2, -3, 1, T(-0.05)};
    EXPECT_EQ(sym(0), sym(1));
    IsoHit<T> h = oct::exactIsoTest(sym);
    ASSERT_TRUE(h.hit);
    EXPECT_LT(h.t, T(0.211));
    EXPECT_NEAR(double(sym(h.t)), 0.0, 1e-6);
    T roots[3];
    EXPECT_EQ(oct::exactIsoRoots(sym, roots), 2);
    EXPECT_FALSE(oct::linearIsoTest(sym).hit);
}

TYPED_TEST(IsoTyped, SBeginSkipsEarlierRoot) {
    using T = TypeParam;
    Cubic<T> f = oct::segmentCubic(saddle<T>(0, 1), {0, 0, T(0.5)}, {1, 1, T(0.5)}, T(0.5));
    IsoHit<T> first = oct::exactIsoTest(f);
    IsoHit<T> second = oct::exactIsoTest(f, T(0.3));
    ASSERT_TRUE(second.hit);
    EXPECT_NEAR(double(second.t), 0.5 + std::sqrt(0.125), 1e-6);
    EXPECT_EQ(oct::exactIsoTest(f, first.t + oct::IsoTraits<T>::refineTol()).hit, true);
    EXPECT_FALSE(oct::exactIsoTest(f, T(0.9)).hit);
    EXPECT_FALSE(oct::exactIsoTest(f, T(1.5)).hit);
    EXPECT_EQ(oct::exactIsoTest(f, T(-1)).t, first.t);  // clamped to 0
    // From sBegin = 0.3 the end values differ in sign, so linear finds the second one.
    IsoHit<T> l = oct::linearIsoTest(f, T(0.3));
    ASSERT_TRUE(l.hit);
    EXPECT_NEAR(double(l.t), 0.5 + std::sqrt(0.125), 1e-6);
    // Closed at sBegin: a root exactly at sBegin is found.
    Cubic<T> g{0, 0, 1, T(-0.5)};
    EXPECT_EQ(oct::exactIsoTest(g, T(0.5)).t, T(0.5));
    EXPECT_EQ(oct::exactIsoTest(Cubic<T>{0, 0, 1, -1}, T(1)).t, T(1));
}

TYPED_TEST(IsoTyped, ThreeRootsInOrder) {
    using T = TypeParam;
    // Along the main diagonal rho(s,s,s) = (s - 0.2)(s - 0.5)(s - 0.8) * 10
    //  = 10 s^3 - 15 s^2 + 6.6 s - 0.8.
    CellCorners<T> c = cellFrom<T>([](T x, T y, T z) {
        return T(-0.8) + T(2.2) * (x + y + z) - 5 * (x * y + x * z + y * z) + 10 * x * y * z;
    });
    Cubic<T> f = oct::segmentCubic(c, {0, 0, 0}, {1, 1, 1}, T(0));
    T roots[3];
    ASSERT_EQ(oct::exactIsoRoots(f, roots), 3);
    EXPECT_NEAR(double(roots[0]), 0.2, 1e-5);
    EXPECT_NEAR(double(roots[1]), 0.5, 1e-5);
    EXPECT_NEAR(double(roots[2]), 0.8, 1e-5);
    EXPECT_EQ(oct::exactIsoTest(f).t, roots[0]);
    EXPECT_NEAR(double(oct::exactIsoTest(f, T(0.3)).t), 0.5, 1e-5);
    EXPECT_NEAR(double(oct::exactIsoTest(f, T(0.6)).t), 0.8, 1e-5);
    // Linear sees f(0) < 0 < f(1) and returns one of the three.
    IsoHit<T> l = oct::linearIsoTest(f);
    ASSERT_TRUE(l.hit);
    EXPECT_NEAR(double(f(l.t)), 0.0, 1e-5);
    EXPECT_EQ(oct::linearIsoRoots(f, roots), 1);
}

TYPED_TEST(IsoTyped, IsoOutsideCornerRangeMisses) {
    using T = TypeParam;
    std::mt19937_64 rng(51);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int n = 0; n < 20000; ++n) {
        Case<T> k = randomCase<T>(rng, n % 4);
        T lo = *std::min_element(k.c.v, k.c.v + 8), hi = *std::max_element(k.c.v, k.c.v + 8);
        T iso = (n & 1) ? hi + T(0.01) + T(u(rng)) : lo - T(0.01) - T(u(rng));
        Cubic<T> f = oct::segmentCubic(k.c, k.p0, k.p1, iso);
        T roots[3];
        ASSERT_FALSE(oct::exactIsoTest(f).hit);
        ASSERT_FALSE(oct::linearIsoTest(f).hit);
        ASSERT_EQ(oct::exactIsoRoots(f, roots), 0);
    }
}

// An opaque ray decides its hit by the bracket in the cell and refines the
// root after its walk (core/render.h finishHit): the decision must be the
// root list's, and the refined root its first root bit for bit, for every
// kind of cell (exact zeros, touches, face points, random starts).
TYPED_TEST(IsoTyped, BracketThenRootIsTheFirstRoot) {
    using T = TypeParam;
    std::mt19937_64 rng(53);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    int hits = 0, exactZeros = 0, certain = 0;
    for (int n = 0; n < 40000; ++n) {
        Case<T> k = randomCase<T>(rng, n % 4);
        if (n % 7 == 6) k.iso = oct::trilinear(k.c, k.p0);  // f(0) is exactly zero: the root without refinement
        Cubic<T> f = oct::segmentCubic(k.c, k.p0, k.p1, k.iso);
        const T lo = n % 5 == 4 ? T(u(rng)) : T(0);
        T roots[3] = {};
        const int count = oct::detail::exactRootsFrom<3>(f, lo, roots);
        const oct::IsoBracket<T> b = oct::exactIsoBracket(f, lo);
        ASSERT_EQ(b.hit, count > 0) << "case " << n;
        if (b.hit) {
            const T r = b.root(f);
            ASSERT_EQ(std::memcmp(&r, &roots[0], sizeof(T)), 0) << "case " << n;
            ++hits;
            exactZeros += b.refine ? 0 : 1;
        }
        if (lo == T(0) && oct::certainCrossing(f)) {  // the walk's shortcut: both tests hit
            ASSERT_TRUE(b.hit) << "case " << n;
            ASSERT_TRUE(oct::linearIsoBracket(f).hit) << "case " << n;
            ++certain;
        }
        const oct::IsoBracket<T> l = oct::linearIsoBracket(f, lo);
        const IsoHit<T> lh = oct::linearIsoTest(f, lo);
        ASSERT_EQ(l.hit, lh.hit);
        if (l.hit) ASSERT_EQ(l.root(f), lh.t);
    }
    EXPECT_GT(hits, 20000);
    EXPECT_GT(exactZeros, 1000);
    EXPECT_GT(certain, 10000);
}

// What certainCrossing leaves out, where the ends' signs alone would lie: a
// constant cubic whose f1 (the field computed at the far end) has the other
// sign, where the search looks at d0 alone and finds nothing, and
// coefficients so large that a breakpoint value could overflow.
TYPED_TEST(IsoTyped, CertainCrossingLeavesOutConstantAndHugeCubics) {
    using T = TypeParam;
    const Cubic<T> flat{0, 0, 0, T(1), T(-1)};
    EXPECT_FALSE(oct::certainCrossing(flat));
    EXPECT_FALSE(oct::exactIsoBracket(flat).hit);
    EXPECT_TRUE(oct::certainCrossing(Cubic<T>{0, 0, T(-2), T(1)}));
    const T big = T(0x1p99);
    EXPECT_FALSE(oct::certainCrossing(Cubic<T>{big, big, -big, T(1), T(-1)}));
    EXPECT_FALSE(oct::certainCrossing(Cubic<T>{0, 0, std::numeric_limits<T>::infinity(), T(1), T(-1)}));
    EXPECT_FALSE(oct::certainCrossing(Cubic<T>{0, 0, T(-2), T(1), std::numeric_limits<T>::quiet_NaN()}));
    const Cubic<T> zeros{T(-0.0), T(-0.0), T(-0.0), T(1), T(-1)};  // -0.0 is constant too
    EXPECT_FALSE(oct::certainCrossing(zeros));
    EXPECT_FALSE(oct::exactIsoBracket(zeros).hit);
    // A far end at -inf (float voxels near the top of the range) still has a sign: both tests hit.
    const Cubic<T> far{0, T(1), T(-3), T(1), -std::numeric_limits<T>::infinity()};
    EXPECT_TRUE(oct::certainCrossing(far));
    EXPECT_TRUE(oct::exactIsoBracket(far).hit);
    EXPECT_TRUE(oct::linearIsoBracket(far).hit);
}

TYPED_TEST(IsoTyped, NonFiniteInputsTerminateWithoutHit) {
    using T = TypeParam;
    T nan = std::numeric_limits<T>::quiet_NaN();
    Cubic<T> f{nan, 1, 1, -1};
    EXPECT_FALSE(oct::exactIsoTest(f).hit);
    EXPECT_FALSE(oct::exactIsoTest(Cubic<T>{0, 0, 1, T(-0.5)}, nan).hit);
    EXPECT_FALSE(oct::linearIsoTest(Cubic<T>{0, 0, 1, T(-0.5)}, nan).hit);
}

TYPED_TEST(IsoTyped, Deterministic) {
    using T = TypeParam;
    std::mt19937_64 rng(61);
    std::vector<Case<T>> cases;
    for (int n = 0; n < 5000; ++n) cases.push_back(randomCase<T>(rng, n % 4));
    auto run = [&](bool reverse) {
        std::vector<T> out(cases.size() * 4, T(-1));
        for (size_t q = 0; q < cases.size(); ++q) {
            size_t i = reverse ? cases.size() - 1 - q : q;
            Cubic<T> f = oct::segmentCubic(cases[i].c, cases[i].p0, cases[i].p1, cases[i].iso);
            oct::exactIsoRoots(f, &out[4 * i]);
            IsoHit<T> h = oct::linearIsoTest(f);
            out[4 * i + 3] = h.hit ? h.t : T(-2);
        }
        return out;
    };
    std::vector<T> a = run(false), b = run(true);
    EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(T)), 0);
}

// The Bernstein early-out (detail::provablyNoRoot) only ever skips a search
// that finds nothing: for random cubics from the cells of randomCase, and for
// cubics built to stay just above or below zero on [0, 1] (a minimum
// k eps sum|d| away, k from 0 to 200, across the grazing tolerance's 16 eps),
// with sBegin 0 or random. It must also fire (a check that cannot pass
// vacuously), for most cubics far from zero.
TYPED_TEST(IsoTyped, NoRootProofOnlySkipsEmptySearches) {
    using T = TypeParam;
    std::mt19937_64 rng(71);
    std::uniform_real_distribution<double> u(0, 1);
    const double eps = double(oct::IsoTraits<T>::eps());
    long proved = 0, provedFar = 0, far = 0, total = 0;
    auto check = [&](const Cubic<T>& f, bool isFar) {
        ++total;
        far += isFar ? 1 : 0;
        if (!oct::detail::provablyNoRoot(f)) return;
        ++proved;
        provedFar += isFar ? 1 : 0;
        T roots[3];
        const T lo = u(rng) < 0.5 ? T(0) : T(u(rng));
        ASSERT_EQ(oct::detail::exactRootsSearch<3>(f, T(0), roots), 0)
            << double(f.d3) << " " << double(f.d2) << " " << double(f.d1) << " " << double(f.d0) << " " << double(f.f1);
        ASSERT_EQ(oct::detail::exactRootsSearch<1>(f, lo, roots), 0);
    };
    for (int n = 0; n < 40000; ++n) {
        Case<T> c = randomCase<T>(rng, n % 4);
        check(oct::segmentCubic(c.c, c.p0, c.p1, c.iso), false);
    }
    const long provedCells = proved, cells = total;
    for (int n = 0; n < 200000; ++n) {
        // p(s) = sign * (a (s - m)^2 (1 + b (s - m)) + delta): its minimum on
        // [0, 1] is near m, delta above zero; delta = k eps S.
        const double m = u(rng), a = std::ldexp(u(rng) + 0.01, int(u(rng) * 40) - 20), b = 2 * u(rng) - 1;
        const double k = n % 2 ? 200 * u(rng) : 24 * u(rng), sign = n % 3 ? 1 : -1;
        // coefficients of a (s-m)^2 + a b (s-m)^3 before delta
        double d3 = a * b, d2 = a - 3 * a * b * m, d1 = -2 * a * m + 3 * a * b * m * m, d0 = a * m * m - a * b * m * m * m;
        const double S = std::fabs(d3) + std::fabs(d2) + std::fabs(d1) + std::fabs(d0);
        d0 += k * eps * S;
        Cubic<T> f(T(sign * d3), T(sign * d2), T(sign * d1), T(sign * d0));
        check(f, false);
        // the same with f1 from its own evaluation, as segmentCubic gives it
        Cubic<T> g(f.d3, f.d2, f.d1, f.d0, T(sign * (d3 + d2 + d1 + d0)));
        check(g, false);
    }
    for (int n = 0; n < 20000; ++n) {  // far from zero: a positive or negative constant plus a small cubic
        const double c = (n % 2 ? 1 : -1) * (1 + u(rng)), w = 0.2;
        check(Cubic<T>(T(w * (2 * u(rng) - 1)), T(w * (2 * u(rng) - 1)), T(w * (2 * u(rng) - 1)), T(c)), true);
    }
    EXPECT_GT(provedCells, cells / 10);
    EXPECT_GT(proved, provedCells);  // some near-zero cubics are proved too
    EXPECT_EQ(provedFar, far);  // every one of those is proved
    // Degenerate and non-finite coefficients are never proved.
    const T inf = std::numeric_limits<T>::infinity(), nan = std::numeric_limits<T>::quiet_NaN();
    EXPECT_FALSE(oct::detail::provablyNoRoot(Cubic<T>(T(0), T(0), T(0), T(0))));
    EXPECT_FALSE(oct::detail::provablyNoRoot(Cubic<T>(T(0), T(0), T(0), inf)));
    EXPECT_FALSE(oct::detail::provablyNoRoot(Cubic<T>(T(0), T(0), nan, T(1))));
    EXPECT_FALSE(oct::detail::provablyNoRoot(Cubic<T>(T(0), T(0), T(0), std::numeric_limits<T>::denorm_min())));
    EXPECT_TRUE(oct::detail::provablyNoRoot(Cubic<T>(T(0), T(0), T(0), T(1))));
}

}  // namespace
