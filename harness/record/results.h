// What every output of octbench records, in one place: the provenance block
// (NVBench's habit: commit, dirty flag, build, compiler, driver, device), the
// FPS statistics of an orbit (one definition of the median), the per-ray
// counter schema, the kernel and scene facts of a GPU run and the per-frame
// record of `render --stats`, each as one list of keyed values. The outputs
// (`render --stats`, `sweep` rows, octbench-bench's counters and context)
// all write these lists, so one key means one thing everywhere; analysis/
// reads them.
#pragma once

#include "harness/backend.h"
#include "harness/cpu/cpu_render.h"
#include "harness/record/tile_times.h"
#include "harness/run.h"

#include <nlohmann/json.hpp>

#include <string>
#include <utility>
#include <vector>

namespace oct {

// Commit, dirty flag, build type, FMA contraction of the kernels, compilers,
// and the GPU backend's driver, runtime and device (backend.h), as flat
// string-valued keys so that a Google Benchmark context can carry them too.
std::vector<std::pair<std::string, std::string>> provenanceFields();
nlohmann::json provenanceJson();

// Statistics of one orbit's frame times (thesis 6.1).
struct FpsStats {
    int frames = 0;
    double totalMs = 0;     // sum of the frame times
    double medianMs = 0;    // the median frame time (mean of the middle two for an even count)
    double avgFps = 0;      // frames / totalMs: a harmonic mean
    double minFps = 0, maxFps = 0;
    double mraysPerSec = 0; // frames * raysPerFrame / totalMs
};
FpsStats fpsStats(const std::vector<double>& frameMs, double raysPerFrame);

// One result's numbers by key, in order.
using ResultValues = std::vector<std::pair<std::string, double>>;
// Adds them to j; whole numbers as integers.
void addValues(nlohmann::json& j, const ResultValues& v);

// frames, frame_ms_median, fps_avg, fps_min, fps_max, mrays_per_s.
ResultValues fpsValues(const FpsStats& s);

// The per-ray schema: every counter's per-ray average (OCT_RAY_COUNTERS'
// keys, in order), then deepest_stack and cap_hits (totals).
ResultValues perRayValues(const CounterTotals& t, double rays);

// registers, local_bytes, static_smem_bytes, occupancy, active_warps_per_sm.
ResultValues kernelValues(const KernelFacts& k);
// The kernel that ran (core/spec.h): "kernel" (its name), "kernel_specialised",
// "kernel_left_out" and "kernel_reason".
void kernelChoiceJson(const KernelChoice& c, nlohmann::json& j);
// kernelChoiceJson, "gpu", "placement", "launch", then kernelValues.
void kernelFactsJson(const KernelFacts& k, nlohmann::json& j);
// stack_bytes (of `kind`'s traversal at the tree's depth), tree_depth,
// volume_bytes, tree_bytes, tree_build_ms, upload_ms, mask_bytes, mask_build_ms.
ResultValues sceneValues(RendererKind kind, const SceneFacts& s);
// A launch timeline's summary flat: tile_span_us, tile_p50_us, tile_p99_us,
// tile_max_us, sm_busy, tail_share, longest_share (tileTimesJson nests more).
ResultValues tileValues(const TileTimeSummary& t);
// Everything a timed run's numbers say, as octbench-bench's counters: the
// FPS statistics (and "fps", fps_avg under the name every earlier result
// and analysis/ use), fps_wall, the tile, kernel and scene values, the
// scene's load and resample times, the run's axes as numbers, and with a
// counting orbit every counter per ray (<key>_per_ray; deepest_stack and
// cap_hits as totals) and hit_fraction.
ResultValues runValues(const RunSpec& spec, const RunResult& r);

// The run's axes as the run asked for them (the row's "spec"): renderer,
// macro_levels, iso, iso_test, shading, alpha, cell_masks ("on" only where
// the renderer reads masks), the renderer's knobs, coop_budget (-1 where
// the renderer has no cooperative mode), width, height, angle, elevation,
// placement, launch, kernel_request, frames, step_deg, warmup_frames. The
// analysis reads a row's axes from here (analysis/octbench_results.py).
nlohmann::json specJson(const RunSpec& spec);
// The one row of a run (issue 33): runValues' keys, the bench's counters,
// flat, and "spec" beside them. `render --stats` (one entry per renderer)
// and sweep (one line per row) write it; octbench-bench writes the same
// values as its counters.
nlohmann::json runRow(const RunSpec& spec, const RunResult& r);
// RunResult of one rendered frame: its time as the one timed frame, its
// counters as the counting orbit's, `kernel` as what ran.
RunResult frameResult(const Frame& f, const KernelFacts& kernel, const SceneFacts& scene);
// A CPU run's SceneFacts: the octree's depth, bytes and build time, the
// volume's bytes, and with `masks` the occupancy masks of `iso` as built
// (PreparedVolume::cellMask); no upload.
SceneFacts cpuSceneFacts(const PreparedVolume& pv, float iso, bool masks);

// The renderer's declared knobs (variants/params.h) as key: value, numbers
// for Real and Integer, true/false for Flag.
void addRendererParamsJson(RendererKind kind, const RenderParams& p, nlohmann::json& j);

std::string hexHash(uint64_t h);  // 16 hex digits

// What a `render --stats` entry says beside its runRow: renderer, device,
// precision, hit_pixels, image_hash, stack_bytes_depth10 and the kernel that
// ran (kernelChoiceJson).
nlohmann::json frameFactsJson(const Frame& f, RendererKind kind, const std::string& device, Precision precision);

// Writes j (indented) to path through a temporary file and a rename.
void writeJson(const std::string& path, const nlohmann::json& j);

}  // namespace oct
