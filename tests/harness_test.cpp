// The harness' single definitions: the registry generated from the type
// list, the one median, the per-ray schema, the data-directory precedence
// and the shared option parsers; the renderers' declared knobs (variants/
// params.h) and the launch axes (harness/launch_axes.h), and the bench names,
// labels and counters built from them.
#include "harness/bench/bench_case.h"
#include "harness/data_dir.h"
#include "harness/launch_axes.h"
#include "harness/options.h"
#include "harness/record/results.h"
#include "harness/scenes.h"
#include "harness/session.h"
#include "tests/test_volumes.h"

#include <gtest/gtest.h>

#include <cmath>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

using namespace oct;

TEST(Registry, NamesRoundTripAndKindsAreTheListPositions) {
    std::set<std::string> names;
    for (int i = 0; i < kRendererCount; ++i) {
        const RendererKind k = kAllRenderers[std::size_t(i)];
        EXPECT_EQ(int(k), i);
        RendererKind found;
        ASSERT_TRUE(findRenderer(rendererName(k), found)) << rendererName(k);
        EXPECT_EQ(found, k);
        names.insert(rendererName(k));
    }
    EXPECT_EQ(int(names.size()), kRendererCount) << "renderer names must be unique";
    RendererKind k;
    EXPECT_FALSE(findRenderer("stackless-thesis-nonexistent", k));
    EXPECT_STREQ(rendererName(kReferenceRenderer), "reference");
    EXPECT_STREQ(rendererName(kDdaRenderer), "dda");
    EXPECT_EQ(kRendererOf<OracleTraversal>, kAllRenderers.back());
    // Exactness and hints come from the traversal structs.
    EXPECT_TRUE(isExact(kRendererOf<StacklessTraversal>));
    EXPECT_FALSE(isExact(kRendererOf<StacklessThesisTraversal>));
    EXPECT_TRUE(needsOracleHints(kRendererOf<OracleTraversal>));
    EXPECT_FALSE(needsOracleHints(kReferenceRenderer));
}

TEST(Registry, DeclaredKnobsAreTheRenderersOwn) {
    RendererKind march{}, thesis{};
    ASSERT_TRUE(findRenderer("march", march));
    ASSERT_TRUE(findRenderer("stackless-thesis", thesis));
    std::vector<std::string> keys;
    for (const RendererParam* p : allRendererParams()) keys.push_back(p->key);
    // Registry order: error's CSV columns and every results key follow it.
    EXPECT_EQ(keys, (std::vector<std::string>{"stackless_threshold", "march_step", "march_refine", "march_skip_empty"}));
    EXPECT_EQ(rendererParams(march).count, 3u);
    EXPECT_EQ(rendererParams(thesis).count, 1u);
    EXPECT_TRUE(rendererParams(kReferenceRenderer).empty());
    EXPECT_TRUE(samplesField(march));
    EXPECT_FALSE(samplesField(kReferenceRenderer));
    EXPECT_EQ(rendererParams(march).begin()->option(), "--march-step");

    RenderParams knobs;
    knobs.marchStep = 0.25f;
    knobs.marchRefine = 2;
    knobs.marchSkipEmpty = true;
    knobs.stacklessThreshold = 0.01f;
    knobs.iso = 7;  // not a declared knob: not copied
    RenderParams to;
    applyRendererParams(to, knobs);
    EXPECT_EQ(to.marchStep, 0.25f);
    EXPECT_EQ(to.marchRefine, 2);
    EXPECT_TRUE(to.marchSkipEmpty);
    EXPECT_EQ(to.stacklessThreshold, 0.01f);
    EXPECT_EQ(to.iso, 0.0f);

    const RendererParam& refine = rendererParams(march).begin()[1];
    EXPECT_TRUE(refine.accepts(64));
    EXPECT_FALSE(refine.accepts(2.5));
    EXPECT_FALSE(refine.accepts(65));
    EXPECT_EQ(refine.text(to), "2");
    EXPECT_FALSE(refine.isDefault(to));
    EXPECT_TRUE(refine.isDefault(RenderParams{}));
}

// The names earlier results and compare_runs key on, built from the declared
// knobs: what the hand-written code of 2f4c147 wrote. The labels hold the
// same key=value pairs (march's knobs now after iso_test).
TEST(BenchCase, NamesAndLabelsFromTheDeclaredKnobs) {
    auto make = [](const char* renderer) {
        bench::Case c{};
        EXPECT_TRUE(findRenderer(renderer, c.run.renderer));
        c.name = "aneurism";
        c.dataset = {"aneurism.nrrd", 80.0f};
        c.run.params.iso = 80.0f;
        c.run.macroLevels = 3;
        c.run.width = c.run.height = 256;
        return c;
    };
    bench::Case m = make("march");
    m.run.params.marchStep = 0.0625f;
    m.run.params.marchRefine = 0;
    EXPECT_EQ(bench::caseName(m), "fps/march/aneurism/L3/iso80/256thr/16x16/reg0/tex3d-tex2d/256x256/"
                                  "march_step0.0625-march_refine0-march_skip_empty0");
    EXPECT_EQ(bench::caseLabel(m), "renderer=march dataset=aneurism iso=80 levels=3 threads=256 block=16x16 reg=0 "
                                   "schedule=blocks tree_cache=none coop=-1 beam=0 placement=tex3d-tex2d size=256x256 "
                                   "iso_test=exact march_step=0.0625 march_refine=0 march_skip_empty=0 alpha=1 "
                                   "shading=lit cell_masks=off kernel_request=auto");
    bench::Case t = make("stackless-thesis");
    EXPECT_EQ(bench::caseName(t), "fps/stackless-thesis/aneurism/L3/iso80/256thr/16x16/reg0/tex3d-tex2d/256x256");
    RenderParams& p = t.run.params;
    p.stacklessThreshold = 0.01f;
    p.isoTest = IsoTest::Linear;
    p.alpha = 0.3f;
    p.ertAlpha = 0.9f;
    p.shading.lit = false;
    EXPECT_EQ(bench::caseName(t),
              "fps/stackless-thesis/aneurism/L3/iso80/256thr/16x16/reg0/tex3d-tex2d/256x256/linear/thr0.01/a0.3-ert0.9/flat");
    EXPECT_NE(bench::caseLabel(t).find(" iso_test=linear stackless_threshold=0.01 alpha=0.3 ert_alpha=0.9 "
                                       "shading=flat cell_masks=off kernel_request=auto"),
              std::string::npos)
        << bench::caseLabel(t);
    // Occupancy masks: a name part only when on (names of earlier runs unchanged), always in the label.
    p.cellMasks = true;
    EXPECT_EQ(bench::caseName(t), "fps/stackless-thesis/aneurism/L3/iso80/256thr/16x16/reg0/tex3d-tex2d/256x256/"
                                  "linear/thr0.01/a0.3-ert0.9/flat/masks");
    EXPECT_NE(bench::caseLabel(t).find(" cell_masks=on "), std::string::npos) << bench::caseLabel(t);
    bench::Case r = make("reference");
    r.run.kernel = KernelRequest::Generic;
    EXPECT_EQ(bench::caseName(r), "fps/reference/aneurism/L3/iso80/256thr/16x16/reg0/tex3d-tex2d/256x256/generic");
    // The run's frame is what a render reads: its params, size, kernel request, and the launch.
    r.run.launch.coopBudget = 2;
    const FrameSettings f = r.run.frame();
    EXPECT_EQ(f.width, 256);
    EXPECT_EQ(f.render.iso, 80.0f);
    EXPECT_EQ(f.kernel, KernelRequest::Generic);
    EXPECT_EQ(f.launch.coopBudget, 2);
}

// One timed run's values under the bench's key set (results.h runValues).
TEST(Results, RunValuesHoldTheStatisticsAxesAndPerRayCounters) {
    RunSpec spec;
    spec.width = 4;
    spec.height = 2;
    spec.params.iso = 7;
    RunResult r;
    r.frameMs = {2.0, 4.0};
    r.wallMs = 8.0;
    r.counted.haveCounters = true;
    r.counted.frameMs = {1.0};
    r.counted.hitPixels = 4;
    r.counted.counters.sum[0] = 16;
    std::map<std::string, double> v;
    for (const auto& [key, value] : runValues(spec, r)) EXPECT_TRUE(v.emplace(key, value).second) << key << " twice";
    EXPECT_DOUBLE_EQ(v.at("fps"), 2 * 1e3 / 6.0);
    EXPECT_DOUBLE_EQ(v.at("fps_avg"), v.at("fps"));
    EXPECT_DOUBLE_EQ(v.at("frame_ms_median"), 3.0);
    EXPECT_DOUBLE_EQ(v.at("fps_wall"), 2 * 1e3 / 8.0);
    EXPECT_DOUBLE_EQ(v.at("iso"), 7.0);
    EXPECT_DOUBLE_EQ(v.at("width"), 4.0);
    EXPECT_DOUBLE_EQ(v.at(std::string(kRayCounterNames[0]) + "_per_ray"), 2.0);
    EXPECT_DOUBLE_EQ(v.at("hit_fraction"), 0.5);
    EXPECT_EQ(v.count("tree_build_ms") + v.count("upload_ms") + v.count("tile_max_us") + v.count("registers"), 4u);
}

// The launch axes (harness/launch_axes.h) write the labels and counters the
// hand-written caseLabel and runValues of 3a96e35 wrote, for every schedule x
// reg 0/64 x tree cache none/shared x coop -1/2 x blocks 16x16/32x8 (written
// out below as those gave them; analysis/ and earlier results key on them).
TEST(LaunchAxes, LabelsAndCountersAsTheHandWrittenCodeGaveThem) {
    const std::string expected = R"(threads=256 block=16x16 reg=0 schedule=blocks tree_cache=none coop=-1 beam=0 | block_x=16 block_y=16 reg_cap=0 persistent=0 spread=0 tree_cache=0 coop_budget=-1 beam=0 tree_cache_nodes=0
threads=256 block=16x16 reg=0 schedule=blocks tree_cache=none coop=2 beam=0 | block_x=16 block_y=16 reg_cap=0 persistent=0 spread=0 tree_cache=0 coop_budget=2 beam=0 tree_cache_nodes=0
threads=256 block=16x16 reg=0 schedule=blocks tree_cache=shared coop=-1 beam=0 | block_x=16 block_y=16 reg_cap=0 persistent=0 spread=0 tree_cache=1 coop_budget=-1 beam=0 tree_cache_nodes=73
threads=256 block=16x16 reg=0 schedule=blocks tree_cache=shared coop=2 beam=0 | block_x=16 block_y=16 reg_cap=0 persistent=0 spread=0 tree_cache=1 coop_budget=2 beam=0 tree_cache_nodes=73
threads=256 block=16x16 reg=64 schedule=blocks tree_cache=none coop=-1 beam=0 | block_x=16 block_y=16 reg_cap=64 persistent=0 spread=0 tree_cache=0 coop_budget=-1 beam=0 tree_cache_nodes=0
threads=256 block=16x16 reg=64 schedule=blocks tree_cache=none coop=2 beam=0 | block_x=16 block_y=16 reg_cap=64 persistent=0 spread=0 tree_cache=0 coop_budget=2 beam=0 tree_cache_nodes=0
threads=256 block=16x16 reg=64 schedule=blocks tree_cache=shared coop=-1 beam=0 | block_x=16 block_y=16 reg_cap=64 persistent=0 spread=0 tree_cache=1 coop_budget=-1 beam=0 tree_cache_nodes=73
threads=256 block=16x16 reg=64 schedule=blocks tree_cache=shared coop=2 beam=0 | block_x=16 block_y=16 reg_cap=64 persistent=0 spread=0 tree_cache=1 coop_budget=2 beam=0 tree_cache_nodes=73
threads=256 block=16x16 reg=0 schedule=persistent tree_cache=none coop=-1 beam=0 | block_x=16 block_y=16 reg_cap=0 persistent=1 spread=0 tree_cache=0 coop_budget=-1 beam=0 tree_cache_nodes=0
threads=256 block=16x16 reg=0 schedule=persistent tree_cache=none coop=2 beam=0 | block_x=16 block_y=16 reg_cap=0 persistent=1 spread=0 tree_cache=0 coop_budget=2 beam=0 tree_cache_nodes=0
threads=256 block=16x16 reg=0 schedule=persistent tree_cache=shared coop=-1 beam=0 | block_x=16 block_y=16 reg_cap=0 persistent=1 spread=0 tree_cache=1 coop_budget=-1 beam=0 tree_cache_nodes=73
threads=256 block=16x16 reg=0 schedule=persistent tree_cache=shared coop=2 beam=0 | block_x=16 block_y=16 reg_cap=0 persistent=1 spread=0 tree_cache=1 coop_budget=2 beam=0 tree_cache_nodes=73
threads=256 block=16x16 reg=64 schedule=persistent tree_cache=none coop=-1 beam=0 | block_x=16 block_y=16 reg_cap=64 persistent=1 spread=0 tree_cache=0 coop_budget=-1 beam=0 tree_cache_nodes=0
threads=256 block=16x16 reg=64 schedule=persistent tree_cache=none coop=2 beam=0 | block_x=16 block_y=16 reg_cap=64 persistent=1 spread=0 tree_cache=0 coop_budget=2 beam=0 tree_cache_nodes=0
threads=256 block=16x16 reg=64 schedule=persistent tree_cache=shared coop=-1 beam=0 | block_x=16 block_y=16 reg_cap=64 persistent=1 spread=0 tree_cache=1 coop_budget=-1 beam=0 tree_cache_nodes=73
threads=256 block=16x16 reg=64 schedule=persistent tree_cache=shared coop=2 beam=0 | block_x=16 block_y=16 reg_cap=64 persistent=1 spread=0 tree_cache=1 coop_budget=2 beam=0 tree_cache_nodes=73
threads=256 block=16x16 reg=0 schedule=spread tree_cache=none coop=-1 beam=0 | block_x=16 block_y=16 reg_cap=0 persistent=0 spread=1 tree_cache=0 coop_budget=-1 beam=0 tree_cache_nodes=0
threads=256 block=16x16 reg=0 schedule=spread tree_cache=none coop=2 beam=0 | block_x=16 block_y=16 reg_cap=0 persistent=0 spread=1 tree_cache=0 coop_budget=2 beam=0 tree_cache_nodes=0
threads=256 block=16x16 reg=0 schedule=spread tree_cache=shared coop=-1 beam=0 | block_x=16 block_y=16 reg_cap=0 persistent=0 spread=1 tree_cache=1 coop_budget=-1 beam=0 tree_cache_nodes=73
threads=256 block=16x16 reg=0 schedule=spread tree_cache=shared coop=2 beam=0 | block_x=16 block_y=16 reg_cap=0 persistent=0 spread=1 tree_cache=1 coop_budget=2 beam=0 tree_cache_nodes=73
threads=256 block=16x16 reg=64 schedule=spread tree_cache=none coop=-1 beam=0 | block_x=16 block_y=16 reg_cap=64 persistent=0 spread=1 tree_cache=0 coop_budget=-1 beam=0 tree_cache_nodes=0
threads=256 block=16x16 reg=64 schedule=spread tree_cache=none coop=2 beam=0 | block_x=16 block_y=16 reg_cap=64 persistent=0 spread=1 tree_cache=0 coop_budget=2 beam=0 tree_cache_nodes=0
threads=256 block=16x16 reg=64 schedule=spread tree_cache=shared coop=-1 beam=0 | block_x=16 block_y=16 reg_cap=64 persistent=0 spread=1 tree_cache=1 coop_budget=-1 beam=0 tree_cache_nodes=73
threads=256 block=16x16 reg=64 schedule=spread tree_cache=shared coop=2 beam=0 | block_x=16 block_y=16 reg_cap=64 persistent=0 spread=1 tree_cache=1 coop_budget=2 beam=0 tree_cache_nodes=73
threads=256 block=32x8 reg=0 schedule=blocks tree_cache=none coop=-1 beam=0 | block_x=32 block_y=8 reg_cap=0 persistent=0 spread=0 tree_cache=0 coop_budget=-1 beam=0 tree_cache_nodes=0
threads=256 block=32x8 reg=0 schedule=blocks tree_cache=none coop=2 beam=0 | block_x=32 block_y=8 reg_cap=0 persistent=0 spread=0 tree_cache=0 coop_budget=2 beam=0 tree_cache_nodes=0
threads=256 block=32x8 reg=0 schedule=blocks tree_cache=shared coop=-1 beam=0 | block_x=32 block_y=8 reg_cap=0 persistent=0 spread=0 tree_cache=1 coop_budget=-1 beam=0 tree_cache_nodes=73
threads=256 block=32x8 reg=0 schedule=blocks tree_cache=shared coop=2 beam=0 | block_x=32 block_y=8 reg_cap=0 persistent=0 spread=0 tree_cache=1 coop_budget=2 beam=0 tree_cache_nodes=73
threads=256 block=32x8 reg=64 schedule=blocks tree_cache=none coop=-1 beam=0 | block_x=32 block_y=8 reg_cap=64 persistent=0 spread=0 tree_cache=0 coop_budget=-1 beam=0 tree_cache_nodes=0
threads=256 block=32x8 reg=64 schedule=blocks tree_cache=none coop=2 beam=0 | block_x=32 block_y=8 reg_cap=64 persistent=0 spread=0 tree_cache=0 coop_budget=2 beam=0 tree_cache_nodes=0
threads=256 block=32x8 reg=64 schedule=blocks tree_cache=shared coop=-1 beam=0 | block_x=32 block_y=8 reg_cap=64 persistent=0 spread=0 tree_cache=1 coop_budget=-1 beam=0 tree_cache_nodes=73
threads=256 block=32x8 reg=64 schedule=blocks tree_cache=shared coop=2 beam=0 | block_x=32 block_y=8 reg_cap=64 persistent=0 spread=0 tree_cache=1 coop_budget=2 beam=0 tree_cache_nodes=73
threads=256 block=32x8 reg=0 schedule=persistent tree_cache=none coop=-1 beam=0 | block_x=32 block_y=8 reg_cap=0 persistent=1 spread=0 tree_cache=0 coop_budget=-1 beam=0 tree_cache_nodes=0
threads=256 block=32x8 reg=0 schedule=persistent tree_cache=none coop=2 beam=0 | block_x=32 block_y=8 reg_cap=0 persistent=1 spread=0 tree_cache=0 coop_budget=2 beam=0 tree_cache_nodes=0
threads=256 block=32x8 reg=0 schedule=persistent tree_cache=shared coop=-1 beam=0 | block_x=32 block_y=8 reg_cap=0 persistent=1 spread=0 tree_cache=1 coop_budget=-1 beam=0 tree_cache_nodes=73
threads=256 block=32x8 reg=0 schedule=persistent tree_cache=shared coop=2 beam=0 | block_x=32 block_y=8 reg_cap=0 persistent=1 spread=0 tree_cache=1 coop_budget=2 beam=0 tree_cache_nodes=73
threads=256 block=32x8 reg=64 schedule=persistent tree_cache=none coop=-1 beam=0 | block_x=32 block_y=8 reg_cap=64 persistent=1 spread=0 tree_cache=0 coop_budget=-1 beam=0 tree_cache_nodes=0
threads=256 block=32x8 reg=64 schedule=persistent tree_cache=none coop=2 beam=0 | block_x=32 block_y=8 reg_cap=64 persistent=1 spread=0 tree_cache=0 coop_budget=2 beam=0 tree_cache_nodes=0
threads=256 block=32x8 reg=64 schedule=persistent tree_cache=shared coop=-1 beam=0 | block_x=32 block_y=8 reg_cap=64 persistent=1 spread=0 tree_cache=1 coop_budget=-1 beam=0 tree_cache_nodes=73
threads=256 block=32x8 reg=64 schedule=persistent tree_cache=shared coop=2 beam=0 | block_x=32 block_y=8 reg_cap=64 persistent=1 spread=0 tree_cache=1 coop_budget=2 beam=0 tree_cache_nodes=73
threads=256 block=32x8 reg=0 schedule=spread tree_cache=none coop=-1 beam=0 | block_x=32 block_y=8 reg_cap=0 persistent=0 spread=1 tree_cache=0 coop_budget=-1 beam=0 tree_cache_nodes=0
threads=256 block=32x8 reg=0 schedule=spread tree_cache=none coop=2 beam=0 | block_x=32 block_y=8 reg_cap=0 persistent=0 spread=1 tree_cache=0 coop_budget=2 beam=0 tree_cache_nodes=0
threads=256 block=32x8 reg=0 schedule=spread tree_cache=shared coop=-1 beam=0 | block_x=32 block_y=8 reg_cap=0 persistent=0 spread=1 tree_cache=1 coop_budget=-1 beam=0 tree_cache_nodes=73
threads=256 block=32x8 reg=0 schedule=spread tree_cache=shared coop=2 beam=0 | block_x=32 block_y=8 reg_cap=0 persistent=0 spread=1 tree_cache=1 coop_budget=2 beam=0 tree_cache_nodes=73
threads=256 block=32x8 reg=64 schedule=spread tree_cache=none coop=-1 beam=0 | block_x=32 block_y=8 reg_cap=64 persistent=0 spread=1 tree_cache=0 coop_budget=-1 beam=0 tree_cache_nodes=0
threads=256 block=32x8 reg=64 schedule=spread tree_cache=none coop=2 beam=0 | block_x=32 block_y=8 reg_cap=64 persistent=0 spread=1 tree_cache=0 coop_budget=2 beam=0 tree_cache_nodes=0
threads=256 block=32x8 reg=64 schedule=spread tree_cache=shared coop=-1 beam=0 | block_x=32 block_y=8 reg_cap=64 persistent=0 spread=1 tree_cache=1 coop_budget=-1 beam=0 tree_cache_nodes=73
threads=256 block=32x8 reg=64 schedule=spread tree_cache=shared coop=2 beam=0 | block_x=32 block_y=8 reg_cap=64 persistent=0 spread=1 tree_cache=1 coop_budget=2 beam=0 tree_cache_nodes=73
)";
    std::vector<std::string> lines;
    for (std::size_t a = 0, b; (b = expected.find('\n', a)) != std::string::npos; a = b + 1)
        lines.push_back(expected.substr(a, b - a));
    ASSERT_EQ(lines.size(), 48u);
    const std::set<std::string> launchKeys = {"block_x", "block_y",    "reg_cap",     "persistent",
                                              "spread",  "tree_cache", "coop_budget", "beam", "tree_cache_nodes"};
    std::size_t i = 0;
    for (const char* block : {"16x16", "32x8"})
        for (Schedule schedule : {Schedule::Blocks, Schedule::Persistent, Schedule::Spread})
            for (int reg : {0, 64})
                for (bool treeCache : {false, true})
                    for (int coop : {-1, 2}) {
                        bench::Case c{};
                        ASSERT_TRUE(findRenderer("stackless", c.run.renderer));
                        c.name = "aneurism";
                        c.dataset = {"aneurism.nrrd", 80.0f};
                        c.run.params.iso = 80.0f;
                        c.run.macroLevels = 3;
                        c.run.width = c.run.height = 256;
                        LaunchConfig& l = c.run.launch;
                        ASSERT_TRUE(parseBlockShape(block, l));
                        l.schedule = schedule;
                        l.maxRegisters = reg;
                        l.treeCache = treeCache;
                        l.coopBudget = coop;
                        const std::string& line = lines.at(i++);
                        const std::size_t bar = line.find(" | ");
                        EXPECT_EQ(bench::caseLabel(c), "renderer=stackless dataset=aneurism iso=80 levels=3 " +
                                                           line.substr(0, bar) +
                                                           " placement=tex3d-tex2d size=256x256 iso_test=exact "
                                                           "alpha=1 shading=lit cell_masks=off kernel_request=auto");
                        RunResult r;
                        r.scene.treeCacheNodes = 73;
                        std::string counters;
                        char value[64];
                        for (const auto& [key, v] : runValues(c.run, r))
                            if (launchKeys.count(key)) {
                                std::snprintf(value, sizeof value, "%g", v);
                                counters += (counters.empty() ? "" : " ") + key + "=" + value;
                            }
                        EXPECT_EQ(counters, line.substr(bar + 3)) << line;
                    }
    // The whole key list, in its order, as before.
    std::string keys;
    for (const auto& kv : runValues(RunSpec{}, RunResult{})) keys += (keys.empty() ? "" : " ") + kv.first;
    EXPECT_EQ(keys, "frames frame_ms_median fps_avg fps_min fps_max mrays_per_s fps fps_wall tile_span_us "
                    "tile_p50_us tile_p99_us tile_max_us sm_busy tail_share longest_share registers local_bytes "
                    "static_smem_bytes occupancy active_warps_per_sm stack_bytes tree_depth volume_bytes tree_bytes "
                    "tree_build_ms upload_ms mask_bytes mask_build_ms load_ms resample_ms macro_levels iso block_x "
                    "block_y reg_cap persistent spread tree_cache coop_budget beam tree_cache_nodes specialised width "
                    "height");
}

// One declaration per knob: its keys and options, defaults, parser (today's
// messages, on the option given) and text; the bench's product in
// declaration order; render's CPU launch takes only the axes the CPU reads.
TEST(LaunchAxes, EachKnobDeclaredOnce) {
    std::string keys, options, lists, defaults;
    for (const LaunchAxis& a : launchAxes()) {
        keys += std::string(" ") + a.key;
        options += std::string(" ") + a.option + (a.cpu ? "(cpu)" : "");
        lists += std::string(" ") + a.listOption;
        defaults += " " + a.text(LaunchConfig{});
    }
    EXPECT_EQ(keys, " block reg schedule tree_cache coop beam");
    EXPECT_EQ(options, " --block --reg-cap --schedule --tree-cache(cpu) --coop(cpu) --beam(cpu)");
    EXPECT_EQ(lists, " --blocks --regs --schedules --tree-caches --coops --beams");
    EXPECT_EQ(defaults, " 16x16 0 blocks none -1 0");
    auto refusal = [](std::size_t axis, const std::string& text) {
        const LaunchAxis& a = launchAxes().at(axis);
        LaunchConfig l;
        try {
            a.parse(a.listOption, text, l);
        } catch (const CLI::ValidationError& e) {
            return std::string(e.what());
        }
        return std::string("accepted");
    };
    EXPECT_EQ(refusal(0, "64x32"), "--blocks: expected WxH with W*H <= 1024, got '64x32'");
    EXPECT_EQ(refusal(1, "33"), "--regs: cap 33 is not compiled (see OCTBENCH_REGISTER_CAPS)");
    EXPECT_EQ(refusal(1, "0.5"), "--regs: cap 0.5 is not compiled (see OCTBENCH_REGISTER_CAPS)");
    EXPECT_EQ(refusal(2, "warps"), "--schedules: expected blocks|persistent|spread, got 'warps'");
    EXPECT_EQ(refusal(3, "global"), "--tree-caches: expected none|shared, got 'global'");
    EXPECT_EQ(refusal(4, "-2"), "--coops: expected budgets -1..1048576, got '-2'");
    EXPECT_EQ(refusal(4, "1048577"), "--coops: expected budgets -1..1048576, got '1048577'");
    EXPECT_EQ(refusal(4, "1048576"), "accepted");
    EXPECT_EQ(refusal(5, "257"), "--beams: expected beam tiles 0..256, got '257'");
    EXPECT_EQ(refusal(5, "-1"), "--beams: expected beam tiles 0..256, got '-1'");
    EXPECT_EQ(refusal(5, "16"), "accepted");
    EXPECT_EQ(refusal(1, "64"), gpuRegisterCapCompiled(64) ? "accepted" : "--regs: cap 64 is not compiled (see "
                                                                           "OCTBENCH_REGISTER_CAPS)");
    // The product: first axis outermost; each LaunchConfig's texts are the items it came from.
    const std::vector<LaunchConfig> p =
        launchProduct({{"16x16", "32x8"}, {"0"}, {"blocks", "spread"}, {"none", "shared"}, {"-1", "4"}, {"0"}});
    ASSERT_EQ(p.size(), 16u);
    EXPECT_EQ(launchLabel(p[0]), "256thr/16x16/reg0");
    EXPECT_EQ(launchLabel(p[1]), "256thr/16x16/reg0/coop4");
    EXPECT_EQ(launchLabel(p[2]), "256thr/16x16/reg0/treecache");
    EXPECT_EQ(launchLabel(p[7]), "256thr/16x16/reg0/spread/treecache/coop4");
    EXPECT_EQ(launchLabel(p[15]), "256thr/32x8/reg0/spread/treecache/coop4");
    for (const LaunchConfig& l : p) {
        std::map<std::string, std::string> texts;
        for (const LaunchAxis& a : launchAxes()) texts[a.key] = a.text(l);
        EXPECT_EQ(launchLabel(launchFromTexts(texts, false)), launchLabel(l));
    }
    // render's CPU launch: the tree cache and the budget only (the block shape and schedule are the GPU's).
    const LaunchConfig cpu = launchFromTexts({{"block", "8x8"}, {"schedule", "spread"}, {"tree_cache", "shared"},
                                              {"coop", "3"}}, true);
    EXPECT_EQ(launchLabel(cpu), "256thr/16x16/reg0/treecache/coop3");
    try {
        launchFromTexts({{"block", "8x"}}, false);
        ADD_FAILURE() << "8x accepted";
    } catch (const CLI::ValidationError& e) {
        EXPECT_EQ(std::string(e.what()), "--block: expected WxH with W*H <= 1024, got '8x'");
    }
}

TEST(Options, RendererListsAndAll) {
    EXPECT_EQ(parseRenderers("--renderer", "all").size(), std::size_t(kRendererCount));
    const auto two = parseRendererList("--renderers", "dda,stackless");
    ASSERT_EQ(two.size(), 2u);
    EXPECT_EQ(two[0], kDdaRenderer);
    EXPECT_THROW(parseRenderers("--renderer", "nosuch"), CLI::ValidationError);
    int w = 0, h = 0;
    parseSize("--size", "640x480", w, h);
    EXPECT_EQ(w, 640);
    EXPECT_EQ(h, 480);
    EXPECT_THROW(parseSize("--size", "640x", w, h), CLI::ValidationError);
    EXPECT_THROW(parseSize("--size", "16385x1", w, h), CLI::ValidationError);
    LaunchConfig c;
    EXPECT_TRUE(parseBlockShape("32x8", c));
    EXPECT_EQ(c.blockX, 32);
    EXPECT_FALSE(parseBlockShape("64x32", c));  // 2048 threads
    int i = 0, n = 0;
    parseShard("--shard", "2/5", i, n);
    EXPECT_EQ(i, 2);
    EXPECT_EQ(n, 5);
    EXPECT_THROW(parseShard("--shard", "5/5", i, n), std::invalid_argument);
    EXPECT_EQ(parseMacroLevels("--macro-levels", "all").size(), 4u);
    EXPECT_THROW(parseMacroLevels("--macro-levels", "1"), CLI::ValidationError);
}

TEST(Results, OneMedian) {
    EXPECT_DOUBLE_EQ(fpsStats({4, 1, 3}, 1).medianMs, 3.0);
    EXPECT_DOUBLE_EQ(fpsStats({4, 1, 3, 2}, 1).medianMs, 2.5);
    const FpsStats s = fpsStats({2, 2, 4, 8}, 1e6);
    EXPECT_EQ(s.frames, 4);
    EXPECT_DOUBLE_EQ(s.totalMs, 16.0);
    EXPECT_DOUBLE_EQ(s.avgFps, 250.0);
    EXPECT_DOUBLE_EQ(s.maxFps, 500.0);
    EXPECT_DOUBLE_EQ(s.minFps, 125.0);
    EXPECT_DOUBLE_EQ(s.mraysPerSec, 250.0);
}

TEST(Results, PerRaySchemaFollowsTheCounterList) {
    CounterTotals t;
    for (int i = 0; i < CounterTotals::kCount; ++i) t.sum[std::size_t(i)] = uint64_t(2 * i);
    t.deepestStack = 7;
    const auto v = perRayValues(t, 2.0);
    ASSERT_EQ(int(v.size()), kRayCounterCount + 2);
    for (int i = 0; i < kRayCounterCount; ++i) {
        EXPECT_EQ(v[std::size_t(i)].first, kRayCounterNames[i]);
        EXPECT_DOUBLE_EQ(v[std::size_t(i)].second, double(i));
    }
    EXPECT_EQ(v[std::size_t(kRayCounterCount)].first, "deepest_stack");
    nlohmann::json row;  // as every row writes them (addValues): the totals stay integers
    addValues(row, v);
    EXPECT_EQ(row["deepest_stack"], 7);
    const nlohmann::json p = provenanceJson();
    for (const char* key : {"octbench_git_sha", "octbench_git_dirty", "octbench_build_type", "octbench_cxx",
                            "octbench_nvcc", "octbench_cuda_fmad", "gpu"})
        EXPECT_TRUE(p.contains(key)) << key;
}

TEST(DataDirectory, FlagThenEnvironmentThenBesideTheRepository) {
    const char* old = std::getenv("OCTBENCH_DATA");
    const std::string saved = old ? old : "";
    EXPECT_EQ(dataDirectory("/x/y"), "/x/y");
    setenv("OCTBENCH_DATA", "/from/env", 1);
    EXPECT_EQ(dataDirectory(), "/from/env");
    EXPECT_EQ(dataDirectory("/x/y"), "/x/y");
    unsetenv("OCTBENCH_DATA");
    const std::string def = dataDirectory();
    EXPECT_EQ(def.substr(def.size() - std::string("shared/data").size()), "shared/data");
    EXPECT_TRUE(std::filesystem::exists(repositoryRoot() + "/core/render.h")) << repositoryRoot();
    if (old) setenv("OCTBENCH_DATA", saved.c_str(), 1);
}

// The launch's and the cooperative mode's rules, in one place (launchProblem,
// validate): what the CLI reports, the bench skips and the GPU layer refuses.
TEST(Validate, LaunchRulesNameTheirOption) {
    RunSpec run;
    EXPECT_FALSE(validate(run)) << validate(run).reason;
    auto problem = [&](auto change) {
        RunSpec r;
        change(r);
        return std::string(validate(r).flag);
    };
    EXPECT_EQ(problem([](RunSpec& r) { r.launch.schedule = Schedule::Persistent, r.launch.maxRegisters = 64; }),
              "--schedule");
    EXPECT_EQ(problem([](RunSpec& r) { r.launch.schedule = Schedule::Persistent, r.launch.blockX = 3; }), "--schedule");
    EXPECT_EQ(problem([](RunSpec& r) { r.launch.schedule = Schedule::Spread, r.launch.blockY = 3; }), "--schedule");
    EXPECT_EQ(problem([](RunSpec& r) { r.launch.blockX = 64, r.launch.blockY = 32; }), "--block");
    EXPECT_EQ(problem([](RunSpec& r) { r.launch.blockX = 0; }), "--block");
    EXPECT_EQ(problem([](RunSpec& r) { r.launch.coopBudget = 2, r.launch.schedule = Schedule::Persistent; }), "--coop");
    EXPECT_EQ(problem([](RunSpec& r) { r.launch.coopBudget = 2, r.launch.maxRegisters = 64; }), "--coop");
    EXPECT_EQ(problem([](RunSpec& r) { r.launch.coopBudget = 2, r.launch.blockX = 5; }), "--coop");
    EXPECT_EQ(problem([](RunSpec& r) { r.launch.coopBudget = 2, r.params.alpha = 0.5f; }), "--coop");
    // Valid: spread in whole warps, a budget on the spread schedule, and a budget a renderer without the mode ignores.
    EXPECT_EQ(problem([](RunSpec& r) { r.launch.schedule = Schedule::Spread, r.launch.blockX = 32, r.launch.blockY = 1; }),
              "");
    EXPECT_EQ(problem([](RunSpec& r) { r.launch.coopBudget = 0, r.launch.schedule = Schedule::Spread; }), "");
    EXPECT_EQ(problem([](RunSpec& r) { r.renderer = kDdaRenderer, r.launch.coopBudget = 2, r.params.alpha = 0.5f; }), "");
    // The early-termination alpha in (0, 1]: an opaque crossing then ends its ray (core/render.h processCell).
    EXPECT_EQ(problem([](RunSpec& r) { r.params.ertAlpha = 1.5f; }), "--compositing");
    EXPECT_EQ(problem([](RunSpec& r) { r.params.ertAlpha = 0.0f; }), "--compositing");
    EXPECT_EQ(problem([](RunSpec& r) { r.params.ertAlpha = std::nanf(""); }), "--compositing");
    EXPECT_EQ(problem([](RunSpec& r) { r.params.ertAlpha = 1.0f; }), "");
    // The CLI's parser reports the same rule on the same option.
    GpuOptions g;
    g.launch["schedule"] = "spread";
    g.launch["block"] = "5x5";
    try {
        parseLaunchOption(g);
        ADD_FAILURE() << "spread in 25-thread blocks accepted";
    } catch (const CLI::ValidationError& e) {
        EXPECT_NE(std::string(e.what()).find("--schedule"), std::string::npos) << e.what();
    }
}

// Session::frame(run, camera): a frame through its own camera is the orbit
// frame of that camera, pixel for pixel (the stability suite's device path);
// a beam or double rays there are refused.
TEST(Session, FrameThroughItsOwnCamera) {
    auto pv = PreparedVolume::create(std::make_shared<HostVolume>(makeMarschnerLobb(17)), 2);
    RunSpec run;
    run.macroLevels = 2;
    run.params.iso = kMarschnerLobbIso;
    run.width = 9, run.height = 7;
    run.camera.angleDeg = 30.0f, run.camera.elevationDeg = 10.0f;
    auto session = Session::open(Device::Cpu, *pv, run);
    const Camera cam = orbitCamera(test::halfExtentOf(pv->volume()), run.camera, run.width, run.height);
    for (RendererKind k : {kReferenceRenderer, kDdaRenderer}) {
        run.renderer = k;
        const Frame orbit = session->frame(run), own = session->frame(run, cam);
        EXPECT_GT(own.hitPixels, 0u) << rendererName(k);
        EXPECT_EQ(own.hitPixels, orbit.hitPixels) << rendererName(k);
        EXPECT_TRUE(own.rgba == orbit.rgba) << rendererName(k);
        EXPECT_EQ(own.counters.sum, orbit.counters.sum) << rendererName(k);
    }
    RunSpec beam = run;
    beam.launch.beam = 8;
    EXPECT_THROW(session->frame(beam, cam), std::invalid_argument);
    CpuOptions doubles;
    doubles.precision = Precision::Double;
    EXPECT_THROW(Session::open(Device::Cpu, *pv, run, doubles)->frame(run, cam), std::invalid_argument);
}
