// Ray-by-ray equivalence of every renderer with the reference: the sequence
// of non-empty macro cells each ray enters, and its colour, on seeded random
// and adversarial rays (issue: axis-parallel with +-0, nearly parallel to
// mid-planes, through node centres, edges and corners, origins inside, on
// faces and far away, grazing the box).
#pragma once

#include "harness/cpu/cpu_render.h"
#include "harness/session.h"

#include <functional>
#include <string>
#include <vector>

namespace oct {

enum class RayFamily : uint8_t {
    Random,          // origin around the volume, target inside it
    AxisParallel,    // +-e_axis with 0.0 / -0.0 in the other components
    NearlyParallel,  // other components 1e-7 .. 1e-3
    LatticePoints,   // through node centres, edge midpoints and corners
    InsideOrigin,    // origin inside the data, also exactly on lattice points
    FaceOrigin,      // origin exactly on a face of the data box
    FarOrigin,       // origin 10^4 volume radii away
    Grazing,         // aimed at points on the box surface, nearly tangent
    kCount
};
const char* rayFamilyName(RayFamily f);

// Ray number i of a seeded sequence (deterministic per i, so any thread
// split gives the same rays); families cycle with i.
Ray<float> verificationRay(const PreparedVolume& pv, uint64_t seed, uint64_t i);

struct VariantReport {
    RendererKind kind;
    uint64_t sequenceMismatches = 0;  // holding-cell or macro-cell sequence differs from the reference
    uint64_t colorMismatches = 0;     // RGBA differs bit-wise
    uint64_t capHits = 0;
    double seconds = 0;               // tracing time of this renderer
};

struct VerifyReport {
    uint64_t rays = 0;
    uint64_t hitRays = 0;            // rays the reference saw a surface on
    uint64_t macroCellsEntered = 0;  // by the reference, summed
    std::vector<VariantReport> variants;
    std::vector<std::string> examples;  // the first few mismatches, described

    bool clean() const;
};

struct VerifyOptions {
    uint64_t rays = 100000;
    uint64_t seed = 1;
    RenderParams params;
    std::vector<RendererKind> kinds;  // compared with the reference; empty = all
    int threads = 0;
    std::function<void(uint64_t done, uint64_t total)> progress;  // optional
};

// The rays come from pv (its box, cells and tree), and every renderer traces
// them through `session` (Session::trace: a CPU session of pv), one run per
// renderer, each prepared once (a refused one throws std::invalid_argument).
VerifyReport verifyRays(Session& session, const PreparedVolume& pv, const VerifyOptions& o);
// The same through a CPU session of pv opened here.
VerifyReport verifyRays(const PreparedVolume& pv, const VerifyOptions& o);

}  // namespace oct
