// The CPU and GPU sessions (harness/session.h).
#include "harness/session.h"

#include "harness/record/results.h"

#include <chrono>
#include <stdexcept>

namespace oct {

namespace {

FrameSettings settingsOf(const RunSpec& run, const CpuOptions& cpu) {
    FrameSettings s = run.frame();
    s.threads = cpu.threads;
    s.precision = cpu.precision;
    s.recordHits = cpu.recordHits;
    return s;
}

void refuse(const LaunchProblem& p) {
    if (p) throw std::invalid_argument(std::string(p.flag) + ": " + p.reason);
}

// A frame through its own camera has no beam tiles (Session::frame(run, camera)).
void refuseCameraBeam(const RunSpec& run) {
    if (run.launch.beam > 0) refuse({"--beam", "a frame through its own camera has no beam tiles"});
}

// Masks are built for a renderer that reads them only; a run without them
// reports none (the bench's rule, for every command).
SceneFacts masksOf(SceneFacts f, const RunSpec& run) {
    if (!readsCellMasks(run.renderer, run.params)) f.maskBytes = 0, f.maskBuildMs = 0;
    return f;
}

class CpuSession final : public Session {
public:
    CpuSession(const PreparedVolume& pv, const CpuOptions& cpu) : mPv(pv), mCpu(cpu) {}

    Device device() const override { return Device::Cpu; }
    std::string deviceLabel() const override { return "cpu"; }
    SceneFacts scene() const override { return cpuSceneFacts(mPv, 0.0f, false); }
    LaunchProblem prepare(const RunSpec& run) override { return validate(run); }
    GpuSession* gpu() override { return nullptr; }

    Frame frame(const RunSpec& run, RunResult* result) override {
        refuse(prepare(run));
        Frame f = mPv.renderCpu(run.renderer, settingsOf(run, mCpu));
        if (result) *result = frameResult(f, KernelFacts{}, facts(run));
        return f;
    }

    Frame frame(const RunSpec& run, const Camera& camera) override {
        refuse(prepare(run));
        refuseCameraBeam(run);
        if (mCpu.precision != Precision::Float)
            throw std::invalid_argument("a frame through its own camera traces float rays");
        Frame f;
        f.width = camera.width;
        f.height = camera.height;
        f.rgba.resize(std::size_t(camera.width) * std::size_t(camera.height) * 4);
        const auto t0 = std::chrono::steady_clock::now();
        for (int y = 0; y < camera.height; ++y)
            for (int x = 0; x < camera.width; ++x) {
                const PixelResult<float> r = mPv.traceRay(run.renderer, camera.ray<float>(x, y), run.params, nullptr);
                float* px = &f.rgba[(std::size_t(y) * std::size_t(camera.width) + std::size_t(x)) * 4];
                px[0] = r.color.r, px[1] = r.color.g, px[2] = r.color.b, px[3] = r.color.a;
                f.hitPixels += r.hit ? 1 : 0;
                f.counters.add(r.counters);
            }
        f.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        return f;
    }

    PixelResult<float> trace(const RunSpec& run, const Ray<float>& ray, std::vector<Int3>& macroCells,
                             std::vector<Int3>& holdingCells) const override {
        macroCells.clear();
        holdingCells.clear();
        return mPv.traceRay(run.renderer, ray, run.params, &macroCells, &holdingCells);
    }

    // The CPU counts every frame it times (the counting orbit is the timed one) and times them from the first:
    // the protocol's warm-up frames are the GPU's (clocks, caches), as they always were.
    RunResult orbit(const RunSpec& run) override {
        refuse(prepare(run));
        FrameSettings s = settingsOf(run, mCpu);
        RunResult r;
        OrbitTiming& t = r.counted;
        t.raysPerFrame = double(s.width) * double(s.height);
        t.haveCounters = true;
        const float angle0 = s.camera.angleDeg;
        const auto t0 = std::chrono::steady_clock::now();
        for (int i = 0; i < run.protocol.frames && !(mCpu.stop && *mCpu.stop); ++i) {
            s.camera.angleDeg = angle0 + run.protocol.stepDeg * float(i);
            const Frame f = mPv.renderCpu(run.renderer, s);
            if (i == 0) r.firstImageHash = f.imageHash();
            t.frameMs.push_back(f.milliseconds);
            t.counters.merge(f.counters);
            t.hitPixels += f.hitPixels;
        }
        t.wallMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        r.frameMs = t.frameMs;
        r.wallMs = t.wallMs;
        r.scene = facts(run);
        return r;
    }

private:
    SceneFacts facts(const RunSpec& run) const {
        return cpuSceneFacts(mPv, run.params.iso, readsCellMasks(run.renderer, run.params));
    }

    const PreparedVolume& mPv;
    CpuOptions mCpu;
};

class GpuRunSession final : public Session {
public:
    GpuRunSession(const PreparedVolume& pv, const RunSpec& base)
        : mSession(GpuSession::open(pv, base.placement)), mPlacement(base.placement) {}

    Device device() const override { return Device::Gpu; }
    std::string deviceLabel() const override { return mSession->deviceLabel(); }
    SceneFacts scene() const override { return mSession->scene(); }
    GpuSession* gpu() override { return mSession.get(); }

    LaunchProblem prepare(const RunSpec& run) override {
        if (LaunchProblem p = validate(run)) return p;
        if (placementLabel(run.placement) != placementLabel(mPlacement))
            return {"--placement", "this session's scene lies as " + placementLabel(mPlacement) + ", not " +
                                       placementLabel(run.placement) + " (open another)"};
        try {  // the kernel chosen once, the launch checked against it (GpuSession::prepare)
            mSession->prepare(run.renderer, run.frame());
        } catch (const GpuError& e) {
            return {"--device", e.what()};
        }
        return {};
    }

    Frame frame(const RunSpec& run, RunResult* result) override {
        refuse(prepare(run));
        KernelFacts kernel;
        Frame f = mSession->render(run.renderer, run.frame(), &kernel);
        if (result) *result = frameResult(f, kernel, masksOf(mSession->scene(), run));
        return f;
    }

    Frame frame(const RunSpec& run, const Camera& camera) override {
        refuse(prepare(run));
        refuseCameraBeam(run);
        return mSession->render(run.renderer, camera, run.params, run.launch);
    }

    PixelResult<float> trace(const RunSpec&, const Ray<float>&, std::vector<Int3>&, std::vector<Int3>&) const override {
        refuse({"--device", "ray-by-ray macro-cell and holding-cell sequences are recorded on the CPU only"});
        return {};
    }

    // The protocol in one call (measureFps): warm-up, the timed frames, then the counting pass.
    RunResult orbit(const RunSpec& run) override {
        refuse(prepare(run));
        RunResult r;
        r.counted = mSession->orbit(run.renderer, run.frame(), run.protocol);
        r.frameMs = r.counted.frameMs;
        r.wallMs = r.counted.wallMs;
        r.scene = masksOf(mSession->scene(), run);
        return r;
    }

private:
    std::unique_ptr<GpuSession> mSession;
    Placement mPlacement;
};

}  // namespace

std::unique_ptr<Session> Session::open(Device device, const PreparedVolume& pv, const RunSpec& base,
                                       const CpuOptions& cpu) {
    if (device == Device::Gpu) return std::make_unique<GpuRunSession>(pv, base);
    if (device != Device::Cpu) throw std::invalid_argument("Session::open: resolve the device first (cpu or gpu)");
    return std::make_unique<CpuSession>(pv, cpu);
}

}  // namespace oct
