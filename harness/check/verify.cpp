#include "harness/check/verify.h"

#include "core/parallel.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <random>

namespace oct {

const char* rayFamilyName(RayFamily f) {
    switch (f) {
        case RayFamily::Random: return "random";
        case RayFamily::AxisParallel: return "axis-parallel";
        case RayFamily::NearlyParallel: return "nearly-parallel";
        case RayFamily::LatticePoints: return "lattice-points";
        case RayFamily::InsideOrigin: return "inside-origin";
        case RayFamily::FaceOrigin: return "face-origin";
        case RayFamily::FarOrigin: return "far-origin";
        case RayFamily::Grazing: return "grazing";
        case RayFamily::kCount: break;
    }
    return "?";
}

namespace {

struct RayMaker {
    Vec3<float> half, spacing;
    Int3 cells;
    OctreeLayout layout;
    std::mt19937_64 rng;

    float uniform(float lo, float hi) { return std::uniform_real_distribution<float>(lo, hi)(rng); }
    int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); }
    float radius() const { return length(half); }

    Vec3<float> world(Vec3<float> cell) const {
        return {cell.x * spacing.x - half.x, cell.y * spacing.y - half.y, cell.z * spacing.z - half.z};
    }
    Vec3<float> insidePoint() { return {uniform(-half.x, half.x), uniform(-half.y, half.y), uniform(-half.z, half.z)}; }
    Vec3<float> onSphere(float r) {
        Vec3<float> d{uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)};
        return normalize(d) * r;
    }
    // A node centre, edge midpoint or corner at a random level, in cell
    // space: integer multiples of half a node's size.
    Vec3<float> latticePoint() {
        int level = integer(0, layout.depth - 1);
        int step = maxOf(1, layout.nodeSize(level) / 2);
        Vec3<float> p;
        for (int a = 0; a < 3; ++a) p[a] = float(step * integer(0, cells[a] / step));
        return world(p);
    }
    float signedZero() { return (rng() & 1) ? 0.0f : -0.0f; }
    float sign() { return (rng() & 1) ? 1.0f : -1.0f; }

    Ray<float> make(RayFamily f) {
        float r = radius();
        switch (f) {
            case RayFamily::Random: {
                Vec3<float> o = onSphere(uniform(1.2f, 4.0f) * r);
                return {o, normalize(insidePoint() - o)};
            }
            case RayFamily::AxisParallel: {
                int a = integer(0, 2);
                Vec3<float> d{signedZero(), signedZero(), signedZero()};
                d[a] = sign();
                Vec3<float> o = (rng() & 1) ? latticePoint() : insidePoint();
                o[a] = -d[a] * uniform(1.1f, 3.0f) * r;
                return {o, d};
            }
            case RayFamily::NearlyParallel: {
                int a = integer(0, 2);
                Vec3<float> d;
                for (int b = 0; b < 3; ++b) d[b] = sign() * std::pow(10.0f, uniform(-7.0f, -3.0f));
                d[a] = sign();
                Vec3<float> o = (rng() & 1) ? latticePoint() : insidePoint();
                o[a] = -d[a] * uniform(1.1f, 3.0f) * r;
                return {o, normalize(d)};
            }
            case RayFamily::LatticePoints: {
                Vec3<float> o = (rng() & 3) ? onSphere(uniform(1.2f, 3.0f) * r) : latticePoint();
                Vec3<float> t = latticePoint();
                Vec3<float> d = t - o;
                if (length(d) == 0.0f) d = {1, 1, 1};
                return {o, normalize(d)};
            }
            case RayFamily::InsideOrigin: {
                Vec3<float> o = (rng() & 1) ? latticePoint() : insidePoint();
                return {o, onSphere(1.0f)};
            }
            case RayFamily::FaceOrigin: {
                Vec3<float> o = insidePoint();
                int a = integer(0, 2);
                o[a] = (rng() & 1) ? half[a] : -half[a];
                return {o, onSphere(1.0f)};
            }
            case RayFamily::FarOrigin: {
                Vec3<float> o = onSphere(1e4f * r);
                return {o, normalize(insidePoint() - o)};
            }
            case RayFamily::Grazing: {
                Vec3<float> p = insidePoint();
                int a = integer(0, 2);
                p[a] = (rng() & 1) ? half[a] : -half[a];
                Vec3<float> d = onSphere(1.0f);
                d[a] = sign() * std::pow(10.0f, uniform(-6.0f, -1.0f));
                d = normalize(d);
                return {p - d * uniform(1.0f, 3.0f) * r, d};
            }
            case RayFamily::kCount: break;
        }
        return {{0, 0, 0}, {1, 0, 0}};
    }
};

std::string describe(const Ray<float>& r, RayFamily f, const char* name, const char* what) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "%s: %s differs on a %s ray o=(%.9g, %.9g, %.9g) d=(%.9g, %.9g, %.9g)", name,
                  what, rayFamilyName(f), r.o.x, r.o.y, r.o.z, r.d.x, r.d.y, r.d.z);
    return buf;
}

bool sameColor(const RGBA& a, const RGBA& b) { return a.r == b.r && a.g == b.g && a.b == b.b && a.a == b.a; }

}  // namespace

Ray<float> verificationRay(const PreparedVolume& pv, uint64_t seed, uint64_t i) {
    const HostVolume& v = pv.volume();
    RayMaker m;
    m.spacing = {float(v.spacing[0]), float(v.spacing[1]), float(v.spacing[2])};
    m.cells = {int(v.dims[0]) - 1, int(v.dims[1]) - 1, int(v.dims[2]) - 1};
    m.half = {0.5f * m.cells.x * m.spacing.x, 0.5f * m.cells.y * m.spacing.y, 0.5f * m.cells.z * m.spacing.z};
    m.layout = pv.layout();
    m.rng.seed(seed * 0x9E3779B97F4A7C15ull + i);
    return m.make(RayFamily(i % uint64_t(RayFamily::kCount)));
}

bool VerifyReport::clean() const {
    for (const VariantReport& v : variants)  // a non-exact renderer's mismatches are its measurement
        if (isExact(v.kind) && (v.sequenceMismatches || v.colorMismatches || v.capHits)) return false;
    return true;
}

VerifyReport verifyRays(const PreparedVolume& pv, const VerifyOptions& o) {
    RunSpec base;
    base.params = o.params;
    const std::unique_ptr<Session> session = Session::open(Device::Cpu, pv, base);
    return verifyRays(*session, pv, o);
}

VerifyReport verifyRays(Session& session, const PreparedVolume& pv, const VerifyOptions& o) {
    std::vector<RendererKind> kinds = o.kinds;
    if (kinds.empty())
        for (RendererKind k : kAllRenderers)
            if (k != kReferenceRenderer && isExact(k) && !needsOracleHints(k)) kinds.push_back(k);
    for (RendererKind k : kinds)
        if (needsOracleHints(k))
            throw std::invalid_argument(std::string(rendererName(k)) + " needs per-pixel hints: it cannot trace a lone ray");
    if (session.device() != Device::Cpu)
        throw std::invalid_argument("--device: verify traces its rays on the CPU (Session::trace)");
    // One run per renderer (the reference first), each prepared once.
    auto runOf = [&](RendererKind k) {
        RunSpec run;
        run.renderer = k;
        run.params = o.params;
        if (const LaunchProblem p = session.prepare(run))
            throw std::invalid_argument(std::string(p.flag) + ": " + rendererName(k) + ": " + p.reason);
        return run;
    };
    const RunSpec refRun = runOf(kReferenceRenderer);
    std::vector<RunSpec> runs;
    for (RendererKind k : kinds) runs.push_back(runOf(k));
    const int threads = threadCount(o.threads);  // core/parallel.h
    VerifyReport report;
    report.rays = o.rays;
    for (RendererKind k : kinds) report.variants.push_back({k});
    // Per thread: its share of the report, and the macro-cell sequences' buffers.
    struct Local {
        VerifyReport part;
        std::vector<Int3> ref, got, refCells, gotCells;
    };
    std::vector<Local> locals(static_cast<std::size_t>(threads));
    for (Local& l : locals) l.part.variants = report.variants;
    std::mutex progressMutex;
    std::atomic<uint64_t> done{0};
    constexpr int64_t kChunk = 1024;
    parallelChunks(threads, int64_t(o.rays), kChunk, [&](int t, int64_t begin, int64_t end) {
        Local& l = locals[std::size_t(t)];
        for (uint64_t i = uint64_t(begin); i < uint64_t(end); ++i) {
            Ray<float> ray = verificationRay(pv, o.seed, i);
            RayFamily family = RayFamily(i % uint64_t(RayFamily::kCount));
            PixelResult<float> r = session.trace(refRun, ray, l.ref, l.refCells);
            l.part.hitRays += r.hit ? 1 : 0;
            l.part.macroCellsEntered += l.ref.size();
            for (std::size_t k = 0; k < runs.size(); ++k) {
                VariantReport& v = l.part.variants[k];
                auto t0 = std::chrono::steady_clock::now();
                PixelResult<float> g = session.trace(runs[k], ray, l.got, l.gotCells);
                v.seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
                v.capHits += g.counters.capHits;
                // Every exact renderer builds the cubics of the reference's cells, in its order; those
                // that enter the tree's macro cells (not dda, not wide) enter the reference's too.
                bool seq = l.gotCells == l.refCells && (!walksTreeLeaves(v.kind) || l.got == l.ref),
                     col = sameColor(g.color, r.color);
                v.sequenceMismatches += seq ? 0 : 1;
                v.colorMismatches += col ? 0 : 1;
                if ((!seq || !col || g.counters.capHits) && l.part.examples.size() < 8)
                    l.part.examples.push_back(describe(ray, family, rendererName(v.kind),
                                                       !seq ? "cell sequence" : (!col ? "colour" : "cap hit")));
            }
        }
        const uint64_t d = done.fetch_add(uint64_t(end - begin)) + uint64_t(end - begin);
        if (o.progress) {
            std::lock_guard<std::mutex> lock(progressMutex);
            o.progress(d, o.rays);
        }
    });
    for (const Local& l : locals) {
        report.hitRays += l.part.hitRays;
        report.macroCellsEntered += l.part.macroCellsEntered;
        for (std::size_t k = 0; k < kinds.size(); ++k) {
            report.variants[k].sequenceMismatches += l.part.variants[k].sequenceMismatches;
            report.variants[k].colorMismatches += l.part.variants[k].colorMismatches;
            report.variants[k].capHits += l.part.variants[k].capHits;
            report.variants[k].seconds += l.part.variants[k].seconds;
        }
        for (const auto& e : l.part.examples)
            if (report.examples.size() < 8) report.examples.push_back(e);
    }
    return report;
}

}  // namespace oct
