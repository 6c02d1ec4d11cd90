// octbench-bench's `auto` (issue 10): the calibration of harness/auto/auto_select.h
// once per dataset x launch x placement, untimed, before the first timed
// iteration of that auto benchmark. Every exact renderer but the oracle at
// every --levels L, without occupancy masks and with them where it reads
// them, renders --auto-frames frames on the GPU at --size (the fixed
// benchmarks of the same run with --cell-masks off,on are exactly auto's
// candidates); the lowest mean frame time's renderer, masks and L are then
// measured under the
// same protocol as every other benchmark. The benchmark's label has
// "renderer=auto chosen_renderer=NAME ... levels=L ... auto_frames=K
// auto_ms=NAME:L:MS,..." (every candidate's mean), its counters
// auto_chosen_renderer (the registry index), auto_candidates, auto_frames
// and auto_calibration_s.
#pragma once

#include "harness/auto/auto_select.h"
#include "harness/bench/scene_cache.h"
#include "harness/datasets.h"

#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <string>
#include <vector>

namespace oct {

// What one calibration chose.
struct AutoPick {
    RendererKind kind{};
    bool cellMasks = false;
    int levels = 0;
    std::size_t candidates = 0;
    int frames = 0;
    double seconds = 0;
    std::string times;  // autoTimesToken
};

class AutoPicks {
public:
    // The pick for (name, launch, placement): calibrated on first use, with
    // the cache's device scene dropped first (one scene on the device at a time).
    const AutoPick& get(SceneCache& cache, const std::string& dir, const std::string& name, const DatasetIso& d,
                        int width, int height, const std::vector<int>& levels, int frames, const LaunchConfig& launch,
                        Placement placement) {
        const std::string key = name + "/" + launchLabel(launch) + "/" + placementLabel(placement);
        auto it = mPicks.find(key);
        if (it != mPicks.end()) return it->second;
        cache.dropDevice();
        FrameSettings fs;
        fs.width = width;
        fs.height = height;
        fs.render.iso = d.iso;
        // The candidates run under the case's launch, but for the tree
        // pre-cache, which only the specialised kernels have: the picked
        // renderer's timed kernel takes it (cooperative launches never pick).
        fs.launch = launch;
        fs.launch.treeCache = false;
        AutoSettings a;
        a.levels = levels;
        a.frames = frames;
        a.device = Device::Gpu;
        a.placement = placement;
        std::fprintf(stderr, "octbench-bench: auto: calibrating %s\n", key.c_str());
        const AutoChoice c = calibrate(cache.volume(dir, name, d.file), fs, a);
        printAutoTable(c, stderr);
        return mPicks[key] = {c.kind(),   c.cellMasks(), c.levels(), c.candidates.size(),
                              c.frames(), c.seconds,     autoTimesToken(c)};
    }

private:
    std::map<std::string, AutoPick> mPicks;
};

inline void addAutoCounters(benchmark::UserCounters& ctr, const AutoPick& p) {
    ctr["auto_chosen_renderer"] = int(p.kind);  // the registry's index (context: octbench_renderers)
    ctr["auto_candidates"] = double(p.candidates);
    ctr["auto_frames"] = p.frames;
    ctr["auto_calibration_s"] = p.seconds;
}

}  // namespace oct
