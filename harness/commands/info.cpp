// octbench info VOLUME: dims, type, value range, spacing, and for every
// macro-cell size the tree side, depth, node count and bytes (5.2's formula).
#include "harness/commands/commands.h"
#include "harness/cpu/cpu_render.h"
#include "harness/scenes.h"

#include <cstdio>
#include <memory>
#include <string>

namespace oct {

namespace {

int info(const std::string& path) {
    auto v = std::make_shared<HostVolume>(loadVolumeOrBuiltin(path));
    std::printf("volume      %s\n", v->source.c_str());
    std::printf("dims        %lld x %lld x %lld (%s, %zu bytes)\n", (long long)v->dims[0], (long long)v->dims[1],
                (long long)v->dims[2], voxelTypeName(v->type), v->byteSize());
    std::printf("spacing     %g %g %g\n", v->spacing[0], v->spacing[1], v->spacing[2]);
    auto pv = PreparedVolume::create(v, kMinMacroLevels);
    auto range = pv->valueRange();
    std::printf("values      %g .. %g\n", range[0], range[1]);
    std::printf("%-13s %6s %6s %6s %14s %16s\n", "macro_levels", "cell", "side", "depth", "nodes", "octree_bytes");
    for (int L = kMinMacroLevels; L <= kMaxMacroLevels; ++L) {
        OctreeLayout l;
        Int3 dims{int(v->dims[0]), int(v->dims[1]), int(v->dims[2])};
        if (!makeOctreeLayout(dims, L, l)) continue;
        std::printf("%-13d %6d %6d %6d %14llu %16llu\n", L, l.macroSize, l.side, l.depth,
                    static_cast<unsigned long long>(l.nodeCount()),
                    static_cast<unsigned long long>(octreeFootprintBytes(l, voxelBytes(v->type))));
    }
    return 0;
}

}  // namespace

Command addInfoCommand(CLI::App& app) {
    auto path = std::make_shared<std::string>();
    auto* c = app.add_subcommand("info", "Print a volume's dims, type, value range, spacing and octree sizes");
    c->add_option("VOLUME", *path, "NRRD (.nrrd/.nhdr), raw + JSON sidecar (.json/.raw), or builtin:marschner-lobb[:N]")
        ->required();
    return {c, [path] { return info(*path); }};
}

}  // namespace oct
