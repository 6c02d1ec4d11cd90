// octbench probe VOLUME --iso V: what each event of a ray costs on the GPU
// (issue 31 item 1). Chosen pixels' rays (--pixels, or every pixel of the
// slowest warps of a timed launch, --slowest) are traced alone with clock64
// stamped at every event (gpu/probe.h), per renderer; the report gives the
// cycles per event kind (count, median, p90, mean), the slowest ray's
// breakdown, and the mean costs as analysis/warp_model.py's --costs. With
// --slowest each warp is then traced again as one warp alone on the GPU
// (its 32 rays side by side, entry and end stamped): what the warp costs
// in the frame, alone, and its slowest ray alone split the frame's longest
// warp into the other warps' share of the SM and the lanes' divergence.
// That slowest ray also runs as a warp of 32 copies of itself, unstamped:
// its cost without the probe, so the stamps' excess per event (what the
// subtraction of the entry stamps' difference leaves) is measured too.
#include "harness/commands/commands.h"
#include "harness/options.h"
#include "harness/record/probe_report.h"
#include "harness/record/results.h"
#include "harness/record/tile_times.h"
#include "harness/scenes.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace oct {

namespace {

struct ProbeOptions {
    std::string volume, renderer = "reference", size = "512x512", pixels, json, cellMasks = "off",
                schedule = "blocks";
    float iso = 0, angle = 0, elevation = 0;
    int macroLevels = kDefaultMacroLevels, slowest = 0;
};

std::vector<std::array<int, 2>> parsePixels(const std::string& s) {
    std::vector<std::array<int, 2>> out;
    std::size_t at = 0;
    while (at < s.size()) {
        std::size_t end = s.find(';', at);
        if (end == std::string::npos) end = s.size();
        const std::string item = s.substr(at, end - at);
        int x = 0, y = 0;
        char extra = 0;
        if (std::sscanf(item.c_str(), "%d,%d%c", &x, &y, &extra) != 2)
            throw CLI::ValidationError("--pixels", "expected X,Y[;X,Y...], got '" + item + "'");
        out.push_back({x, y});
        at = end + 1;
    }
    return out;
}

// Prints one renderer's report (harness/record/probe_report.h) and returns it as JSON.
nlohmann::json reportRenderer(RendererKind kind, const std::vector<ProbedRay>& rays, const std::string& kernel) {
    const ProbeReport r = summariseProbe(rays);
    std::printf("%s (%s kernel): %zu rays alone, %.0f cycles per stamp subtracted\n", rendererName(kind),
                kernel.c_str(), r.rays.size(), r.overhead);
    std::printf("  %-24s %9s %9s %9s %9s\n", "event", "count", "median", "p90", "mean");
    for (const char* k = kProbeKinds; *k; ++k) {
        auto it = r.kinds.find(*k);
        if (it == r.kinds.end()) continue;
        const ProbeKindStats& st = it->second;
        std::printf("  %c %-22s %9zu %9.0f %9.0f %9.0f\n", *k, probeKindName(*k), st.count, st.median, st.p90, st.mean);
    }
    std::map<char, std::pair<int, double>> by;
    for (const auto& [k, c] : r.slowest.events) by[k].first += 1, by[k].second += c;
    std::printf("  slowest ray: pixel %d,%d, %.0f cycles:", r.slowest.x, r.slowest.y, r.slowest.total);
    for (const char* k = kProbeKinds; *k; ++k)
        if (by.count(*k)) std::printf(" %c %d x = %.0f;", *k, by[*k].first, by[*k].second);
    std::printf("\n  warp model costs (cycles): %s\n", r.warpModelCosts.c_str());
    nlohmann::json j = probeReportJson(r);
    j["renderer"] = rendererName(kind);
    j["kernel"] = kernel;
    return j;
}

int probe(const ProbeOptions& o) {
    std::vector<RendererKind> kinds = parseRenderers("--renderer", o.renderer);
    kinds.erase(std::remove_if(kinds.begin(), kinds.end(),
                               [](RendererKind k) { return needsOracleHints(k) || samplesField(k); }),
                kinds.end());
    if (kinds.empty())
        throw CLI::ValidationError("--renderer", "the probe traces lone rays through cells: not the oracle or march");
    if (o.pixels.empty() == (o.slowest == 0))
        throw CLI::ValidationError("--pixels", "give the pixels (--pixels X,Y;...) or --slowest N, one of the two");
    FrameSettings s;
    parseSize("--size", o.size, s.width, s.height);
    s.camera.angleDeg = o.angle;
    s.camera.elevationDeg = o.elevation;
    s.render.iso = o.iso;
    s.render.cellMasks = parseCellMasks("--cell-masks", o.cellMasks);
    if (!parseSchedule(o.schedule, s.launch.schedule) || s.launch.schedule == Schedule::Persistent)
        throw CLI::ValidationError("--schedule", "expected blocks or spread, got '" + o.schedule + "'");
    const std::vector<std::array<int, 2>> given = o.pixels.empty() ? std::vector<std::array<int, 2>>{}
                                                                    : parsePixels(o.pixels);
    resolveDevice(Device::Gpu);  // refuses with the reason where there is no usable GPU
    auto v = std::make_shared<HostVolume>(loadVolumeOrBuiltin(o.volume));
    auto pv = PreparedVolume::create(v, o.macroLevels);
    auto session = GpuSession::open(*pv, Placement{});
    std::printf("%s, iso %g, %dx%d, angle %g, L%d, cell masks %s, GPU %s\n", v->source.c_str(), o.iso, s.width,
                s.height, o.angle, o.macroLevels, o.cellMasks.c_str(), session->deviceLabel().c_str());
    nlohmann::json out;
    out["volume"] = v->source;
    out["iso"] = o.iso;
    out["size"] = o.size;
    out["angle"] = o.angle;
    out["macro_levels"] = o.macroLevels;
    out["cell_masks"] = o.cellMasks;
    out["provenance"] = provenanceJson();
    out["renderers"] = nlohmann::json::array();
    for (RendererKind k : kinds) {
        std::vector<std::array<int, 2>> pixels = given;
        nlohmann::json warps = nlohmann::json::array();
        if (o.slowest > 0) {
            // The slowest warps of one timed launch (the bench's 16x16 blocks, o.schedule), every pixel of each.
            std::vector<TileTime> records;
            const TileTimeSummary sum = session->tileTimes(k, s, "", &records);
            std::vector<std::size_t> order(records.size());
            for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
            std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
                return records[a].endNs - records[a].startNs > records[b].endNs - records[b].startNs;
            });
            for (std::size_t j = 0; j < order.size() && int(j) < o.slowest; ++j) {
                const TileTime& r = records[order[j]];
                const PixelRect p = tileRegion(s.launch, s.width, s.height, order[j]);
                if (s.launch.schedule == Schedule::Spread) {  // the warp's own 32 pixels (spreadPixel)
                    const unsigned n = spreadWarpCount(unsigned(s.width) * unsigned(s.height));
                    for (unsigned lane = 0; lane < 32; ++lane) {
                        const unsigned px = spreadPixel(unsigned(order[j]), lane, n);
                        if (px < unsigned(s.width) * unsigned(s.height))
                            pixels.push_back({int(px % unsigned(s.width)), int(px / unsigned(s.width))});
                    }
                } else {
                    for (int y = p.y0; y < p.y1; ++y)
                        for (int x = p.x0; x < p.x1; ++x) pixels.push_back({x, y});
                }
                warps.push_back({{"record", order[j]},
                                 {"us", double(r.endNs - r.startNs) * 1e-3},
                                 {"cycles", double(r.endClock - r.startClock)},
                                 {"x0", p.x0}, {"y0", p.y0}, {"x1", p.x1}, {"y1", p.y1}});
            }
            std::printf("%s: the %d slowest warps of one %s launch: %s\n", rendererName(k), o.slowest,
                        o.schedule.c_str(), tileTimesLine(sum, "warp").c_str());
        }
        std::string kernel;
        const std::vector<ProbedRay> rays = session->probe(k, s, pixels, &kernel);
        nlohmann::json j = reportRenderer(k, rays, kernel);
        if (!warps.empty() && pixels.size() == 32 * warps.size()) {
            // Each warp together; then its slowest ray as a warp of 32 copies of itself, unstamped: that ray's
            // cost without the probe, so what the stamps still add per event after the subtraction shows.
            std::vector<std::size_t> slowest(warps.size());
            std::vector<std::array<int, 2>> copies;
            for (std::size_t w = 0; w < warps.size(); ++w) {
                slowest[w] = 32 * w;
                for (std::size_t i = 32 * w; i < 32 * w + 32; ++i)
                    if (j["rays"][i]["cycles"].get<double>() > j["rays"][slowest[w]]["cycles"].get<double>())
                        slowest[w] = i;
                copies.insert(copies.end(), 32, pixels[slowest[w]]);
            }
            const std::vector<double> together = warpsTogetherCycles(session->probe(k, s, pixels, &kernel, true));
            const std::vector<double> bare = warpsTogetherCycles(session->probe(k, s, copies, &kernel, true));
            std::printf("  %-5s %13s %16s %18s %18s %15s %13s %13s\n", "warp", "frame cycles", "together cycles",
                        "slowest ray alone", "same, unstamped", "stamps' excess", "frame/tog.", "tog./ray");
            for (std::size_t w = 0; w < warps.size(); ++w) {
                const nlohmann::json& ray = j["rays"][slowest[w]];
                const double alone = ray["cycles"].get<double>(), frame = warps[w]["cycles"].get<double>();
                const double events = double(ray["events"].get<std::string>().size());
                warps[w]["together_cycles"] = together[w];
                warps[w]["slowest_ray_alone_cycles"] = alone;
                warps[w]["slowest_ray_unstamped_cycles"] = bare[w];
                warps[w]["slowest_ray_events"] = events;
                std::printf("  %-5zu %13.0f %16.0f %18.0f %18.0f %11.0f/ev. %13.2f %13.2f\n", w, frame, together[w],
                            alone, bare[w], (alone - bare[w]) / events, frame / together[w], together[w] / bare[w]);
            }
        }
        if (!warps.empty()) j["slowest_warps"] = warps;
        out["renderers"].push_back(j);
    }
    if (!o.json.empty()) writeJson(o.json, out);
    return 0;
}

}  // namespace

Command addProbeCommand(CLI::App& app) {
    auto o = std::make_shared<ProbeOptions>();
    auto* c = app.add_subcommand(
        "probe", "GPU: trace chosen pixels' rays alone with clock64 at every event; cycles per event kind");
    addSceneOptions(c, o->volume, o->iso);
    c->add_option("--renderer", o->renderer, "renderer name or all (not oracle or march)")->capture_default_str();
    c->add_option("--pixels", o->pixels, "pixels to probe: X,Y[;X,Y...]");
    c->add_option("--slowest", o->slowest,
                  "probe every pixel of the N slowest warps of one timed launch (16x16 blocks, --schedule), then "
                  "each of those warps again as one warp alone")
        ->check(CLI::Range(1, 4096));
    c->add_option("--schedule", o->schedule, "the launch --slowest times: blocks | spread")->capture_default_str();
    addViewOptions(c, o->size, o->angle, o->elevation);
    c->add_option("--macro-levels", o->macroLevels, "macro-cell levels L (cells of 2^(L-1))")
        ->check(CLI::Range(kMinMacroLevels, kMaxMacroLevels))
        ->capture_default_str();
    addCellMaskOption(c, o->cellMasks);
    c->add_option("--json", o->json, "write every renderer's report and every ray's events as JSON");
    return {c, [o] { return probe(*o); }};
}

}  // namespace oct
