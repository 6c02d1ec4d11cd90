// `--renderer auto`: the calibration (harness/auto/auto_select.h).
#include "harness/auto/auto_select.h"

#include "harness/record/results.h"
#include "harness/session.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace oct {

std::vector<RendererKind> autoRenderers() {
    std::vector<RendererKind> out;
    for (RendererKind k : kAllRenderers)
        if (isExact(k) && !needsOracleHints(k)) out.push_back(k);
    return out;
}

std::vector<bool> autoCellMasks(RendererKind k) {
    if (usesCellMasks(k) && !needsCellMasks(k)) return {false, true};
    return {false};
}

std::string candidateName(const AutoCandidate& c) {
    return std::string(rendererName(c.kind)) + (c.cellMasks ? "+masks" : "") +
           (c.beam > 0 ? "+beam" + std::to_string(c.beam) : "");
}

std::vector<float> autoAngles(float startDeg, int frames) {
    std::vector<float> out;
    for (int i = 0; i < frames; ++i) out.push_back(startDeg + 360.0f * (float(i) + 0.5f) / float(frames));
    return out;
}

void autoFrameSize(Device device, int w, int h, int& cw, int& ch) {
    cw = w, ch = h;
    const double pixels = double(w) * double(h);
    if (device == Device::Gpu || pixels <= kAutoCpuMaxPixels) return;
    // Scale both sides by the same factor, rounding down, so the budget holds.
    const double f = std::sqrt(double(kAutoCpuMaxPixels) / pixels);
    cw = std::max(1, int(std::floor(w * f)));
    ch = std::max(1, int(std::floor(h * f)));
}

std::size_t fastestCandidate(const std::vector<AutoCandidate>& c) {
    if (c.empty()) throw std::logic_error("auto: no candidates");
    std::size_t best = 0;
    for (std::size_t i = 1; i < c.size(); ++i)
        if (c[i].meanMs < c[best].meanMs) best = i;  // strict: the first one keeps a tie
    return best;
}

std::string AutoChoice::reason() const {
    char b[256];
    std::snprintf(b, sizeof b, "fastest of %zu candidates over %d frames on %s (mean frame time, %dx%d)",
                  candidates.size(), frames(), deviceName(device), width, height);
    std::string r = b;
    // The runner-up says how close the call was.
    std::size_t second = candidates.size();
    for (std::size_t i = 0; i < candidates.size(); ++i)
        if (i != chosen && (second == candidates.size() || candidates[i].meanMs < candidates[second].meanMs))
            second = i;
    if (second < candidates.size() && best().meanMs > 0) {
        const AutoCandidate& s = candidates[second];
        std::snprintf(b, sizeof b, "; runner-up %s L%d %.1f%% slower", candidateName(s).c_str(), s.levels,
                      100.0 * (s.meanMs / best().meanMs - 1.0));
        r += b;
    }
    return r;
}

// The candidates' frames through one Session per prepared volume (one upload
// on the GPU, shared by its renderers): the angles as one orbit, its step
// 360 / frames degrees from the first angle (autoAngles).
CandidateTimer deviceTimer(const AutoSettings& a) {
    struct State {
        const PreparedVolume* pv = nullptr;
        std::unique_ptr<Session> session;
    };
    auto state = std::make_shared<State>();
    return [state, a](const PreparedVolume& pv, RendererKind kind, const FrameSettings& s,
                      const std::vector<float>& angles) {
        RunSpec run;
        run.renderer = kind;
        run.macroLevels = pv.layout().macroLevels;
        run.params = s.render;
        run.width = s.width;
        run.height = s.height;
        run.camera = s.camera;
        run.camera.angleDeg = angles.empty() ? s.camera.angleDeg : angles[0];
        run.kernel = s.kernel;
        run.placement = a.placement;
        run.launch = s.launch;
        run.protocol.frames = int(angles.size());
        run.protocol.stepDeg = run.protocol.frames > 0 ? 360.0f / float(run.protocol.frames) : 0.0f;
        if (state->pv != &pv) {
            state->session.reset();  // one scene on the device at a time
            CpuOptions cpu;
            cpu.threads = s.threads;
            state->session = Session::open(a.device, pv, run, cpu);
            state->pv = &pv;
        }
        return state->session->orbit(run).frameMs;
    };
}

AutoChoice calibrate(std::shared_ptr<const HostVolume> volume, const FrameSettings& s, const AutoSettings& a) {
    return calibrate(std::move(volume), s, a, deviceTimer(a));
}

AutoChoice calibrate(std::shared_ptr<const HostVolume> volume, const FrameSettings& s, const AutoSettings& a,
                     const CandidateTimer& timer) {
    if (a.frames < 1) throw std::invalid_argument("auto: at least one calibration frame is needed");
    std::vector<int> levels = a.levels;
    if (levels.empty())
        for (int L = kMinMacroLevels; L <= kMaxMacroLevels; ++L) levels.push_back(L);
    struct Config {
        RendererKind kind;
        bool masks;
        int beam;
    };
    std::vector<int> beams{s.launch.beam};
    if (a.chooseBeam && s.launch.beam > 0) beams = {0, s.launch.beam};
    std::vector<Config> configs;  // registry order, masks off before on, the beam off before on
    for (RendererKind k : autoRenderers())
        for (bool m : autoCellMasks(k))
            for (int b : beams) configs.push_back({k, m, b});
    const auto start = std::chrono::steady_clock::now();

    AutoChoice c;
    c.device = a.device == Device::Gpu ? Device::Gpu : Device::Cpu;
    autoFrameSize(c.device, s.width, s.height, c.width, c.height);
    c.angles = autoAngles(s.camera.angleDeg, a.frames);
    FrameSettings f = s;
    f.width = c.width;
    f.height = c.height;
    f.recordHits = false;

    // Candidates in registry order, then L; the loops run L outermost so each
    // tree is built (and on the GPU uploaded) once.
    c.candidates.resize(configs.size() * levels.size());
    std::vector<std::unique_ptr<PreparedVolume>> prepared(levels.size());
    for (std::size_t li = 0; li < levels.size(); ++li) {
        prepared[li] = PreparedVolume::create(volume, levels[li]);
        for (std::size_t ki = 0; ki < configs.size(); ++ki) {
            AutoCandidate& cand = c.candidates[ki * levels.size() + li];
            cand.kind = configs[ki].kind;
            cand.cellMasks = configs[ki].masks;
            cand.levels = levels[li];
            cand.beam = configs[ki].beam;
            f.render.cellMasks = cand.cellMasks;
            f.launch.beam = cand.beam;
            cand.frameMs = timer(*prepared[li], cand.kind, f, c.angles);
            if (cand.frameMs.size() != c.angles.size())
                throw std::runtime_error("auto: " + candidateName(cand) + " L" +
                                         std::to_string(levels[li]) + " returned " +
                                         std::to_string(cand.frameMs.size()) + " frame times, expected " +
                                         std::to_string(c.angles.size()));
            // 1000 / avgFps: the statistic the FPS protocol reports.
            const FpsStats st = fpsStats(cand.frameMs, double(f.width) * double(f.height));
            cand.meanMs = st.totalMs / double(st.frames);
        }
    }
    c.chosen = fastestCandidate(c.candidates);
    for (std::size_t li = 0; li < levels.size(); ++li)
        if (levels[li] == c.levels()) c.prepared = std::move(prepared[li]);
    c.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return c;
}

void printAutoTable(const AutoChoice& c, std::FILE* out) {
    std::fprintf(out, "auto: calibrating %zu candidates, %d frames each at %dx%d on %s (%.1f s)\n",
                 c.candidates.size(), c.frames(), c.width, c.height, deviceName(c.device), c.seconds);
    std::fprintf(out, "  %-22s %2s %10s  %s\n", "renderer", "L", "mean_ms", "frame_ms");
    for (std::size_t i = 0; i < c.candidates.size(); ++i) {
        const AutoCandidate& a = c.candidates[i];
        std::string frames;
        for (double ms : a.frameMs) {
            char b[32];
            std::snprintf(b, sizeof b, "%s%.3f", frames.empty() ? "" : " ", ms);
            frames += b;
        }
        std::fprintf(out, "  %-22s %2d %10.3f  %s%s\n", candidateName(a).c_str(), a.levels, a.meanMs, frames.c_str(),
                     i == c.chosen ? "  <- chosen" : "");
    }
    std::fprintf(out, "auto: chose %s with %d-level macro cells: %s\n", candidateName(c.best()).c_str(), c.levels(),
                 c.reason().c_str());
    std::fflush(out);
}

nlohmann::json autoJson(const AutoChoice& c) {
    nlohmann::json cands = nlohmann::json::array();
    for (const AutoCandidate& a : c.candidates)
        cands.push_back({{"renderer", rendererName(a.kind)},
                         {"cell_masks", readsCellMasks(a.kind, a.cellMasks) ? "on" : "off"},
                         {"macro_levels", a.levels},
                         {"beam", a.beam},
                         {"frame_ms", a.frameMs},
                         {"mean_ms", a.meanMs}});
    return {{"device", deviceName(c.device)},
            {"frames", c.frames()},
            {"angles", c.angles},
            {"width", c.width},
            {"height", c.height},
            {"score", "mean frame time, lowest wins, ties to the earlier candidate"},
            {"candidates", cands},
            {"chosen_renderer", rendererName(c.kind())},
            {"chosen_cell_masks", readsCellMasks(c.kind(), c.cellMasks()) ? "on" : "off"},
            {"chosen_macro_levels", c.levels()},
            {"chosen_beam", c.beam()},
            {"reason", c.reason()},
            {"seconds", c.seconds}};
}

std::string autoTimesToken(const AutoChoice& c) {
    std::string t;
    for (const AutoCandidate& a : c.candidates) {
        char b[64];
        std::snprintf(b, sizeof b, "%s%s:%d:%.4g", t.empty() ? "" : ",", candidateName(a).c_str(), a.levels, a.meanMs);
        t += b;
    }
    return t;
}

}  // namespace oct
