// What `octbench probe` reports (issue 31 item 1): a probed ray's stamps
// (gpu/probe.h) turned into its events with their cycles, and per event
// kind over all the rays the count, median, p90 and mean cycles, the
// slowest ray's breakdown and the means as analysis/warp_model.py's costs.
// Plain host code: the CPU tests check it on stamps made by hand.
#pragma once

#include "gpu/probe.h"

#include <nlohmann/json.hpp>

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace oct {

// One ray's events: (kind, cycles since the previous stamp less the probe's
// own cost per stamp, the difference of its two entry stamps; at least 0),
// in order, from the setup on (the entry stamps are not events).
struct ProbeEvents {
    int x = 0, y = 0;
    double overhead = 0, total = 0;
    std::vector<std::pair<char, double>> events;
    std::string kinds() const;  // the events' kinds as a string, e.g. "BmMNtX"
};
// Throws std::runtime_error for a ray with more events than the probe keeps
// (kMaxProbeStamps) or without its two entry stamps and an end.
ProbeEvents probeEvents(const ProbedRay& r);

struct ProbeKindStats {
    std::size_t count = 0;
    double median = 0, p90 = 0, mean = 0;
};

struct ProbeReport {
    std::map<char, ProbeKindStats> kinds;
    double overhead = 0;  // mean cycles per stamp subtracted
    ProbeEvents slowest;  // the ray of the most cycles
    // Analysis/warp_model.py's --costs, in cycles, from the means: leaf (m),
    // enter (M - m), node (n), cell (E), exact (N + t - E), search (T - t),
    // skip (e), ray (B + H).
    std::string warpModelCosts;
    std::vector<ProbeEvents> rays;
};
// Throws std::runtime_error for no rays, or as probeEvents.
ProbeReport summariseProbe(const std::vector<ProbedRay>& rays);

// The probe's warps traced together (probeRays' `together`): rays 32j ..
// 32j + 31 are warp j's lanes, each with its entry stamps and its end only.
// A warp's cycles run from its first lane's entry to its last lane's end.
// Throws std::runtime_error when the rays are not whole warps or a lane's
// stamps are not A A and an end.
std::vector<double> warpsTogetherCycles(const std::vector<ProbedRay>& lanes);

// The kinds in a ray's order and their names ("setup", "node", ...).
constexpr const char* kProbeKinds = "BnmMEeNtTHX";
const char* probeKindName(char kind);

// The report as JSON: stamp_overhead_cycles, kinds {K: name, count, median,
// p90, mean}, slowest {x, y, cycles, events, by_kind {K: count, cycles}},
// warp_model_costs, rays [{x, y, cycles, events}].
nlohmann::json probeReportJson(const ProbeReport& r);

}  // namespace oct
