// Host side of GPU rendering: one timed frame, the thesis' FPS protocol
// (6.1), launch timelines and kernel attributes (device queries:
// gpu_device.cpp). Only the runtime API is used here; the kernels live in
// the variants' .cu files.
#include "harness/gpu/gpu_render.h"

#include "gpu/cuda_check.h"
#include "gpu/kernels.h"
#include "harness/gpu/device_scene.h"
#include "harness/record/tile_times.h"
#include "variants/variants.h"

#include <string>
#include <vector>

namespace oct {

namespace {

using gpu::kCounterSlots;

template <typename T>
struct DeviceBuffer {
    T* p = nullptr;
    explicit DeviceBuffer(std::size_t n) { OCT_CUDA_CHECK(cudaMalloc(&p, n * sizeof(T))); }
    ~DeviceBuffer() { cudaFree(p); }
    DeviceBuffer(const DeviceBuffer&) = delete;
    DeviceBuffer& operator=(const DeviceBuffer&) = delete;
};

using gpu::CudaEvent;
using gpu::elapsedMs;

// Counters do not depend on the launch shape, so the counting kernel (no
// register cap) always runs in 16x16 blocks, which it can always launch;
// they depend on where rays start, so it runs with the launch's beam.
LaunchConfig countingLaunch(const LaunchConfig& l) {
    LaunchConfig c{16, 16, 0};
    c.beam = l.beam;
    return c;
}

// The frame at orbit angle angleDeg; the kernel builds its camera by the
// CPU's recipe (core/scene.h), bit for bit.
gpu::FrameSpec frameAt(const FrameSettings& fs, float angleDeg) {
    gpu::FrameSpec f;
    f.width = fs.width;
    f.height = fs.height;
    f.camera = fs.camera;
    f.render = fs.render;
    f.camera.angleDeg = angleDeg;
    return f;
}

// p with the scene's masks of its isovalue where it asks for them and the
// renderer reads them (usesCellMasks); otherwise without any. Built before
// any frame's timing starts (DeviceScene::cellMask).
RenderParams withMasks(RendererKind k, const DeviceScene& scene, RenderParams p) {
    p.cellMask = readsCellMasks(k, p) ? scene.cellMask(p.iso).view : CellMaskView{};
    return p;
}

// Renderers without a cooperative mode (dda, march, oracle) ignore the
// launch's budget: their plain kernel.
int coopBudgetOf(RendererKind k, const LaunchConfig& l) { return isCooperative(k) ? l.coopBudget : -1; }

gpu::KernelRole roleOf(RendererKind k, const LaunchConfig& l, bool counting) {
    if (counting) return gpu::KernelRole::Counting;
    if (l.schedule == Schedule::Persistent) return gpu::KernelRole::Persistent;
    return coopBudgetOf(k, l) >= 0 ? gpu::KernelRole::Coop : gpu::KernelRole::Timed;
}

const void* kernelFunction(RendererKind k, const DeviceScene::Impl& s, int maxRegisters, gpu::KernelRole role,
                           const SpecKey& spec) {
    return withTraversal(
        k, [&](auto t) { return gpu::RendererKernels<decltype(t)>::function(s.view, maxRegisters, role, spec); });
}

// The oracle's per-pixel hints for one frame (a reference pre-pass, enqueued
// before the frame's timing starts); other renderers need none.
class OracleHints {
public:
    OracleHints(RendererKind k, int width, int height)
        : mBuffer(needsOracleHints(k) ? std::size_t(width) * std::size_t(height) : 0) {}
    // Fills the hints for `frame` and points frame.render at them.
    void prepare(const DeviceScene::Impl& s, gpu::FrameSpec& frame) {
        if (mBuffer.empty()) return;
        gpu::launchOracleHints(s.view, s.stream, frame, mBuffer.p);
        frame.render.oracleLeaves = mBuffer.p;
    }

private:
    struct Buffer {
        uint32_t* p = nullptr;
        explicit Buffer(std::size_t n) {
            if (n) OCT_CUDA_CHECK(cudaMalloc(&p, n * sizeof(uint32_t)));
        }
        ~Buffer() { cudaFree(p); }
        Buffer(const Buffer&) = delete;
        Buffer& operator=(const Buffer&) = delete;
        bool empty() const { return p == nullptr; }
    } mBuffer;
};

// The launch's rules (launchProblem, the one home of them), then what this kernel on this device allows.
void checkLaunch(RendererKind k, const LaunchConfig& l, const KernelInfo& info, int width, int height, float alpha) {
    if (width < 1 || height < 1 || height > 65535 * l.blockY)
        throw GpuError("image size " + std::to_string(width) + "x" + std::to_string(height) + " not supported");
    if (const LaunchProblem p = launchProblem(l, isCooperative(k), alpha)) throw GpuError(p.reason);
    if (l.threads() > info.maxThreadsPerBlock)
        throw GpuError(std::string(rendererName(k)) + ": block " + std::to_string(l.blockX) + "x" +
                       std::to_string(l.blockY) + " not launchable: the kernel (reg cap " +
                       std::to_string(l.maxRegisters) + ", " + std::to_string(info.registers) +
                       " registers) allows 1.." + std::to_string(info.maxThreadsPerBlock) + " threads per block");
}

// With the launch's beam (core/beam.h), the frame's pre-pass first, on the
// same stream: inside the frame's events, as it is part of the frame. Its
// buffer grows on the first frame of a size (a warm-up frame, which every
// timed run has).
void launchFrame(RendererKind k, const DeviceScene::Impl& s, const gpu::FrameSpec& frame, const LaunchConfig& l,
                 float4* out, unsigned long long* counters, TileTime* times = nullptr) {
    dim3 block(unsigned(l.blockX), unsigned(l.blockY));
    unsigned* work = counters == nullptr && l.schedule == Schedule::Persistent ? s.work : nullptr;
    gpu::FrameSpec f = frame;
    if (l.beam > 0) {
        const int tilesX = beamTiles(f.width, l.beam);
        const std::size_t tiles = std::size_t(tilesX) * std::size_t(beamTiles(f.height, l.beam));
        if (tiles > s.beamCapacity) {
            if (s.beamStarts) OCT_CUDA_CHECK(cudaFree(s.beamStarts));
            s.beamStarts = nullptr;
            s.beamCapacity = 0;
            OCT_CUDA_CHECK(cudaMalloc(&s.beamStarts, tiles * sizeof(float)));
            s.beamCapacity = tiles;
        }
        gpu::launchBeamStarts(s.view, s.stream, f, l.beam, s.beamStarts);
        f.render.beam = {s.beamStarts, l.beam, tilesX};
    }
    f.spreadLanes = l.schedule == Schedule::Spread;
    f.coopBudget = counters == nullptr ? coopBudgetOf(k, l) : -1;
    withTraversal(k, [&](auto t) {
        gpu::RendererKernels<decltype(t)>::launch(s.view, s.stream, f, block, l.maxRegisters, out, counters, work,
                                                  times);
    });
}

void readCounters(const unsigned long long* dev, cudaStream_t stream, CounterTotals& c, uint64_t& hits) {
    unsigned long long h[kCounterSlots];
    OCT_CUDA_CHECK(cudaMemcpyAsync(h, dev, sizeof h, cudaMemcpyDeviceToHost, stream));
    OCT_CUDA_CHECK(cudaStreamSynchronize(stream));
    for (int i = 0; i < CounterTotals::kCount; ++i) c.sum[i] = h[i];
    c.deepestStack = h[gpu::kMaxStackSlot];
    hits = h[gpu::kHitsSlot];
}

}  // namespace

KernelChoice kernelChoice(const DeviceScene& scene, const RenderParams& p, const LaunchConfig& launch,
                          KernelRequest request) {
    const DeviceScene::Impl& s = scene.impl();
    SpecScene facts{s.view.type, s.view.layout.depth, p.alpha, p.isoTest, false, "", launch.treeCache,
                    p.shading.lit};
    const Placement def{};
    if (s.view.placement.volume != def.volume || s.view.placement.tree != def.tree)
        facts.extraReason = "placement " + placementLabel(s.view.placement) + " runs the generic kernel";
    else if (launch.maxRegisters != 0)
        facts.extraReason = "register caps run the generic kernel";
    else if (launch.coopBudget >= 0)
        facts.extraReason = "cooperative slow rays run the generic kernel";
    KernelChoice c = chooseKernel(facts, request);
    if (launch.treeCache && !c.specialised)
        throw GpuError("the shared-memory tree pre-cache is compiled into the specialised opaque exact kernels "
                       "only; this scene runs the generic kernel (" + c.reason + ")");
    return c;
}

KernelInfo kernelInfo(RendererKind kind, const DeviceScene& scene, const LaunchConfig& launch, bool counting,
                      const SpecKey& spec) {
    const DeviceScene::Impl& s = scene.impl();
    const void* fn = kernelFunction(kind, s, launch.maxRegisters, roleOf(kind, launch, counting), spec);
    cudaFuncAttributes a{};
    OCT_CUDA_CHECK(cudaFuncGetAttributes(&a, fn));
    KernelInfo k;
    k.registers = a.numRegs;
    k.localBytes = a.localSizeBytes;
    k.staticSharedBytes = a.sharedSizeBytes;
    k.maxThreadsPerBlock = a.maxThreadsPerBlock;
    cudaDeviceProp p{};
    OCT_CUDA_CHECK(cudaGetDeviceProperties(&p, s.device));
    const int maxWarpsPerSm = p.maxThreadsPerMultiProcessor / p.warpSize;
    const int threads = launch.threads();
    if (threads >= 1 && threads <= a.maxThreadsPerBlock) {
        int blocks = 0;
        OCT_CUDA_CHECK(cudaOccupancyMaxActiveBlocksPerMultiprocessor(&blocks, fn, threads, 0));
        k.activeWarpsPerSm = blocks * ((threads + p.warpSize - 1) / p.warpSize);
        k.occupancy = double(k.activeWarpsPerSm) / double(maxWarpsPerSm);
    }
    return k;
}

KernelPlan planKernel(RendererKind kind, const DeviceScene& scene, const RenderParams& p, const LaunchConfig& launch,
                      KernelRequest request, int width, int height) {
    OCT_CUDA_CHECK(cudaSetDevice(scene.impl().device));
    KernelPlan plan;
    plan.choice = kernelChoice(scene, p, launch, request);
    plan.info = kernelInfo(kind, scene, launch, false, plan.choice.key);
    checkLaunch(kind, launch, plan.info, width, height, p.alpha);
    return plan;
}

namespace {

GpuFrame renderFrame(RendererKind kind, const DeviceScene& scene, gpu::FrameSpec frame, const LaunchConfig& launch,
                     bool counters, const KernelPlan& plan) {
    const DeviceScene::Impl& s = scene.impl();
    OCT_CUDA_CHECK(cudaSetDevice(s.device));
    GpuFrame f;
    frame.render = withMasks(kind, scene, frame.render);
    f.Frame::kernel = plan.choice;
    frame.spec = plan.choice.key;
    f.kernel = plan.info;
    f.width = frame.width;
    f.height = frame.height;
    const std::size_t pixels = std::size_t(frame.width) * std::size_t(frame.height);
    DeviceBuffer<float4> out(pixels);
    OracleHints hints(kind, frame.width, frame.height);
    hints.prepare(s, frame);
    DeviceBuffer<unsigned long long> totals(kCounterSlots);
    CudaEvent start, stop;
    if (counters) {
        OCT_CUDA_CHECK(cudaMemsetAsync(totals.p, 0, kCounterSlots * sizeof(unsigned long long), s.stream));
        launchFrame(kind, s, frame, countingLaunch(launch), out.p, totals.p);
    }
    launchFrame(kind, s, frame, launch, out.p, nullptr);  // warm-up: caches, clocks
    OCT_CUDA_CHECK(cudaEventRecord(start.e, s.stream));
    launchFrame(kind, s, frame, launch, out.p, nullptr);
    OCT_CUDA_CHECK(cudaEventRecord(stop.e, s.stream));
    f.rgba.resize(pixels * 4);
    OCT_CUDA_CHECK(cudaMemcpyAsync(f.rgba.data(), out.p, pixels * sizeof(float4), cudaMemcpyDeviceToHost, s.stream));
    OCT_CUDA_CHECK(cudaStreamSynchronize(s.stream));
    f.milliseconds = elapsedMs(start, stop);
    // Hit pixels as the CPU counts them (PixelResult::hit) when counting;
    // otherwise from the image, which differs only for a zero opacity.
    if (counters)
        readCounters(totals.p, s.stream, f.counters, f.hitPixels);
    else
        for (std::size_t i = 0; i < pixels; ++i) f.hitPixels += f.rgba[4 * i + 3] > 0.0f ? 1 : 0;
    return f;
}

}  // namespace

GpuFrame renderGpu(RendererKind kind, const DeviceScene& scene, const FrameSettings& fs, bool counters,
                   const KernelPlan* plan) {
    return renderFrame(kind, scene, frameAt(fs, fs.camera.angleDeg), fs.launch, counters,
                       plan ? *plan : planKernel(kind, scene, fs));
}

GpuFrame renderGpu(RendererKind kind, const DeviceScene& scene, const Camera& camera, const RenderParams& p,
                   const LaunchConfig& launch, bool counters, KernelRequest request, const KernelPlan* plan) {
    gpu::FrameSpec frame;
    frame.width = camera.width;
    frame.height = camera.height;
    frame.render = p;
    frame.explicitCamera = camera;
    return renderFrame(kind, scene, frame, launch, counters,
                       plan ? *plan : planKernel(kind, scene, p, launch, request, camera.width, camera.height));
}

TileTimeline recordTileTimes(RendererKind kind, const DeviceScene& scene, const FrameSettings& fs,
                             const KernelPlan* plan) {
    const DeviceScene::Impl& s = scene.impl();
    OCT_CUDA_CHECK(cudaSetDevice(s.device));
    const LaunchConfig& launch = fs.launch;
    gpu::FrameSpec frame = frameAt(fs, fs.camera.angleDeg);
    frame.spec = (plan ? *plan : planKernel(kind, scene, fs)).choice.key;
    frame.render = withMasks(kind, scene, frame.render);
    TileTimeline t;
    t.perBlock = launch.schedule != Schedule::Persistent;
    const std::size_t records = tileRecordCount(launch, frame.width, frame.height);
    OCT_CUDA_CHECK(cudaDeviceGetAttribute(&t.smCount, cudaDevAttrMultiProcessorCount, s.device));
    DeviceBuffer<float4> out(std::size_t(frame.width) * std::size_t(frame.height));
    DeviceBuffer<TileTime> times(records);
    OracleHints hints(kind, frame.width, frame.height);
    hints.prepare(s, frame);
    OCT_CUDA_CHECK(cudaMemsetAsync(times.p, 0, records * sizeof(TileTime), s.stream));
    launchFrame(kind, s, frame, launch, out.p, nullptr);  // warm-up, as for every timed frame
    launchFrame(kind, s, frame, launch, out.p, nullptr, times.p);
    t.records.resize(records);
    OCT_CUDA_CHECK(
        cudaMemcpyAsync(t.records.data(), times.p, records * sizeof(TileTime), cudaMemcpyDeviceToHost, s.stream));
    OCT_CUDA_CHECK(cudaStreamSynchronize(s.stream));
    return t;
}

std::vector<ProbedRay> probeRays(RendererKind kind, const DeviceScene& scene, const FrameSettings& fs,
                                 const std::vector<std::array<int, 2>>& pixels, std::string* ran, bool together) {
    const DeviceScene::Impl& s = scene.impl();
    OCT_CUDA_CHECK(cudaSetDevice(s.device));
    if (needsOracleHints(kind)) throw GpuError("the event probe traces lone rays; the oracle needs a frame's hints");
    if (pixels.empty()) return {};
    if (together && pixels.size() % 32 != 0)
        throw GpuError("the probe's warps together need 32 pixels per warp, got " + std::to_string(pixels.size()));
    for (const auto& p : pixels)
        if (p[0] < 0 || p[1] < 0 || p[0] >= fs.width || p[1] >= fs.height)
            throw GpuError("probe pixel " + std::to_string(p[0]) + "," + std::to_string(p[1]) + " outside the " +
                           std::to_string(fs.width) + "x" + std::to_string(fs.height) + " image");
    gpu::FrameSpec frame = frameAt(fs, fs.camera.angleDeg);
    frame.render = withMasks(kind, scene, frame.render);
    frame.spec = kernelChoice(scene, frame.render, LaunchConfig{}, fs.kernel).key;
    const int n = int(pixels.size());
    std::vector<int> xy;
    for (const auto& p : pixels) xy.insert(xy.end(), {p[0], p[1]});
    DeviceBuffer<int> dxy(xy.size()), counts(pixels.size());
    DeviceBuffer<ProbeStamp> stamps(pixels.size() * std::size_t(kMaxProbeStamps));
    OCT_CUDA_CHECK(cudaMemcpyAsync(dxy.p, xy.data(), xy.size() * sizeof(int), cudaMemcpyHostToDevice, s.stream));
    SpecKey spec = frame.spec;
    // Twice: the first run warms the caches as a frame's rays find them warm; the second is kept.
    for (int run = 0; run < 2; ++run)
        withTraversal(kind, [&](auto t) {
            gpu::RendererKernels<decltype(t)>::probe(s.view, s.stream, frame, dxy.p, n, together, stamps.p,
                                                     counts.p, spec);
        });
    std::vector<int> c(pixels.size());
    std::vector<ProbeStamp> all(pixels.size() * std::size_t(kMaxProbeStamps));
    OCT_CUDA_CHECK(cudaMemcpyAsync(c.data(), counts.p, c.size() * sizeof(int), cudaMemcpyDeviceToHost, s.stream));
    OCT_CUDA_CHECK(cudaMemcpyAsync(all.data(), stamps.p, all.size() * sizeof(ProbeStamp), cudaMemcpyDeviceToHost,
                                   s.stream));
    OCT_CUDA_CHECK(cudaStreamSynchronize(s.stream));
    std::vector<ProbedRay> out(pixels.size());
    for (std::size_t i = 0; i < pixels.size(); ++i) {
        out[i].x = pixels[i][0];
        out[i].y = pixels[i][1];
        out[i].stampCount = c[i];
        const auto first = all.begin() + std::ptrdiff_t(i) * kMaxProbeStamps;
        out[i].stamps.assign(first, first + std::min(c[i], kMaxProbeStamps));
    }
    if (ran) *ran = specName(spec);
    return out;
}

OrbitTiming measureFps(RendererKind kind, const DeviceScene& scene, const FrameSettings& settings,
                       const OrbitSettings& fps, const KernelPlan* plan) {
    const DeviceScene::Impl& s = scene.impl();
    OCT_CUDA_CHECK(cudaSetDevice(s.device));
    if (fps.frames < 1) throw GpuError("measureFps: frames must be >= 1");
    const KernelPlan p = plan ? *plan : planKernel(kind, scene, settings);
    const LaunchConfig& launch = settings.launch;
    FrameSettings fs = settings;
    fs.render = withMasks(kind, scene, fs.render);
    const KernelChoice& choice = p.choice;
    const float angle0 = fs.camera.angleDeg;
    auto angle = [&](int i) { return angle0 + float(i) * fps.stepDeg; };
    DeviceBuffer<float4> out(std::size_t(fs.width) * std::size_t(fs.height));

    OrbitTiming r;
    static_cast<KernelResources&>(r.kernel) = p.info;
    r.kernel.choice = choice;
    r.raysPerFrame = double(fs.width) * double(fs.height);
    OracleHints hints(kind, fs.width, fs.height);
    auto frameFor = [&](int i) {
        gpu::FrameSpec frame = frameAt(fs, angle(i));
        frame.spec = choice.key;
        hints.prepare(s, frame);  // the oracle's pre-pass, outside the frame's events
        return frame;
    };
    for (int i = 0; i < fps.warmupFrames; ++i) launchFrame(kind, s, frameFor(i), launch, out.p, nullptr);
    std::vector<CudaEvent> start(fps.frames), stop(fps.frames);
    // All frames are queued back to back; the host computes the next camera
    // while the GPU renders, and each frame's own events time only it.
    for (int i = 0; i < fps.frames; ++i) {
        const gpu::FrameSpec frame = frameFor(i);
        OCT_CUDA_CHECK(cudaEventRecord(start[i].e, s.stream));
        launchFrame(kind, s, frame, launch, out.p, nullptr);
        OCT_CUDA_CHECK(cudaEventRecord(stop[i].e, s.stream));
    }
    OCT_CUDA_CHECK(cudaStreamSynchronize(s.stream));
    r.frameMs.resize(fps.frames);
    for (int i = 0; i < fps.frames; ++i) r.frameMs[i] = elapsedMs(start[i], stop[i]);
    r.wallMs = elapsedMs(start.front(), stop.back());

    if (fps.counting) {
        DeviceBuffer<unsigned long long> totals(kCounterSlots);
        OCT_CUDA_CHECK(cudaMemsetAsync(totals.p, 0, kCounterSlots * sizeof(unsigned long long), s.stream));
        for (int i = 0; i < fps.frames; ++i)
            launchFrame(kind, s, frameFor(i), countingLaunch(launch), out.p, totals.p);
        readCounters(totals.p, s.stream, r.counters, r.hitPixels);  // synchronises
        r.haveCounters = true;
    }
    return r;
}

}  // namespace oct
