// The GPU launch knobs as axes, each declared once (issue 33, NVBench's
// habit): its label key, its option in render and run, its list option in
// octbench-bench, the parser of one item's text onto a LaunchConfig (the
// knobs' only home, gpu/launch_config.h), the text back, and its counters.
// addGpuOptions and parseLaunchOption (harness/options.h), render's CPU
// launch, the bench's list options, cases and labels (harness/bench/) and
// runValues (harness/record/results.h) iterate launchAxes() and name no
// knob; the bench name's part is launchLabel (gpu/launch_config.h). A new
// knob: docs/design.md, "Adding a bench axis".
#pragma once

#include "gpu/launch_config.h"

#include <CLI/CLI.hpp>

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace oct {

struct LaunchAxis {
    const char* key;         // the label's key (bench_case.h caseLabel: key=text) and GpuOptions::launch's
    const char* option;      // the option of render and run: --block
    const char* help;        // its help
    const char* listOption;  // octbench-bench's comma-separated list of items: --blocks
    const char* listHelp;    // its help
    bool cpu;                // the CPU loop reads it too (FrameSettings): render takes it on either device
    // The single-run option's CLI11 check (and its type's name in --help); nullptr for none.
    void (*check)(CLI::Option* o);
    // One item's text onto l (this axis' fields only); throws CLI::ValidationError(flag, ...) for any other.
    void (*parse)(const std::string& flag, const std::string& text, LaunchConfig& l);
    // The value as the label writes it (and the options' default: text(LaunchConfig{})); parse's inverse.
    std::string (*text)(const LaunchConfig& l);
    // Its numeric counters, as runValues writes them (ResultValues, harness/record/results.h).
    std::vector<std::pair<std::string, double>> (*counters)(const LaunchConfig& l);
};

// Every launch axis, in the label's order: block, reg, schedule, tree_cache, coop, beam.
const std::vector<LaunchAxis>& launchAxes();

// LaunchConfig{} with the axes' texts (axis key -> text; an absent key keeps
// the default) parsed onto it under their single-run options; cpuOnly: only
// the axes the CPU loop reads. Launch rules are the caller's (launchProblem).
LaunchConfig launchFromTexts(const std::map<std::string, std::string>& texts, bool cpuOnly);

// Every combination of the axes' items (items[i]: launchAxes()[i]'s texts,
// parsed under its list option), the first axis outermost: octbench-bench's
// launches, in their registration order.
std::vector<LaunchConfig> launchProduct(const std::vector<std::vector<std::string>>& items);

}  // namespace oct
