// The fixed-step marcher (variants/march/), the double CPU path and the error
// metrics of `octbench error` (issue #12).
//   - march converges to the exact test as the step h shrinks (hit/miss
//     agreement -> 1, depth error -> 0) on Marschner-Lobb;
//   - empty-space skipping does not change march's image: the sample lattice
//     is fixed from the box entry, so skipping only leaves out samples whose
//     sign cannot change;
//   - the double reference agrees with the independent brute-force caster;
//   - the metrics on synthetic frames with known differences.
#include "harness/cpu/cpu_render.h"
#include "harness/check/error_metrics.h"
#include "harness/scenes.h"
#include "tests/test_volumes.h"
#include "truth/ground_truth.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <random>

using namespace oct;

namespace {

RendererKind marchKind() {
    RendererKind k;
    if (!findRenderer("march", k)) ADD_FAILURE() << "march is not registered";
    return k;
}

std::unique_ptr<PreparedVolume> marschnerLobb(int n = 41) {
    return PreparedVolume::create(std::make_shared<HostVolume>(makeMarschnerLobb(n)), 3);
}

FrameSettings frame(int w, int h, float iso, float angle, float elevation = 25.0f) {
    FrameSettings s = test::frameSettings(w, h, iso, angle, elevation);
    s.threads = 2;
    s.recordHits = true;
    return s;
}

Frame truthOf(const PreparedVolume& pv, FrameSettings s) {
    s.precision = Precision::Double;
    return pv.renderCpu(kReferenceRenderer, s);
}

// A sparse volume: two blobs in a 48x40x36 box, so most macro cells are empty.
std::unique_ptr<PreparedVolume> sparseBlobs() {
    auto v = std::make_shared<HostVolume>();
    v->dims[0] = 48, v->dims[1] = 40, v->dims[2] = 36;
    v->type = VoxelType::F32;
    v->spacing[0] = 1.0, v->spacing[1] = 1.2, v->spacing[2] = 0.9;
    v->source = "sparse-blobs";
    v->data.resize(v->voxelCount() * sizeof(float));
    float* d = reinterpret_cast<float*>(v->data.data());
    for (int z = 0; z < 36; ++z)
        for (int y = 0; y < 40; ++y)
            for (int x = 0; x < 48; ++x) {
                auto blob = [&](float cx, float cy, float cz, float r) {
                    float dx = x - cx, dy = y - cy, dz = z - cz;
                    return r - std::sqrt(dx * dx + dy * dy + dz * dz);
                };
                d[(std::size_t(z) * 40 + y) * 48 + x] = std::max(blob(14, 12, 10, 6.5f), blob(33, 27, 24, 5.0f));
            }
    return PreparedVolume::create(v, 3);
}

}  // namespace

TEST(March, IsRegisteredAndNotExact) {
    RendererKind k = marchKind();
    EXPECT_FALSE(isExact(k));
    EXPECT_FALSE(needsOracleHints(k));
    EXPECT_EQ(stackBytes(k, 10), 0u);
}

// Hit/miss agreement with the double reference rises to ~1 and the mean
// depth error falls to ~0 as h shrinks; at h = 1/16 cell with 4 bisection
// steps march places the surfaces it sees within 1e-3 cell (median) and
// loses < 0.5% of the pixels. The mean is dominated by the pixels where it
// missed a thin front surface and hit one behind (cells away), so it is
// only required to fall.
TEST(March, ApproachesTheExactTestAsTheStepShrinks) {
    auto pv = marschnerLobb();
    const RendererKind m = marchKind();
    for (float angle : {0.0f, 37.0f}) {
        FrameSettings s = frame(64, 64, kMarschnerLobbIso, angle);
        const Frame truth = truthOf(*pv, s);
        double prevShare = 2, prevDepth = 1e9, prevMedian = 1e9;
        double firstShare = 0, firstDepth = 0;
        const float steps[] = {2.0f, 1.0f, 0.5f, 0.25f, 0.125f, 0.0625f};
        for (float h : steps) {
            s.render.marchStep = h;
            s.render.marchRefine = 4;
            const Frame f = pv->renderCpu(m, s);
            ErrorMetrics e;
            e.add(f, truth);
            std::printf("angle %g h %-6g: hit/miss differ %.4f%%, depth mean %.3g median %.3g max %.3g cells, %.1f "
                        "samples/ray\n",
                        double(angle), double(h), 100 * e.hitMissShare(), e.depthMean(), e.depthMedian(), e.depthMax,
                        double(f.counters[RayCounterIndex::samples]) / double(f.rays()));
            EXPECT_GT(f.counters[RayCounterIndex::samples], 0u);
            EXPECT_EQ(f.counters.capHits(), 0u);
            if (h == steps[0]) firstShare = e.hitMissShare(), firstDepth = e.depthMean();
            // Monotone-ish: halving h never makes it much worse.
            EXPECT_LE(e.hitMissShare(), prevShare * 1.5 + 1e-3) << "h " << h;
            EXPECT_LE(e.depthMean(), prevDepth * 1.5 + 1e-4) << "h " << h;
            EXPECT_LE(e.depthMedian(), prevMedian * 1.5 + 1e-6) << "h " << h;
            prevShare = e.hitMissShare();
            prevDepth = e.depthMean();
            prevMedian = e.depthMedian();
        }
        EXPECT_LT(prevShare, 5e-3);
        EXPECT_LT(prevMedian, 1e-3);
        EXPECT_LT(prevShare, firstShare) << "a finer step must find more of the surface";
        EXPECT_LT(prevDepth, 0.1 * firstDepth);
    }
}

// More bisection steps move the hit closer, at a fixed h.
TEST(March, RefinementReducesTheDepthError) {
    auto pv = marschnerLobb();
    FrameSettings s = frame(48, 48, kMarschnerLobbIso, 20.0f);
    const Frame truth = truthOf(*pv, s);
    s.render.marchStep = 0.5f;
    double prev = 1e9;
    for (int k : {0, 2, 4, 8}) {
        s.render.marchRefine = k;
        ErrorMetrics e;
        e.add(pv->renderCpu(marchKind(), s), truth);
        EXPECT_LT(e.depthMedian(), prev) << "k " << k;
        prev = e.depthMedian();
    }
}

// Skipping empty macro cells gives the very same image and hit points (the
// lattice is fixed from the box entry), with fewer samples, opaque and
// transparent, float and double.
TEST(March, SkipEmptyGivesTheSameImage) {
    auto ml = marschnerLobb();
    auto blobs = sparseBlobs();
    struct Case {
        const PreparedVolume* pv;
        float iso;
    };
    const Case cases[] = {{ml.get(), kMarschnerLobbIso}, {blobs.get(), 0.0f}, {blobs.get(), 2.5f}};
    int compared = 0;
    for (const Case& c : cases)
        for (float angle : {0.0f, 73.0f, 180.0f})
            for (float h : {2.0f, 0.5f, 0.125f})
                for (int k : {0, 4})
                    for (float alpha : {1.0f, 0.3f})
                        for (Precision p : {Precision::Float, Precision::Double}) {
                            if (p == Precision::Double && (h != 0.5f || alpha < 1.0f)) continue;
                            FrameSettings s = frame(40, 32, c.iso, angle, 20.0f);
                            s.precision = p;
                            s.render.marchStep = h;
                            s.render.marchRefine = k;
                            s.render.alpha = alpha;
                            const Frame a = c.pv->renderCpu(marchKind(), s);
                            s.render.marchSkipEmpty = true;
                            const Frame b = c.pv->renderCpu(marchKind(), s);
                            const std::string what = c.pv->volume().source + " iso " + std::to_string(c.iso) +
                                                     " angle " + std::to_string(angle) + " h " + std::to_string(h) +
                                                     " k " + std::to_string(k) + " alpha " + std::to_string(alpha);
                            ASSERT_EQ(a.rgba, b.rgba) << what;
                            ASSERT_EQ(0, std::memcmp(a.hitPoints.data(), b.hitPoints.data(),
                                                     a.hitPoints.size() * sizeof(double)))
                                << what;
                            EXPECT_GT(a.hitPixels, 0u) << what;
                            EXPECT_LT(b.counters[RayCounterIndex::samples], a.counters[RayCounterIndex::samples])
                                << what;
                            ++compared;
                        }
    EXPECT_GT(compared, 50);
}

// The double reference against the independent brute-force caster on the
// same double rays: hit/miss identical, hit points within 1e-9 cell.
TEST(DoublePath, ReferenceMatchesBruteForceCaster) {
    for (int n : {41, 23}) {
        auto pv = marschnerLobb(n);
        const HostVolume& hv = pv->volume();
        FrameSettings s = frame(32, 32, kMarschnerLobbIso, 25.0f + float(n));
        const Frame f = truthOf(*pv, s);
        VolumeView<float> view;
        view.data = reinterpret_cast<const float*>(hv.data.data());
        view.dims = {int(hv.dims[0]), int(hv.dims[1]), int(hv.dims[2])};
        view.spacing = {1, 1, 1};
        const Vec3<float> h = view.halfExtent();
        const gt::D3 half{h.x, h.y, h.z};
        const gt::BruteForceCaster bf = gt::BruteForceCaster::fromVoxels(
            view.data, {view.dims.x, view.dims.y, view.dims.z}, {1, 1, 1}, double(kMarschnerLobbIso), &half);
        const Camera cam = orbitCamera(h, s.camera, s.width, s.height);
        int hits = 0;
        for (int y = 0; y < s.height; ++y)
            for (int x = 0; x < s.width; ++x) {
                const Ray<double> r = cam.ray<double>(x, y);
                const gt::Hit g = bf.cast({r.o.x, r.o.y, r.o.z}, {r.d.x, r.d.y, r.d.z});
                const double* q = &f.hitPoints[3 * (std::size_t(y) * s.width + x)];
                ASSERT_EQ(!std::isnan(q[0]), g.hit) << "n " << n << " pixel " << x << "," << y;
                if (!g.hit) continue;
                ++hits;
                const double d = std::sqrt((q[0] - g.p[0]) * (q[0] - g.p[0]) + (q[1] - g.p[1]) * (q[1] - g.p[1]) +
                                           (q[2] - g.p[2]) * (q[2] - g.p[2]));
                EXPECT_LE(d, 1e-9) << "n " << n << " pixel " << x << "," << y;
            }
        EXPECT_GT(hits, 50);
    }
}

// Float and double renders of the same renderer agree closely, and double
// is what --precision double selects (the images differ in low bits).
TEST(DoublePath, FloatAndDoubleAgree) {
    auto pv = marschnerLobb();
    FrameSettings s = frame(48, 48, kMarschnerLobbIso, 10.0f);
    const Frame d = truthOf(*pv, s);
    const Frame f = pv->renderCpu(kReferenceRenderer, s);
    ErrorMetrics e;
    e.add(f, d);
    EXPECT_LE(e.hitMissDiffer, 1u);
    EXPECT_LT(e.depthMax, 2e-3);
    EXPECT_LT(e.colourMax, 1e-2);
    EXPECT_NE(f.rgba, d.rgba);
}

namespace {

// A w x h frame with recordHits, every pixel a miss.
Frame emptyFrame(int w, int h) {
    Frame f;
    f.width = w;
    f.height = h;
    f.rgba.assign(std::size_t(w) * h * 4, 0.0f);
    f.hitPoints.assign(std::size_t(w) * h * 3, std::nan(""));
    return f;
}

void setHit(Frame& f, int i, float r, float g, float b, double x, double y, double z) {
    f.rgba[4 * i] = r, f.rgba[4 * i + 1] = g, f.rgba[4 * i + 2] = b, f.rgba[4 * i + 3] = 1;
    f.hitPoints[3 * i] = x, f.hitPoints[3 * i + 1] = y, f.hitPoints[3 * i + 2] = z;
}

}  // namespace

// Known differences: of 4 pixels, pixel 0 hit by both (colour off by
// (0.3, 0, 0), hit 3-4-0 = 5 cells away), pixel 1 hit by both identically,
// pixel 2 hit by truth only, pixel 3 missed by both.
TEST(ErrorMetrics, SyntheticFrames) {
    Frame truth = emptyFrame(2, 2), f = emptyFrame(2, 2);
    setHit(truth, 0, 0.5f, 0.5f, 0.5f, 1, 1, 1);
    setHit(f, 0, 0.8f, 0.5f, 0.5f, 4, 5, 1);
    setHit(truth, 1, 0.2f, 0.4f, 0.6f, 2, 2, 2);
    setHit(f, 1, 0.2f, 0.4f, 0.6f, 2, 2, 2);
    setHit(truth, 2, 0.1f, 0.1f, 0.1f, 3, 3, 3);
    ErrorMetrics e;
    e.add(f, truth);
    EXPECT_EQ(e.pixels, 4u);
    EXPECT_EQ(e.truthHits, 3u);
    EXPECT_EQ(e.hits, 2u);
    EXPECT_EQ(e.hitMissDiffer, 1u);
    EXPECT_EQ(e.bothHit, 2u);
    EXPECT_DOUBLE_EQ(e.hitMissShare(), 0.25);
    const double d = double(0.8f) - double(0.5f);
    EXPECT_NEAR(e.colourRmse(), std::sqrt(d * d / 6.0), 1e-12);  // 2 pixels x 3 channels
    EXPECT_NEAR(e.colourMax, d, 1e-12);
    EXPECT_DOUBLE_EQ(e.depthMean(), 2.5);
    EXPECT_DOUBLE_EQ(e.depthMedian(), 2.5);  // of {0, 5}
    EXPECT_DOUBLE_EQ(e.depthMax, 5.0);
    // Accumulates: the same comparison again doubles the counts, not the means.
    e.add(f, truth);
    EXPECT_EQ(e.pixels, 8u);
    EXPECT_DOUBLE_EQ(e.hitMissShare(), 0.25);
    EXPECT_DOUBLE_EQ(e.depthMean(), 2.5);
    // Identical frames: all zero.
    ErrorMetrics z;
    z.add(truth, truth);
    EXPECT_EQ(z.hitMissDiffer, 0u);
    EXPECT_EQ(z.colourRmse(), 0.0);
    EXPECT_EQ(z.depthMax, 0.0);
}

TEST(ErrorMetrics, RejectsMismatchedFrames) {
    ErrorMetrics e;
    Frame a = emptyFrame(2, 2), b = emptyFrame(2, 3);
    EXPECT_THROW(e.add(a, b), std::invalid_argument);
    Frame c = emptyFrame(2, 2);
    c.hitPoints.clear();  // rendered without recordHits
    EXPECT_THROW(e.add(c, a), std::invalid_argument);
}
