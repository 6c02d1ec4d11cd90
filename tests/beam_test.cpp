// The beam (issue 32 item 3, core/beam.h): every renderer's image is the
// same with and without it, bit for bit, and ray by ray every exact
// renderer that starts at its tile's beam start builds the cubics of the
// very cells it builds from the eye, in order, and enters the same non-empty
// macro cells (wide: bricks), with the same colour: the start is no later
// than anything a ray needs. And the beam does skip: its starts lie inside the
// data where the surface is far, and the dda walk steps fewer cells.
#include "core/beam.h"
#include "harness/cpu/cpu_render.h"
#include "harness/scenes.h"
#include "tests/shared_data.h"
#include "tests/test_volumes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace oct;
using namespace oct::test;

namespace {

// Per pixel of s's camera: each exact renderer from its tile's start against
// itself from the eye (cells, macro cells, colour); per renderer the
// whole image with and without the beam. Returns the tiles whose finite
// start lies past the eye's distance to the data box (inside the data), for
// the caller's "it skips" check.
int expectBeamExact(const PreparedVolume& pv, const FrameSettings& s, int tile, const std::string& what) {
    const Camera cam = orbitCamera(halfExtentOf(pv.volume()), s.camera, s.width, s.height);
    const std::vector<float> starts = pv.beamStarts(cam, s.render.iso, tile);
    const int tilesX = beamTiles(s.width, tile);
    EXPECT_EQ(starts.size(), std::size_t(tilesX) * std::size_t(beamTiles(s.height, tile))) << what;
    const Vec3<float> h = halfExtentOf(pv.volume());
    const float dataEntry = std::sqrt(boxDistance2(cam.eye, -h, h));  // no ray of the frame enters the data sooner
    int inside = 0;
    for (float t : starts) inside += t > dataEntry && std::isfinite(t) ? 1 : 0;
    std::vector<Int3> ref, refCells, got, gotCells;
    int mismatches = 0;
    for (int y = 0; y < s.height; ++y)
        for (int x = 0; x < s.width; ++x) {
            const Ray<float> ray = cam.ray<float>(x, y);
            const float t0 = starts[std::size_t(y / tile) * std::size_t(tilesX) + std::size_t(x / tile)];
            for (RendererKind k : kAllRenderers) {
                if (!isExact(k) || needsOracleHints(k)) continue;
                ref.clear(), refCells.clear(), got.clear(), gotCells.clear();
                const PixelResult<float> r = pv.traceRay(k, ray, s.render, &ref, &refCells);
                const PixelResult<float> g = pv.traceRay(k, ray, s.render, &got, &gotCells, t0);
                const bool same = gotCells == refCells && got == ref && g.color.r == r.color.r &&
                                  g.color.g == r.color.g && g.color.b == r.color.b && g.color.a == r.color.a &&
                                  g.counters.capHits == 0;
                if (!same && ++mismatches <= 3)
                    ADD_FAILURE() << what << " tile " << tile << ": " << rendererName(k) << " pixel " << x << "," << y
                                  << " from " << t0 << ": holding cells " << gotCells.size() << " against "
                                  << refCells.size() << " from the eye, macro cells " << got.size() << " against "
                                  << ref.size() << ", alpha " << g.color.a << " against " << r.color.a;
            }
        }
    FrameSettings b = s;
    b.launch.beam = tile;
    for (RendererKind k : kAllRenderers) {
        const Frame plain = pv.renderCpu(k, s), beam = pv.renderCpu(k, b);
        EXPECT_TRUE(plain.rgba == beam.rgba) << what << " tile " << tile << ": " << rendererName(k) << " image";
        EXPECT_EQ(beam.counters.capHits(), 0u) << what << " " << rendererName(k);
        if (isExact(k)) {
            EXPECT_EQ(beam.counters[RayCounterIndex::isoTests], plain.counters[RayCounterIndex::isoTests])
                << what << " " << rendererName(k);
        }
    }
    return inside;
}

}  // namespace

TEST(Beam, MarschnerLobbEveryMacroSize) {
    auto v = std::make_shared<HostVolume>(makeMarschnerLobb(41));
    for (int L = kMinMacroLevels; L <= kMaxMacroLevels; ++L) {
        auto pv = PreparedVolume::create(v, L);
        for (int tile : {1, 4, 13}) {
            const FrameSettings s = frameSettings(61, 47, kMarschnerLobbIso, 33.0f + 20.0f * float(L), 17.0f);
            EXPECT_GT(expectBeamExact(*pv, s, tile, "marschner-lobb L" + std::to_string(L)), 0);
        }
    }
}

// Sparse blobs (tiny features a cone must not miss), NaN/Inf/-0.0 and
// isovalue-equal voxels, an int16 ramp; transparent compositing; double
// precision.
TEST(Beam, TrickyVolumesAndCompositing) {
    struct Case {
        std::shared_ptr<HostVolume> v;
        float iso;
        const char* name;
    };
    const Case cases[] = {{blobsU8({37, 29, 41}, 7), 140.0f, "blobs"},
                          {trickyFloat({23, 26, 21}, 3), 2.0f, "tricky float"},
                          {rampI16({30, 17, 25}), 13.0f, "ramp i16"}};
    for (const Case& c : cases) {
        auto pv = PreparedVolume::create(c.v, 2);
        for (float angle : {0.0f, 90.0f, 211.0f}) {
            FrameSettings s = frameSettings(53, 40, c.iso, angle, angle == 90.0f ? 0.0f : -23.0f);
            expectBeamExact(*pv, s, 8, std::string(c.name) + " angle " + std::to_string(angle));
            s.render.alpha = 0.4f;  // every crossing composited, front to back
            expectBeamExact(*pv, s, 3, std::string(c.name) + " transparent");
        }
        FrameSettings d = frameSettings(40, 32, c.iso, 45.0f, 10.0f);
        d.precision = Precision::Double;
        FrameSettings db = d;
        db.launch.beam = 8;
        for (RendererKind k : kAllRenderers)
            EXPECT_TRUE(pv->renderCpu(k, d).rgba == pv->renderCpu(k, db).rgba) << c.name << " double " << rendererName(k);
    }
}

// The beam skips: on a ball deep inside the data box, dda's walk (which
// steps every cell from the box entry) steps far fewer cells, and tiles
// that see no surface start past the data (+inf).
TEST(Beam, SkipsEmptySpace) {
    auto pv = PreparedVolume::create(fieldU8({64, 64, 64},
                                             [](int x, int y, int z) {
                                                 const float r = std::sqrt(float((x - 32) * (x - 32) + (y - 30) * (y - 30) +
                                                                                 (z - 33) * (z - 33)));
                                                 return uint8_t(std::max(0.0f, 200.0f - 12.0f * r));
                                             }),
                                     3);
    const FrameSettings s = frameSettings(96, 96, 100.0f, 30.0f, 12.0f);
    FrameSettings b = s;
    b.launch.beam = 8;
    const Frame plain = pv->renderCpu(kDdaRenderer, s), beam = pv->renderCpu(kDdaRenderer, b);
    EXPECT_TRUE(plain.rgba == beam.rgba);
    EXPECT_LT(double(beam.counters[RayCounterIndex::cellsStepped]),
              0.8 * double(plain.counters[RayCounterIndex::cellsStepped]));
    const Camera cam = orbitCamera(halfExtentOf(pv->volume()), s.camera, s.width, s.height);
    int none = 0;
    for (float t : pv->beamStarts(cam, s.render.iso, 8)) none += std::isinf(t) ? 1 : 0;
    EXPECT_GT(none, 0);  // the frame's corners see no ball
}

// A beam start with no non-empty macro cell in the cone: every ray of the
// tile misses, as the reference says it does.
TEST(Beam, ConeBoundsAreConservative) {
    auto pv = PreparedVolume::create(blobsU8({33, 33, 33}, 5), 2);
    for (float angle = 0.0f; angle < 360.0f; angle += 37.0f) {
        const FrameSettings s = frameSettings(64, 64, 140.0f, angle, 31.0f);
        const Camera cam = orbitCamera(halfExtentOf(pv->volume()), s.camera, s.width, s.height);
        for (int tile : {2, 7, 64}) {
            const std::vector<float> starts = pv->beamStarts(cam, s.render.iso, tile);
            const int tilesX = beamTiles(s.width, tile);
            for (int y = 0; y < s.height; ++y)
                for (int x = 0; x < s.width; ++x) {
                    const float t0 = starts[std::size_t(y / tile) * std::size_t(tilesX) + std::size_t(x / tile)];
                    std::vector<Int3> cells;
                    pv->traceRay(kReferenceRenderer, cam.ray<float>(x, y), s.render, nullptr, &cells);
                    if (std::isinf(t0)) {
                        EXPECT_TRUE(cells.empty()) << "angle " << angle << " pixel " << x << "," << y;
                    }
                }
        }
    }
}

// Every shared volume at its isovalue (skips without ../shared/data).
TEST(Beam, SharedVolumes) {
    const auto sets = loadSharedDatasets(dataDirectory());
    if (sets.empty()) GTEST_SKIP() << dataDirectory() << " is not a directory";
    int skipping = 0;
    for (const auto& [d, v] : sets) {
        auto pv = PreparedVolume::create(v, 3);
        const FrameSettings s = frameSettings(64, 48, d.iso, 47.0f, 15.0f);
        skipping += expectBeamExact(*pv, s, 8, std::string(d.file) + " iso " + std::to_string(d.iso)) > 0 ? 1 : 0;
    }
    EXPECT_EQ(skipping, int(sets.size()));  // every volume has tiles that start inside
}
