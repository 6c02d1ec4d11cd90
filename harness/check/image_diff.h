// Per-pixel comparison of two renders of the same frame, e.g. GPU against
// CPU. The GPU contracts a*b+c into FMAs where the CPU build does not, so
// the images are close, not identical; the agreement criterion (hit/miss on
// at least 99.99% of pixels, colour within 1/255) is checked here, never by
// eye (STYLE.md, golden images). Host only; no CUDA.
#pragma once

#include "harness/cpu/cpu_render.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace oct {

struct ImageDiff {
    uint64_t pixels = 0;
    uint64_t hitMismatches = 0;     // alpha > 0 in one image, 0 in the other
    uint64_t colourMismatches = 0;  // both hit or both miss, some channel differs by more than the tolerance
    double maxColourDiff = 0;       // largest channel difference over the pixels that agree on hit/miss
    float tolerance = 1.0f / 255.0f;

    double hitAgreement() const { return pixels ? 1.0 - double(hitMismatches) / double(pixels) : 1.0; }
    // The criterion: hit/miss agrees on >= minHitAgreement of the
    // pixels, and at most maxColourMismatchFraction of them differ in colour.
    bool passes(double minHitAgreement = 0.9999, double maxColourMismatchFraction = 0.0) const {
        return hitAgreement() >= minHitAgreement &&
               double(colourMismatches) <= maxColourMismatchFraction * double(pixels);
    }
};

inline ImageDiff compareImages(const Frame& a, const Frame& b, float tolerance = 1.0f / 255.0f) {
    if (a.width != b.width || a.height != b.height || a.rgba.size() != b.rgba.size())
        throw std::invalid_argument("compareImages: images differ in size");
    ImageDiff d;
    d.tolerance = tolerance;
    d.pixels = uint64_t(a.width) * uint64_t(a.height);
    for (uint64_t i = 0; i < d.pixels; ++i) {
        const float* p = &a.rgba[4 * i];
        const float* q = &b.rgba[4 * i];
        if ((p[3] > 0.0f) != (q[3] > 0.0f)) {
            ++d.hitMismatches;
            continue;
        }
        double worst = 0;
        for (int c = 0; c < 4; ++c) worst = std::max(worst, std::fabs(double(p[c]) - double(q[c])));
        d.maxColourDiff = std::max(d.maxColourDiff, worst);
        if (worst > double(tolerance)) ++d.colourMismatches;
    }
    return d;
}

}  // namespace oct
