// Image error against ground truth (issue #12, "Error against run time"):
// the metrics `octbench error` reports per configuration, as pure functions
// of two frames rendered with recordHits (harness/cpu/cpu_render.h), so that
// tests can pin them down on synthetic images.
//
// Over all pixels: the share whose hit/miss differs. Over the pixels that
// both images hit: the colour error (RMSE over their R, G and B values, and
// the largest absolute difference of one channel) and the hit-depth error
// (distance between the two first shaded points, in cells: mean, median and
// max; the mean and max are dominated by pixels where one image found a
// surface the other missed in front of a later one, the median by how
// precisely a surface both see is placed).
// Misses are counted by the first metric only, so a renderer that loses a
// pixel does not also pay for it in colour.
#pragma once

#include "harness/cpu/cpu_render.h"
#include "io/volume_io.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <vector>

namespace oct {

struct ErrorMetrics {
    uint64_t pixels = 0, truthHits = 0, hits = 0, hitMissDiffer = 0, bothHit = 0;
    double colourSquares = 0, colourMax = 0;  // over bothHit pixels x 3 channels
    double depthSum = 0, depthMax = 0;        // over bothHit pixels, cells
    std::vector<double> depthErrors;          // each bothHit pixel's, for the median

    // Adds the comparison of `f` with `truth` (same size, both recordHits);
    // throws std::invalid_argument otherwise. Accumulates, so several angles
    // add up to one row.
    void add(const Frame& f, const Frame& truth);

    double hitMissShare() const { return pixels ? double(hitMissDiffer) / double(pixels) : 0.0; }
    double colourRmse() const;
    double depthMean() const { return bothHit ? depthSum / double(bothHit) : 0.0; }
    double depthMedian() const;  // the mean of the middle two for an even count
};

// The check of ground truth against the independent brute-force caster
// (truth/ground_truth.h) on a lattice of about `wanted` pixels of `truth`
// (rendered with recordHits at settings `s` from volume `hv`).
//
// Conditioning, the criterion of tests/ground_truth_test.cpp: a pixel whose
// hit/miss differs, or whose hit points differ by more than `tolerance`
// cells (1e-9 for a double truth, 2e-3 for float), is re-cast by the caster
// with the ray origin moved by +-`eps` cells along each axis (1e-9 double,
// 1e-4 float: the rounding of the renderer's positions). It is
// ill-conditioned when that flips the caster's hit/miss, or moves its hit by
// at least (difference - tolerance): the true answer itself is not defined
// to better than the difference there (tangent rays, near-plateau cells).
// Both kinds are counted and their largest differences reported apart;
// none is dropped.
struct TruthCheck {
    int pixels = 0, hitMissDiffer = 0, bothHit = 0;
    double maxDepthDiff = 0;  // cells, over every pixel both hit
    double tolerance = 0, eps = 0;  // cells: the conditioning criterion above
    int hitMissIllConditioned = 0;  // of hitMissDiffer
    int depthOverTolerance = 0, depthIllConditioned = 0;  // pixels both hit
    double maxDepthDiffWellConditioned = 0, maxDepthDiffIllConditioned = 0;  // cells
    double seconds = 0;
};
TruthCheck checkTruth(const HostVolume& hv, const Frame& truth, const FrameSettings& s, int wanted);
// Its record in octbench error's JSON (`truth_checks`).
nlohmann::json truthCheckJson(const TruthCheck& c);

}  // namespace oct
