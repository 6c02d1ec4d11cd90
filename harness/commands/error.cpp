// octbench error VOLUME --iso V --out DIR: error against run time (issue #12).
// For each configuration a user could pick -- every exact renderer in float,
// the reference in double, the linear test, the thesis' stackless threshold,
// fixed-step marching (h x k x empty-space skipping) and transparent mode's
// early-termination alpha -- renders the volume on the CPU and compares it
// with ground truth (harness/check/error_metrics.h), writing one CSV row per
// configuration and a JSON with provenance.
//
// Ground truth is the double reference (renderPixel<ReferenceTraversal,
// double>: roots refined to 1e-12 of the cell parameter, IsoTraits<double>),
// opaque; for the early-termination rows the double reference in
// transparent mode without early termination (ertAlpha 1). It is checked on
// a lattice of pixels against the independent brute-force caster of
// truth/ground_truth.h (too slow for every pixel at 512^2), and the largest
// disagreement is reported: ground truth does not rest on the code it judges.
#include "core/parallel.h"
#include "harness/commands/commands.h"
#include "harness/check/error_metrics.h"
#include "harness/options.h"
#include "harness/record/median.h"
#include "harness/record/results.h"
#include "harness/run.h"
#include "harness/scenes.h"
#include "harness/session.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

namespace oct {

namespace {

struct ErrorOptions {
    std::string volume;
    float iso = 0.0f;
    std::string size = "256x256";
    std::string angles = "0";
    float elevation = 0.0f;
    std::string configs = "all";
    int macroLevels = kDefaultMacroLevels;
    int threads = 0;
    int checkPixels = 1024;
    int repeats = 1;
    std::string out;
};

// One configuration: a renderer and the settings it renders with.
struct ErrorConfig {
    ErrorConfig(std::string n, std::string g, RendererKind k) : name(std::move(n)), group(std::move(g)) {
        run.renderer = k;
    }
    std::string name, group;
    // The renderer and its settings (iso test, compositing, declared knobs);
    // the iso, size, angles and macro cells are the command's.
    RunSpec run;
    Precision precision = Precision::Float;
    RendererKind kind() const { return run.renderer; }
    bool transparent() const { return run.params.alpha < 1.0f; }
};

constexpr float kErtTruthAlpha = 0.3f;  // opacity per crossing of the early-termination rows

std::string fmt(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return b;
}

// Every configuration, in the order the CSV lists them.
std::vector<ErrorConfig> allConfigs() {
    std::vector<ErrorConfig> c;
    RendererKind ref = kReferenceRenderer, thesis, march;
    findRenderer("stackless-thesis", thesis);
    findRenderer("march", march);
    for (RendererKind k : kAllRenderers)
        if (isExact(k)) c.emplace_back(rendererName(k), "exact", k);
    ErrorConfig d{"reference-double", "double", ref};
    d.precision = Precision::Double;
    c.push_back(d);
    ErrorConfig lin{"reference-linear", "linear", ref};
    lin.run.params.isoTest = IsoTest::Linear;
    c.push_back(lin);
    for (float t : {1e-4f, 1e-3f, 1e-2f, 1e-1f}) {
        ErrorConfig s{"stackless-thesis-" + fmt(t), "thesis", thesis};
        s.run.params.stacklessThreshold = t;
        c.push_back(s);
    }
    for (float h : {2.0f, 1.0f, 0.5f, 0.25f, 0.125f, 0.0625f})
        for (int k : {0, 4})
            for (bool skip : {false, true}) {
                ErrorConfig m{"march-h" + fmt(h) + "-k" + std::to_string(k) + (skip ? "-skip" : ""), "march", march};
                m.run.params.marchStep = h;
                m.run.params.marchRefine = k;
                m.run.params.marchSkipEmpty = skip;
                c.push_back(m);
            }
    for (float e : {0.9f, 0.95f, 0.99f, 1.0f}) {
        ErrorConfig t{e < 1.0f ? "ert-" + fmt(e) : "ert-none", "ert", ref};
        t.run.params.alpha = kErtTruthAlpha;
        t.run.params.ertAlpha = e;
        c.push_back(t);
    }
    return c;
}

// --configs: comma-separated configuration names and group names (exact,
// double, linear, thesis, march, ert) or all; each configuration once, in
// allConfigs' order.
std::vector<ErrorConfig> parseConfigs(const std::string& s) {
    const std::vector<ErrorConfig> all = allConfigs();
    std::vector<bool> keep(all.size(), false);
    const std::vector<std::string> items = splitList(s);
    if (items.empty()) throw CLI::ValidationError("--configs", "empty list");
    for (const std::string& item : items) {
        bool found = false;
        for (std::size_t i = 0; i < all.size(); ++i)
            if (item == "all" || item == all[i].name || item == all[i].group) keep[i] = found = true;
        if (!found) {
            std::string names = "all, exact, double, linear, thesis, march, ert";
            for (const ErrorConfig& c : all) names += ", " + c.name;
            throw CLI::ValidationError("--configs", "unknown configuration '" + item + "' (have: " + names + ")");
        }
    }
    std::vector<ErrorConfig> out;
    for (std::size_t i = 0; i < all.size(); ++i)
        if (keep[i]) out.push_back(all[i]);
    return out;
}

std::vector<float> parseAngles(const std::string& s) {
    std::vector<float> a;
    for (const std::string& item : splitList(s)) {
        char* end = nullptr;
        const double v = std::strtod(item.c_str(), &end);
        if (*end || !std::isfinite(v)) throw CLI::ValidationError("--angles", "expected degrees A,B,..., got '" + s + "'");
        a.push_back(float(v));
    }
    if (a.empty()) throw CLI::ValidationError("--angles", "no angle given");
    return a;
}

// A configuration's run at one angle: its renderer and settings, the
// command's isovalue, size, camera and macro cells.
RunSpec runAt(const ErrorConfig& c, const RunSpec& base, float angle) {
    RunSpec run = c.run;
    run.params.iso = base.params.iso;
    run.width = base.width;
    run.height = base.height;
    run.camera = base.camera;
    run.camera.angleDeg = angle;
    run.macroLevels = base.macroLevels;
    return run;
}

// The ground truth of a configuration: opaque, or transparent without early
// termination, in double precision.
ErrorConfig truthConfig(bool transparent) {
    ErrorConfig t{"truth", "truth", kReferenceRenderer};
    t.precision = Precision::Double;
    if (transparent) t.run.params.alpha = kErtTruthAlpha, t.run.params.ertAlpha = 1.0f;
    return t;
}

// One CSV row's accumulators over the angles.
struct Row {
    explicit Row(const ErrorConfig& c) : config(c) {}
    ErrorConfig config;
    ErrorMetrics metrics;
    std::vector<double> frameMs;  // per angle: the median of --repeats frame times
    double meanMs() const { return std::accumulate(frameMs.begin(), frameMs.end(), 0.0) / double(frameMs.size()); }
    CounterTotals counters;
    uint64_t rays = 0;
};

std::string volumeLabel(const HostVolume& v, const std::string& spec) {
    std::string s = spec.rfind("builtin:", 0) == 0 ? spec.substr(8) : std::filesystem::path(spec).filename().string();
    s = s.substr(0, s.find('.'));
    for (char& ch : s)
        if (ch == ':' || ch == '/') ch = '-';
    (void)v;
    return s;
}

// Every renderer's knobs (variants/params.h) have a column between iso_test
// and alpha, empty in the rows of the renderers without that knob.
std::string csvHeader() {
    std::string h = "volume,iso,config,group,renderer,precision,iso_test,";
    for (const RendererParam* p : allRendererParams()) h += std::string(p->key) + ",";
    return h + "alpha,ert_alpha,width,height,angles,pixels,truth_hits,hits,hitmiss_differ,hitmiss_share,"
               "colour_rmse,colour_max,depth_mean_cells,depth_median_cells,depth_max_cells,cpu_ms_per_frame,"
               "cpu_threads,samples_per_ray,cells_per_ray,cap_hits";
}

// The cells of csvHeader's knob columns for a configuration.
std::string knobCells(const ErrorConfig& c) {
    std::string s;
    const RendererParams own = rendererParams(c.kind());
    for (const RendererParam* p : allRendererParams()) {
        const bool mine = std::any_of(own.begin(), own.end(), [p](const RendererParam& q) { return &q == p; });
        s += (mine ? p->text(c.run.params) : "") + ",";
    }
    return s;
}

std::string csvRow(const std::string& volume, float iso, const Row& r, const RunSpec& base, int angles,
                   int threads) {
    const ErrorConfig& c = r.config;
    const ErrorMetrics& m = r.metrics;
    auto g = [](double v) {
        char b[40];
        std::snprintf(b, sizeof b, "%.9g", v);
        return std::string(b);
    };
    const double rays = double(r.rays);
    std::ostringstream o;
    o << volume << ',' << fmt(iso) << ',' << c.name << ',' << c.group << ',' << rendererName(c.kind()) << ','
      << precisionName(c.precision) << ','
      << (c.run.params.isoTest == IsoTest::Exact ? "exact" : "linear") << ',' << knobCells(c)
      << fmt(c.run.params.alpha) << ',' << (c.transparent() ? fmt(c.run.params.ertAlpha) : "") << ',' << base.width << ',' << base.height << ',' << angles << ','
      << m.pixels << ',' << m.truthHits << ',' << m.hits << ',' << m.hitMissDiffer << ',' << g(m.hitMissShare())
      << ',' << g(m.colourRmse()) << ',' << g(m.colourMax) << ',' << g(m.depthMean()) << ',' << g(m.depthMedian()) << ',' << g(m.depthMax) << ','
      << g(r.meanMs()) << ',' << threads << ',' << g(double(r.counters[RayCounterIndex::samples]) / rays)
      << ',' << g(double(r.counters[RayCounterIndex::cellsStepped]) / rays) << ',' << r.counters.capHits();
    return o.str();
}

int runError(const ErrorOptions& o) {
    RunSpec base;  // the command's part of every configuration's run
    parseSize("--size", o.size, base.width, base.height);
    base.camera.elevationDeg = o.elevation;
    base.params.iso = o.iso;
    const std::vector<float> angles = parseAngles(o.angles);
    const std::vector<ErrorConfig> configs = parseConfigs(o.configs);
    if (o.out.empty()) throw CLI::ValidationError("--out", "a results directory is required");
    auto v = std::make_shared<HostVolume>(loadVolumeOrBuiltin(o.volume));
    auto pv = PreparedVolume::create(v, o.macroLevels);
    base.macroLevels = pv->layout().macroLevels;
    const int threads = threadCount(o.threads);  // core/parallel.h
    // The frames through two CPU sessions (harness/session.h): float and
    // double rays, each frame with its hit points.
    std::unique_ptr<Session> sessions[2];
    for (Precision p : {Precision::Float, Precision::Double}) {
        CpuOptions cpu;
        cpu.threads = o.threads;
        cpu.precision = p;
        cpu.recordHits = true;
        sessions[p == Precision::Double] = Session::open(Device::Cpu, *pv, base, cpu);
    }
    auto frameOf = [&](const ErrorConfig& c, const RunSpec& run) {
        return sessions[c.precision == Precision::Double]->frame(run);
    };
    std::filesystem::create_directories(o.out);
    const std::string label = volumeLabel(*v, o.volume);
    const std::string stem = o.out + "/error-" + label + "-" + fmt(o.iso);
    const bool anyTransparent = std::any_of(configs.begin(), configs.end(), [](auto& c) { return c.transparent(); });
    const bool anyOpaque = std::any_of(configs.begin(), configs.end(), [](auto& c) { return !c.transparent(); });

    std::vector<Row> rows;
    for (const ErrorConfig& c : configs) rows.emplace_back(c);
    nlohmann::json checks = nlohmann::json::array();
    std::fprintf(stderr, "octbench error: %s iso %g, %dx%d, %zu angle(s), %zu configurations, CPU %d thread(s)\n",
                 v->source.c_str(), double(o.iso), base.width, base.height, angles.size(), configs.size(), threads);
    for (float angle : angles) {
        Frame truth[2];  // opaque, transparent
        for (int t = 0; t < 2; ++t) {
            if (!(t ? anyTransparent : anyOpaque)) continue;
            const ErrorConfig truthOf = truthConfig(t == 1);
            const RunSpec run = runAt(truthOf, base, angle);
            truth[t] = frameOf(truthOf, run);
            const TruthCheck tc = checkTruth(*v, truth[t], run.frame(), o.checkPixels);
            std::fprintf(stderr,
                         "  angle %g %s truth: %.0f ms; vs brute-force caster on %d pixels: %d hit/miss differ (%d "
                         "ill-conditioned), max depth difference %.3g cells (well-conditioned %.3g; %d over %.0e, "
                         "%d of them ill-conditioned, max %.3g) (%.1f s)\n",
                         double(angle), t ? "transparent" : "opaque", truth[t].milliseconds, tc.pixels,
                         tc.hitMissDiffer, tc.hitMissIllConditioned, tc.maxDepthDiff, tc.maxDepthDiffWellConditioned,
                         tc.depthOverTolerance, tc.tolerance, tc.depthIllConditioned, tc.maxDepthDiffIllConditioned,
                         tc.seconds);
            nlohmann::json check = truthCheckJson(tc);
            check["angle"] = angle;
            check["truth"] = t ? "transparent" : "opaque";
            check["truth_ms"] = truth[t].milliseconds;
            checks.push_back(check);
        }
        for (std::size_t i = 0; i < rows.size(); ++i) {
            Row& r = rows[i];
            const RunSpec run = runAt(r.config, base, angle);
            const Frame f = frameOf(r.config, run);
            r.metrics.add(f, truth[r.config.transparent() ? 1 : 0]);
            // The frame time: the median of --repeats renders (a shared
            // machine's noise), the first one included.
            std::vector<double> ms{f.milliseconds};
            for (int k = 1; k < o.repeats; ++k) ms.push_back(frameOf(r.config, run).milliseconds);
            const double mid = median(ms);  // harness/record/median.h
            r.frameMs.push_back(mid);
            r.counters.merge(f.counters);
            r.rays += f.rays();
            std::fprintf(stderr, "  [%zu/%zu] angle %g %-24s %9.1f ms\n", i + 1, rows.size(), double(angle),
                         r.config.name.c_str(), mid);
        }
    }

    std::ofstream csv(stem + ".csv.tmp");
    csv << csvHeader() << '\n';
    nlohmann::json jrows = nlohmann::json::array();
    for (const Row& r : rows) {
        csv << csvRow(label, o.iso, r, base, int(angles.size()), threads) << '\n';
        // The configuration's row (harness/record/results.h runRow): its frames are the angles, each the
        // median of --repeats; the spec's angle is the first (the file's `angles` has them all).
        RunSpec spec = runAt(r.config, base, angles.front());
        spec.protocol.frames = int(angles.size());
        spec.protocol.warmupFrames = 0;
        RunResult result;
        result.frameMs = r.frameMs;
        result.counted.frameMs = r.frameMs;
        result.counted.haveCounters = true;
        result.counted.counters = r.counters;
        result.counted.hitPixels = r.metrics.hits;
        result.scene = cpuSceneFacts(*pv, o.iso, readsCellMasks(spec.renderer, spec.params));
        nlohmann::json row = runRow(spec, result);
        row["config"] = r.config.name;
        row["precision"] = precisionName(r.config.precision);
        row["cpu_ms_per_frame"] = r.meanMs();
        jrows.push_back(row);
    }
    csv.close();
    if (!csv) throw std::runtime_error(stem + ".csv: write failed");
    std::filesystem::rename(stem + ".csv.tmp", stem + ".csv");
    nlohmann::json j;
    j["volume"] = v->source;
    j["label"] = label;
    j["iso"] = o.iso;
    j["width"] = base.width;
    j["height"] = base.height;
    j["angles"] = angles;
    j["elevation"] = o.elevation;
    j["macro_levels"] = pv->layout().macroLevels;
    j["device"] = "cpu";
    j["cpu_threads"] = threads;
    j["repeats"] = o.repeats;
    j["timing"] = "cpu_ms_per_frame: per angle the median of `repeats` frame times (steady_clock around the "
                  "threaded CPU loop; the oracle's pre-pass excluded), then the mean over angles";
    j["ground_truth"] = "reference, double precision (roots to 1e-12 in the cell parameter); transparent rows: alpha " +
                        fmt(kErtTruthAlpha) + " without early termination";
    j["truth_checks"] = checks;
    j["truth_check_conditioning"] =
        "a checked pixel whose hit/miss differs, or whose hit points differ by more than depth_tolerance_cells, is "
        "re-cast by the brute-force caster with the ray origin moved by +-conditioning_eps_cells along each axis; it "
        "is ill-conditioned when that flips the caster's hit/miss or moves its hit by at least the difference minus "
        "the tolerance (harness/check/error_metrics.h). Ill-conditioned pixels are counted and reported apart, not dropped";
    j["rows"] = jrows;
    j["provenance"] = provenanceJson();
    writeJson(stem + ".json", j);
    std::printf("%s.csv: %zu configurations\n", stem.c_str(), rows.size());
    return 0;
}

}  // namespace

Command addErrorCommand(CLI::App& app) {
    auto o = std::make_shared<ErrorOptions>();
    auto* c = app.add_subcommand(
        "error", "Error against run time: every configuration against the double reference (CPU), one CSV per volume");
    c->footer(
        "Configurations (--configs, comma-separated names or groups): exact (every exact renderer, float), double "
        "(reference-double), linear (reference-linear), thesis (stackless-thesis-0.0001, -0.001, -0.01, -0.1), march "
        "(march-h<H>-k<K>[-skip], H in 2,1,0.5,0.25,0.125,0.0625, K in 0,4), ert (transparent alpha 0.3: ert-0.9, "
        "ert-0.95, ert-0.99, ert-none), all. Writes DIR/error-<volume>-<iso>.csv and .json.");
    addSceneOptions(c, o->volume, o->iso);
    c->add_option("--size", o->size, "image size WxH")->capture_default_str();
    c->add_option("--angles", o->angles, "comma-separated orbit angles, degrees")->capture_default_str();
    c->add_option("--elevation", o->elevation, "eye elevation, degrees")
        ->check(CLI::Range(-89.0f, 89.0f))
        ->capture_default_str();
    c->add_option("--configs", o->configs, "configurations (see below)")->capture_default_str();
    c->add_option("--macro-levels", o->macroLevels, "macro-cell levels L")
        ->check(CLI::Range(kMinMacroLevels, kMaxMacroLevels))
        ->capture_default_str();
    c->add_option("--threads", o->threads, "CPU threads (0 = all)")->capture_default_str();
    c->add_option("--check-pixels", o->checkPixels,
                  "pixels (a lattice) on which ground truth is checked against the brute-force caster; 0 = none")
        ->check(CLI::NonNegativeNumber)
        ->capture_default_str();
    c->add_option("--repeats", o->repeats, "renders per configuration and angle; the CPU time is their median")
        ->check(CLI::Range(1, 1000))
        ->capture_default_str();
    c->add_option("--out", o->out, "results directory")->required();
    return {c, [o] { return runError(*o); }};
}

}  // namespace oct
