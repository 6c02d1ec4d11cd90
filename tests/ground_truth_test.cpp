// The reference renderer against an independent brute-force caster
// (tests/ground_truth.h; issue #12, "Ground truth"). Every renderer is proven
// bit-identical to `reference` elsewhere; this file is what says how far
// `reference` itself is from the true surface, in float and in double.
//
// Metrics per image: the share of pixels whose hit/miss differs, and the mean
// and maximum hit-depth error (distance between the renderer's shaded point
// and the caster's hit, in cells). A disagreement is excused only where the
// true answer is ill-conditioned at the renderer's precision: the caster,
// re-run with the ray origin moved by +-eps cells along each axis, changes
// its hit/miss or moves its hit by more than the stated tolerance
// (eps = 1e-4 cell for float rays, whose positions carry ~6e-5 cell of
// rounding at the default eye distance; 1e-9 cell for double).
#include "harness/cpu/cpu_render.h"
#include "harness/check/error_metrics.h"
#include "tests/random_volume.h"
#include "tests/truth_scene.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <random>

using namespace truth;

namespace {

template <typename T>
struct Tolerance;
// Float rays: o + t d rounds by an ulp of the eye distance (~300 cells at the
// default camera: 3e-5 cell per term), the float cubic's coefficients and
// its 1e-6 refinement add ~1e-5 cell; on a surface seen at a grazing angle a
// position error along the surface becomes a depth error divided by the
// angle's sine. 2e-3 cell covers angles down to ~3 degrees.
template <>
struct Tolerance<float> {
    static constexpr double depth = 2e-3;   // cells
    static constexpr double eps = 1e-4;     // perturbation for ill-conditioning, cells
    static constexpr double maxShare = 1e-3; // hit/miss disagreements (well- or ill-conditioned)
};
// Double rays: refinement to 1e-12 and positions exact to ~1e-13 cell.
template <>
struct Tolerance<double> {
    static constexpr double depth = 1e-9;
    static constexpr double eps = 1e-9;
    static constexpr double maxShare = 1e-4;
};

struct Metrics {
    int pixels = 0, hitTruth = 0, hitMissDiffer = 0, hitMissExcused = 0;
    int depthCount = 0, depthExcused = 0;
    double depthSum = 0, depthMax = 0;        // over all pixels both hit
    double depthMaxConditioned = 0;           // over the well-conditioned ones
    std::vector<std::string> failures;
    double share() const { return pixels ? double(hitMissDiffer) / pixels : 0; }
    double mean() const { return depthCount ? depthSum / depthCount : 0; }
    std::string summary() const {
        char b[256];
        std::snprintf(b, sizeof b,
                      "%d px, %d truth hits, hit/miss differ %d (%.4f%%, %d ill-conditioned), depth err mean %.3g "
                      "max %.3g cells (max where well-conditioned %.3g, %d excused)",
                      pixels, hitTruth, hitMissDiffer, 100.0 * share(), hitMissExcused, mean(), depthMax,
                      depthMaxConditioned, depthExcused);
        return b;
    }
};

// How unstable the true answer is under +-eps cell moves of the origin:
// whether hit/miss flips, and how far the hit moves (cells).
struct Conditioning {
    bool flips = false;
    double spread = 0;
};

inline Conditioning condition(const gt::BruteForceCaster& bf, const gt::D3& o, const gt::D3& d,
                              const gt::Hit& h0, Vec3<float> spacing, double eps) {
    Conditioning c;
    for (int a = 0; a < 3; ++a)
        for (double sgn : {-1.0, 1.0}) {
            gt::D3 o2 = o;
            o2[a] += sgn * eps * double(spacing[a]);
            gt::Hit h = bf.cast(o2, d);
            if (h.hit != h0.hit) c.flips = true;
            if (h.hit && h0.hit) c.spread = std::max(c.spread, distance3(h.p.data(), h0.p.data()));
        }
    return c;
}

// Compares one renderer pixel with the caster on the same ray.
template <typename T>
void comparePixel(const gt::BruteForceCaster& bf, const gt::D3& o, const gt::D3& d, const Outcome& r,
                  Vec3<float> spacing, const std::string& where, Metrics& m) {
    gt::Hit h = bf.cast(o, d);
    ++m.pixels;
    m.hitTruth += h.hit;
    if (h.hit != r.hit) {
        ++m.hitMissDiffer;
        Conditioning c = condition(bf, o, d, h, spacing, Tolerance<T>::eps);
        if (c.flips) {
            ++m.hitMissExcused;
        } else {
            char b[200];
            std::snprintf(b, sizeof b, "%s: renderer %s, truth %s (t=%.9g at %.6f %.6f %.6f)", where.c_str(),
                          r.hit ? "hit" : "miss", h.hit ? "hit" : "miss", h.t, h.p[0], h.p[1], h.p[2]);
            m.failures.push_back(b);
        }
        return;
    }
    if (!h.hit) return;
    double e = distance3(r.q, h.p.data());
    ++m.depthCount;
    m.depthSum += e;
    m.depthMax = std::max(m.depthMax, e);
    if (e <= Tolerance<T>::depth) {
        m.depthMaxConditioned = std::max(m.depthMaxConditioned, e);
        return;
    }
    Conditioning c = condition(bf, o, d, h, spacing, Tolerance<T>::eps);
    if (c.flips || e <= Tolerance<T>::depth + c.spread) {
        ++m.depthExcused;
        return;
    }
    m.depthMaxConditioned = std::max(m.depthMaxConditioned, e);
    char b[240];
    std::snprintf(b, sizeof b, "%s: depth error %.3g cells (renderer %.6f %.6f %.6f, truth %.6f %.6f %.6f)",
                  where.c_str(), e, r.q[0], r.q[1], r.q[2], h.p[0], h.p[1], h.p[2]);
    m.failures.push_back(b);
}

template <typename T, typename V>
Metrics compareImage(const TestVolume<V>& vol, float iso, const CameraParams& cp, int w, int h) {
    Camera cam = orbitCamera(vol.halfExtent(), cp, w, h);
    RenderParams p;
    p.iso = iso;
    gt::BruteForceCaster bf = vol.caster(double(iso));
    Metrics m;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            Outcome r = vol.template render<ReferenceTraversal, T>(cam, p, x, y);
            gt::D3 o, d;
            cameraRay<T>(cam, x, y, o, d);
            comparePixel<T>(bf, o, d, r, vol.spacing(), "pixel (" + std::to_string(x) + "," + std::to_string(y) + ")",
                            m);
        }
    return m;
}

template <typename T, typename V>
void expectImageAgrees(const TestVolume<V>& vol, float iso, const CameraParams& cp, int w, int h,
                       const std::string& what) {
    Metrics m = compareImage<T>(vol, iso, cp, w, h);
    std::string tag = what + (sizeof(T) == 4 ? " [float]" : " [double]");
    std::printf("%s: %s\n", tag.c_str(), m.summary().c_str());
    EXPECT_LE(m.share(), Tolerance<T>::maxShare) << tag << ": " << m.summary();
    for (std::size_t i = 0; i < m.failures.size() && i < 10; ++i) ADD_FAILURE() << tag << " " << m.failures[i];
    EXPECT_TRUE(m.failures.empty()) << tag << ": " << m.failures.size() << " well-conditioned disagreements; "
                                    << m.summary();
}

template <typename V>
void expectBoth(const TestVolume<V>& vol, float iso, const CameraParams& cp, int w, int h, const std::string& what) {
    expectImageAgrees<float>(vol, iso, cp, w, h, what);
    expectImageAgrees<double>(vol, iso, cp, w, h, what);
}

TestVolume<uint8_t> randomSmooth(Int3 dims, uint32_t seed, Vec3<float> spacing) {
    return TestVolume<uint8_t>(randomVoxels(dims, seed, true), dims, spacing);  // tests/random_volume.h
}

TestVolume<float> randomFloat(Int3 dims, uint32_t seed) {
    std::vector<float> v(std::size_t(dims.x) * dims.y * dims.z);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (float& x : v) x = u(rng);
    return TestVolume<float>(std::move(v), dims, {1.0f, 1.3f, 0.8f});
}

}  // namespace

// The double path exists: every core template takes the scalar type, and
// renderPixel<ReferenceTraversal, double> compiles and runs (this file would
// not build otherwise).
TEST(GroundTruth, DoubleInstantiates) {
    TestVolume<float> vol(marschnerLobb(41), {41, 41, 41}, {1, 1, 1});
    Camera cam = orbitCamera(vol.halfExtent(), CameraParams{0.0f, 45.0f, 0.0f, 25.0f}, 32, 32);
    RenderParams p;
    p.iso = 0.5f;
    int hits = 0;
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
            PixelResult<double> r = vol.renderPlain<ReferenceTraversal, double>(cam, p, x, y);
            hits += r.hit;
            EXPECT_EQ(r.counters.capHits, 0u);
        }
    EXPECT_GT(hits, 0);
}

// The recording accessor changes nothing: same colour as the plain VolumeView.
TEST(GroundTruth, RecordingAccessorIsTransparent) {
    TestVolume<float> vol(marschnerLobb(41), {41, 41, 41}, {1, 1, 1});
    Camera cam = orbitCamera(vol.halfExtent(), CameraParams{30.0f, 45.0f, 0.0f, 25.0f}, 32, 32);
    RenderParams p;
    p.iso = 0.5f;
    int hits = 0;
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
            Outcome a = vol.render<ReferenceTraversal, float>(cam, p, x, y);
            PixelResult<float> b = vol.renderPlain<ReferenceTraversal, float>(cam, p, x, y);
            ASSERT_EQ(a.hit, b.hit);
            ASSERT_EQ(0, std::memcmp(&a.color, &b.color, sizeof a.color));
            hits += a.hit;
        }
    EXPECT_GT(hits, 100);
}

// The caster itself on fields whose surface is known in closed form: a
// multilinear field is reproduced exactly by trilinear interpolation.
TEST(GroundTruth, CasterOnClosedFormFields) {
    // f = x (cell coordinate): the plane x = 3.3 at iso 3.3.
    const int n = 8;
    std::vector<double> v(n * n * n);
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) v[(k * n + j) * n + i] = i;
    gt::BruteForceCaster plane(v, {n, n, n}, {1, 1, 1}, 3.3);
    gt::Hit h = plane.cast({-10, 0.2, 0.1}, {1, 0, 0});
    ASSERT_TRUE(h.hit);
    EXPECT_NEAR(h.p[0], 3.3, 1e-12);
    // f = x y: tangent to the ray (a - s, a + s) at (a, a) for iso = a^2.
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) v[(k * n + j) * n + i] = double(i) * j;
    const double a = 4.25, half = 3.5;  // world = cell - 3.5
    gt::D3 o{a - 3 - half, a + 3 - half, 0.5}, d{1 / std::sqrt(2.0), -1 / std::sqrt(2.0), 0};
    gt::BruteForceCaster tangent(v, {n, n, n}, {1, 1, 1}, a * a);
    h = tangent.cast(o, d);
    ASSERT_TRUE(h.hit) << "tangent double root not seen";
    EXPECT_NEAR(h.p[0], a, 1e-5);
    EXPECT_NEAR(h.p[1], a, 1e-5);
    tangent.setIso(a * a + 1e-9);  // just above the maximum: no root
    EXPECT_FALSE(tangent.cast(o, d).hit);
    tangent.setIso(a * a - 1e-10);  // two roots 1.4e-5 apart, far below the 1/64 step: the first one
    h = tangent.cast(o, d);
    ASSERT_TRUE(h.hit);
    EXPECT_FALSE(h.touch);
    EXPECT_NEAR(h.p[0], a - 1e-5, 1e-7);  // x = a + w, y = a - w: f = a^2 - w^2, first root w = -1e-5
}

// The caster is not limited by its step: its enclosures find every root the
// step would miss, so steps of 1/8, 1/64 and 1/512 cell give the same first
// hit (to the 1e-12 bisection) on seeded random rays through Marschner-Lobb,
// whose 41^3 sampling makes many rays graze thin ridges.
TEST(GroundTruth, CasterIndependentOfStep) {
    TestVolume<float> vol(marschnerLobb(41), {41, 41, 41}, {1, 1, 1});
    gt::BruteForceCaster bf = vol.caster(0.5);
    std::mt19937 rng(99);
    std::normal_distribution<double> g;
    int hits = 0;
    for (int i = 0; i < 400; ++i) {
        gt::D3 o{30 * g(rng), 30 * g(rng), 30 * g(rng)}, d;
        for (int a = 0; a < 3; ++a) d[a] = 5 * g(rng) - o[a];
        gt::Hit h[3];
        const double steps[3] = {1.0 / 8, 1.0 / 64, 1.0 / 512};
        for (int k = 0; k < 3; ++k) {
            gt::Options opt;
            opt.step = steps[k];
            h[k] = bf.cast(o, d, opt);
        }
        hits += h[1].hit;
        for (int k : {0, 2}) {
            ASSERT_EQ(h[k].hit, h[1].hit) << "ray " << i << " step " << steps[k];
            if (h[1].hit) {
                EXPECT_NEAR(h[k].t, h[1].t, 1e-9) << "ray " << i << " step " << steps[k];
            }
        }
    }
    EXPECT_GT(hits, 100);
}

TEST(GroundTruth, MarschnerLobb) {
    TestVolume<float> vol(marschnerLobb(41), {41, 41, 41}, {1, 1, 1});
    for (float angle : {0.0f, 33.0f, 211.0f})
        expectBoth(vol, 0.5f, CameraParams{angle, 45.0f, 0.0f, 25.0f}, 96, 96,
                   "marschner-lobb 41 angle " + std::to_string(int(angle)));
}

TEST(GroundTruth, RandomVolumesNonPowerOfTwoDims) {
    uint32_t seed = 7;
    for (Int3 dims : {Int3{19, 7, 33}, Int3{40, 41, 9}, Int3{13, 29, 11}}) {
        std::string name = std::to_string(dims.x) + "x" + std::to_string(dims.y) + "x" + std::to_string(dims.z);
        TestVolume<uint8_t> a = randomSmooth(dims, seed++, {1.0f, 0.7f, 1.9f});
        expectBoth(a, 150.0f, CameraParams{40.0f, 45.0f, 0.0f, 17.0f}, 64, 64, "smooth uint8 " + name);
        TestVolume<float> b = randomFloat(dims, seed++);
        expectBoth(b, 0.1f, CameraParams{125.0f, 45.0f, 0.0f, -20.0f}, 64, 64, "white-noise float " + name);
    }
}

TEST(GroundTruth, SharedVolumes) {
    std::string dir = sharedDataDir();
    struct Set {
        const char* file;
        float iso;
    };
    const Set sets[] = {{"bucky.nrrd", 128},  {"tooth.nrrd", 160},  {"engine.nrrd", 80},  {"bonsai.nrrd", 40},
                        {"aneurism.nrrd", 80}, {"headsq.nrrd", 500}, {"headsq.nrrd", 1150}, {"cranium.nrrd", 226},
                        {"cranium.nrrd", -142}, {"stent.nrrd", 300}, {"brain1.nrrd", 1000}};
    if (dir.empty() || !std::filesystem::is_directory(dir))
        GTEST_SKIP() << "shared data directory '" << dir << "' not found (set OCTBENCH_DATA): skipping";
    std::string loaded;
    HostVolume hv;
    for (const Set& s : sets) {
        std::string path = dir + "/" + s.file;
        if (!std::filesystem::exists(path)) {
            std::printf("%s absent: skipped\n", path.c_str());
            continue;
        }
        if (loaded != path) hv = loadVolume(path), loaded = path;
        withLoaded(hv, 3, [&](const auto& vol) {
            expectBoth(vol, s.iso, CameraParams{30.0f, 45.0f, 0.0f, 20.0f}, 64, 64,
                       std::string(s.file) + " iso " + std::to_string(int(s.iso)));
        });
    }
}

// ---------------------------------------------------------------------------
// The segment-sliver bug (issue #12, "A bug an independent brute-force caster
// found"): processCell() computes a cell's segment ends as
// clamp(o + t d - c, 0, 1) in float; with the eye hundreds of cells away one
// ulp is ~6e-5 cell, so consecutive cells' segments need not meet, and a
// crossing in the sliver between them belongs to neither: the ray hits a
// surface further back. EXPECTED TO FAIL until core/render.h makes
// consecutive segments meet exactly.

namespace {

// Float reference vs the caster on the very float ray, one pixel: hit/miss
// must agree and the hit must lie within 1e-2 cell (the bug moves it cells).
constexpr double kSliverDepthTol = 1e-2;

void expectSliverPixel(const char* file, float iso, float angle, int px, int py) {
    std::string path = sharedDataDir() + "/" + file;
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " not found (set OCTBENCH_DATA): skipping";
    HostVolume hv = loadVolume(path);
    withLoaded(hv, 3, [&](const auto& vol) {
        CameraParams cp;
        cp.angleDeg = angle;
        Camera cam = orbitCamera(vol.halfExtent(), cp, 256, 256);
        RenderParams p;
        p.iso = iso;
        Outcome r = vol.template render<ReferenceTraversal, float>(cam, p, px, py);
        gt::D3 o, d;
        cameraRay<float>(cam, px, py, o, d);
        gt::Hit h = vol.caster(iso).cast(o, d);
        Outcome rd = vol.template render<ReferenceTraversal, double>(cam, p, px, py);
        gt::D3 od, dd;
        cameraRay<double>(cam, px, py, od, dd);
        gt::Hit hd = vol.caster(iso).cast(od, dd);
        std::printf("%s iso %g angle %g pixel (%d,%d): float renderer %s at (%.6f %.6f %.6f), truth %s at (%.6f %.6f "
                    "%.6f) face distance %.2g; double renderer %s, error %.3g\n",
                    file, iso, angle, px, py, r.hit ? "hit" : "miss", r.q[0], r.q[1], r.q[2], h.hit ? "hit" : "miss",
                    h.p[0], h.p[1], h.p[2], h.faceDistance(), rd.hit ? "hit" : "miss",
                    rd.hit && hd.hit ? distance3(rd.q, hd.p.data()) : -1.0);
        ASSERT_EQ(r.hit, h.hit);
        if (h.hit) {
            EXPECT_LE(distance3(r.q, h.p.data()), kSliverDepthTol) << "float reference hit lies behind the truth";
        }
        ASSERT_EQ(rd.hit, hd.hit);
        if (hd.hit) {
            EXPECT_LE(distance3(rd.q, hd.p.data()), Tolerance<double>::depth);
        }
    });
}

}  // namespace

TEST(GroundTruth, SegmentSliverTooth160Angle260Pixel91x117) { expectSliverPixel("tooth.nrrd", 160, 260, 91, 117); }
TEST(GroundTruth, SegmentSliverTooth160Angle125Pixel109x154) { expectSliverPixel("tooth.nrrd", 160, 125, 109, 154); }
TEST(GroundTruth, SegmentSliverHeadsq1150Angle35Pixel139x104) { expectSliverPixel("headsq.nrrd", 1150, 35, 139, 104); }

// The class: rays aimed from the default eye distance at points where the
// isosurface meets a cell face (on faces whose four corners equal the
// isovalue, where there are such, as in the tooth case, any point of the
// face); every crossing the caster finds within 1e-4 cell of a face must be
// found by the float reference within kSliverDepthTol, unless the true answer
// is ill-conditioned at 1e-4 cell (the ray only grazes the surface there).
namespace {

struct SliverClassResult {
    int rays = 0, nearFace = 0, bad = 0, excused = 0;
    std::vector<std::string> firstBad;
};

template <typename V>
SliverClassResult sliverClass(const TestVolume<V>& vol, float iso, int rays, uint32_t seed) {
    SliverClassResult res;
    const Int3 dims = vol.dims();
    gt::BruteForceCaster bf = vol.caster(iso);
    Vec3<float> half = vol.halfExtent(), sp = vol.spacing();
    float dist = length(half) / (0.8f * std::sin(0.5f * 45.0f * kPi / 180.0f));
    RenderParams p;
    p.iso = iso;
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    const auto& data = vol.data();
    auto at = [&](int x, int y, int z) { return double(data[(std::size_t(z) * dims.y + y) * dims.x + x]); };
    for (long tries = 0; res.rays < rays && tries < 2000L * rays; ++tries) {
        // A random face (axis a, plane k) of a random cell; a point on it where the bilinear face field = iso.
        int a = int(rng() % 3), b = (a + 1) % 3, c = (a + 2) % 3;
        int idx[3];
        for (int q = 0; q < 3; ++q) idx[q] = int(rng() % unsigned(dims[q] - 1));
        idx[a] = 1 + int(rng() % unsigned(dims[a] - 2));
        auto corner = [&](int ib, int ic) {
            int w[3] = {idx[0], idx[1], idx[2]};
            w[b] += ib, w[c] += ic;
            return at(w[0], w[1], w[2]) - iso;
        };
        double f00 = corner(0, 0), f10 = corner(1, 0), f01 = corner(0, 1), f11 = corner(1, 1);
        if (std::min({f00, f10, f01, f11}) > 0 || std::max({f00, f10, f01, f11}) < 0) continue;
        double ub = u01(rng), uc;
        bool plateau = f00 == 0 && f10 == 0 && f01 == 0 && f11 == 0;
        if (plateau) {
            uc = u01(rng);
        } else {
            double A = f00 + ub * (f10 - f00), B = f01 + ub * (f11 - f01);  // f = A + uc (B - A)
            if (A == B) continue;
            uc = A / (A - B);
            if (!(uc > 0 && uc < 1)) continue;
        }
        double target[3];
        target[a] = idx[a], target[b] = idx[b] + ub, target[c] = idx[c] + uc;
        double ang = 2 * 3.14159265358979 * u01(rng), el = 0.6 * (u01(rng) - 0.5);
        Vec3<float> eye{float(dist * std::sin(ang) * std::cos(el)), float(dist * std::sin(el)),
                        float(dist * std::cos(ang) * std::cos(el))};
        Vec3<float> tw{float(target[0] * sp.x - half.x), float(target[1] * sp.y - half.y),
                       float(target[2] * sp.z - half.z)};
        Camera cam = rayCamera(eye, tw - eye);
        ++res.rays;
        Outcome r = vol.template render<ReferenceTraversal, float>(cam, p, 0, 0);
        gt::D3 o, d;
        cameraRay<float>(cam, 0, 0, o, d);
        gt::Hit h = bf.cast(o, d);
        if (!h.hit || h.faceDistance() > 1e-4) continue;
        ++res.nearFace;
        double e = r.hit ? distance3(r.q, h.p.data()) : 1e300;
        if (e <= kSliverDepthTol) continue;
        if (illConditioned(bf, o, d, h, sp, 1e-4, kSliverDepthTol)) {
            ++res.excused;
            continue;
        }
        ++res.bad;
        if (res.firstBad.size() < 8) {
            char s[400];
            std::snprintf(s, sizeof s,
                          "%s face: truth (%.6f %.6f %.6f), float reference %s (%.6f %.6f %.6f); ray o=(%.9g %.9g "
                          "%.9g) d=(%.9g %.9g %.9g)",
                          plateau ? "plateau" : "crossing", h.p[0], h.p[1], h.p[2], r.hit ? "hit" : "miss", r.q[0],
                          r.q[1], r.q[2], o[0], o[1], o[2], d[0], d[1], d[2]);
            res.firstBad.push_back(s);
        }
    }
    std::printf("near-face crossings: %d of %d rays, %d disagree with ground truth (%d more excused as "
                "ill-conditioned at 1e-4 cell)\n",
                res.nearFace, res.rays, res.bad, res.excused);
    for (const std::string& s : res.firstBad) std::printf("  %s\n", s.c_str());
    return res;
}

}  // namespace

// Integer data, integer isovalue, like the scans; terraced so that many faces
// have all four corners at the isovalue.
TEST(GroundTruth, SegmentSliverClassNearFaceCrossings) {
    const Int3 dims{48, 40, 44};
    std::vector<uint8_t> v(std::size_t(dims.x) * dims.y * dims.z);
    for (int z = 0; z < dims.z; ++z)
        for (int y = 0; y < dims.y; ++y)
            for (int x = 0; x < dims.x; ++x) {
                double r = std::sqrt(double((x - 24) * (x - 24) + (y - 20) * (y - 20) + (z - 22) * (z - 22)));
                // Terraced: plateaus of equal values around r = 12, so faces with four corners at iso 100.
                int val = int(std::lround(200 - 8 * r));
                if (val > 96 && val < 104) val = 100;
                v[(std::size_t(z) * dims.y + y) * dims.x + x] = uint8_t(std::clamp(val, 0, 255));
            }
    TestVolume<uint8_t> vol(std::move(v), dims, {1, 1, 1});
    SliverClassResult r = sliverClass(vol, 100.0f, 3000, 12);
    EXPECT_GT(r.nearFace, 1000);
    EXPECT_EQ(r.bad, 0) << r.bad << " of " << r.nearFace << " near-face crossings lost (segment sliver)";
}

// The same class on the real scans of the issue (tooth iso 160, headsq iso 1150).
TEST(GroundTruth, SegmentSliverClassSharedVolumes) {
    const std::pair<const char*, float> sets[] = {{"tooth.nrrd", 160.0f}, {"headsq.nrrd", 1150.0f}};
    int ran = 0;
    for (const auto& [file, iso] : sets) {
        std::string path = sharedDataDir() + "/" + file;
        if (!std::filesystem::exists(path)) continue;
        ++ran;
        HostVolume hv = loadVolume(path);
        withLoaded(hv, 3, [&, file = file, iso = iso](const auto& vol) {
            std::printf("%s iso %g: ", file, iso);
            SliverClassResult r = sliverClass(vol, iso, 3000, 21);
            EXPECT_GT(r.nearFace, 300) << file;
            EXPECT_EQ(r.bad, 0) << file << ": " << r.bad << " of " << r.nearFace
                                << " near-face crossings lost (segment sliver)";
        });
    }
    if (ran == 0) GTEST_SKIP() << "tooth.nrrd / headsq.nrrd not found under '" << sharedDataDir() << "' (set OCTBENCH_DATA)";
}

// ---------------------------------------------------------------------------
// `octbench error`'s truth check (harness/check/error_metrics.h, checkTruth): the
// caster must place voxels with the renderers' float spacing. On headsq (3.2)
// and cranium (0.957031), spacings a float cannot hold, a Release build once
// handed it the double spacing instead (a GCC 12.2 SLP-vectorizer folding of
// double(float(x)) into x; see rendererSpacing()), and the check reported
// 1-2e-5 cell depth differences that no renderer had. The double reference
// against the caster must agree to 1e-9 cell on every checked pixel here.
namespace {

HostVolume smoothHostVolume(double sx, double sy, double sz) {
    HostVolume h;
    h.dims[0] = 37, h.dims[1] = 31, h.dims[2] = 23;
    h.type = VoxelType::I16;
    h.spacing[0] = sx, h.spacing[1] = sy, h.spacing[2] = sz;
    h.data.resize(h.byteSize());
    std::vector<int16_t> v(h.voxelCount());
    std::mt19937 rng(5);
    for (int z = 0; z < 23; ++z)
        for (int y = 0; y < 31; ++y)
            for (int x = 0; x < 37; ++x) {
                double r = std::sqrt(double((x - 18) * (x - 18) + (y - 13) * (y - 13) + (z - 11) * (z - 11)));
                v[(std::size_t(z) * 31 + y) * 37 + x] = int16_t(2000 - 120 * r + int(rng() % 60));
            }
    std::memcpy(h.data.data(), v.data(), h.byteSize());
    h.source = "smooth-int16";
    return h;
}

TruthCheck truthCheckOf(const HostVolume& hv, float iso, float angle, Precision precision) {
    auto v = std::make_shared<HostVolume>(hv);
    auto pv = PreparedVolume::create(v, 3);
    FrameSettings s;
    s.width = s.height = 64;
    s.render.iso = iso;
    s.camera.angleDeg = angle;
    s.precision = precision;
    s.recordHits = true;
    s.threads = 1;
    Frame f = pv->renderCpu(kReferenceRenderer, s);
    return checkTruth(hv, f, s, 64 * 64);
}

}  // namespace

TEST(GroundTruth, TruthCheckUsesTheRenderersFloatSpacing) {
    for (const auto& sp : {std::array<double, 3>{3.2, 3.2, 1.5}, std::array<double, 3>{0.957031, 0.957031, 1.5},
                           std::array<double, 3>{0.1, 0.3, 0.7}})
        for (float angle : {30.0f, 120.0f}) {
            HostVolume hv = smoothHostVolume(sp[0], sp[1], sp[2]);
            TruthCheck c = truthCheckOf(hv, 600.0f, angle, Precision::Double);
            std::printf("spacing %g %g %g angle %g: %d px, %d both hit, %d hit/miss differ, max depth %.3g cells\n",
                        sp[0], sp[1], sp[2], angle, c.pixels, c.bothHit, c.hitMissDiffer, c.maxDepthDiff);
            EXPECT_EQ(c.pixels, 64 * 64);
            EXPECT_GT(c.bothHit, 200);
            EXPECT_EQ(c.hitMissDiffer, 0);
            EXPECT_LE(c.maxDepthDiff, 1e-9) << "spacing " << sp[0] << " " << sp[1] << " " << sp[2];
            EXPECT_EQ(c.depthOverTolerance, 0);
            EXPECT_EQ(c.tolerance, 1e-9);
        }
}

// The conditioning classification: a float truth is checked at the float
// criterion (2e-3 cell, eps 1e-4), and every pixel over the tolerance is
// either ill-conditioned or counted in the well-conditioned maximum.
TEST(GroundTruth, TruthCheckConditioningFloat) {
    HostVolume hv = smoothHostVolume(1.0, 0.7, 1.9);
    TruthCheck c = truthCheckOf(hv, 600.0f, 40.0f, Precision::Float);
    EXPECT_EQ(c.tolerance, 2e-3);
    EXPECT_EQ(c.eps, 1e-4);
    EXPECT_GT(c.bothHit, 200);
    EXPECT_LE(c.depthIllConditioned, c.depthOverTolerance);
    EXPECT_LE(c.maxDepthDiffWellConditioned, c.maxDepthDiff);
    EXPECT_LE(c.maxDepthDiffWellConditioned, 2e-3) << "a well-conditioned float pixel off by more than 2e-3 cell";
    EXPECT_EQ(c.hitMissDiffer - c.hitMissIllConditioned, 0);
}
