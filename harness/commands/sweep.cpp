// octbench sweep --out LOG.jsonl: the thesis' FPS protocol (6.1) per dataset
// x renderer x macro-cell size, one JSON line per finished row, resumable
// (harness/record/sweep.h).
#include "harness/commands/commands.h"
#include "harness/data_dir.h"
#include "harness/datasets.h"
#include "harness/options.h"
#include "harness/record/results.h"
#include "harness/scenes.h"
#include "harness/record/sweep.h"
#include "harness/run.h"
#include "harness/session.h"

#include <csignal>
#include <cstdio>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace oct {

namespace {

struct SweepOptions {
    std::string out;
    std::string data;  // empty: dataDirectory()'s default
    std::vector<std::string> volumes;  // FILE:ISO
    std::string renderers = "all";
    std::string macroLevels = "2,3,4,5";
    std::string size = "512x512";
    int frames = 360;
    float step = 1.0f;
    std::string device = "auto";
    std::string shard = "0/1";
    int threads = 0;
};

volatile std::sig_atomic_t gInterrupted = 0;
extern "C" void onSigint(int) {
    gInterrupted = 1;
    std::signal(SIGINT, SIG_DFL);  // a second ^C kills at once
}

int sweep(const SweepOptions& o) {
    int shardIndex = 0, shardCount = 1;
    parseShard("--shard", o.shard, shardIndex, shardCount);
    const Device device = resolveDevice(parseDevice(o.device));
    int width = 0, height = 0;
    parseSize("--size", o.size, width, height);
    if (o.frames < 1) throw CLI::ValidationError("--frames", "must be at least 1");
    std::vector<std::pair<std::string, float>> volumes;
    for (const std::string& v : o.volumes) {
        auto colon = v.rfind(':');
        if (colon == std::string::npos || colon == 0) throw CLI::ValidationError("--volume", "expected FILE:ISO, got '" + v + "'");
        volumes.push_back({v.substr(0, colon), std::stof(v.substr(colon + 1))});
    }
    if (volumes.empty())
        for (const DatasetIso& d : sharedDatasets()) volumes.push_back({dataDirectory(o.data) + "/" + d.file, d.iso});
    const std::vector<RendererKind> kinds = parseRendererList("--renderer", o.renderers);
    const std::vector<int> levels = parseMacroLevels("--macro-levels", o.macroLevels);
    ResultLog log(o.out);
    // Every row of the sweep in a fixed order; this shard takes every
    // shardCount-th one.
    struct Item {
        std::size_t volume;
        int level;
        RendererKind kind;
        std::string key;
    };
    std::vector<Item> todo;
    std::size_t index = 0, done = 0;
    for (std::size_t v = 0; v < volumes.size(); ++v)
        for (int L : levels)
            for (RendererKind k : kinds) {
                std::string name = volumes[v].first.substr(volumes[v].first.find_last_of('/') + 1);
                char key[512];
                std::snprintf(key, sizeof key, "%s/%s/%s/iso%g/L%d/%s/f%d/s%g", deviceName(device), rendererName(k),
                              name.c_str(), volumes[v].second, L, o.size.c_str(), o.frames, o.step);
                if (int(index++ % std::size_t(shardCount)) != shardIndex) continue;
                if (log.has(key)) {
                    ++done;
                    continue;
                }
                todo.push_back({v, L, k, key});
            }
    std::printf("sweep: %zu rows in shard %d/%d, %zu already in %s, %zu to run\n", todo.size() + done, shardIndex,
                shardCount, done, o.out.c_str(), todo.size());
    std::signal(SIGINT, onSigint);
    const nlohmann::json provenance = provenanceJson();
    std::shared_ptr<HostVolume> vol;
    std::size_t loaded = std::size_t(-1);
    int n = 0;
    for (const Item& it : todo) {
        if (gInterrupted) break;
        if (it.volume != loaded) vol = std::make_shared<HostVolume>(loadVolumeOrBuiltin(volumes[it.volume].first)), loaded = it.volume;
        RunSpec run;  // the default placement and launch
        run.renderer = it.kind;
        run.macroLevels = it.level;
        run.params.iso = volumes[it.volume].second;
        run.width = width;
        run.height = height;
        run.protocol.frames = o.frames;
        run.protocol.stepDeg = o.step;
        auto pv = PreparedVolume::create(vol, run.macroLevels);
        CpuOptions cpu;
        cpu.threads = o.threads;
        cpu.stop = &gInterrupted;
        // The row (harness/record/results.h runRow): the bench's key set and the run's spec.
        const RunResult result = Session::open(device, *pv, run, cpu)->orbit(run);
        if (gInterrupted) break;
        nlohmann::json row = runRow(run, result);
        if (device == Device::Gpu)
            kernelFactsJson(result.counted.kernel, row);
        else
            row["image_hash_frame0"] = hexHash(result.firstImageHash);
        row["key"] = it.key;
        row["device"] = deviceName(device);
        row["renderer"] = rendererName(it.kind);
        row["volume"] = vol->source;
        row["provenance"] = provenance;
        log.append(row);
        std::printf("[%d/%zu] %s  %.2f fps avg (%.2f..%.2f)\n", ++n, todo.size(), it.key.c_str(),
                    row["fps_avg"].get<double>(), row["fps_min"].get<double>(), row["fps_max"].get<double>());
        std::fflush(stdout);
    }
    if (gInterrupted) {
        std::printf("sweep: interrupted; %zu rows are in %s; rerun the same command to resume\n", log.size(),
                    o.out.c_str());
        return 130;
    }
    std::printf("sweep: done, %zu rows in %s\n", log.size(), o.out.c_str());
    return 0;
}

}  // namespace

Command addSweepCommand(CLI::App& app) {
    auto o = std::make_shared<SweepOptions>();
    auto* c = app.add_subcommand(
        "sweep", "Resumable FPS sweep (thesis 6.1 protocol) over datasets x renderers x macro-cell sizes, one JSON "
                 "line per finished row");
    c->add_option("--out", o->out, "JSON-lines result log; rows already there are skipped")->required();
    addDataOption(c, o->data);
    c->add_option("--volume", o->volumes, "FILE:ISO, repeatable; replaces the shared datasets");
    c->add_option("--renderers", o->renderers, "comma-separated renderer names, or all")->capture_default_str();
    c->add_option("--macro-levels", o->macroLevels, "comma-separated macro-cell levels")->capture_default_str();
    c->add_option("--size", o->size, "image size WxH")->capture_default_str();
    c->add_option("--frames", o->frames, "frames per row (the thesis: 360)")->capture_default_str();
    c->add_option("--step", o->step, "degrees of rotation about y per frame")->capture_default_str();
    addDeviceOption(c, o->device);
    c->add_option("--shard", o->shard, "i/N: run every N-th row starting at i (e.g. a Slurm array task)")
        ->capture_default_str();
    c->add_option("--threads", o->threads, "CPU threads (0 = all)")->capture_default_str();
    return {c, [o] { return sweep(*o); }};
}

}  // namespace oct
