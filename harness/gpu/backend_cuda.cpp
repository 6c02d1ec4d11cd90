// The GPU seam of a CUDA build (harness/backend.h) over gpu_render.h.
#include "harness/backend.h"

#include "harness/gpu/gpu_render.h"

#include <tuple>

namespace oct {

bool gpuUsable(std::string* why) { return gpuAvailable(why); }

std::string gpuRefusal(const std::string& why) { return "gpu: " + why; }

bool gpuRegisterCapCompiled(int cap) { return registerCapCompiled(cap); }

std::vector<std::pair<std::string, std::string>> gpuProvenance() {
    std::string why;
    if (!gpuAvailable(&why)) return {{"gpu", "none: " + why}};
    const DeviceInfo d = deviceInfo();
    auto ver = [](int v) { return std::to_string(v / 1000) + "." + std::to_string(v % 1000 / 10); };
    return {{"gpu", d.name},
            {"gpu_cc", std::to_string(d.ccMajor) + "." + std::to_string(d.ccMinor)},
            {"gpu_sm_count", std::to_string(d.smCount)},
            {"gpu_sm_clock_mhz", std::to_string(d.smClockMHz)},
            {"gpu_mem_clock_mhz", std::to_string(d.memClockMHz)},
            {"gpu_mem_bus_bits", std::to_string(d.memBusBits)},
            {"gpu_mem_bytes", std::to_string(d.totalBytes)},
            {"gpu_l2_bytes", std::to_string(d.l2Bytes)},
            {"gpu_pci_bus", d.pciBusId},
            {"cuda_driver", ver(d.driverVersion)},
            {"cuda_runtime", ver(d.runtimeVersion)}};
}

namespace {

class CudaSession final : public GpuSession {
public:
    CudaSession(const PreparedVolume& pv, Placement p) : mScene(pv, p), mName(deviceInfo().name), mBuildMs(pv.buildMs()) {}

    std::string deviceLabel() const override { return mName; }

    SceneFacts scene() const override {
        SceneFacts f;
        f.treeDepth = mScene.layout().depth;
        f.volumeBytes = mScene.volumeBytes();
        f.treeBytes = mScene.treeBytes();
        f.treeCacheNodes = cachedTopNodeCount(mScene.layout());
        f.treeBuildMs = mBuildMs;
        f.uploadMs = mScene.uploadMs();
        const CellMaskBuild m = mScene.lastCellMask();
        f.maskBytes = m.bytes;
        f.maskBuildMs = m.buildMs;
        return f;
    }

    void prepare(RendererKind kind, const FrameSettings& s) override { plan(kind, s); }

    Frame render(RendererKind kind, const FrameSettings& s, KernelFacts* kernel) override {
        GpuFrame g = renderGpu(kind, mScene, s, true, &plan(kind, s));
        if (kernel) *kernel = facts(g.kernel, g.Frame::kernel, s.launch);
        return std::move(g);
    }

    Frame render(RendererKind kind, const Camera& camera, const RenderParams& p, const LaunchConfig& launch,
                 KernelFacts* kernel) override {
        FrameSettings s;  // what plan() keys the kernel by: this frame's size, parameters and launch
        s.width = camera.width;
        s.height = camera.height;
        s.render = p;
        s.launch = launch;
        GpuFrame g = renderGpu(kind, mScene, camera, p, launch, true, s.kernel, &plan(kind, s));
        if (kernel) *kernel = facts(g.kernel, g.Frame::kernel, launch);
        return std::move(g);
    }

    OrbitTiming orbit(RendererKind kind, const FrameSettings& s, const OrbitSettings& o) override {
        OrbitTiming t = measureFps(kind, mScene, s, o, &plan(kind, s));
        t.kernel = facts(t.kernel, t.kernel.choice, s.launch);
        return t;
    }

    TileTimeSummary tileTimes(RendererKind kind, const FrameSettings& s, const std::string& csvPath,
                              std::vector<TileTime>* records) override {
        TileTimeline t = recordTileTimes(kind, mScene, s, &plan(kind, s));
        if (!csvPath.empty()) writeTileTimesCsv(csvPath, t.records, s.launch, s.width, s.height);
        const TileTimeSummary sum = summariseTileTimes(t.records, t.smCount, t.perBlock);
        if (records) *records = std::move(t.records);
        return sum;
    }

    std::vector<ProbedRay> probe(RendererKind kind, const FrameSettings& s,
                                 const std::vector<std::array<int, 2>>& pixels, std::string* kernel,
                                 bool together) override {
        return probeRays(kind, mScene, s, pixels, kernel, together);
    }

private:
    // The kernel of kind's frames under s: the one prepared last when the
    // settings it depends on are the same, else chosen now and kept.
    const KernelPlan& plan(RendererKind kind, const FrameSettings& s) {
        auto key = std::make_tuple(int(kind), launchLabel(s.launch), s.render.alpha, int(s.render.isoTest),
                                   s.render.shading.lit, int(s.kernel), s.width, s.height);
        if (!mPlanned || key != mPlanKey) {
            mPlan = planKernel(kind, mScene, s);
            mPlanKey = std::move(key);
            mPlanned = true;
        }
        return mPlan;
    }

    KernelFacts facts(const KernelResources& k, const KernelChoice& c, const LaunchConfig& launch) const {
        KernelFacts f;
        static_cast<KernelResources&>(f) = k;
        f.choice = c;
        f.gpu = mName;
        f.placement = placementLabel(mScene.placement());
        f.launch = launchLabel(launch);
        return f;
    }

    DeviceScene mScene;
    std::string mName;
    double mBuildMs;
    KernelPlan mPlan;
    std::tuple<int, std::string, float, int, bool, int, int, int> mPlanKey;
    bool mPlanned = false;
};

}  // namespace

std::unique_ptr<GpuSession> GpuSession::open(const PreparedVolume& pv, Placement placement) {
    return std::make_unique<CudaSession>(pv, placement);
}

}  // namespace oct
