#include "harness/record/results.h"

#include "harness/launch_axes.h"
#include "harness/options.h"
#include "harness/record/median.h"
#include "octbench_git.h"  // generated at build time (cmake/git_info.cmake)

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace oct {

std::vector<std::pair<std::string, std::string>> provenanceFields() {
    std::vector<std::pair<std::string, std::string>> f = {
        {"octbench_git_sha", OCTBENCH_GIT_SHA},
        {"octbench_git_dirty", OCTBENCH_GIT_DIRTY},
        {"octbench_build_type", OCTBENCH_BUILD_TYPE},
        {"octbench_cxx", OCTBENCH_CXX_COMPILER},
        {"octbench_nvcc", OCTBENCH_CUDA_COMPILER_VERSION},
        {"octbench_cuda_fmad", OCTBENCH_CUDA_FMAD_FLAG},
    };
    for (auto& kv : gpuProvenance()) f.push_back(std::move(kv));
    return f;
}

nlohmann::json provenanceJson() {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& [k, v] : provenanceFields()) j[k] = v;
    return j;
}

FpsStats fpsStats(const std::vector<double>& frameMs, double raysPerFrame) {
    FpsStats s;
    s.frames = int(frameMs.size());
    if (frameMs.empty()) return s;
    for (double ms : frameMs) s.totalMs += ms;
    s.medianMs = median(frameMs);  // harness/record/median.h
    const auto [fastest, slowest] = std::minmax_element(frameMs.begin(), frameMs.end());
    if (s.totalMs > 0) {
        s.avgFps = double(s.frames) * 1e3 / s.totalMs;
        s.mraysPerSec = double(s.frames) * raysPerFrame / (s.totalMs * 1e3);
    }
    if (*fastest > 0) s.maxFps = 1e3 / *fastest;
    if (*slowest > 0) s.minFps = 1e3 / *slowest;
    return s;
}

void addValues(nlohmann::json& j, const ResultValues& v) {
    for (const auto& [key, value] : v)
        if (value == std::floor(value) && std::fabs(value) < 9e15) j[key] = int64_t(value);
        else j[key] = value;
}

ResultValues fpsValues(const FpsStats& s) {
    return {{"frames", s.frames},       {"frame_ms_median", s.medianMs}, {"fps_avg", s.avgFps},
            {"fps_min", s.minFps},      {"fps_max", s.maxFps},           {"mrays_per_s", s.mraysPerSec}};
}

ResultValues kernelValues(const KernelFacts& k) {
    return {{"registers", k.registers},
            {"local_bytes", double(k.localBytes)},
            {"static_smem_bytes", double(k.staticSharedBytes)},
            {"occupancy", k.occupancy},
            {"active_warps_per_sm", k.activeWarpsPerSm}};
}

void kernelChoiceJson(const KernelChoice& c, nlohmann::json& j) {
    j["kernel"] = c.name;
    j["kernel_specialised"] = c.specialised;
    j["kernel_left_out"] = c.leftOut;
    j["kernel_reason"] = c.reason;
}

void kernelFactsJson(const KernelFacts& k, nlohmann::json& j) {
    kernelChoiceJson(k.choice, j);
    j["gpu"] = k.gpu;
    j["placement"] = k.placement;
    j["launch"] = k.launch;
    addValues(j, kernelValues(k));
}

ResultValues sceneValues(RendererKind kind, const SceneFacts& s) {
    return {{"stack_bytes", stackBytes(kind, s.treeDepth)},  // variants/variants.h
            {"tree_depth", s.treeDepth},
            {"volume_bytes", double(s.volumeBytes)},
            {"tree_bytes", double(s.treeBytes)},
            {"tree_build_ms", s.treeBuildMs},
            {"upload_ms", s.uploadMs},
            {"mask_bytes", double(s.maskBytes)},
            {"mask_build_ms", s.maskBuildMs}};
}

ResultValues tileValues(const TileTimeSummary& t) {
    return {{"tile_span_us", t.spanUs},          {"tile_p50_us", t.perRecord.p50Us},
            {"tile_p99_us", t.perRecord.p99Us},  {"tile_max_us", t.perRecord.maxUs},
            {"sm_busy", t.smBusy},               {"tail_share", t.tailShare},
            {"longest_share", t.longestShare}};
}

ResultValues runValues(const RunSpec& spec, const RunResult& r) {
    const double rays = double(spec.width) * double(spec.height);
    const FpsStats st = fpsStats(r.frameMs, rays);
    ResultValues v = fpsValues(st);
    v.push_back({"fps", st.avgFps});
    v.push_back({"fps_wall", r.wallMs > 0 ? double(r.frameMs.size()) * 1e3 / r.wallMs : 0.0});
    for (const ResultValues& part : {tileValues(r.tiles), kernelValues(r.counted.kernel),
                                     sceneValues(spec.renderer, r.scene)})
        v.insert(v.end(), part.begin(), part.end());
    const ResultValues axes = {{"load_ms", r.loadMs},
                               {"resample_ms", r.resampleMs},
                               {"macro_levels", spec.macroLevels},
                               {"iso", spec.params.iso}};
    v.insert(v.end(), axes.begin(), axes.end());
    for (const LaunchAxis& a : launchAxes())  // block_x, block_y, reg_cap, ... (harness/launch_axes.h)
        for (const auto& counter : a.counters(spec.launch)) v.push_back(counter);
    const ResultValues facts = {{"tree_cache_nodes", spec.launch.treeCache ? r.scene.treeCacheNodes : 0},
                                {"specialised", r.counted.kernel.choice.specialised ? 1 : 0},
                                {"width", spec.width},
                                {"height", spec.height}};
    v.insert(v.end(), facts.begin(), facts.end());
    if (r.counted.haveCounters) {
        const double orbitRays = rays * double(r.counted.frameMs.size());
        // Every counter per ray, but cap_hits: that one is the total (perRayValues' last two), which
        // must stay 0.
        const ResultValues perRay = perRayValues(r.counted.counters, orbitRays);
        for (std::size_t i = 0; i < perRay.size(); ++i) {
            const bool total = i + 2 >= perRay.size();
            if (!total && perRay[i].first == "cap_hits") continue;
            v.push_back({total ? perRay[i].first : perRay[i].first + "_per_ray", perRay[i].second});
        }
        v.push_back({"hit_fraction", double(r.counted.hitPixels) / orbitRays});
    }
    return v;
}

ResultValues perRayValues(const CounterTotals& t, double rays) {
    ResultValues v;
    for (int i = 0; i < CounterTotals::kCount; ++i) v.push_back({kRayCounterNames[i], double(t.sum[i]) / rays});
    v.push_back({"deepest_stack", double(t.deepestStack)});
    v.push_back({"cap_hits", double(t.capHits())});
    return v;
}

void addRendererParamsJson(RendererKind kind, const RenderParams& p, nlohmann::json& j) {
    for (const RendererParam& r : rendererParams(kind)) {
        if (r.type == RendererParam::Type::Flag) j[r.key] = p.*r.flag;
        else if (r.type == RendererParam::Type::Integer) j[r.key] = p.*r.integer;
        else j[r.key] = p.*r.real;
    }
}

std::string hexHash(uint64_t h) {
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
    return buf;
}

nlohmann::json specJson(const RunSpec& spec) {
    const RenderParams& p = spec.params;
    nlohmann::json j;
    j["renderer"] = rendererName(spec.renderer);
    j["macro_levels"] = spec.macroLevels;
    j["iso"] = p.iso;
    j["iso_test"] = p.isoTest == IsoTest::Exact ? "exact" : "linear";
    j["shading"] = p.shading.lit ? "lit" : "flat";
    j["alpha"] = p.alpha;
    j["cell_masks"] = readsCellMasks(spec.renderer, p) ? "on" : "off";
    addRendererParamsJson(spec.renderer, p, j);
    j["coop_budget"] = isCooperative(spec.renderer) ? spec.launch.coopBudget : -1;
    j["width"] = spec.width;
    j["height"] = spec.height;
    j["angle"] = spec.camera.angleDeg;
    j["elevation"] = spec.camera.elevationDeg;
    j["placement"] = placementLabel(spec.placement);
    j["launch"] = launchLabel(spec.launch);
    j["kernel_request"] = kernelRequestName(spec.kernel);
    j["frames"] = spec.protocol.frames;
    j["step_deg"] = spec.protocol.stepDeg;
    j["warmup_frames"] = spec.protocol.warmupFrames;
    return j;
}

nlohmann::json runRow(const RunSpec& spec, const RunResult& r) {
    nlohmann::json j;
    addValues(j, runValues(spec, r));
    j["spec"] = specJson(spec);
    return j;
}

RunResult frameResult(const Frame& f, const KernelFacts& kernel, const SceneFacts& scene) {
    RunResult r;
    r.frameMs = {f.milliseconds};
    r.wallMs = f.milliseconds;
    r.counted.frameMs = r.frameMs;
    r.counted.wallMs = f.milliseconds;
    r.counted.raysPerFrame = double(f.rays());
    r.counted.haveCounters = true;
    r.counted.counters = f.counters;
    r.counted.hitPixels = f.hitPixels;
    r.counted.kernel = kernel;
    r.scene = scene;
    return r;
}

SceneFacts cpuSceneFacts(const PreparedVolume& pv, float iso, bool masks) {
    SceneFacts f;
    f.treeDepth = pv.layout().depth;
    f.volumeBytes = pv.volume().byteSize();
    f.treeBytes = octreeFootprintBytes(pv.layout(), voxelBytes(pv.volume().type));
    f.treeBuildMs = pv.buildMs();
    if (masks) {
        const CellMaskBuild m = pv.cellMask(iso);
        f.maskBytes = m.bytes;
        f.maskBuildMs = m.buildMs;
    }
    return f;
}

nlohmann::json frameFactsJson(const Frame& f, RendererKind kind, const std::string& device, Precision precision) {
    nlohmann::json j;
    j["renderer"] = rendererName(kind);
    j["device"] = device;
    j["precision"] = precisionName(precision);
    j["hit_pixels"] = f.hitPixels;
    j["image_hash"] = hexHash(f.imageHash());
    j["stack_bytes_depth10"] = stackBytes(kind, kMaxTreeDepth);
    kernelChoiceJson(f.kernel, j);
    return j;
}

void writeJson(const std::string& path, const nlohmann::json& j) {
    std::string tmp = path + ".tmp";
    {
        std::ofstream o(tmp);
        if (!o) throw std::runtime_error(path + ": cannot write");
        o << j.dump(2) << '\n';
        if (!o) throw std::runtime_error(path + ": write failed");
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) throw std::runtime_error(path + ": cannot rename " + tmp);
}

}  // namespace oct
