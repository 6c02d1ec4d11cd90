// GPU renders agree with the CPU's: every renderer, every placement, the
// issue's criterion (hit/miss on >= 99.99% of pixels, colour within 1/255).
// Skips where no GPU is present, so the CPU-only build machine passes.
#include "harness/data_dir.h"
#include "harness/datasets.h"
#include "gpu/register_caps.h"
#include "harness/gpu/device_scene.h"
#include "harness/gpu/gpu_render.h"
#include "harness/check/image_diff.h"
#include "harness/record/probe_report.h"
#include "harness/record/results.h"
#include "harness/scenes.h"
#include "harness/session.h"
#include "core/scene.h"
#include "harness/record/tile_times.h"
#include "tests/test_volumes.h"

#include <gtest/gtest.h>

#include <cuda_runtime.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

using namespace oct;

namespace {

const Placement kPlacements[] = {{VolumePlacement::Texture3D, TreePlacement::Texture2D},
                                 {VolumePlacement::Texture3D, TreePlacement::Linear},
                                 {VolumePlacement::Global, TreePlacement::Texture2D},
                                 {VolumePlacement::Global, TreePlacement::Linear}};

#define OCT_REQUIRE_GPU()                               \
    do {                                                \
        std::string why;                                \
        if (!gpuAvailable(&why)) GTEST_SKIP() << why;   \
    } while (0)

FrameSettings frame(float iso, float angle) {
    FrameSettings s;
    s.width = 203;  // not a multiple of any block side: edge blocks are partial
    s.height = 157;
    s.camera.angleDeg = angle;
    s.camera.elevationDeg = 17.0f;
    s.render.iso = iso;
    return s;
}

// s's frame under launch l (FrameSettings::launch), and rendered so.
FrameSettings under(FrameSettings s, const LaunchConfig& l) {
    s.launch = l;
    return s;
}
GpuFrame renderUnder(RendererKind k, const DeviceScene& scene, const FrameSettings& s, const LaunchConfig& l,
                     bool counters = true) {
    return renderGpu(k, scene, under(s, l), counters);
}

void expectAgrees(const PreparedVolume& pv, const FrameSettings& s, const std::string& what) {
    for (RendererKind k : kAllRenderers) {
        const Frame cpu = pv.renderCpu(k, s);
        for (Placement p : kPlacements) {
            DeviceScene scene(pv, p);
            const GpuFrame gpu = renderUnder(k, scene, s, LaunchConfig{8, 4, 0});
            const ImageDiff d = compareImages(cpu, gpu);
            const std::string tag = what + " " + rendererName(k) + " " + placementLabel(p);
            EXPECT_TRUE(d.passes()) << tag << ": hit agreement " << d.hitAgreement() << ", " << d.colourMismatches
                                    << " colour mismatches, max colour difference " << d.maxColourDiff;
            EXPECT_EQ(gpu.counters.capHits(), 0u) << tag;
            // Counters see the same cells up to the few rays whose hit/miss differs.
            const double cells = double(cpu.counters.sum[0]), gcells = double(gpu.counters.sum[0]);
            EXPECT_NEAR(gcells, cells, 1e-3 * cells + 64) << tag << ": cells_stepped";
        }
        // The persistent schedule renders the same pixels, only in another order.
        DeviceScene scene(pv, kPlacements[0]);
        LaunchConfig persistent{16, 8, 0};
        persistent.schedule = Schedule::Persistent;
        for (int repeat = 0; repeat < 2; ++repeat) {  // the tile counter must reset itself between launches
            const GpuFrame gpu = renderUnder(k, scene, s, persistent, false);
            const ImageDiff d = compareImages(cpu, gpu);
            EXPECT_TRUE(d.passes()) << what << " " << rendererName(k) << " persistent: hit agreement "
                                    << d.hitAgreement() << ", " << d.colourMismatches << " colour mismatches";
        }
        // The spread schedule runs the blocks launch's kernel with its lanes on other pixels: bit-identical.
        LaunchConfig blocks{16, 8, 0}, spread{16, 8, 0};
        spread.schedule = Schedule::Spread;
        const GpuFrame a = renderUnder(k, scene, s, blocks, false), b = renderUnder(k, scene, s, spread, false);
        ASSERT_EQ(a.rgba.size(), b.rgba.size());
        EXPECT_EQ(std::memcmp(a.rgba.data(), b.rgba.data(), a.rgba.size() * sizeof(float)), 0)
            << what << " " << rendererName(k) << " spread";
        // Cooperative slow rays (core/coop.h): the generic kernel's image on both schedules that take
        // them; budget 0 shares every ray that meets a non-empty macro cell. Bit for bit where the kernels
        // are built without FMA contraction (-DOCTBENCH_CUDA_FMAD=OFF); with it, each kernel contracts
        // a*b+c its own way and the cooperative kernel is another kernel, so its image agrees with the
        // plain one by the criterion every pair of GPU kernels is held to (H100, 2f4c147: bit for bit
        // without FMA on Marschner-Lobb and the 11 shared pairs; with FMA, different bits, 0 mismatches).
        if (isCooperative(k) && s.render.alpha >= 1.0f) {
            FrameSettings g = s;
            g.kernel = KernelRequest::Generic;
            const GpuFrame plain = renderUnder(k, scene, g, blocks, false);
            for (int budget : {0, 2})
                for (Schedule sc : {Schedule::Blocks, Schedule::Spread}) {
                    LaunchConfig coop{16, 8, 0};
                    coop.schedule = sc;
                    coop.coopBudget = budget;
                    const GpuFrame c = renderUnder(k, scene, g, coop, false);
#if OCTBENCH_CUDA_FMAD
                    const ImageDiff d = compareImages(plain, c);
                    EXPECT_TRUE(d.passes()) << what << " " << rendererName(k) << " " << launchLabel(coop) << ": hit "
                                            << "agreement " << d.hitAgreement() << ", " << d.colourMismatches
                                            << " colour mismatches";
#else
                    EXPECT_TRUE(c.rgba == plain.rgba) << what << " " << rendererName(k) << " " << launchLabel(coop);
#endif
                }
        }
    }
}

}  // namespace

TEST(GpuRender, MarschnerLobbMatchesCpu) {
    OCT_REQUIRE_GPU();
    auto v = std::make_shared<HostVolume>(makeMarschnerLobb(41));
    auto pv = PreparedVolume::create(v, 2);
    for (float angle : {0.0f, 33.0f, 90.0f}) expectAgrees(*pv, frame(kMarschnerLobbIso, angle), "marschner-lobb");
}

TEST(GpuRender, SharedDatasetsMatchCpu) {
    OCT_REQUIRE_GPU();
    const std::string dir = dataDirectory();
    if (!std::filesystem::exists(dir + "/bucky.nrrd")) GTEST_SKIP() << dir << " has no bucky.nrrd";
    for (const char* file : {"bucky.nrrd", "headsq.nrrd"})
        for (const DatasetIso& d : sharedDatasets())
            if (std::string(d.file) == file) {
                auto v = std::make_shared<HostVolume>(loadVolume(dir + "/" + file));
                auto pv = PreparedVolume::create(v, 3);
                expectAgrees(*pv, frame(d.iso, 20.0f), file);
            }
}

// The partial last warp and blocks past the image edge: counters must not
// depend on the launch shape, and odd shapes must give the same image.
TEST(GpuRender, BlockShapesGiveOneImage) {
    OCT_REQUIRE_GPU();
    auto v = std::make_shared<HostVolume>(makeMarschnerLobb(33));
    auto pv = PreparedVolume::create(v, 3);
    DeviceScene scene(*pv);
    const FrameSettings s = frame(kMarschnerLobbIso, 10.0f);
    const GpuFrame ref = renderUnder(kReferenceRenderer, scene, s, LaunchConfig{16, 16, 0});
    // 1024 threads need at most 64 registers each: uncapped kernels refuse.
    EXPECT_THROW(renderUnder(kReferenceRenderer, scene, s, LaunchConfig{32, 32, 0}), GpuError);
    for (LaunchConfig c : {LaunchConfig{32, 1, 0}, LaunchConfig{7, 5, 0}, LaunchConfig{32, 32, 64},
                           LaunchConfig{1, 64, 0}, LaunchConfig{16, 16, 64}}) {
        if (!registerCapCompiled(c.maxRegisters)) continue;  // a build with fewer OCTBENCH_REGISTER_CAPS
        const GpuFrame f = renderUnder(kReferenceRenderer, scene, s, c);
        EXPECT_TRUE(f.rgba == ref.rgba) << launchLabel(c);
        EXPECT_EQ(f.counters.sum, ref.counters.sum) << launchLabel(c);
        EXPECT_EQ(f.hitPixels, ref.hitPixels) << launchLabel(c);
    }
}

TEST(GpuRender, FpsProtocolCountsEveryFrame) {
    OCT_REQUIRE_GPU();
    auto v = std::make_shared<HostVolume>(makeMarschnerLobb(33));
    auto pv = PreparedVolume::create(v, 3);
    DeviceScene scene(*pv);
    FrameSettings s = frame(kMarschnerLobbIso, 0.0f);
    OrbitSettings fps;
    fps.frames = 12;
    fps.warmupFrames = 2;
    const OrbitTiming r = measureFps(kReferenceRenderer, scene, s, fps);
    ASSERT_EQ(r.frameMs.size(), 12u);
    const FpsStats st = fpsStats(r.frameMs, r.raysPerFrame);
    EXPECT_GT(st.avgFps, 0.0);
    EXPECT_LE(st.minFps, st.avgFps);
    EXPECT_GE(st.maxFps, st.avgFps);
    EXPECT_TRUE(r.haveCounters);
    // The orbit's hit pixels equal the sum of its frames' hit pixels.
    uint64_t hits = 0;
    for (int i = 0; i < fps.frames; ++i) {
        s.camera.angleDeg = float(i);
        hits += renderGpu(kReferenceRenderer, scene, s).hitPixels;
    }
    EXPECT_EQ(r.hitPixels, hits);
}

// The launch timeline (harness/record/tile_times.h): every warp (blocks, partial
// edge blocks included) or 8x4 tile (persistent) is stamped once, on a real
// SM, inside one launch; the summary accepts it.
TEST(GpuRender, TileTimesStampEveryWarpOnce) {
    OCT_REQUIRE_GPU();
    auto v = std::make_shared<HostVolume>(makeMarschnerLobb(33));
    auto pv = PreparedVolume::create(v, 3);
    DeviceScene scene(*pv);
    const FrameSettings s = frame(kMarschnerLobbIso, 30.0f);  // 203 x 157
    for (Schedule sc : {Schedule::Blocks, Schedule::Persistent, Schedule::Spread})
        for (RendererKind k : {kRendererOf<DdaTraversal>, kRendererOf<FullStackTraversal>}) {
            LaunchConfig l{16, 8, 0};
            l.schedule = sc;
            const TileTimeline t = recordTileTimes(k, scene, under(s, l));
            const std::size_t expect = sc == Schedule::Persistent ? std::size_t(26 * 40) : std::size_t(13 * 20 * 4);
            ASSERT_EQ(t.records.size(), expect) << scheduleName(sc);
            EXPECT_EQ(t.perBlock, sc != Schedule::Persistent);
            const TileTimeSummary sum = summariseTileTimes(t.records, t.smCount, t.perBlock);  // throws if unstamped
            EXPECT_GT(sum.spanUs, 0.0);
            EXPECT_LT(sum.spanUs, 1e6) << "one small frame took over a second";
            EXPECT_GT(sum.smBusy, 0.0);
            EXPECT_LE(sum.smBusy, 1.0);
            EXPECT_GT(sum.cyclesPerNs, 0.1);  // an SM clock between 0.1 and 5 GHz
            EXPECT_LT(sum.cyclesPerNs, 5.0);
            if (sc != Schedule::Persistent) {
                for (std::size_t i = 0; i < t.records.size(); ++i)
                    ASSERT_EQ(t.records[i].block, i / 4) << "record " << i;
            }
        }
}

// Specialised kernels (core/spec.h) against the generic one on the GPU, every
// renderer, both schedules, opaque and transparent, exact and linear: the
// same source with the scene's run-time values as constants. nvcc contracts
// a*b+c per kernel, so the two compilations may differ in the last bits of a
// colour; the test asks for bit-identical hit/miss and reports (and bounds)
// the colour differences.
TEST(GpuRender, SpecialisedKernelsMatchGeneric) {
    OCT_REQUIRE_GPU();
    const std::string dir = dataDirectory();
    if (!std::filesystem::exists(dir + "/bucky.nrrd")) GTEST_SKIP() << dir << " has no bucky.nrrd";
    for (const char* file : {"bucky.nrrd", "headsq.nrrd"})  // uint8 and int16
        for (const DatasetIso& d : sharedDatasets()) {
            if (std::string(d.file) != file) continue;
            auto v = std::make_shared<HostVolume>(loadVolume(dir + "/" + file));
            auto pv = PreparedVolume::create(v, 3);
            DeviceScene scene(*pv);
            for (float alpha : {1.0f, 0.4f})
                for (IsoTest test : {IsoTest::Exact, IsoTest::Linear})
                  for (bool lit : {true, false})  // flat: curated for opaque exact only
                    for (RendererKind k : kAllRenderers) {
                        if (needsOracleHints(k) && alpha < 1.0f) continue;
                        for (Schedule sc : {Schedule::Blocks, Schedule::Persistent}) {
                            LaunchConfig l{16, 8, 0};
                            l.schedule = sc;
                            FrameSettings s = frame(d.iso, 20.0f);
                            s.render.alpha = alpha;
                            s.render.isoTest = test;
                            s.render.shading.lit = lit;
                            s.kernel = KernelRequest::Generic;
                            const GpuFrame g = renderUnder(k, scene, s, l, false);
                            s.kernel = KernelRequest::Auto;
                            const GpuFrame a = renderUnder(k, scene, s, l, false);
                            const std::string tag = std::string(file) + " " + rendererName(k) + " " +
                                                    a.Frame::kernel.name + " " + scheduleName(sc);
                            EXPECT_EQ(a.Frame::kernel.specialised,
                                      lit ? !(alpha < 1.0f && test == IsoTest::Linear)
                                          : alpha >= 1.0f && test == IsoTest::Exact)
                                << tag;
                            const ImageDiff diff = compareImages(g, a);
                            EXPECT_EQ(diff.hitMismatches, 0u) << tag;
                            EXPECT_TRUE(diff.passes()) << tag << ": max colour difference " << diff.maxColourDiff;
                            std::size_t differ = 0;
                            for (std::size_t i = 0; i < a.rgba.size(); i += 4)
                                differ += std::memcmp(&a.rgba[i], &g.rgba[i], 4 * sizeof(float)) != 0 ? 1 : 0;
                            if (differ)
                                std::printf("%s: %zu pixels differ in some bit, max colour difference %.3g\n",
                                            tag.c_str(), differ, diff.maxColourDiff);
                        }
                    }
        }
}

// Occupancy masks (core/cell_mask.h): the device's build gives the CPU's
// words bit for bit on every placement and macro size, and every renderer's
// masked image is its plain one: bit for bit without FMA contraction, by the
// agreement criterion with it (the masked walk is other code, contracted its
// own way), and against the CPU's image either way.
TEST(GpuRender, CellMasksMatchCpuWordsAndImages) {
    OCT_REQUIRE_GPU();
    auto v = std::make_shared<HostVolume>(makeMarschnerLobb(41));
    for (int L = kMinMacroLevels; L <= kMaxMacroLevels; ++L) {
        auto pv = PreparedVolume::create(v, L);
        const FrameSettings s = frame(kMarschnerLobbIso, 33.0f);
        FrameSettings m = s;
        m.render.cellMasks = true;
        for (Placement p : kPlacements) {
            DeviceScene scene(*pv, p);
            for (float iso : {kMarschnerLobbIso, 0.25f}) {
                const CellMaskBuild cpu = pv->cellMask(iso), gpu = scene.cellMask(iso);
                ASSERT_EQ(gpu.bytes, cpu.bytes);
                std::vector<uint64_t> words(gpu.bytes / sizeof(uint64_t));
                ASSERT_EQ(cudaMemcpy(words.data(), gpu.view.words, gpu.bytes, cudaMemcpyDeviceToHost), cudaSuccess);
                EXPECT_EQ(std::memcmp(words.data(), cpu.view.words, gpu.bytes), 0)
                    << "L" << L << " " << placementLabel(p) << " iso " << iso;
            }
            for (RendererKind k : kAllRenderers) {
                const std::string tag = std::string(rendererName(k)) + " L" + std::to_string(L) + " " + placementLabel(p);
                const GpuFrame plain = renderUnder(k, scene, s, LaunchConfig{16, 8, 0});
                const GpuFrame masked = renderUnder(k, scene, m, LaunchConfig{16, 8, 0});
                EXPECT_EQ(masked.counters.capHits(), 0u) << tag;
                EXPECT_EQ(masked.counters.sum[RayCounterIndex::isoTests], plain.counters.sum[RayCounterIndex::isoTests])
                    << tag;
                const ImageDiff d = compareImages(pv->renderCpu(k, m), masked);
                EXPECT_TRUE(d.passes()) << tag << ": hit agreement " << d.hitAgreement() << ", "
                                        << d.colourMismatches << " colour mismatches";
#if OCTBENCH_CUDA_FMAD
                EXPECT_TRUE(compareImages(plain, masked).passes()) << tag;
#else
                EXPECT_TRUE(plain.rgba == masked.rgba) << tag;
#endif
            }
        }
    }
}

// The beam (core/beam.h): the GPU's pre-pass and the kernels that start
// there give the very image of the same kernel from the eye, bit for bit
// (the same cells and events in the same kernel), on every schedule and
// with cooperative slow rays; the holding cells are the same, the steps
// fewer; the device's starts are the CPU's but for rounding; and the CPU's
// beam image is the CPU's plain one.
TEST(GpuRender, BeamGivesTheSameImage) {
    OCT_REQUIRE_GPU();
    auto v = std::make_shared<HostVolume>(makeMarschnerLobb(41));
    for (int L : {2, 3}) {
        auto pv = PreparedVolume::create(v, L);
        DeviceScene scene(*pv, kPlacements[0]);
        for (float angle : {0.0f, 33.0f}) {
            FrameSettings s = frame(kMarschnerLobbIso, angle);
            for (RendererKind k : kAllRenderers) {
                FrameSettings b = s;
                b.launch.beam = 8;
                EXPECT_TRUE(pv->renderCpu(k, s).rgba == pv->renderCpu(k, b).rgba) << rendererName(k) << " CPU";
                for (Schedule sc : {Schedule::Blocks, Schedule::Spread, Schedule::Persistent})
                    for (int tile : {5, 16}) {
                        LaunchConfig plain{16, 8, 0}, beam{16, 8, 0};
                        plain.schedule = beam.schedule = sc;
                        beam.beam = tile;
                        const bool count = sc != Schedule::Persistent;
                        const GpuFrame a = renderUnder(k, scene, s, plain, count), c = renderUnder(k, scene, s, beam, count);
                        const std::string tag = std::string(rendererName(k)) + " L" + std::to_string(L) + " " +
                                                launchLabel(beam) + " angle " + std::to_string(angle);
                        EXPECT_TRUE(a.rgba == c.rgba) << tag;
                        if (sc == Schedule::Blocks) {  // the device's starts (8 lanes a tile) are the CPU's (1 lane)
                            const Camera cam = orbitCamera(test::halfExtentOf(*v), s.camera, s.width, s.height);
                            const std::vector<float> cpu = pv->beamStarts(cam, s.render.iso, tile);
                            std::vector<float> gpu(cpu.size());
                            ASSERT_EQ(cudaMemcpy(gpu.data(), scene.impl().beamStarts, gpu.size() * sizeof(float),
                                                 cudaMemcpyDeviceToHost),
                                      cudaSuccess);
                            // The device's float rounding (FMA contraction, its acos, cos, sin and sqrt) may
                            // order two frontier nodes the other way, and a budget-bound search then returns
                            // another bound (measured, H100, 2d82d34: 2-3% of tiles differ bit-wise);
                            // conservative either way (the images above). Most agree within 0.1%.
                            std::size_t close = 0;
                            for (std::size_t i = 0; i < cpu.size(); ++i)
                                close += (std::isinf(gpu[i]) && std::isinf(cpu[i])) ||
                                                 std::fabs(gpu[i] - cpu[i]) <= 1e-3f * std::max(cpu[i], 1.0f)
                                             ? 1
                                             : 0;
                            EXPECT_GE(double(close), 0.95 * double(cpu.size())) << tag << ": beam starts";
                        }
                        if (!count) continue;
                        EXPECT_EQ(c.counters.capHits(), 0u) << tag;
                        EXPECT_EQ(c.counters.sum[RayCounterIndex::isoTests], a.counters.sum[RayCounterIndex::isoTests])
                            << tag;
                        EXPECT_LE(c.counters.sum[RayCounterIndex::cellsStepped] +
                                      c.counters.sum[RayCounterIndex::macroCellsVisited] +
                                      c.counters.sum[RayCounterIndex::nodesEntered] + c.counters.sum[RayCounterIndex::samples],
                                  a.counters.sum[RayCounterIndex::cellsStepped] +
                                      a.counters.sum[RayCounterIndex::macroCellsVisited] +
                                      a.counters.sum[RayCounterIndex::nodesEntered] + a.counters.sum[RayCounterIndex::samples])
                            << tag;
                    }
                if (isCooperative(k)) {
                    FrameSettings g = s;
                    g.kernel = KernelRequest::Generic;
                    LaunchConfig coop{16, 8, 0};
                    coop.coopBudget = 1;
                    const GpuFrame a = renderUnder(k, scene, g, coop, false);
                    coop.beam = 8;
                    EXPECT_TRUE(a.rgba == renderUnder(k, scene, g, coop, false).rgba) << rendererName(k) << " coop beam";
                }
            }
        }
    }
}

// The event probe (gpu/probe.h): on the GPU each ray's stamps are the very
// events the renderer's code makes on the CPU (the observer hooks of
// core/render.h, recorded here by a CPU observer), in order, with and
// without occupancy masks; the clock only grows along a ray.
namespace {
struct KindRecorder : NullObserver {
    std::string* s = nullptr;
    int leafLevel = 0;
    void rayStart() { *s += 'B'; }
    void nodeTest(int level, bool holds) { *s += level == leafLevel ? (holds ? 'M' : 'm') : 'n'; }
    void cell(Int3, bool holds) { *s += holds ? 'N' : 'E'; }
    void cellTested(bool crossing) { *s += crossing ? 'T' : 't'; }
    void maskedCell(Int3) { *s += 'e'; }
};
}  // namespace

TEST(GpuRender, ProbeStampsAreTheCpuEvents) {
    OCT_REQUIRE_GPU();
    auto v = std::make_shared<HostVolume>(makeMarschnerLobb(41));
    auto pv = PreparedVolume::create(v, 3);
    DeviceScene scene(*pv);
    FrameSettings s = frame(kMarschnerLobbIso, 33.0f);
    std::vector<std::array<int, 2>> pixels;
    for (int i = 0; i < 40; ++i) pixels.push_back({(i * 37) % s.width, (i * 53) % s.height});
    const VolumeView<float> vol{{}, reinterpret_cast<const float*>(v->data.data()), {41, 41, 41}, {1, 1, 1}};
    const OctreeView<float> tree{pv->layout(), static_cast<const MinMax<float>*>(pv->octreeNodes())};
    for (bool masks : {false, true}) {
        s.render.cellMasks = masks;
        for (RendererKind k : kAllRenderers) {
            if (needsOracleHints(k) || samplesField(k)) continue;
            RenderParams p = s.render;
            if (readsCellMasks(k, p)) p.cellMask = pv->cellMask(p.iso).view;
            const auto cpuScene = makeScene(vol, tree, s.camera, s.width, s.height, p);
            std::string ran;
            const std::vector<ProbedRay> rays = probeRays(k, scene, s, pixels, &ran);
            ASSERT_EQ(rays.size(), pixels.size());
            // FMA contraction lets a rare grazing ray decide otherwise on the GPU (the images agree by the
            // criterion, not bit for bit): at most 2 of the 40 rays may differ.
            int differ = 0;
            withTraversal(k, [&](auto t) {
                for (const ProbedRay& r : rays) {
                    std::string want = "AA";
                    KindRecorder rec;
                    rec.s = &want;
                    rec.leafLevel = pv->layout().depth - 1;
                    const PixelResult<float> c = renderPixel<decltype(t), float>(cpuScene, r.x, r.y, &rec);
                    want += c.hit ? 'H' : 'X';
                    std::string got;
                    for (const ProbeStamp& st : r.stamps) got += char(st.kind);
                    if (got != want && differ++ == 0)
                        std::printf("probe: %s pixel %d,%d masks %d: GPU %s, CPU %s\n", rendererName(k), r.x, r.y,
                                    int(masks), got.c_str(), want.c_str());
                    EXPECT_EQ(r.stampCount, int(r.stamps.size()));
                    for (std::size_t i = 1; i < r.stamps.size(); ++i)
                        EXPECT_GE(r.stamps[i].clock, r.stamps[i - 1].clock);
                }
            });
            EXPECT_LE(differ, 2) << rendererName(k) << " masks " << masks;
            if (masks) continue;
            // Traced together (32 rays to a warp): each lane stamps its entry and its end only, the end its
            // lone ray's; a warp lasts at least as long as its slowest lane's trip from entry to end.
            const std::vector<std::array<int, 2>> warp(pixels.begin(), pixels.begin() + 32);
            const std::vector<ProbedRay> together = probeRays(k, scene, s, warp, &ran, true);
            ASSERT_EQ(together.size(), 32u);
            double slowest = 0;
            for (std::size_t i = 0; i < 32; ++i) {
                ASSERT_EQ(together[i].stamps.size(), 3u) << rendererName(k);
                EXPECT_EQ(together[i].stamps[2].kind, rays[i].stamps.back().kind) << rendererName(k);
                slowest = std::max(slowest, double(together[i].stamps[2].clock - together[i].stamps[1].clock));
            }
            EXPECT_GE(warpsTogetherCycles(together).at(0), slowest) << rendererName(k);
            EXPECT_THROW(probeRays(k, scene, s, pixels, &ran, true), GpuError);  // 40 rays: no whole warps
        }
    }
}

// The GPU session (harness/session.h): prepare chooses the kernel and checks
// the launch against the device once, refusing with the device's reason (not
// a throw) what the kernel cannot launch; the frames and orbits after it run
// that kernel, and the orbit's kernel facts are the plan's; a frame through
// its own camera agrees with the orbit frame of that camera.
TEST(GpuRender, SessionPreparesTheKernelOnce) {
    OCT_REQUIRE_GPU();
    auto pv = PreparedVolume::create(std::make_shared<HostVolume>(makeMarschnerLobb(33)), 3);
    RunSpec run;
    run.macroLevels = 3;
    run.params.iso = kMarschnerLobbIso;
    run.width = 203, run.height = 157;
    run.camera.angleDeg = 20.0f;
    run.launch = LaunchConfig{32, 32, 0};  // 1,024 threads: more than the uncapped kernel allows
    auto s = Session::open(Device::Gpu, *pv, run);
    const LaunchProblem refused = s->prepare(run);
    EXPECT_TRUE(refused);
    EXPECT_STREQ(refused.flag, "--device") << refused.reason;
    EXPECT_THROW(s->frame(run), std::invalid_argument);
    run.launch = LaunchConfig{16, 8, 0};
    EXPECT_FALSE(s->prepare(run));
    RunResult one;
    const Frame f = s->frame(run, &one);
    EXPECT_GT(f.hitPixels, 0u);
    run.protocol.frames = 3, run.protocol.warmupFrames = 1;
    const RunResult r = s->orbit(run);
    EXPECT_EQ(r.frameMs.size(), 3u);
    EXPECT_GT(r.counted.kernel.registers, 0);
    EXPECT_EQ(r.counted.kernel.registers, one.counted.kernel.registers);
    EXPECT_EQ(r.counted.kernel.choice.name, f.kernel.name);
    EXPECT_EQ(r.counted.kernel.launch, launchLabel(run.launch));
    const Camera cam = orbitCamera(test::halfExtentOf(pv->volume()), run.camera, run.width, run.height);
    // The host's camera against the one the kernel builds by the same recipe: FMA may move a ray by an ulp.
    EXPECT_TRUE(compareImages(s->frame(run, cam), f).passes());
}
