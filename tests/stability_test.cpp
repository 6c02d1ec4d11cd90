// Stiff and extreme cases (issue #12): every case of the stability registry
// (harness/check/stability.h, the suite `octbench stability` runs) on the CPU
// through every exact renderer, in float and in double; one test per case,
// named after it. The checks and tolerances are the registry's. Known
// failures run as DISABLED_ tests (--gtest_also_run_disabled_tests).
#include "harness/cpu/cpu_render.h"
#include "harness/check/stability.h"
#include "harness/check/stability_session.h"
#include "tests/truth_scene.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <ostream>

using namespace truth;
using namespace oct::stability;

namespace oct::stability {
// Test names and CTest's show the case, not its address.
void PrintTo(const Case* c, std::ostream* os) { *os << c->name; }
}  // namespace oct::stability

namespace {

std::vector<const Case*> registry(bool known) {
    std::vector<const Case*> v;
    for (const Case& c : cases())
        if ((c.knownFailure != nullptr) == known) v.push_back(&c);
    return v;
}

std::string testName(const testing::TestParamInfo<const Case*>& info) {
    std::string s = info.param->name;
    std::replace(s.begin(), s.end(), '-', '_');
    return s;
}

void expectClean(const Case& c) {
    CaseResult r = runCase(c, RunOptions{});
    std::printf("[%s] %d rays, %d truth hits, %d excused as ill-conditioned, worst depth error float %.3g (tol %g) "
                "double %.3g (tol %g) cells, %llu failures\n",
                r.name.c_str(), r.rays, r.truthHits, r.excused, r.worstFloat, r.tolFloat, r.worstDouble, r.tolDouble,
                (unsigned long long)r.failureCount);
    EXPECT_GT(r.rays, 0);
    for (const std::string& f : r.failures) ADD_FAILURE() << c.name << ": " << f;
    EXPECT_EQ(r.failureCount, 0u) << c.name << ": " << c.checks;
}

class StabilityCase : public testing::TestWithParam<const Case*> {};
TEST_P(StabilityCase, MatchesGroundTruth) { expectClean(*GetParam()); }
INSTANTIATE_TEST_SUITE_P(Registry, StabilityCase, testing::ValuesIn(registry(false)), testName);

// The prefix, not the suite, carries DISABLED_: CTest (gtest_discover_tests)
// marks a test disabled only when its full suite name starts with it.
class StabilityKnownFailure : public testing::TestWithParam<const Case*> {};
TEST_P(StabilityKnownFailure, MatchesGroundTruth) { expectClean(*GetParam()); }
INSTANTIATE_TEST_SUITE_P(DISABLED_Registry, StabilityKnownFailure, testing::ValuesIn(registry(true)), testName);

}  // namespace

// The registry's shape: unique names (the CLI's --case) and a line each.
TEST(Stability, RegistryNamesAreUniqueAndDescribed) {
    std::vector<std::string> names;
    for (const Case& c : cases()) {
        names.push_back(c.name);
        EXPECT_NE(std::string(c.checks), "") << c.name;
        EXPECT_EQ(findCase(c.name), &c);
    }
    std::sort(names.begin(), names.end());
    EXPECT_EQ(std::adjacent_find(names.begin(), names.end()), names.end());
    EXPECT_GE(registry(false).size(), 27u);
    EXPECT_EQ(findCase("no-such-case"), nullptr);
}

// The device path of `octbench stability --device gpu` with the CPU standing
// in for the GPU: the same SessionRenderer (harness/check/stability_session.h)
// over a CPU Session, orbit jobs as frames of their run, ray jobs as frames
// through their camera (Session::frame(run, camera)), then the suite's
// per-pixel comparison. Being the same code on the same device, every
// renderer must agree with its CPU twin bit for bit: a mismatch is a bug in
// the plumbing, not the GPU.
TEST(Stability, DevicePathAgreesWithItsCpuTwin) {
    CpuOptions one;
    one.threads = 1;
    SessionRenderer dev(Device::Cpu, one);
    RunOptions o;
    o.doubleRays = false;
    o.device = &dev;
    for (const Case* c : registry(false)) {
        const char* name = c->name;
        CaseResult r = runCase(*c, o);
        if (r.rays == 0) continue;  // double rays only
        EXPECT_TRUE(r.device);
        EXPECT_EQ(r.deviceChecks % uint64_t(r.rays), 0u) << name;
        EXPECT_GE(r.deviceChecks / uint64_t(r.rays), 6u) << name;
        EXPECT_EQ(r.failureCount, 0u) << name << ": " << (r.failures.empty() ? "" : r.failures.front());
        EXPECT_EQ(r.deviceFailures, 0u) << name;
        EXPECT_EQ(r.hitMissVsCpu, 0u) << name;
        EXPECT_EQ(r.colourVsCpu, 0u) << name;
        EXPECT_EQ(r.maxColourDiff, 0.0) << name;
    }
}

// NaN and +-Inf voxels: a record, not a check (nan-inf-voxels checks): for
// the pixels whose ray meets a cell with the bad corner, what the float
// reference returns against the caster, which skips those cells.
TEST(Stability, NanInfVoxelsRecord) {
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    for (float bad : {nan, inf, -inf}) {
        TestVolume<float> vol = blobWithBadVoxel(bad);
        const char* what = std::isnan(bad) ? "NaN" : (bad > 0 ? "+Inf" : "-Inf");
        RenderParams p;
        p.iso = kNanIso;
        Camera cam = orbitCamera(vol.halfExtent(), CameraParams{90.0f, 45.0f, 0.0f, 0.0f}, 48, 48);
        gt::BruteForceCaster bf = vol.caster(kNanIso);
        int touched = 0, hits = 0, truthHits = 0, nonFinite = 0, differ = 0, nonFiniteAll = 0, hitsAll = 0;
        for (int y = 0; y < 48; ++y)
            for (int x = 0; x < 48; ++x) {
                gt::D3 o, d;
                cameraRay<float>(cam, x, y, o, d);
                gt::Hit h = bf.cast(o, d);
                Outcome r = vol.render<ReferenceTraversal, float>(cam, p, x, y);
                EXPECT_EQ(r.capHits, 0u);
                nonFiniteAll += !r.finiteColor();
                hitsAll += r.hit;
                if (h.nonFiniteCells == 0) continue;
                ++touched;
                hits += r.hit;
                truthHits += h.hit;
                nonFinite += !r.finiteColor();
                differ += r.hit != h.hit || (r.hit && distance3(r.q, h.p.data()) > 2e-3);
            }
        std::printf("%s voxel: float reference: %d hit pixels of 2304, %d with a non-finite colour; of the %d pixels "
                    "whose ray meets a cell with it: %d hit (caster, skipping those cells: %d), %d non-finite colours, "
                    "%d differ from the caster\n",
                    what, hitsAll, nonFiniteAll, touched, hits, truthHits, nonFinite, differ);
        EXPECT_GT(touched, 0);
    }
}
