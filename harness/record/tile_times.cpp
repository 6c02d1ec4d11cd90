#include "harness/record/tile_times.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <stdexcept>
#include <utility>

namespace oct {

namespace {

// Nearest-rank quantile of sorted values (q in (0, 1]).
double quantile(const std::vector<double>& sorted, double q) {
    const std::size_t n = sorted.size();
    std::size_t rank = std::size_t(std::ceil(q * double(n)));
    return sorted[std::min(n, std::max<std::size_t>(rank, 1)) - 1];
}

DurationStats durationStats(std::vector<double> us) {
    DurationStats d;
    d.count = us.size();
    if (us.empty()) return d;
    std::sort(us.begin(), us.end());
    double sum = 0;
    for (double v : us) sum += v;
    d.meanUs = sum / double(us.size());
    d.p50Us = quantile(us, 0.5);
    d.p90Us = quantile(us, 0.9);
    d.p99Us = quantile(us, 0.99);
    d.maxUs = us.back();
    return d;
}

// Length of the union of intervals [a, b].
double coveredNs(std::vector<std::pair<uint64_t, uint64_t>> iv) {
    std::sort(iv.begin(), iv.end());
    double total = 0;
    uint64_t lo = 0, hi = 0;
    bool open = false;
    for (const auto& [a, b] : iv) {
        if (open && a <= hi) {
            hi = std::max(hi, b);
            continue;
        }
        if (open) total += double(hi - lo);
        lo = a, hi = b, open = true;
    }
    if (open) total += double(hi - lo);
    return total;
}

}  // namespace

TileTimeSummary summariseTileTimes(const std::vector<TileTime>& records, int smCount, bool perBlock) {
    if (records.empty()) throw std::invalid_argument("tile times: no records");
    if (smCount < 1) throw std::invalid_argument("tile times: the device has no SMs");
    TileTimeSummary s;
    s.records = records.size();
    s.smCount = smCount;
    uint64_t first = records.front().startNs, last = records.front().endNs;
    std::vector<std::vector<std::pair<uint64_t, uint64_t>>> bySm(static_cast<std::size_t>(smCount));
    std::vector<double> us;
    std::vector<uint64_t> ends;
    std::map<uint32_t, std::pair<uint64_t, uint64_t>> blocks;
    us.reserve(records.size());
    ends.reserve(records.size());
    const TileTime* longest = &records.front();
    for (const TileTime& r : records) {
        if (r.startNs == 0 || r.endNs == 0)
            throw std::invalid_argument("tile times: a record was never stamped (the kernel did not write it)");
        if (r.endNs < r.startNs || r.endClock < r.startClock)
            throw std::invalid_argument("tile times: a record ends before it starts");
        if (r.sm >= uint32_t(smCount))
            throw std::invalid_argument("tile times: SM " + std::to_string(r.sm) + " on a device of " +
                                        std::to_string(smCount) + " SMs");
        first = std::min(first, r.startNs);
        last = std::max(last, r.endNs);
        bySm[r.sm].push_back({r.startNs, r.endNs});
        us.push_back(double(r.endNs - r.startNs) * 1e-3);
        ends.push_back(r.endNs);
        if (r.endNs - r.startNs > longest->endNs - longest->startNs) longest = &r;
        if (perBlock) {
            auto [it, fresh] = blocks.try_emplace(r.block, r.startNs, r.endNs);
            if (!fresh) it->second = {std::min(it->second.first, r.startNs), std::max(it->second.second, r.endNs)};
        }
    }
    const double span = double(last - first);
    s.spanUs = span * 1e-3;
    s.perRecord = durationStats(us);
    std::vector<double> blockUs;
    for (const auto& [id, iv] : blocks) blockUs.push_back(double(iv.second - iv.first) * 1e-3);
    s.perBlock = durationStats(blockUs);
    double busy = 0;
    for (const auto& iv : bySm) {
        if (iv.empty()) continue;
        ++s.smsUsed;
        busy += span > 0 ? coveredNs(iv) / span : 1.0;
    }
    s.smBusy = busy / double(smCount);
    std::sort(ends.begin(), ends.end());
    const uint64_t end90 = ends[std::size_t(std::ceil(0.9 * double(ends.size()))) - 1];
    s.tailShare = span > 0 ? double(last - end90) / span : 0.0;
    const uint64_t longestNs = longest->endNs - longest->startNs;
    s.longestShare = span > 0 ? double(longestNs) / span : 1.0;
    s.cyclesPerNs = longestNs > 0 ? double(longest->endClock - longest->startClock) / double(longestNs) : 0.0;
    return s;
}

nlohmann::json tileTimesJson(const TileTimeSummary& s) {
    auto stats = [](const DurationStats& d) {
        return nlohmann::json{{"count", d.count}, {"mean_us", d.meanUs}, {"p50_us", d.p50Us},
                              {"p90_us", d.p90Us}, {"p99_us", d.p99Us}, {"max_us", d.maxUs}};
    };
    nlohmann::json j{{"records", s.records},       {"sm_count", s.smCount},   {"sms_used", s.smsUsed},
                     {"span_us", s.spanUs},        {"per_record", stats(s.perRecord)},
                     {"sm_busy", s.smBusy},        {"tail_share", s.tailShare},
                     {"longest_share", s.longestShare}, {"sm_clock_ghz", s.cyclesPerNs}};
    if (s.perBlock.count) j["per_block"] = stats(s.perBlock);
    return j;
}

std::string tileTimesLine(const TileTimeSummary& s, const char* unit) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "span %.1f us, %s p50 %.1f / p99 %.1f / max %.1f us, SMs busy %.0f%%, last 10%% of %ss %.0f%% "
                  "of the span",
                  s.spanUs, unit, s.perRecord.p50Us, s.perRecord.p99Us, s.perRecord.maxUs, 100 * s.smBusy, unit,
                  100 * s.tailShare);
    return buf;
}

std::size_t tileRecordCount(const LaunchConfig& launch, int width, int height) {
    if (width < 1 || height < 1 || launch.blockX < 1 || launch.blockY < 1)
        throw std::invalid_argument("tile records need a positive image and block size");
    if (launch.schedule == Schedule::Persistent)
        return std::size_t((width + kTileW - 1) / kTileW) * std::size_t((height + kTileH - 1) / kTileH);
    return std::size_t((width + launch.blockX - 1) / launch.blockX) *
           std::size_t((height + launch.blockY - 1) / launch.blockY) * std::size_t((launch.threads() + 31) / 32);
}

PixelRect tileRegion(const LaunchConfig& launch, int width, int height, std::size_t record) {
    if (record >= tileRecordCount(launch, width, height))
        throw std::out_of_range("tile record " + std::to_string(record) + " is past the launch's records");
    PixelRect r;
    if (launch.schedule == Schedule::Persistent) {
        const std::size_t tilesX = std::size_t((width + kTileW - 1) / kTileW);
        r.x0 = int(record % tilesX) * kTileW;
        r.y0 = int(record / tilesX) * kTileH;
        r.x1 = r.x0 + kTileW;
        r.y1 = r.y0 + kTileH;
    } else if (launch.schedule == Schedule::Spread) {
        // The bounding box of the warp's pixels (spreadPixel).
        const unsigned long long pixels = (unsigned long long)width * (unsigned long long)height;
        if (pixels > kMaxSpreadPixels) throw std::invalid_argument("spread lanes take frames of at most 2^31 pixels");
        const unsigned n = spreadWarpCount(unsigned(pixels));
        r = {width, height, 0, 0};
        for (unsigned l = 0; l < 32 && record < n; ++l) {
            const unsigned p = spreadPixel(unsigned(record), l, n);
            if (p >= pixels) break;
            const int x = int(p % unsigned(width)), y = int(p / unsigned(width));
            r.x0 = std::min(r.x0, x), r.y0 = std::min(r.y0, y);
            r.x1 = std::max(r.x1, x + 1), r.y1 = std::max(r.y1, y + 1);
        }
    } else {
        const int bw = launch.blockX, threads = launch.threads();
        const std::size_t warps = std::size_t((threads + 31) / 32);
        const std::size_t blocksX = std::size_t((width + bw - 1) / bw);
        const std::size_t block = record / warps;
        const int first = int(record % warps) * 32, last = std::min(first + 32, threads) - 1;  // thread indices
        const int bx = int(block % blocksX) * bw, by = int(block / blocksX) * launch.blockY;
        const int row0 = first / bw, row1 = last / bw;
        r.y0 = by + row0;
        r.y1 = by + row1 + 1;
        r.x0 = bx + (row0 == row1 ? first % bw : 0);
        r.x1 = bx + (row0 == row1 ? last % bw + 1 : bw);
    }
    r.x0 = std::min(r.x0, width), r.x1 = std::min(r.x1, width);
    r.y0 = std::min(r.y0, height), r.y1 = std::min(r.y1, height);
    if (r.x0 >= r.x1 || r.y0 >= r.y1) r = {r.x0, r.y0, r.x0, r.y0};
    return r;
}

void writeTileTimesCsv(const std::string& path, const std::vector<TileTime>& records, const LaunchConfig& launch,
                       int width, int height) {
    if (records.size() != tileRecordCount(launch, width, height))
        throw std::invalid_argument(std::to_string(records.size()) + " tile records for a launch that writes " +
                                    std::to_string(tileRecordCount(launch, width, height)));
    std::ofstream f(path);
    if (!f) throw std::runtime_error("cannot write " + path);
    uint64_t first = records.empty() ? 0 : records.front().startNs;
    for (const TileTime& r : records) first = std::min(first, r.startNs);
    f << "record,sm,block,start_ns,end_ns,cycles,x0,y0,x1,y1\n";
    for (std::size_t i = 0; i < records.size(); ++i) {
        const TileTime& r = records[i];
        const PixelRect p = tileRegion(launch, width, height, i);
        f << i << ',' << r.sm << ',' << r.block << ',' << (r.startNs - first) << ',' << (r.endNs - first) << ','
          << (r.endClock - r.startClock) << ',' << p.x0 << ',' << p.y0 << ',' << p.x1 << ',' << p.y1 << '\n';
    }
    if (!f) throw std::runtime_error("cannot write " + path);
}

}  // namespace oct
