#include "harness/options.h"

#include "harness/launch_axes.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace oct {

std::vector<std::string> splitList(const std::string& s) {
    std::vector<std::string> out;
    std::stringstream in(s);
    for (std::string item; std::getline(in, item, ',');)
        if (!item.empty()) out.push_back(item);
    return out;
}

bool fullNumber(const std::string& s, double& v) {
    char* end = nullptr;
    v = std::strtod(s.c_str(), &end);
    return !s.empty() && *end == 0 && std::isfinite(v);
}

bool parseWxH(const std::string& s, int& w, int& h) {
    int n = 0;
    return std::sscanf(s.c_str(), "%dx%d%n", &w, &h, &n) == 2 && n == int(s.size()) && w >= 1 && h >= 1;
}

void parseSize(const std::string& flag, const std::string& s, int& w, int& h) {
    if (!parseWxH(s, w, h) || w > 16384 || h > 16384)
        throw CLI::ValidationError(flag, "expected WxH with 1..16384 each, got '" + s + "'");
}

bool parseBlockShape(const std::string& s, LaunchConfig& c) {
    int x = 0, y = 0;
    if (!parseWxH(s, x, y) || x * y > 1024) return false;
    c.blockX = x;
    c.blockY = y;
    return true;
}

std::vector<RendererKind> parseRenderers(const std::string& flag, const std::string& s) {
    if (s == "all") return {kAllRenderers.begin(), kAllRenderers.end()};
    RendererKind k;
    if (findRenderer(s.c_str(), k)) return {k};
    std::string names;
    for (RendererKind r : kAllRenderers) names += std::string(names.empty() ? "" : ", ") + rendererName(r);
    throw CLI::ValidationError(flag, "unknown renderer '" + s + "' (have: " + names + ", all)");
}

std::vector<RendererKind> parseRendererList(const std::string& flag, const std::string& s) {
    std::vector<RendererKind> kinds;
    for (const std::string& r : splitList(s))
        for (RendererKind k : parseRenderers(flag, r)) kinds.push_back(k);
    return kinds;
}

std::vector<int> parseMacroLevels(const std::string& flag, const std::string& s) {
    std::vector<int> levels;
    if (s == "all") {
        for (int L = kMinMacroLevels; L <= kMaxMacroLevels; ++L) levels.push_back(L);
        return levels;
    }
    std::stringstream in(s);
    for (std::string item; std::getline(in, item, ',');) {
        char* end = nullptr;
        long L = std::strtol(item.c_str(), &end, 10);
        if (item.empty() || *end || L < kMinMacroLevels || L > kMaxMacroLevels)
            throw CLI::ValidationError(flag, "expected levels 2..5 (comma-separated) or all, got '" + s + "'");
        levels.push_back(int(L));
    }
    if (levels.empty()) throw CLI::ValidationError(flag, "no levels given");
    return levels;
}

void parseShard(const std::string& flag, const std::string& s, int& index, int& count) {
    int i = -1, n = -1, used = 0;
    if (std::sscanf(s.c_str(), "%d/%d%n", &i, &n, &used) != 2 || used != int(s.size()) || n < 1 || i < 0 || i >= n)
        throw std::invalid_argument(flag + ": expected i/N with 0 <= i < N, got '" + s + "'");
    index = i;
    count = n;
}

IsoTest parseIsoTest(const std::string& flag, const std::string& s) {
    if (s != "exact" && s != "linear") throw CLI::ValidationError(flag, "expected exact or linear, got '" + s + "'");
    return s == "exact" ? IsoTest::Exact : IsoTest::Linear;
}

bool parseShading(const std::string& flag, const std::string& s) {
    if (s != "lit" && s != "flat") throw CLI::ValidationError(flag, "expected lit or flat, got '" + s + "'");
    return s == "lit";
}

Precision parsePrecision(const std::string& flag, const std::string& s) {
    if (s != "float" && s != "double") throw CLI::ValidationError(flag, "expected float or double, got '" + s + "'");
    return s == "float" ? Precision::Float : Precision::Double;
}

const char* precisionName(Precision p) { return p == Precision::Double ? "double" : "float"; }

void addDeviceOption(CLI::App* c, std::string& d) {
    c->add_option("--device", d, "cpu | gpu | auto")->check(CLI::IsMember({"cpu", "gpu", "auto"}))->capture_default_str();
}

Device parseDevice(const std::string& s) {
    return s == "cpu" ? Device::Cpu : s == "gpu" ? Device::Gpu : Device::Auto;
}

Device resolveDevice(Device d) {
    if (d == Device::Cpu) return Device::Cpu;
    std::string why;
    if (gpuUsable(&why)) return Device::Gpu;
    if (d == Device::Gpu) throw CLI::ValidationError("--device", gpuRefusal(why));
    std::fprintf(stderr, "octbench: no usable GPU (%s): rendering on the CPU\n", why.c_str());
    return Device::Cpu;
}

void addGpuOptions(CLI::App* c, GpuOptions& g) {
    for (const LaunchAxis& a : launchAxes()) {
        std::string& text = g.launch[a.key] = a.text(LaunchConfig{});
        CLI::Option* o = c->add_option(a.option, text, a.help);
        if (a.check) a.check(o);
        o->capture_default_str();
    }
    c->add_option("--placement", g.placement, "GPU data placement VOLUME-TREE: tex3d|global - tex2d|linear (5.2.1)")
        ->capture_default_str();
}

void addKernelOption(CLI::App* c, std::string& k) {
    c->add_option("--kernel", k,
                  "auto: the scene's specialised kernel where the curated set has one (opaque or transparent, exact "
                  "or linear test, stacks by tree depth, no counters in timed GPU kernels; core/spec.h), else the "
                  "generic one; generic: always the generic kernel (the baseline)")
        ->check(CLI::IsMember({"auto", "generic"}))
        ->capture_default_str();
}

KernelRequest parseKernelRequest(const std::string& flag, const std::string& s) {
    if (s != "auto" && s != "generic") throw CLI::ValidationError(flag, "expected auto or generic, got '" + s + "'");
    return s == "generic" ? KernelRequest::Generic : KernelRequest::Auto;
}

const char* kernelRequestName(KernelRequest r) { return r == KernelRequest::Generic ? "generic" : "auto"; }

Placement parsePlacementOption(const std::string& flag, const std::string& s) {
    Placement p;
    if (!parsePlacement(s, p)) throw CLI::ValidationError(flag, "expected tex3d|global-tex2d|linear, got '" + s + "'");
    return p;
}

LaunchConfig parseLaunchOption(const GpuOptions& g) {
    const LaunchConfig l = launchFromTexts(g.launch, false);
    // The launch alone (compositing is checked with the run, validate in harness/run.h).
    if (const LaunchProblem p = launchProblem(l, true, 1.0f)) throw CLI::ValidationError(p.flag, p.reason);
    return l;
}

void addRendererParamOptions(CLI::App* c, RenderParams& knobs) {
    for (RendererKind k : kAllRenderers)
        for (const RendererParam& p : rendererParams(k)) {
            const std::string help = std::string(rendererName(k)) + ": " + p.help;
            if (p.type == RendererParam::Type::Flag) {
                c->add_flag(p.option(), knobs.*p.flag, help);
            } else if (p.type == RendererParam::Type::Integer) {
                c->add_option(p.option(), knobs.*p.integer, help)->check(CLI::Range(int(p.min), int(p.max)))
                    ->capture_default_str();
            } else {
                c->add_option(p.option(), knobs.*p.real, help)->check(CLI::Range(p.min, p.max))->capture_default_str();
            }
        }
}

void addSceneOptions(CLI::App* c, std::string& volume, float& iso) {
    c->add_option("VOLUME", volume, "volume file or builtin:marschner-lobb[:N]")->required();
    c->add_option("--iso", iso, "isovalue, in the volume's units")->required();
}

void addViewOptions(CLI::App* c, std::string& size, float& angle, float& elevation) {
    c->add_option("--size", size, "image size WxH")->capture_default_str();
    c->add_option("--angle", angle, "orbit angle about y, degrees")->capture_default_str();
    c->add_option("--elevation", elevation, "eye elevation above the orbit plane, degrees")
        ->check(CLI::Range(-89.0f, 89.0f))
        ->capture_default_str();
}

void addCellMaskOption(CLI::App* c, std::string& m) {
    c->add_option("--cell-masks", m,
                  "on: one bit per cell, per isovalue, says which cells' corners hold it (core/cell_mask.h); "
                  "walks skip empty cells and leaves without reading their corners. Same image; built once per "
                  "isovalue, apart from the frame time. dda (the baseline) and march never read them")
        ->check(CLI::IsMember({"off", "on"}))
        ->capture_default_str();
}

bool parseCellMasks(const std::string& flag, const std::string& s) {
    if (s != "off" && s != "on") throw CLI::ValidationError(flag, "expected off or on, got '" + s + "'");
    return s == "on";
}

const char* cellMasksName(bool on) { return on ? "on" : "off"; }

void addDataOption(CLI::App* c, std::string& dir) {
    c->add_option("--data", dir,
                  "directory of the shared datasets (default: $OCTBENCH_DATA, else ../shared/data beside the "
                  "repository)");
}

}  // namespace oct
