// octbench stability: the stiff and extreme cases of issue #12
// (harness/check/stability.h) against the brute-force caster, on the CPU or through
// the GPU kernels; one line per case and a summary; exit 5 when a case fails.
#include "harness/commands/commands.h"
#include "harness/options.h"
#include "harness/record/results.h"
#include "harness/check/stability.h"
#include "harness/check/stability_session.h"

#include <chrono>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <variant>
#include <vector>

namespace oct {

namespace {

using namespace stability;

constexpr int kExitFailed = 5;

struct StabilityCliOptions {
    std::string device = "auto";
    std::string caseName = "all";
    std::string precision = "both";
    std::string json;
    bool list = false;
    bool includeKnown = false;
};

void listCases() {
    for (const Case& c : cases()) {
        std::printf("%-36s %s\n", c.name, c.checks);
        std::printf("%-36s tolerance: %s%s\n", "", describe(c.tol).c_str(),
                    c.minTruthHits ? (", > " + std::to_string(c.minTruthHits) + " truth hits").c_str() : "");
        if (c.knownFailure) std::printf("%-36s known failure: %s\n", "", c.knownFailure);
    }
}

std::string errorColumn(const CaseResult& r) {
    char b[96];
    std::string s;
    if (r.tolFloat > 0) std::snprintf(b, sizeof b, "float %.2g/%.2g", r.worstFloat, r.tolFloat), s += b;
    if (r.tolDouble > 0)
        std::snprintf(b, sizeof b, "%sdouble %.2g/%.2g", s.empty() ? "" : ", ", r.worstDouble, r.tolDouble), s += b;
    return s.empty() ? "-" : s;
}

std::string deviceColumn(const CaseResult& r) {
    if (!r.device) return "";
    char b[160];
    std::snprintf(b, sizeof b, "  gpu: %llu fail, hit/miss!=cpu %llu (%llu ill-cond), colour>1/255 %llu",
                  (unsigned long long)r.deviceFailures, (unsigned long long)r.hitMissVsCpu,
                  (unsigned long long)r.hitMissVsCpuIllCond, (unsigned long long)r.colourVsCpu);
    return b;
}

nlohmann::json caseJson(const Case& c, const CaseResult* r) {
    nlohmann::json j{{"name", c.name}, {"checks", c.checks}, {"tolerance", describe(c.tol)},
                     {"min_truth_hits", c.minTruthHits}, {"ran", r != nullptr}};
    j["known_failure"] = c.knownFailure ? nlohmann::json(c.knownFailure) : nlohmann::json(nullptr);
    if (!r) return j;
    j["pass"] = r->pass();
    j["rays"] = r->rays;
    j["truth_hits"] = r->truthHits;
    j["excused_ill_conditioned"] = r->excused;
    j["worst_depth_error_float"] = r->worstFloat;
    j["tolerance_float"] = r->tolFloat;
    j["worst_depth_error_double"] = r->worstDouble;
    j["tolerance_double"] = r->tolDouble;
    j["failure_count"] = r->failureCount;
    j["failures"] = r->failures;
    if (r->device)
        j["gpu"] = {{"checks", r->deviceChecks},
                    {"failures", r->deviceFailures},
                    {"hit_miss_vs_cpu", r->hitMissVsCpu},
                    {"hit_miss_vs_cpu_ill_conditioned", r->hitMissVsCpuIllCond},
                    {"colour_vs_cpu_beyond_1_255", r->colourVsCpu},
                    {"max_colour_diff", r->maxColourDiff}};
    return j;
}

int runStability(const StabilityCliOptions& o) {
    if (o.list) {
        listCases();
        return 0;
    }
    std::vector<const Case*> selected;
    if (o.caseName == "all") {
        for (const Case& c : cases()) selected.push_back(&c);
    } else if (const Case* c = findCase(o.caseName)) {
        selected.push_back(c);
    } else {
        throw CLI::ValidationError("--case", "no case '" + o.caseName + "' (octbench stability --list)");
    }
    const Device device = resolveDevice(parseDevice(o.device));
    if (device == Device::Gpu && o.precision == "double")
        throw CLI::ValidationError("--precision", "the GPU kernels trace float rays: use float or both");
    RunOptions ro;
    ro.floatRays = o.precision != "double";
    ro.doubleRays = o.precision != "float";
    std::unique_ptr<SessionRenderer> gpu;
    if (device == Device::Gpu) ro.device = (gpu = std::make_unique<SessionRenderer>(Device::Gpu)).get();

    const bool explicitCase = o.caseName != "all";
    std::printf("stability: %zu case(s) on the %s, %s rays, exact renderers:", selected.size(),
                device == Device::Gpu ? "CPU and through the GPU kernels" : "CPU",
                o.precision == "both" ? "float and double" : o.precision.c_str());
    for (RendererKind k : kAllRenderers)
        if (isExact(k) && !needsOracleHints(k)) std::printf(" %s", rendererName(k));
    std::printf("\n");

    nlohmann::json out{{"command", "stability"}, {"device", deviceName(device)}, {"precision", o.precision},
                       {"provenance", provenanceJson()}};
    out["cases"] = nlohmann::json::array();
    int passed = 0, failed = 0, skipped = 0, knownFailed = 0, knownSkipped = 0;
    long long rays = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (const Case* c : selected) {
        if (c->knownFailure && !o.includeKnown && !explicitCase) {
            ++knownSkipped;
            std::printf("KNOWN %-36s not run (--include-known): %s\n", c->name, c->knownFailure);
            out["cases"].push_back(caseJson(*c, nullptr));
            continue;
        }
        const auto c0 = std::chrono::steady_clock::now();
        CaseResult r = runCase(*c, ro);
        if (gpu) gpu->endCase();
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count();
        rays += r.rays;
        const char* verdict = r.rays == 0 ? "SKIP" : r.pass() ? "PASS" : "FAIL";
        if (r.rays == 0) {
            ++skipped;
        } else if (c->knownFailure && !explicitCase) {
            r.pass() ? ++passed : ++knownFailed;
        } else {
            r.pass() ? ++passed : ++failed;
        }
        std::printf("%s  %-36s %6d rays  %-36s %5.1f s%s  %s\n", verdict, c->name, r.rays, errorColumn(r).c_str(), s,
                    deviceColumn(r).c_str(), c->checks);
        if (r.rays == 0) std::printf("      no rays in %s precision\n", o.precision.c_str());
        if (c->knownFailure)
            std::printf("      known failure (%s): %s%s\n", explicitCase ? "named by --case: counted" : "not counted",
                        c->knownFailure, r.pass() && r.rays ? "; it passes now: promote it" : "");
        for (std::size_t i = 0; i < r.failures.size() && i < 4; ++i) std::printf("      %s\n", r.failures[i].c_str());
        if (r.failureCount > 4) std::printf("      ... %llu failures in all\n", (unsigned long long)r.failureCount);
        nlohmann::json j = caseJson(*c, &r);
        j["seconds"] = s;
        out["cases"].push_back(std::move(j));
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (gpu && !gpu->deviceLabel().empty()) out["gpu"] = gpu->deviceLabel();
    out["summary"] = {{"passed", passed}, {"failed", failed}, {"skipped", skipped}, {"known_failed", knownFailed},
                      {"known_not_run", knownSkipped}, {"rays", rays}, {"seconds", wall}};
    std::printf("stability: %d passed, %d failed, %d skipped (no rays in this precision), %d known failures (%d run, "
                "not counted), %lld rays, %.1f s%s\n",
                passed, failed, skipped, knownFailed + knownSkipped, knownFailed, rays, wall,
                gpu && !gpu->deviceLabel().empty() ? (", GPU " + gpu->deviceLabel()).c_str() : "");
    if (!o.json.empty()) writeJson(o.json, out);
    return failed == 0 ? 0 : kExitFailed;
}

}  // namespace

Command addStabilityCommand(CLI::App& app) {
    auto o = std::make_shared<StabilityCliOptions>();
    auto* c = app.add_subcommand(
        "stability",
        "Run the stiff and extreme cases (issue #12) through every exact renderer against the brute-force "
        "ground truth");
    c->footer(
        "Each ray: the renderer terminates (no iteration-cap hit), its colour is finite, all exact renderers agree "
        "bit for bit (CPU), and hit/miss and depth match the brute-force caster within the case's tolerance "
        "(disagreements on ill-conditioned rays excused). --device gpu adds the same rays through the GPU kernels "
        "(float rays; hit/miss against the caster and against the CPU per renderer).\n"
        "Known failures are listed, not run, unless --include-known (then run and reported, not counted) or named "
        "by --case (run and counted).\n"
        "Exit status: 0 every case run passed; 5 a case failed (a job the GPU cannot run fails its case); 1 an "
        "error (e.g. --json not writable); 105 a bad option value (an unknown --case, --device gpu without a "
        "usable GPU, --device gpu with --precision double).");
    addDeviceOption(c, o->device);
    c->add_option("--case", o->caseName, "a case name (--list) or all; a known failure named here is run and counted")
        ->capture_default_str();
    c->add_flag("--list", o->list, "list the cases: name, what each checks, tolerance, known failures");
    c->add_option("--precision", o->precision, "CPU rays: float, double or both (the GPU traces float rays)")
        ->check(CLI::IsMember({"float", "double", "both"}))
        ->capture_default_str();
    c->add_flag("--include-known", o->includeKnown, "also run the known failures (reported, not counted)");
    c->add_option("--json", o->json, "write every case's result and the provenance block to this JSON file");
    return {c, [o] { return runStability(*o); }};
}

}  // namespace oct
