#include "harness/record/probe_report.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

namespace oct {

std::string ProbeEvents::kinds() const {
    std::string s;
    for (const auto& e : events) s += e.first;
    return s;
}

ProbeEvents probeEvents(const ProbedRay& r) {
    const std::string at = "pixel " + std::to_string(r.x) + "," + std::to_string(r.y);
    if (r.stampCount > kMaxProbeStamps)
        throw std::runtime_error(at + ": " + std::to_string(r.stampCount) + " events, more than the probe keeps (" +
                                 std::to_string(kMaxProbeStamps) + ")");
    // A ray that misses the box has only its entry stamps and its end: A A X.
    if (r.stamps.size() < 3 || r.stamps[0].kind != 'A' || r.stamps[1].kind != 'A')
        throw std::runtime_error(at + ": malformed stamps (no two entry stamps and an end)");
    ProbeEvents e;
    e.x = r.x, e.y = r.y;
    e.overhead = double(r.stamps[1].clock - r.stamps[0].clock);
    for (std::size_t i = 2; i < r.stamps.size(); ++i) {
        const double c = std::max(0.0, double(r.stamps[i].clock - r.stamps[i - 1].clock) - e.overhead);
        e.events.push_back({char(r.stamps[i].kind), c});
        e.total += c;
    }
    return e;
}

namespace {

// The q-quantile by the nearest rank of the sorted values (0 for none).
double quantile(std::vector<double> v, double q) {
    if (v.empty()) return 0;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, std::size_t(q * double(v.size() - 1) + 0.5))];
}

}  // namespace

const char* probeKindName(char k) {
    switch (k) {
    case 'B': return "setup";
    case 'n': return "node";
    case 'm': return "leaf empty";
    case 'M': return "leaf non-empty";
    case 'E': return "cell empty";
    case 'e': return "cell masked";
    case 'N': return "cell holds";
    case 't': return "exact test, no crossing";
    case 'T': return "exact test, crossing";
    case 'H': return "shading and finish (opaque: after the root's refinement)";
    case 'X': return "finish, no hit";
    default: return "?";
    }
}

ProbeReport summariseProbe(const std::vector<ProbedRay>& rays) {
    if (rays.empty()) throw std::runtime_error("no probed rays");
    ProbeReport r;
    std::map<char, std::vector<double>> cycles;
    for (const ProbedRay& ray : rays) {
        r.rays.push_back(probeEvents(ray));
        r.overhead += r.rays.back().overhead / double(rays.size());
        for (const auto& [k, c] : r.rays.back().events) cycles[k].push_back(c);
    }
    for (const auto& [k, v] : cycles) {
        double sum = 0;
        for (double c : v) sum += c;
        r.kinds[k] = {v.size(), quantile(v, 0.5), quantile(v, 0.9), sum / double(v.size())};
    }
    r.slowest = *std::max_element(r.rays.begin(), r.rays.end(),
                                  [](const ProbeEvents& a, const ProbeEvents& b) { return a.total < b.total; });
    auto mean = [&](char k) { return r.kinds.count(k) ? r.kinds[k].mean : 0.0; };
    const double e = mean('E');
    char costs[512];
    std::snprintf(costs, sizeof costs,
                  "leaf=%.0f,enter=%.0f,node=%.0f,cell=%.0f,exact=%.0f,search=%.0f,skip=%.0f,ray=%.0f", mean('m'),
                  std::max(0.0, mean('M') - mean('m')), mean('n'), e, std::max(0.0, mean('N') + mean('t') - e),
                  std::max(0.0, mean('T') - mean('t')), mean('e'), mean('B') + mean('H'));
    r.warpModelCosts = costs;
    return r;
}

std::vector<double> warpsTogetherCycles(const std::vector<ProbedRay>& lanes) {
    if (lanes.size() % 32 != 0)
        throw std::runtime_error("warps together: " + std::to_string(lanes.size()) + " rays are no whole warps");
    std::vector<double> out;
    for (std::size_t w = 0; w < lanes.size(); w += 32) {
        uint64_t first = ~uint64_t(0), last = 0;
        for (std::size_t i = w; i < w + 32; ++i) {
            const ProbedRay& r = lanes[i];
            if (r.stamps.size() != 3 || r.stamps[0].kind != 'A' || r.stamps[1].kind != 'A' ||
                (r.stamps[2].kind != 'H' && r.stamps[2].kind != 'X'))
                throw std::runtime_error("warps together: pixel " + std::to_string(r.x) + "," + std::to_string(r.y) +
                                         ": expected its entry stamps and its end (A A H or X)");
            first = std::min(first, r.stamps[0].clock);
            last = std::max(last, r.stamps[2].clock);
        }
        out.push_back(double(last - first));
    }
    return out;
}

nlohmann::json probeReportJson(const ProbeReport& r) {
    nlohmann::json kinds = nlohmann::json::object(), by = nlohmann::json::object(), rays = nlohmann::json::array();
    for (const auto& [k, s] : r.kinds)
        kinds[std::string(1, k)] = {{"name", probeKindName(k)}, {"count", s.count}, {"median", s.median},
                                    {"p90", s.p90}, {"mean", s.mean}};
    std::map<char, std::pair<int, double>> breakdown;
    for (const auto& [k, c] : r.slowest.events) breakdown[k].first += 1, breakdown[k].second += c;
    for (const auto& [k, v] : breakdown) by[std::string(1, k)] = {{"count", v.first}, {"cycles", v.second}};
    for (const ProbeEvents& e : r.rays)
        rays.push_back({{"x", e.x}, {"y", e.y}, {"cycles", e.total}, {"events", e.kinds()}});
    return {{"stamp_overhead_cycles", r.overhead},
            {"kinds", kinds},
            {"slowest",
             {{"x", r.slowest.x}, {"y", r.slowest.y}, {"cycles", r.slowest.total}, {"events", r.slowest.kinds()},
              {"by_kind", by}}},
            {"warp_model_costs", r.warpModelCosts},
            {"rays", rays}};
}

}  // namespace oct
