// The launch axes' declarations (harness/launch_axes.h): one entry per
// LaunchConfig knob.
#include "harness/launch_axes.h"

#include "harness/backend.h"
#include "harness/options.h"

namespace oct {

namespace {

using Counters = std::vector<std::pair<std::string, double>>;

// A whole number in [lo, hi] that fills the whole of s to v; false otherwise.
bool wholeNumber(const std::string& s, double lo, double hi, int& v) {
    double n = 0;
    if (!fullNumber(s, n) || n < lo || n > hi || n != double(int64_t(n))) return false;
    v = int(n);
    return true;
}

}  // namespace

const std::vector<LaunchAxis>& launchAxes() {
    static const std::vector<LaunchAxis> axes = {
        {"block", "--block", "GPU threads per block as WxH (x fastest; thesis 6.1.3)", "--blocks",
         "comma-separated block shapes WxH", false, nullptr,
         [](const std::string& flag, const std::string& s, LaunchConfig& l) {
             if (!parseBlockShape(s, l))
                 throw CLI::ValidationError(flag, "expected WxH with W*H <= 1024, got '" + s + "'");
         },
         [](const LaunchConfig& l) { return std::to_string(l.blockX) + "x" + std::to_string(l.blockY); },
         [](const LaunchConfig& l) { return Counters{{"block_x", l.blockX}, {"block_y", l.blockY}}; }},
        {"reg", "--reg-cap",
         "GPU registers per thread cap: 0 (none), or one of 32..255 compiled into this build "
         "(CMake OCTBENCH_REGISTER_CAPS; thesis 6.1.2)",
         "--regs", "comma-separated register caps (compiled: OCTBENCH_REGISTER_CAPS)", false,
         [](CLI::Option* o) {
             o->check(CLI::IsMember({0, 32, 40, 48, 56, 64, 72, 80, 96, 128, 160, 192, 255}))->type_name("INT");
         },
         [](const std::string& flag, const std::string& s, LaunchConfig& l) {
             int cap = 0;
             if (!wholeNumber(s, 0, 1024, cap) || !gpuRegisterCapCompiled(cap))
                 throw CLI::ValidationError(flag, "cap " + s + " is not compiled (see OCTBENCH_REGISTER_CAPS)");
             l.maxRegisters = cap;
         },
         [](const LaunchConfig& l) { return std::to_string(l.maxRegisters); },
         [](const LaunchConfig& l) { return Counters{{"reg_cap", l.maxRegisters}}; }},
        {"schedule", "--schedule",
         "GPU pixels to threads: blocks (one thread per pixel, the thesis' launch), persistent (warps "
         "take 8x4-pixel tiles from a counter until none is left; uncapped kernels only) or spread (one "
         "thread per pixel, a warp's 32 lanes ceil(pixels/32) raster pixels apart; whole warps per block)",
         "--schedules",
         "comma-separated: blocks (one thread per pixel, the thesis' launch), persistent (warps take 8x4 tiles from a "
         "counter), spread (a warp's lanes ceil(pixels/32) raster pixels apart)",
         false, [](CLI::Option* o) { o->check(CLI::IsMember({"blocks", "persistent", "spread"})); },
         [](const std::string& flag, const std::string& s, LaunchConfig& l) {
             if (!parseSchedule(s, l.schedule))
                 throw CLI::ValidationError(flag, "expected blocks|persistent|spread, got '" + s + "'");
         },
         [](const LaunchConfig& l) { return std::string(scheduleName(l.schedule)); },
         [](const LaunchConfig& l) {
             return Counters{{"persistent", l.schedule == Schedule::Persistent ? 1 : 0},
                             {"spread", l.schedule == Schedule::Spread ? 1 : 0}};
         }},
        {"tree_cache", "--tree-cache",
         "none, or shared: each block first copies the top 3 tree levels (73 nodes) into shared memory "
         "and reads them there (thesis 5.4.1, table 6.5); specialised opaque exact kernels only "
         "(on the CPU: a copy in host memory, same image)",
         "--tree-caches",
         "comma-separated: none, shared (the top 3 tree levels in shared memory per block, thesis 5.4.1; "
         "specialised opaque exact kernels)",
         true, [](CLI::Option* o) { o->check(CLI::IsMember({"none", "shared"})); },
         [](const std::string& flag, const std::string& s, LaunchConfig& l) {
             if (s != "none" && s != "shared")
                 throw CLI::ValidationError(flag, "expected none|shared, got '" + s + "'");
             l.treeCache = s == "shared";
         },
         [](const LaunchConfig& l) { return std::string(l.treeCache ? "shared" : "none"); },
         [](const LaunchConfig& l) { return Counters{{"tree_cache", l.treeCache ? 1 : 0}}; }},
        {"coop", "--coop",
         "cooperative slow rays (core/coop.h, issue 26): a ray walks N non-empty macro cells alone, then "
         "its warp's lanes walk the rest of its macro cells side by side; -1 = off. Opaque only; the "
         "generic kernel (its own 128-register cap; --reg-cap 0), blocks or spread schedule, whole warps "
         "per block; dda, march and the "
         "oracle render plainly. Same image. On the CPU the lanes are emulated (32-pixel row warps)",
         "--coops",
         "comma-separated cooperative slow-ray budgets (core/coop.h, issue 26): N = a ray walks N non-empty "
         "macro cells alone, then its warp's lanes share the rest; -1 = off. Budgets >= 0 run the generic "
         "kernel, opaque, uncapped, blocks/spread, on the renderers that have the mode (not dda, march, "
         "oracle); other combinations are left out",
         true, [](CLI::Option* o) { o->check(CLI::Range(-1, 1 << 20))->type_name("INT"); },
         [](const std::string& flag, const std::string& s, LaunchConfig& l) {
             if (!wholeNumber(s, -1, 1 << 20, l.coopBudget))
                 throw CLI::ValidationError(flag, "expected budgets -1..1048576, got '" + s + "'");
         },
         [](const LaunchConfig& l) { return std::to_string(l.coopBudget); },
         [](const LaunchConfig& l) { return Counters{{"coop_budget", l.coopBudget}}; }},
        {"beam", "--beam",
         "the beam (core/beam.h, issue 32): a pre-pass over N x N pixel tiles finds for each the distance no "
         "later than the first non-empty macro cell any of its rays can enter, and its rays start there; "
         "0 = off. Every renderer and schedule; the pre-pass is timed with the frame. Same image",
         "--beams", "comma-separated beam tile sizes N (core/beam.h; 0 = off)", true,
         [](CLI::Option* o) { o->check(CLI::Range(0, kMaxBeamTile))->type_name("INT"); },
         [](const std::string& flag, const std::string& s, LaunchConfig& l) {
             if (!wholeNumber(s, 0, kMaxBeamTile, l.beam))
                 throw CLI::ValidationError(flag, "expected beam tiles 0.." + std::to_string(kMaxBeamTile) + ", got '" +
                                                      s + "'");
         },
         [](const LaunchConfig& l) { return std::to_string(l.beam); },
         [](const LaunchConfig& l) { return Counters{{"beam", l.beam}}; }},
    };
    return axes;
}

LaunchConfig launchFromTexts(const std::map<std::string, std::string>& texts, bool cpuOnly) {
    LaunchConfig l;
    for (const LaunchAxis& a : launchAxes()) {
        const auto t = texts.find(a.key);
        if (t != texts.end() && (a.cpu || !cpuOnly)) a.parse(a.option, t->second, l);
    }
    return l;
}

std::vector<LaunchConfig> launchProduct(const std::vector<std::vector<std::string>>& items) {
    std::vector<LaunchConfig> out{LaunchConfig{}};
    const std::vector<LaunchAxis>& axes = launchAxes();
    for (std::size_t i = 0; i < axes.size(); ++i) {
        std::vector<LaunchConfig> next;
        for (const LaunchConfig& c : out)
            for (const std::string& item : items.at(i)) {
                LaunchConfig l = c;
                axes[i].parse(axes[i].listOption, item, l);
                next.push_back(l);
            }
        out = std::move(next);
    }
    return out;
}

}  // namespace oct
