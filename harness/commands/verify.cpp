// octbench verify VOLUME --iso V: ray by ray, every renderer's macro-cell
// sequence and colour against the reference's (harness/check/verify.h); exit 4 on
// any mismatch or cap hit.
#include "harness/commands/commands.h"
#include "harness/options.h"
#include "harness/scenes.h"
#include "harness/check/verify.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

namespace oct {

namespace {

struct VerifyCliOptions {
    std::string volume;
    float iso = 0.0f;
    uint64_t rays = 1000000;
    uint64_t seed = 1;
    std::string macroLevels = "all";
    std::string renderer = "all";
    std::string isoTest = "exact";
    float alpha = 0.001f;
    int threads = 0;
    RenderParams knobs;  // the renderers' declared knobs (addRendererParamOptions)
    std::string cellMasks = "off";
};

int verify(const VerifyCliOptions& o) {
    auto v = std::make_shared<HostVolume>(loadVolumeOrBuiltin(o.volume));
    const std::vector<int> levels = parseMacroLevels("--macro-levels", o.macroLevels);
    std::vector<RendererKind> kinds;
    if (o.renderer != "all") kinds = parseRenderers("--renderer", o.renderer);
    const IsoTest isoTest = parseIsoTest("--iso-test", o.isoTest);
    if (!(o.alpha > 0.0f && o.alpha <= 1.0f)) throw CLI::ValidationError("--alpha", "must be in (0, 1]");
    bool clean = true;
    for (int L : levels) {
        auto pv = PreparedVolume::create(v, L);
        VerifyOptions vo;
        vo.rays = o.rays;
        vo.seed = o.seed;
        vo.kinds = kinds;
        vo.threads = o.threads;
        vo.params.iso = o.iso;
        vo.params.alpha = o.alpha;
        vo.params.isoTest = isoTest;
        applyRendererParams(vo.params, o.knobs);
        vo.params.cellMasks = parseCellMasks("--cell-masks", o.cellMasks);
        uint64_t step = std::max<uint64_t>(o.rays / 20, 1);
        uint64_t shown = 0;
        const bool tty = isatty(fileno(stderr));
        vo.progress = [&](uint64_t done, uint64_t total) {
            if (tty && (done >= shown + step || done == total)) {
                shown = done;
                std::fprintf(stderr, "\r  L=%d: %llu / %llu rays", L, (unsigned long long)done, (unsigned long long)total);
                if (done == total) std::fprintf(stderr, "\n");
            }
        };
        auto t0 = std::chrono::steady_clock::now();
        VerifyReport r = verifyRays(*pv, vo);
        double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::printf("%s, iso %g, %d-level macro cells (depth %d): %llu rays (%llu hit, %.2f macro cells entered per ray), "
                    "%.1f s\n",
                    v->source.c_str(), o.iso, L, pv->layout().depth, (unsigned long long)r.rays,
                    (unsigned long long)r.hitRays, double(r.macroCellsEntered) / double(std::max<uint64_t>(r.rays, 1)),
                    wall);
        std::printf("  %-16s %14s %14s %10s %16s\n", "renderer", "seq_mismatch", "color_mismatch", "cap_hits",
                    "Mrays/s/thread");
        for (const VariantReport& vr : r.variants)
            std::printf("  %-16s %14llu %14llu %10llu %16.3f\n", rendererName(vr.kind),
                        (unsigned long long)vr.sequenceMismatches, (unsigned long long)vr.colorMismatches,
                        (unsigned long long)vr.capHits, vr.seconds > 0 ? double(r.rays) / vr.seconds * 1e-6 : 0.0);
        for (const std::string& e : r.examples) std::printf("  %s\n", e.c_str());
        clean = clean && r.clean();
    }
    std::printf(clean ? "verify: all exact renderers match the reference\n" : "verify: MISMATCHES FOUND\n");
    return clean ? 0 : 4;
}

}  // namespace

Command addVerifyCommand(CLI::App& app) {
    auto o = std::make_shared<VerifyCliOptions>();
    auto* c = app.add_subcommand(
        "verify", "Check ray by ray that every renderer enters the reference's macro cells and gives its colour");
    addSceneOptions(c, o->volume, o->iso);
    c->add_option("--rays", o->rays, "rays per macro-cell size (families cycle: random, axis-parallel, "
                                     "nearly-parallel, lattice points, inside, face and far origins, grazing)")
        ->capture_default_str();
    c->add_option("--seed", o->seed, "ray sequence seed")->capture_default_str();
    c->add_option("--macro-levels", o->macroLevels, "2..5 or all")->capture_default_str();
    c->add_option("--renderer", o->renderer,
                  "renderer to compare with the reference, or all (the exact ones; an inexact one, named, has its "
                  "mismatches reported, not failed)")
        ->capture_default_str();
    c->add_option("--iso-test", o->isoTest, "exact | linear")->capture_default_str();
    c->add_option("--alpha", o->alpha,
                  "opacity per crossing; the small default lets rays run through the whole volume so the "
                  "full macro-cell sequence is compared (1 = opaque first hit)")
        ->capture_default_str();
    c->add_option("--threads", o->threads, "CPU threads (0 = all)")->capture_default_str();
    addCellMaskOption(c, o->cellMasks);
    addRendererParamOptions(c, o->knobs);
    return {c, [o] { return verify(*o); }};
}

}  // namespace oct
