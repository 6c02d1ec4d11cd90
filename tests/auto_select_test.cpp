// `--renderer auto` (harness/auto/auto_select.h): the candidate set, the frame
// size and angle rules, the choice as a function of the measured times
// (through an injected timer with known times, so a wrong pick fails), and
// a real CPU calibration on a small built-in volume.
#include "harness/auto/auto_select.h"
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

namespace {
// Candidates per L: every auto renderer once per mask setting it is tried with.
std::size_t autoConfigCount() {
    std::size_t n = 0;
    for (RendererKind k : autoRenderers()) n += autoCellMasks(k).size();
    return n;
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
    // Half a step past the start: no axis-aligned view (the dda's best case).
    EXPECT_EQ(autoAngles(0.0f, 4), (std::vector<float>{45.0f, 135.0f, 225.0f, 315.0f}));
    EXPECT_EQ(autoAngles(30.0f, 2), (std::vector<float>{120.0f, 300.0f}));
    EXPECT_EQ(autoAngles(0.0f, 1), (std::vector<float>{180.0f}));
    EXPECT_EQ(autoAngles(0.0f, kDefaultAutoFrames).front(), 22.5f);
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

// Occupancy masks are an axis of the choice: off and on for every renderer
// that reads them, one setting for dda (never) and wide (always).
TEST(AutoSelect, MasksAreCandidatesWhereTheyAreOptional) {
    EXPECT_EQ(autoCellMasks(kDdaRenderer), std::vector<bool>{false});
    EXPECT_EQ(autoCellMasks(kReferenceRenderer), (std::vector<bool>{false, true}));
    RendererKind wide{};
    ASSERT_TRUE(findRenderer("wide", wide));
    EXPECT_EQ(autoCellMasks(wide), std::vector<bool>{false});
    AutoCandidate c;
    c.kind = kReferenceRenderer;
    c.cellMasks = true;
    EXPECT_EQ(candidateName(c), "reference+masks");
}

TEST(AutoSelect, ChoosesTheLowestMeanFirstOnTies) {
    std::vector<AutoCandidate> c(3);
    c[0].meanMs = 2.0, c[1].meanMs = 1.0, c[2].meanMs = 1.0;
    EXPECT_EQ(fastestCandidate(c), 1u);
    c[2].meanMs = 0.5;
    EXPECT_EQ(fastestCandidate(c), 2u);
    EXPECT_THROW(fastestCandidate({}), std::logic_error);
}

// Known times: a timer whose means are a fixed function of (renderer, L).
// One decoy has the lowest median but one slow frame: the mean, the FPS
// protocol's statistic, counts that frame, so the decoy loses.
TEST(AutoSelect, CalibrationPicksTheMinimumOfInjectedTimes) {
    const RendererKind want = autoRenderers()[2];
    const int wantL = 4;
    std::map<std::pair<int, int>, int> calls;
    CandidateTimer timer = [&](const PreparedVolume& pv, RendererKind k, const FrameSettings& s,
                               const std::vector<float>& angles) {
        EXPECT_EQ(s.width, 48);
        EXPECT_EQ(angles.size(), 3u);
        ++calls[{int(k), pv.layout().macroLevels}];
        if (k == want && pv.layout().macroLevels == wantL)  // mean 1 with masks, 1.5 without
            return s.render.cellMasks ? std::vector<double>{0.9, 1.0, 1.1} : std::vector<double>{1.5, 1.5, 1.5};
        if (k == autoRenderers()[0] && pv.layout().macroLevels == 2)
            return std::vector<double>{0.5, 0.5, 100.0};  // median 0.5, mean 33.67
        const double base = 2.0 + 0.1 * int(k);
        return std::vector<double>{base, base, base};
    };
    AutoSettings a;
    a.frames = 3;
    const AutoChoice c = calibrate(smallVolume(), smallFrame(), a, timer);
    const std::size_t n = autoConfigCount() * 4;
    ASSERT_EQ(c.candidates.size(), n);
    EXPECT_EQ(calls.size(), autoRenderers().size() * 4);  // every (renderer, L) once per mask setting
    for (const auto& [key, count] : calls) EXPECT_EQ(count, int(autoCellMasks(RendererKind(key.first)).size()));
    EXPECT_EQ(c.kind(), want);
    EXPECT_TRUE(c.cellMasks());
    EXPECT_EQ(c.levels(), wantL);
    EXPECT_DOUBLE_EQ(c.best().meanMs, 1.0);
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

// The beam as a candidate axis (AutoSettings::chooseBeam, render's --beam N
// with auto): every candidate without and with the frame's beam, and the
// choice says which; without chooseBeam every candidate keeps the frame's.
TEST(AutoSelect, TheBeamIsChosenLikeTheMasks) {
    CandidateTimer timer = [](const PreparedVolume&, RendererKind k, const FrameSettings& s,
                              const std::vector<float>& angles) {
        const double beamGain = k == kDdaRenderer && s.launch.beam == 8 ? 0.5 : 0.0;  // only dda gains
        return std::vector<double>(angles.size(), 1.0 + 0.1 * int(k) - beamGain);
    };
    AutoSettings a;
    a.levels = {3};
    a.frames = 2;
    FrameSettings f = smallFrame();
    f.launch.beam = 8;
    const AutoChoice fixed = calibrate(smallVolume(), f, a, timer);  // the bench: the beam is the case's
    ASSERT_EQ(fixed.candidates.size(), autoConfigCount());
    for (const AutoCandidate& x : fixed.candidates) EXPECT_EQ(x.beam, 8);
    a.chooseBeam = true;
    const AutoChoice c = calibrate(smallVolume(), f, a, timer);
    ASSERT_EQ(c.candidates.size(), 2 * autoConfigCount());
    EXPECT_EQ(c.candidates[0].beam, 0);  // the beam off before on
    EXPECT_EQ(c.candidates[1].beam, 8);
    EXPECT_EQ(c.kind(), kDdaRenderer);
    EXPECT_EQ(c.beam(), 8);
    EXPECT_EQ(candidateName(c.best()), "dda+beam8");
    EXPECT_EQ(autoJson(c)["chosen_beam"], 8);
    f.launch.beam = 0;  // no beam asked: nothing to choose
    EXPECT_EQ(calibrate(smallVolume(), f, a, timer).candidates.size(), autoConfigCount());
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
    ASSERT_EQ(c.candidates.size(), autoConfigCount());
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
    ASSERT_EQ(c.candidates.size(), autoConfigCount() * 2);
    double lowest = 1e300;
    for (const AutoCandidate& x : c.candidates) {
        ASSERT_EQ(x.frameMs.size(), 2u);
        for (double ms : x.frameMs) EXPECT_GT(ms, 0.0);
        EXPECT_DOUBLE_EQ(x.meanMs, 0.5 * (x.frameMs[0] + x.frameMs[1]));
        lowest = std::min(lowest, x.meanMs);
    }
    EXPECT_EQ(c.best().meanMs, lowest);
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
