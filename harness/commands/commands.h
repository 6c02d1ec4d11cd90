// The subcommands of octbench, one file each (harness/commands/<name>.cpp).
// Each adds its subcommand and options to the app and returns the action
// main() runs when that subcommand was given; the action's value is the
// exit status. A new command is one more file and one more line in main.cpp.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>

namespace oct {

struct Command {
    CLI::App* app = nullptr;
    std::function<int()> run;
};

Command addInfoCommand(CLI::App& app);
Command addRenderCommand(CLI::App& app);
Command addRunCommand(CLI::App& app);
Command addVerifyCommand(CLI::App& app);
Command addSweepCommand(CLI::App& app);
Command addResampleCommand(CLI::App& app);
Command addErrorCommand(CLI::App& app);
Command addStabilityCommand(CLI::App& app);
Command addStepsCommand(CLI::App& app);
Command addProbeCommand(CLI::App& app);

}  // namespace oct
