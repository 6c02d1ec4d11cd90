// One row (issue 33 item 2): `render --stats`, sweep, error and octbench-bench
// write the same keys for the same run. The bench's counters are runValues itself
// (harness/bench/bench.cpp); this test runs render, sweep and error as the CLI runs
// them (CPU) and holds each row to exactly those keys, plus "spec" and each
// command's documented facts (docs/commands.md), so a key written by one
// command and not the others, or a key lost, fails here.
#include "harness/commands/commands.h"
#include "harness/record/results.h"
#include "harness/run.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

namespace oct {
namespace {

int runCommand(Command (*add)(CLI::App&), std::vector<std::string> args) {
    CLI::App app{"test"};
    const Command c = add(app);
    std::vector<const char*> argv{"octbench"};
    for (const std::string& a : args) argv.push_back(a.c_str());
    app.parse(int(argv.size()), argv.data());
    return c.run();
}

std::set<std::string> keysOf(const nlohmann::json& j) {
    std::set<std::string> k;
    for (auto it = j.begin(); it != j.end(); ++it) k.insert(it.key());
    return k;
}

// runValues' keys for a run with a counting orbit: what every bench row holds.
std::set<std::string> benchKeys() {
    RunSpec spec;
    RunResult r;
    r.frameMs = {1.0};
    r.counted.haveCounters = true;
    r.counted.frameMs = {1.0};
    std::set<std::string> k;
    for (const auto& kv : runValues(spec, r)) k.insert(kv.first);
    return k;
}

std::set<std::string> minus(std::set<std::string> a, const std::set<std::string>& b) {
    for (const std::string& x : b) a.erase(x);
    return a;
}

TEST(RowKeys, RenderStatsAndSweepRowsHoldTheBenchKeySet) {
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / ("octbench_row_keys_test." + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const std::string stats = (dir / "stats.json").string(), log = (dir / "sweep.jsonl").string();
    ASSERT_EQ(runCommand(addRenderCommand, {"render", "builtin:marschner-lobb:24", "--iso", "0.5", "--size", "16x16",
                                            "--renderer", "fullstack", "--device", "cpu", "--stats", stats}),
              0);
    ASSERT_EQ(runCommand(addSweepCommand, {"sweep", "--out", log, "--volume", "builtin:marschner-lobb:24:0.5",
                                           "--renderers", "fullstack", "--macro-levels", "3", "--size", "16x16",
                                           "--frames", "2", "--device", "cpu"}),
              0);
    nlohmann::json rendered, swept;
    std::ifstream(stats) >> rendered;
    std::ifstream(log) >> swept;  // the log's one line
    const nlohmann::json& row = rendered.at("renderers").at(0);

    const std::set<std::string> bench = benchKeys();
    const std::set<std::string> renderFacts = {"spec", "renderer", "device", "precision", "hit_pixels", "image_hash",
                                               "stack_bytes_depth10", "kernel", "kernel_specialised",
                                               "kernel_left_out", "kernel_reason"};
    const std::set<std::string> sweepFacts = {"spec", "renderer", "device", "volume", "key", "provenance",
                                              "image_hash_frame0"};
    EXPECT_EQ(minus(keysOf(row), renderFacts), bench);
    EXPECT_EQ(minus(keysOf(swept), sweepFacts), bench);
    // The same spec keys, and the same run's axes say the same.
    EXPECT_EQ(keysOf(row.at("spec")), keysOf(swept.at("spec")));
    for (const char* axis : {"renderer", "macro_levels", "iso", "iso_test", "width", "height", "placement", "launch"})
        EXPECT_EQ(row.at("spec").at(axis), swept.at("spec").at(axis)) << axis;
    EXPECT_EQ(row.at("spec").at("frames"), 1);
    EXPECT_EQ(swept.at("spec").at("frames"), 2);
    // And the numbers are the run's: one frame of 16x16 rays that hit something.
    EXPECT_EQ(row.at("frames"), 1);
    EXPECT_GT(row.at("cells_stepped_per_ray").get<double>(), 0.0);
    EXPECT_EQ(row.at("cap_hits"), 0);
    EXPECT_EQ(swept.at("frames"), 2);
    EXPECT_EQ(row.at("tree_depth"), swept.at("tree_depth"));

    // octbench error's per-configuration rows: the same key set, beside its own three.
    ASSERT_EQ(runCommand(addErrorCommand, {"error", "builtin:marschner-lobb:17", "--iso", "0.5", "--size", "16x16",
                                           "--angles", "0,45", "--configs", "fullstack", "--threads", "1",
                                           "--check-pixels", "16", "--out", (dir / "e").string()}),
              0);
    nlohmann::json error;
    std::ifstream((dir / "e" / "error-marschner-lobb-17-0.5.json").string()) >> error;
    const nlohmann::json& erow = error.at("rows").at(0);
    EXPECT_EQ(minus(keysOf(erow), {"spec", "config", "precision", "cpu_ms_per_frame"}), bench);
    EXPECT_EQ(keysOf(erow.at("spec")), keysOf(row.at("spec")));
    EXPECT_EQ(erow.at("frames"), 2);  // the two angles
    std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace oct
