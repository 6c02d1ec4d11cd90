// The GPU seam of a CUDA build (harness/backend.h) over gpu_render.h.
#include "harness/backend.h"

#include "harness/gpu/gpu_render.h"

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
    CudaSession(const PreparedVolume& pv, Placement p, const LaunchConfig& l)
        : mScene(pv, p), mLaunch(l), mName(deviceInfo().name), mBuildMs(pv.buildMs()) {}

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

    void setLaunch(const LaunchConfig& launch) override { mLaunch = launch; }

    Frame render(RendererKind kind, const FrameSettings& s, KernelFacts* kernel) override {
        GpuFrame g = renderGpu(kind, mScene, s, mLaunch, true);
        if (kernel) *kernel = facts(g.kernel, g.Frame::kernel);
        return std::move(g);
    }

    Frame render(RendererKind kind, const Camera& camera, const RenderParams& p, KernelFacts* kernel) override {
        GpuFrame g = renderGpu(kind, mScene, camera, p, mLaunch, true);
        if (kernel) *kernel = facts(g.kernel, g.Frame::kernel);
        return std::move(g);
    }

    OrbitTiming orbit(RendererKind kind, const FrameSettings& s, const OrbitSettings& o) override {
        OrbitTiming t = measureFps(kind, mScene, s, mLaunch, o);
        t.kernel = facts(kernelInfo(kind, mScene, mLaunch, false, t.kernel.choice.key), t.kernel.choice);
        return t;
    }

    TileTimeSummary tileTimes(RendererKind kind, const FrameSettings& s, const std::string& csvPath,
                              std::vector<TileTime>* records) override {
        TileTimeline t = recordTileTimes(kind, mScene, s, mLaunch);
        if (!csvPath.empty()) writeTileTimesCsv(csvPath, t.records, mLaunch, s.width, s.height);
        const TileTimeSummary sum = summariseTileTimes(t.records, t.smCount, t.perBlock);
        if (records) *records = std::move(t.records);
        return sum;
    }

    std::vector<ProbedRay> probe(RendererKind kind, const FrameSettings& s,
                                 const std::vector<std::array<int, 2>>& pixels, std::string* kernel) override {
        return probeRays(kind, mScene, s, pixels, kernel);
    }

private:
    KernelFacts facts(const KernelInfo& k, const KernelChoice& c) const {
        KernelFacts f;
        static_cast<KernelResources&>(f) = k;
        f.choice = c;
        f.gpu = mName;
        f.placement = placementLabel(mScene.placement());
        f.launch = launchLabel(mLaunch);
        return f;
    }

    DeviceScene mScene;
    LaunchConfig mLaunch;
    std::string mName;
    double mBuildMs;
};

}  // namespace

std::unique_ptr<GpuSession> GpuSession::open(const PreparedVolume& pv, Placement placement, const LaunchConfig& launch) {
    return std::make_unique<CudaSession>(pv, placement, launch);
}

}  // namespace oct
