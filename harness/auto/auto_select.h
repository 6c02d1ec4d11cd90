// `--renderer auto` (issue 10): a short calibration that picks, per scene,
// the exact renderer and macro-cell size expected to be fastest on the
// device that will render it, and says what it chose and why. Used by
// `octbench render` and octbench-bench.
//
// Candidates: every exact renderer of the registry (variants/variants.h
// isExact(); the oracle needs an untimed reference pre-pass, so it is left
// out), each without occupancy masks and, where it reads them, with them
// (core/cell_mask.h; dda never does, wide always does: one candidate each;
// the masks' build is untimed, like the tree's) x every candidate macro-cell
// size L (2..5 unless restricted); and where the frame's launch has a beam
// (core/beam.h, --beam N) and AutoSettings::chooseBeam, each of those with
// and without it (its pre-pass costs more than it saves at 512², and saves
// more at 2048²: results/nvidia-h100-80gb-hbm3/beam/). Each
// candidate renders `frames` frames spread evenly over the orbit, half a
// step past the requested angle (8 frames: +22.5, 67.5, ..., 337.5 degrees;
// 4 would be +45, 135, 225, 315), so that no frame is an axis-aligned view,
// where rays run along one axis and cross one plane per cell: the dda's best
// case, which the old +0/90/180/270 schedule sampled exclusively and so
// chose dda on stent and tooth (H100, results/nvidia-h100-80gb-hbm3/spec/) where
// reference was 16% and 7% faster over the orbit:
//   gpu  at the requested image size, through GpuSession::orbit (the
//        thesis' FPS protocol, CUDA-event frame times, warm-up untimed);
//   cpu  at a reduced size: the requested one scaled down, aspect kept, to
//        at most kAutoCpuMaxPixels (128x128) pixels, never up, so that the
//        whole calibration (6 renderers x 4 L x 8 frames) takes seconds.
// A candidate's score is its mean frame time, the statistic the FPS
// protocol reports (frames / total time); the lowest score wins,
// and a tie goes to the earlier candidate (registry order, then smaller L),
// so the choice is a deterministic function of the measured times.
#pragma once

#include "harness/backend.h"
#include "harness/cpu/cpu_render.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace oct {

constexpr int kDefaultAutoFrames = 8;
constexpr int kAutoCpuMaxPixels = 128 * 128;

struct AutoCandidate {
    RendererKind kind{};
    bool cellMasks = false;  // RenderParams::cellMasks (wide: false, its masks are its own)
    int levels = 0;
    int beam = 0;  // LaunchConfig::beam: 0, or the frame's beam tile
    std::vector<double> frameMs;  // one per calibration angle, in order
    double meanMs = 0;            // the score
};

struct AutoSettings {
    std::vector<int> levels;  // candidate macro-cell sizes; empty = 2..5
    int frames = kDefaultAutoFrames;
    Device device = Device::Cpu;  // resolved: Cpu or Gpu
    Placement placement{};        // GPU only
    // With the frame's beam N > 0: every candidate also without it, the
    // choice saying which (render); false keeps the frame's beam on every
    // candidate (octbench-bench, where the beam is the case's axis).
    bool chooseBeam = false;
};

struct AutoChoice {
    Device device = Device::Cpu;
    int width = 0, height = 0;  // the calibration frames' size
    std::vector<float> angles;  // degrees, one per frame
    std::vector<AutoCandidate> candidates;  // registry order, masks off before on, then L ascending
    std::size_t chosen = 0;                 // index into candidates
    double seconds = 0;                     // wall time of the calibration
    // The chosen L's prepared volume, ready to render.
    std::unique_ptr<PreparedVolume> prepared;

    const AutoCandidate& best() const { return candidates[chosen]; }
    RendererKind kind() const { return best().kind; }
    bool cellMasks() const { return best().cellMasks; }
    int levels() const { return best().levels; }
    int beam() const { return best().beam; }
    int frames() const { return int(angles.size()); }
    // "fastest of 24 candidates over 8 frames on gpu (mean frame time, ...)".
    std::string reason() const;
};

// The candidate renderers: exact ones, registry order, without the oracle.
std::vector<RendererKind> autoRenderers();
// The mask settings auto tries for renderer k: off, and on where k reads
// masks and does not always read them.
std::vector<bool> autoCellMasks(RendererKind k);
// "reference", "reference+masks", "reference+beam8": a candidate's name in tables and tokens.
std::string candidateName(const AutoCandidate& c);
// `frames` angles spread evenly over 360 degrees, the first half a step
// (180 / frames degrees) past `startDeg`.
std::vector<float> autoAngles(float startDeg, int frames);
// The calibration image size for a requested w x h (see the header comment).
void autoFrameSize(Device device, int w, int h, int& cw, int& ch);
// The index of the lowest mean; the first one on a tie. Candidates must
// not be empty.
std::size_t fastestCandidate(const std::vector<AutoCandidate>& c);

// Times `kind` on `pv` at each angle of `angles` with the rest of `s`
// (its size already the calibration size): milliseconds per frame.
using CandidateTimer = std::function<std::vector<double>(const PreparedVolume& pv, RendererKind kind,
                                                         const FrameSettings& s, const std::vector<float>& angles)>;
// The timer of a device: cpu (PreparedVolume::renderCpu per angle) or gpu
// (one GpuSession per prepared volume; throws GpuError when it cannot open).
CandidateTimer deviceTimer(const AutoSettings& a);

// Runs the calibration with the device's timer; `s` is the requested frame
// (size, start angle, iso, ...). Throws GpuError on the GPU as
// GpuSession::open does, InputError as PreparedVolume::create does.
AutoChoice calibrate(std::shared_ptr<const HostVolume> volume, const FrameSettings& s, const AutoSettings& a);
// The same with any timer (tests).
AutoChoice calibrate(std::shared_ptr<const HostVolume> volume, const FrameSettings& s, const AutoSettings& a,
                     const CandidateTimer& timer);

// The table (renderer, masks, L, mean ms, frame times) and the choice with its reason.
void printAutoTable(const AutoChoice& c, std::FILE* out);
// The stats JSON "auto" block: device, frames, angles, width, height,
// score, candidates [{renderer, cell_masks, macro_levels, beam, frame_ms,
// mean_ms}], chosen_renderer, chosen_cell_masks, chosen_macro_levels,
// chosen_beam, reason, seconds.
nlohmann::json autoJson(const AutoChoice& c);
// "dda:2:1.234,reference:2:0.987,reference+masks:2:0.954,...": the
// candidates' means in one whitespace-free token (octbench-bench's label).
std::string autoTimesToken(const AutoChoice& c);

}  // namespace oct
