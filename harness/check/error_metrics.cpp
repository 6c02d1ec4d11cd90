#include "harness/check/error_metrics.h"

#include "core/camera.h"
#include "core/voxel_type.h"
#include "harness/record/median.h"
#include "truth/ground_truth.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace oct {

void ErrorMetrics::add(const Frame& f, const Frame& truth) {
    const std::size_t n = std::size_t(f.width) * std::size_t(f.height);
    if (f.width != truth.width || f.height != truth.height)
        throw std::invalid_argument("error metrics: frames of different sizes");
    if (f.hitPoints.size() != 3 * n || truth.hitPoints.size() != 3 * n || f.rgba.size() != 4 * n ||
        truth.rgba.size() != 4 * n)
        throw std::invalid_argument("error metrics: a frame was rendered without recordHits");
    for (std::size_t i = 0; i < n; ++i) {
        const double* p = &f.hitPoints[3 * i];
        const double* q = &truth.hitPoints[3 * i];
        const bool a = !std::isnan(p[0]), b = !std::isnan(q[0]);
        ++pixels;
        hits += a;
        truthHits += b;
        if (a != b) {
            ++hitMissDiffer;
            continue;
        }
        if (!a) continue;
        ++bothHit;
        for (int c = 0; c < 3; ++c) {
            const double d = double(f.rgba[4 * i + c]) - double(truth.rgba[4 * i + c]);
            colourSquares += d * d;
            colourMax = std::max(colourMax, std::fabs(d));
        }
        double s = 0;
        for (int c = 0; c < 3; ++c) s += (p[c] - q[c]) * (p[c] - q[c]);
        const double e = std::sqrt(s);
        depthSum += e;
        depthErrors.push_back(e);
        depthMax = std::max(depthMax, e);
    }
}

double ErrorMetrics::depthMedian() const { return median(depthErrors); }

double ErrorMetrics::colourRmse() const { return bothHit ? std::sqrt(colourSquares / (3.0 * double(bothHit))) : 0.0; }

namespace {

// The float spacing the renderers place voxels with (makeView: float(spacing)).
// Through a volatile, because GCC 12.2 at -O2/-O3 compiled the plain
// double(float(hv.spacing[a])) of the caster's spacing as hv.spacing[a]
// itself: its SLP vectorizer narrowed spacing[0..1] as one vector, and the
// widening back was folded into a lane of the unrounded double vector
// (-fno-tree-slp-vectorize or -fno-tree-forwprop restored the rounding). The
// caster then saw headsq (3.2) and cranium (0.957031) about 1.5e-8 larger
// than the renderers and reported 1-2e-5 cell depth differences on
// grazing surfaces; tests/ground_truth_test.cpp's TruthCheck* cases guard it.
constexpr double kFlips = std::numeric_limits<double>::infinity();

double distance(const double* a, const double* b) {
    double d = 0;
    for (int i = 0; i < 3; ++i) d += (a[i] - b[i]) * (a[i] - b[i]);
    return std::sqrt(d);
}

Vec3<float> rendererSpacing(const HostVolume& hv) {
    volatile float s[3];
    for (int a = 0; a < 3; ++a) s[a] = float(hv.spacing[a]);
    return {s[0], s[1], s[2]};
}

}  // namespace

TruthCheck checkTruth(const HostVolume& hv, const Frame& truth, const FrameSettings& s, int wanted) {
    TruthCheck r;
    if (wanted <= 0) return r;
    auto t0 = std::chrono::steady_clock::now();
    VolumeView<uint8_t> shape;  // only dims and spacing: the half extent the renderers place the box with
    shape.dims = {int(hv.dims[0]), int(hv.dims[1]), int(hv.dims[2])};
    shape.spacing = rendererSpacing(hv);
    const Vec3<float> h = shape.halfExtent();
    const gt::D3 half{double(h.x), double(h.y), double(h.z)};
    const gt::BruteForceCaster bf = withVoxelType(hv.type, [&](auto tag) {
        using V = decltype(tag);
        return gt::BruteForceCaster::fromVoxels(reinterpret_cast<const V*>(hv.data.data()),
                                                {shape.dims.x, shape.dims.y, shape.dims.z},
                                                // the float spacing the renderers place voxels with
                                                {double(shape.spacing.x), double(shape.spacing.y),
                                                 double(shape.spacing.z)},
                                                double(s.render.iso),
                                                &half);
    });
    const Camera cam = orbitCamera(h, s.camera, s.width, s.height);
    const bool dbl = s.precision == Precision::Double;
    r.tolerance = dbl ? 1e-9 : 2e-3;
    r.eps = dbl ? 1e-9 : 1e-4;
    // How far the caster's hit moves when the origin moves by +-eps cells
    // along each axis (kFlips: its hit/miss changes).
    auto spread = [&](const Ray<double>& ray, const gt::Hit& h0) {
        double m = 0;
        for (int a = 0; a < 3; ++a)
            for (double sgn : {-1.0, 1.0}) {
                gt::D3 o{ray.o.x, ray.o.y, ray.o.z};
                o[a] += sgn * r.eps * double(shape.spacing[a]);
                const gt::Hit h1 = bf.cast(o, {ray.d.x, ray.d.y, ray.d.z});
                if (h1.hit != h0.hit) return kFlips;
                if (h1.hit) m = std::max(m, distance(h1.p.data(), h0.p.data()));
            }
        return m;
    };
    const int stride = std::max(1, int(std::sqrt(double(s.width) * s.height / double(wanted))));
    for (int y = stride / 2; y < s.height; y += stride)
        for (int x = stride / 2; x < s.width; x += stride) {
            const Ray<double> ray = cam.ray<double>(x, y);
            const gt::Hit g = bf.cast({ray.o.x, ray.o.y, ray.o.z}, {ray.d.x, ray.d.y, ray.d.z});
            const double* q = &truth.hitPoints[3 * (std::size_t(y) * s.width + x)];
            const bool hit = !std::isnan(q[0]);
            ++r.pixels;
            if (hit != g.hit) {
                ++r.hitMissDiffer;
                r.hitMissIllConditioned += spread(ray, g) == kFlips;
                continue;
            }
            if (!hit) continue;
            ++r.bothHit;
            const double e = distance(q, g.p.data());
            r.maxDepthDiff = std::max(r.maxDepthDiff, e);
            if (e <= r.tolerance) {
                r.maxDepthDiffWellConditioned = std::max(r.maxDepthDiffWellConditioned, e);
                continue;
            }
            ++r.depthOverTolerance;
            if (e <= r.tolerance + spread(ray, g)) {
                ++r.depthIllConditioned;
                r.maxDepthDiffIllConditioned = std::max(r.maxDepthDiffIllConditioned, e);
            } else {
                r.maxDepthDiffWellConditioned = std::max(r.maxDepthDiffWellConditioned, e);
            }
        }
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
}


nlohmann::json truthCheckJson(const TruthCheck& c) {
    return {{"pixels_checked", c.pixels},
            {"hitmiss_differ", c.hitMissDiffer},
            {"hitmiss_ill_conditioned", c.hitMissIllConditioned},
            {"both_hit", c.bothHit},
            {"max_depth_difference_cells", c.maxDepthDiff},
            {"depth_tolerance_cells", c.tolerance},
            {"conditioning_eps_cells", c.eps},
            {"depth_over_tolerance", c.depthOverTolerance},
            {"depth_ill_conditioned", c.depthIllConditioned},
            {"max_depth_difference_well_conditioned_cells", c.maxDepthDiffWellConditioned},
            {"max_depth_difference_ill_conditioned_cells", c.maxDepthDiffIllConditioned}};
}

}  // namespace oct
