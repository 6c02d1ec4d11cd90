// What every output of octbench records, in one place: the provenance block
// (NVBench's habit: commit, dirty flag, build, compiler, driver, device), the
// FPS statistics of an orbit (one definition of the median), the per-ray
// counter schema and the per-frame record of `render --stats`. The three
// outputs (`render --stats`, `sweep` rows, the octbench-bench context) all
// take them from here; analysis/ reads them.
#pragma once

#include "harness/cpu/cpu_render.h"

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
// frames, frame_ms_median, fps_avg, fps_min, fps_max, mrays_per_s.
void addFpsJson(nlohmann::json& j, const FpsStats& s);

// The per-ray schema: every counter's per-ray average (OCT_RAY_COUNTERS'
// keys, in order), then deepest_stack and cap_hits (totals).
std::vector<std::pair<std::string, double>> perRayValues(const CounterTotals& t, double rays);
nlohmann::json perRayJson(const CounterTotals& t, double rays);
// Adds the kernel that ran (core/spec.h) to j: "kernel" (its name),
// "kernel_specialised", "kernel_left_out" and "kernel_reason". Inline: the
// GPU backend (octbench_backend, a layer below this file's octbench_app)
// writes it too, and a static library must not call up into the one that
// links it (a test linking only auto_select.o from octbench_app failed to
// link when nothing else pulled results.o in).
inline void kernelChoiceJson(const KernelChoice& c, nlohmann::json& j) {
    j["kernel"] = c.name;
    j["kernel_specialised"] = c.specialised;
    j["kernel_left_out"] = c.leftOut;
    j["kernel_reason"] = c.reason;
}

std::string hexHash(uint64_t h);  // 16 hex digits

// One renderer's frame in `render --stats`.
nlohmann::json frameJson(const Frame& f, RendererKind kind, const std::string& device, const FrameSettings& s,
                         int macroLevels, int depth);

// Writes j (indented) to path through a temporary file and a rename.
void writeJson(const std::string& path, const nlohmann::json& j);

}  // namespace oct
