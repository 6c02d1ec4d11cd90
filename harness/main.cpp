// octbench: the command line. One file per subcommand in harness/commands/;
// this file only wires them into one CLI11 app and maps errors to exit codes
// (usage errors: CLI11's codes; any other failure: one "octbench: error:"
// line and exit 1).
#include "harness/commands/commands.h"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <vector>

int main(int argc, char** argv) {
    CLI::App app{"octbench: octree traversal variants for isosurface ray casting (Pavlik 2009)"};
    app.require_subcommand(1);
    app.set_version_flag("--version", "octbench 0.1");

    const std::vector<oct::Command> commands = {oct::addInfoCommand(app), oct::addRenderCommand(app),
                                                oct::addRunCommand(app), oct::addVerifyCommand(app),
                                                oct::addSweepCommand(app), oct::addResampleCommand(app),
                                                oct::addErrorCommand(app), oct::addStabilityCommand(app),
                                                oct::addStepsCommand(app), oct::addProbeCommand(app)};
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    }
    try {
        for (const oct::Command& c : commands)
            if (*c.app) return c.run();
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "octbench: error: %s\n", e.what());
        return 1;
    }
    return 0;
}
