// The event probe (issue 31 item 1): chosen pixels' rays traced alone, one
// thread per block, with the SM's clock64 stamped at every event the
// renderer's own code reaches (the observer hooks of core/render.h). Plain
// data shared by the kernel (gpu/probe.cuh) and the host
// (harness/gpu/gpu_render.cpp, `octbench probe`); no CUDA.
//
// Kinds, in a ray's order: A the kernel's entry (twice, back to back: the
// probe's own cost per stamp), B the ray's setup done (camera ray, box and
// grid set-up), n an inner node's test, m / M a leaf test that excludes /
// admits the isovalue, E / N a cell whose corners exclude / hold it (after
// its corners were read), e a cell a mask stepped over unread, t / T a
// holding cell's exact test done (its cubic solved) without / with a
// crossing, H / X the ray
// finished with / without a hit (the crossing's shading lies before H).
// A stamp's cycles are those since the previous stamp: what it took to get
// from the last decision to this one.
#pragma once

#include <cstdint>
#include <vector>

namespace oct {

struct ProbeStamp {
    uint64_t clock;  // clock64 of the SM the ray ran on
    uint32_t kind;   // one of the characters above
    uint32_t pad;
};
static_assert(sizeof(ProbeStamp) == 16, "the kernel writes this layout");

// Stamps kept per ray; a ray with more records only their count.
constexpr int kMaxProbeStamps = 8192;

// One probed ray as the host gets it back: its pixel, its stamps in order
// (the first kMaxProbeStamps) and how many it made.
struct ProbedRay {
    int x = 0, y = 0;
    int stampCount = 0;
    std::vector<ProbeStamp> stamps;
};

}  // namespace oct
