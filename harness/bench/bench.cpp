// octbench-bench: the GPU sweep as Google Benchmark benchmarks, one per
// renderer x dataset x macro-cell levels x launch configuration x placement,
// named fps/<renderer>/<dataset>/L3/iso80/256thr/16x16/reg0/tex3d-tex2d/512x512
// so that --benchmark_filter selects them.
//
// One iteration is the thesis' FPS test (6.1): 360 frames turning the
// dataset 1 degree about y each, every frame timed by CUDA events; the
// iteration's manual time is the sum of the frame times. Iterations are fixed
// (--iterations, default 1): use --benchmark_repetitions (>= 9 for
// compare.py's U test) for independent samples. Before the timed iterations
// one untimed orbit with the counting kernel warms up and gives the per-ray
// counters, so the timed kernel carries no counting code. After them one
// more launch at the first angle records every warp's (persistent: tile's)
// start and end: the counters tile_*_us, sm_busy, tail_share and
// longest_share (harness/record/tile_times.h). The scene's own times sit
// apart from the frame times: load_ms, resample_ms (name@N), tree_build_ms
// and upload_ms, the scene's once (every benchmark on it reports the same
// figures; do not sum them over benchmarks). Every benchmark reaches the GPU through a Session
// (harness/session.h), as render, sweep and auto do.
//
// Our flags (CLI11, harness/options.h; everything else goes to Google
// Benchmark; --octbench-help lists ours):
//   --data DIR            volumes (default: harness/data_dir.h)
//   --shard i/N           keep benchmark k only if k % N == i (Slurm arrays)
//   --renderers a,b|all|auto   --datasets stem,stem@1024,stem@XxYxZ,...|all   --levels 2,3,4
//   --blocks 16x16,32x8   --regs 0,128,64,32   --schedules blocks,persistent,spread   --tree-caches none,shared
//   --coops -1,0,2        the launch axes (harness/launch_axes.h): every combination, less what cannot run
//   --kernels auto,generic (core/spec.h)   --placements tex3d-tex2d,global-linear|all
//   --settings R:KEY=V[:KEY=V],...   settings of renderer R's declared knobs (variants/params.h), one
//                         benchmark each; shorthands: --march 0.5:4:0,0.25:4:1 (march's h, k, skip-empty),
//                         --stackless-thresholds 0.001,0.1 (stackless-thesis)
//   --iso-tests exact,linear
//   --compositing opaque,0.3:0.95   issue 12's quality knobs (alpha:ert-alpha = transparent)
//   --shadings lit,flat   flat: the surface colour, no gradient (core/shading.h)
//   --cell-masks off,on   occupancy masks (core/cell_mask.h; name part /masks, counters mask_bytes,
//                         mask_build_ms: the build's, apart from the frame times)
//   --size 512x512        --frames 360   --warmup 10   --iterations 1   --no-counters
//   --auto-frames 4       calibration frames per candidate of `auto`
// `auto` in --renderers adds fps/auto/<dataset>/Lauto/... per launch and
// placement: calibrated untimed first (harness/bench/auto_pick.h), then the
// chosen renderer and L measured like every other benchmark.
// Every benchmark's axes are also data: its label ("renderer=dda
// dataset=aneurism iso=80 levels=3 ...") and numeric counters, which
// analysis/ reads instead of splitting the name.
// Merge shards' JSON output with analysis/merge_results.py.
#include "harness/bench/auto_pick.h"
#include "harness/bench/bench_case.h"
#include "harness/bench/scene_cache.h"
#include "harness/data_dir.h"
#include "harness/datasets.h"
#include "harness/backend.h"
#include "harness/options.h"
#include "harness/record/results.h"
#include "harness/record/tile_times.h"
#include "io/resample.h"
#include "io/volume_io.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

using namespace oct;
using namespace oct::bench;

namespace {


void runCase(benchmark::State& state, const Case& asked, const Options& o, SceneCache& cache, AutoPicks& picks) {
    try {
        Case c = asked;
        RunSpec& run = c.run;
        const AutoPick* pick = nullptr;
        if (c.autoPick) {
            pick = &picks.get(cache, o.data, c.name, c.dataset, run.width, run.height, o.levels, o.autoFrames,
                              run.launch, run.placement);
            run.renderer = pick->kind;
            run.params.cellMasks = pick->cellMasks;
            run.macroLevels = pick->levels;
        }
        Session& session = cache.get(o.data, c.name, c.dataset.file, run);  // orbit() prepares the run
        // The untimed first orbit: warm-up, and the counters; then the timed orbits.
        RunResult result = session.orbit(run);
        result.frameMs.clear();
        result.wallMs = 0;
        RunSpec timed = run;
        timed.protocol.counting = false;
        for (auto _ : state) {
            const RunResult r = session.orbit(timed);
            double ms = 0;
            for (double f : r.frameMs) ms += f;
            state.SetIterationTime(ms * 1e-3);
            result.wallMs += r.wallMs;
            result.frameMs.insert(result.frameMs.end(), r.frameMs.begin(), r.frameMs.end());
        }
        if (result.frameMs.empty()) return;
        // One more launch at the orbit's first angle, every warp's (tile's)
        // span recorded: how much of a frame the SMs are busy, and its tail.
        result.tiles = session.gpu()->tileTimes(run.renderer, run.frame(), "");
        result.loadMs = cache.times(c.name).loadMs;
        result.resampleMs = cache.times(c.name).resampleMs;
        // One key set (harness/record/results.h runValues).
        for (const auto& [key, value] : runValues(run, result)) state.counters[key] = value;
        const KernelFacts& k = result.counted.kernel;
        const std::string label = caseLabel(c) + " kernel=" + k.choice.name;
        if (pick) {
            addAutoCounters(state.counters, *pick);
            state.SetLabel("renderer=auto chosen_" + label + " auto_frames=" + std::to_string(pick->frames) +
                           " auto_ms=" + pick->times);
        } else {
            state.SetLabel(label);
        }
    } catch (const std::exception& e) {
        state.SkipWithError(e.what());
    }
}

// The provenance block of every octbench output (harness/record/results.h), then
// this run's own settings.
void addContext(const Options& o) {
    for (const auto& [key, value] : provenanceFields()) benchmark::AddCustomContext(key, value);
    benchmark::AddCustomContext("octbench_data", dataDirectory(o.data));
    std::string renderers;  // the registry's order, for tables (analysis/tables.py)
    for (RendererKind k : kAllRenderers) renderers += (renderers.empty() ? "" : ",") + std::string(rendererName(k));
    benchmark::AddCustomContext("octbench_renderers", renderers);
    if (o.autoPick)
        benchmark::AddCustomContext("octbench_auto", std::to_string(o.autoFrames) +
                                                         " calibration frames per candidate on the GPU at --size, "
                                                         "exact renderers but the oracle x --levels, lowest mean "
                                                         "frame time (harness/auto/auto_select.h)");
    benchmark::AddCustomContext("octbench_shard", std::to_string(o.shard) + "/" + std::to_string(o.shards));
    benchmark::AddCustomContext("octbench_protocol", std::to_string(o.frames) + " frames x 1 deg about y, " +
                                                         std::to_string(o.warmup) + " warm-up, " +
                                                         std::to_string(o.iterations) + " orbit(s) per iteration");
}

}  // namespace

int main(int argc, char** argv) {
    Options o;
    try {
        o = parseOptions(argc, argv);
    } catch (const std::exception& e) {  // CLI::ParseError, std::invalid_argument
        std::fprintf(stderr, "octbench-bench: %s\n", e.what());
        return 2;
    }
    for (const std::string& name : o.datasets) {
        const std::string base = name.substr(0, name.find('@'));
        if (std::none_of(sharedDatasets().begin(), sharedDatasets().end(),
                         [&](const DatasetIso& d) { return fileStem(d.file) == base; })) {
            std::fprintf(stderr, "octbench-bench: --datasets: '%s' is not in harness/datasets.h\n", base.c_str());
            return 2;
        }
        if (base != name) try {
                parseScaledSpec(name);
            } catch (const std::exception& e) {
                std::fprintf(stderr, "octbench-bench: --datasets: %s\n", e.what());
                return 2;
            }
    }
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;

    // Registration order (dataset, levels, placement outermost) keeps
    // consecutive benchmarks on one device scene; the shard index counts
    // every case, so shards partition the full sweep.
    SceneCache cache;  // destroyed before main returns, while CUDA is still up
    AutoPicks picks;
    std::vector<Case> cases;
    std::vector<std::pair<std::string, DatasetIso>> sets;  // (name, dataset), in --datasets order
    if (o.datasets.empty())
        for (const DatasetIso& d : sharedDatasets()) sets.push_back({fileStem(d.file), d});
    for (const std::string& name : o.datasets)
        for (const DatasetIso& d : sharedDatasets())
            if (fileStem(d.file) == name.substr(0, name.find('@'))) sets.push_back({name, d});
    // The renderer's knob settings: the product of the axes it reads (the
    // iso tests, but for the samplers; its declared knobs' settings; all of
    // them compositing and shading).
    auto knobs = [&](RendererKind k) {
        std::vector<Case> out;
        for (std::size_t ti = 0; ti < (samplesField(k) ? 1 : o.isoTests.size()); ++ti)
            for (const RenderParams& kn : o.knobSettings[std::size_t(k)])
                for (const CompositingSetting& cm : o.compositing)
                    for (bool lit : o.shadings)
                      for (bool masks : o.cellMasks) {
                        if (masks && !usesCellMasks(k)) continue;  // dda and march: without, always
                        // wide: with, always (its structure): one case, whatever the list says
                        if (needsCellMasks(k) && masks != o.cellMasks.front()) continue;
                        RenderParams p = kn;  // its declared knobs; the shared ones here
                        if (!samplesField(k)) p.isoTest = o.isoTests[ti];
                        p.alpha = cm.alpha;
                        p.ertAlpha = cm.ertAlpha;
                        p.shading.lit = lit;
                        p.cellMasks = masks && !needsCellMasks(k);
                        Case c{};
                        c.run.params = p;
                        out.push_back(c);
                    }
        return out;
    };
    auto add = [&](const std::string& name, const DatasetIso& d, RendererKind k, int levels, Placement p, bool pick) {
        for (const LaunchConfig& b : o.launches)  // the product of the launch axes (harness/launch_axes.h)
            for (KernelRequest kr : o.kernels)
                for (Case c : knobs(k)) {
                    // One benchmark per distinct run: budgets only for the renderers with the mode, which
                    // `auto` does not choose (core/coop.h).
                    if (b.coopBudget >= 0 && (!isCooperative(k) || pick)) continue;
                    if (b.coopBudget >= 0 && kr == KernelRequest::Auto &&
                        std::count(o.kernels.begin(), o.kernels.end(), KernelRequest::Generic))
                        continue;  // generic either way: one benchmark
                    if (pick) {  // auto chooses the masks as it chooses the renderer and L: one benchmark
                        if (c.run.params.cellMasks != o.cellMasks.front()) continue;
                        c.run.params.cellMasks = false;
                    }
                    RunSpec& run = c.run;
                    run.renderer = k;
                    run.params.iso = d.iso;
                    run.macroLevels = levels;
                    run.width = o.width;
                    run.height = o.height;
                    run.launch = b;
                    run.placement = p;
                    run.kernel = kr;
                    run.protocol.frames = o.frames;
                    run.protocol.warmupFrames = o.warmup;
                    run.protocol.counting = o.counters;
                    if (validate(run)) continue;  // the combinations that cannot run (harness/run.h)
                    c.name = name;
                    c.dataset = d;
                    c.autoPick = pick;
                    cases.push_back(c);
                }
    };
    for (const auto& [name, d] : sets) {
        for (int levels : o.levels)
            for (Placement p : o.placements)
                for (RendererKind k : o.renderers) add(name, d, k, levels, p, false);
        if (o.autoPick)  // after the dataset's fixed benchmarks, so its scene is dropped only then
            for (Placement p : o.placements) add(name, d, kReferenceRenderer, 0, p, true);
    }
    for (std::size_t i = 0; i < cases.size(); ++i) {
        if (int(i % std::size_t(o.shards)) != o.shard) continue;
        const Case c = cases[i];
        benchmark::RegisterBenchmark(caseName(c).c_str(),
                                     [c, &o, &cache, &picks](benchmark::State& st) { runCase(st, c, o, cache, picks); })
            ->UseManualTime()
            ->Iterations(o.iterations)
            ->Unit(benchmark::kMillisecond);
    }
    addContext(o);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
