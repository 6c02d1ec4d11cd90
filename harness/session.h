// One prepared volume on one device, run after run (issue 33): the commands'
// one way to a frame or an orbit, on the CPU or the GPU, with RunSpec as the
// only currency. open() uploads the scene once (the GPU; its placement from
// `base`); prepare(run) says why the run cannot run (validate in
// harness/run.h, then, on the GPU, the device's own limits: the kernel is
// chosen there, once, and kept for the run's frames) or nothing; frame(run) renders
// the run's first frame with counters and fills a RunResult (the row's
// numbers, harness/record/results.h runRow); orbit(run) runs the thesis' FPS
// protocol (run.protocol: frames, step, warm-up, counting; the CPU counts
// every frame and has no warm-up) and returns its RunResult; trace(run, ray)
// one ray with its macro-cell and holding-cell sequences (verify). Frames and
// orbits refuse a run prepare refuses (std::invalid_argument).
#pragma once

#include "harness/run.h"

#include <csignal>
#include <memory>
#include <string>
#include <vector>

namespace oct {

// What a session's CPU frames take beyond a RunSpec.
struct CpuOptions {
    int threads = 0;  // 0 = all hardware threads
    Precision precision = Precision::Float;
    bool recordHits = false;  // frames fill Frame::hitPoints (the error metrics)
    // Checked before each frame of an orbit: once set, the orbit ends early
    // (its result is then partial; sweep's ^C discards it).
    const volatile std::sig_atomic_t* stop = nullptr;
};

class Session {
public:
    virtual ~Session() = default;
    // Device::Gpu throws GpuError when the GPU cannot take the scene; Auto is
    // not a device here (resolveDevice first).
    static std::unique_ptr<Session> open(Device device, const PreparedVolume& pv, const RunSpec& base,
                                         const CpuOptions& cpu = {});

    virtual Device device() const = 0;
    virtual std::string deviceLabel() const = 0;  // the GPU's name, or "cpu"
    virtual SceneFacts scene() const = 0;          // as it lies on the device (CPU: in memory)
    // Empty when `run` can run here; otherwise the reason and the option that asks for it.
    virtual LaunchProblem prepare(const RunSpec& run) = 0;
    // The run's first frame (angle run.camera.angleDeg) with counters; `result`, when given, its row's numbers.
    virtual Frame frame(const RunSpec& run, RunResult* result = nullptr) = 0;
    virtual RunResult orbit(const RunSpec& run) = 0;
    // One frame of run's renderer and params, with counters, through `camera`
    // itself (its width x height pixels) instead of run's orbit camera: e.g.
    // a 1x1 camera whose pixel is one world ray (the stability suite,
    // harness/check/truth_scene.h rayCamera). Rays from the eye (no beam);
    // float rays on the CPU, one thread.
    virtual Frame frame(const RunSpec& run, const Camera& camera) = 0;
    // One world ray of run's renderer and params (float, from the eye) with
    // what `octbench verify` holds to the reference's: the non-empty macro
    // cells it enters (wide: its bricks) and the cells whose cubic it builds,
    // in order (both cleared first). For a run prepare has accepted; the
    // CPU's is thread-safe. The GPU's session refuses (std::invalid_argument,
    // --device): its frames record no sequences.
    virtual PixelResult<float> trace(const RunSpec& run, const Ray<float>& ray, std::vector<Int3>& macroCells,
                                     std::vector<Int3>& holdingCells) const = 0;
    // The GPU's session, for what only it does (tile timelines, the probe); null on the CPU.
    virtual GpuSession* gpu() = 0;
};

}  // namespace oct
