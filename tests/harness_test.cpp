// The harness' single definitions: the registry generated from the type
// list, the one median, the per-ray schema, the data-directory precedence
// and the shared option parsers.
#include "harness/data_dir.h"
#include "harness/options.h"
#include "harness/record/results.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>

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
    EXPECT_EQ(perRayJson(t, 2.0)["deepest_stack"], 7);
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
