// `--renderer auto` (harness/auto_select.h): the candidate set, the frame
// size and angle rules, the choice as a function of the measured times
// (through an injected timer with known times, so a wrong pick fails), and
// a real CPU calibration on a small built-in volume.
#include "harness/auto_select.h"
#include "harness/scenes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <string>

using namespace oct;

namespace {

std::shared_ptr<const HostVolume> smallVolume() {
    return std::make_shared<HostVolume>(loadVolumeOrBuiltin("builtin:marschner-lobb:32"));
}

FrameSettings smallFrame() {
    FrameSettings s;
    s.width = s.height = 48;
    s.render.iso = kMarschnerLobbIso;
    s.threads = 2;
    return s;
}

}  // namespace

TEST(AutoSelect, CandidatesAreTheExactRenderersWithoutTheOracle) {
    const std::vector<RendererKind> r = autoRenderers();
    std::set<std::string> names;
    for (RendererKind k : r) {
        EXPECT_TRUE(isExact(k)) << rendererName(k);
        EXPECT_FALSE(needsOracleHints(k)) << rendererName(k);
        names.insert(rendererName(k));
    }
    for (RendererKind k : kAllRenderers)
        if (isExact(k) && !needsOracleHints(k)) {
            EXPECT_TRUE(names.count(rendererName(k))) << rendererName(k);
        }
    EXPECT_TRUE(names.count("reference"));
    EXPECT_TRUE(names.count("dda"));
    EXPECT_FALSE(names.count("oracle"));
    EXPECT_FALSE(names.count("march"));
    EXPECT_FALSE(names.count("stackless-thesis"));
    EXPECT_TRUE(std::is_sorted(r.begin(), r.end()));  // registry order
}

TEST(AutoSelect, AnglesAndFrameSize) {
    EXPECT_EQ(autoAngles(0.0f, 4), (std::vector<float>{0.0f, 90.0f, 180.0f, 270.0f}));
    EXPECT_EQ(autoAngles(30.0f, 2), (std::vector<float>{30.0f, 210.0f}));
    EXPECT_EQ(autoAngles(0.0f, 1), (std::vector<float>{0.0f}));
    int w = 0, h = 0;
    autoFrameSize(Device::Cpu, 512, 512, w, h);
    EXPECT_EQ(w, 128);
    EXPECT_EQ(h, 128);
    autoFrameSize(Device::Cpu, 1024, 256, w, h);
    EXPECT_EQ(w, 256);
    EXPECT_EQ(h, 64);
    autoFrameSize(Device::Cpu, 100, 50, w, h);  // small enough: never scaled up
    EXPECT_EQ(w, 100);
    EXPECT_EQ(h, 50);
    autoFrameSize(Device::Cpu, 1000, 777, w, h);
    EXPECT_LE(w * h, kAutoCpuMaxPixels);
    autoFrameSize(Device::Gpu, 2048, 2048, w, h);  // the GPU calibrates at the requested size
    EXPECT_EQ(w, 2048);
    EXPECT_EQ(h, 2048);
}

TEST(AutoSelect, ChoosesTheLowestMedianFirstOnTies) {
    std::vector<AutoCandidate> c(3);
    c[0].medianMs = 2.0, c[1].medianMs = 1.0, c[2].medianMs = 1.0;
    EXPECT_EQ(fastestCandidate(c), 1u);
    c[2].medianMs = 0.5;
    EXPECT_EQ(fastestCandidate(c), 2u);
    EXPECT_THROW(fastestCandidate({}), std::logic_error);
}

// Known times: a timer whose medians are a fixed function of (renderer, L),
// with one slow outlier frame that a mean (not the median) would count.
TEST(AutoSelect, CalibrationPicksTheMinimumOfInjectedTimes) {
    const RendererKind want = autoRenderers()[2];
    const int wantL = 4;
    std::map<std::pair<int, int>, int> calls;
    CandidateTimer timer = [&](const PreparedVolume& pv, RendererKind k, const FrameSettings& s,
                               const std::vector<float>& angles) {
        EXPECT_EQ(s.width, 48);
        EXPECT_EQ(angles.size(), 3u);
        ++calls[{int(k), pv.layout().macroLevels}];
        const double base = (k == want && pv.layout().macroLevels == wantL) ? 1.0 : 2.0 + 0.1 * int(k);
        return std::vector<double>{base, base, 100.0 * base};  // median = base
    };
    AutoSettings a;
    a.frames = 3;
    const AutoChoice c = calibrate(smallVolume(), smallFrame(), a, timer);
    const std::size_t n = autoRenderers().size() * 4;
    ASSERT_EQ(c.candidates.size(), n);
    EXPECT_EQ(calls.size(), n);  // every (renderer, L) once
    for (const auto& [key, count] : calls) EXPECT_EQ(count, 1);
    EXPECT_EQ(c.kind(), want);
    EXPECT_EQ(c.levels(), wantL);
    EXPECT_DOUBLE_EQ(c.best().medianMs, 1.0);
    ASSERT_TRUE(c.prepared);
    EXPECT_EQ(c.prepared->layout().macroLevels, wantL);
    EXPECT_EQ(c.frames(), 3);
    EXPECT_EQ(c.reason().rfind("fastest of " + std::to_string(n) + " candidates over 3 frames on cpu", 0), 0u)
        << c.reason();
    // A timer that returns the wrong number of frames is an error, not a pick.
    CandidateTimer shortTimer = [](const PreparedVolume&, RendererKind, const FrameSettings&,
                                   const std::vector<float>&) { return std::vector<double>{1.0}; };
    EXPECT_THROW(calibrate(smallVolume(), smallFrame(), a, shortTimer), std::runtime_error);
}

TEST(AutoSelect, ExplicitLevelsRestrictTheCandidates) {
    CandidateTimer timer = [](const PreparedVolume&, RendererKind k, const FrameSettings&,
                              const std::vector<float>& angles) {
        return std::vector<double>(angles.size(), 1.0 + int(k));
    };
    AutoSettings a;
    a.levels = {3};
    a.frames = 1;
    const AutoChoice c = calibrate(smallVolume(), smallFrame(), a, timer);
    ASSERT_EQ(c.candidates.size(), autoRenderers().size());
    for (const AutoCandidate& x : c.candidates) EXPECT_EQ(x.levels, 3);
    EXPECT_EQ(c.kind(), autoRenderers().front());  // the smallest time
    EXPECT_EQ(c.prepared->layout().macroLevels, 3);
}

// The real thing on the CPU: every candidate timed, the pick the minimum of
// what was measured, and the JSON block complete.
TEST(AutoSelect, CpuCalibrationOnASmallVolume) {
    AutoSettings a;
    a.levels = {2, 3};
    a.frames = 2;
    const AutoChoice c = calibrate(smallVolume(), smallFrame(), a);
    ASSERT_EQ(c.candidates.size(), autoRenderers().size() * 2);
    double lowest = 1e300;
    for (const AutoCandidate& x : c.candidates) {
        ASSERT_EQ(x.frameMs.size(), 2u);
        for (double ms : x.frameMs) EXPECT_GT(ms, 0.0);
        EXPECT_DOUBLE_EQ(x.medianMs, 0.5 * (x.frameMs[0] + x.frameMs[1]));
        lowest = std::min(lowest, x.medianMs);
    }
    EXPECT_EQ(c.best().medianMs, lowest);
    EXPECT_EQ(c.chosen, fastestCandidate(c.candidates));
    EXPECT_TRUE(isExact(c.kind()));
    ASSERT_TRUE(c.prepared);
    EXPECT_EQ(c.prepared->layout().macroLevels, c.levels());
    const nlohmann::json j = autoJson(c);
    EXPECT_EQ(j["device"], "cpu");
    EXPECT_EQ(j["frames"], 2);
    EXPECT_EQ(j["width"], 48);
    EXPECT_EQ(j["candidates"].size(), c.candidates.size());
    EXPECT_EQ(j["chosen_renderer"], rendererName(c.kind()));
    EXPECT_EQ(j["chosen_macro_levels"], c.levels());
    const std::string token = autoTimesToken(c);
    EXPECT_EQ(std::count(token.begin(), token.end(), ','), std::ptrdiff_t(c.candidates.size()) - 1);
    EXPECT_EQ(token.find(' '), std::string::npos);
}
