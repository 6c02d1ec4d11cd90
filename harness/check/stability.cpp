// The stability suite's checks (harness/check/stability.h): every pixel of every
// job of a case through every exact renderer on the CPU, in float and in
// double, against the brute-force caster; and, given a DeviceRenderer, the
// same renderers' GPU images against their CPU twins and the caster.
#include "harness/check/stability.h"

#include "harness/check/stability_cases.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <optional>
#include <type_traits>

namespace oct::stability {

using truth::Outcome;

std::string describe(const Tolerance& t) {
    char b[200];
    std::string s;
    if (t.truth) {
        std::string prec;
        if (t.floatRays) std::snprintf(b, sizeof b, "%g cell float", t.depthFloat), prec += b;
        if (t.doubleRays) std::snprintf(b, sizeof b, "%s%g cell double", prec.empty() ? "" : ", ", t.depthDouble), prec += b;
        s = "hit/miss = truth, depth <= " + prec;
    } else {
        s = "no truth";
    }
    s += t.finite ? ", finite" : "";
    return s;
}

void CaseBuilder::ray(const std::shared_ptr<const AnyVolume>& v, float iso, Vec3<float> o, Vec3<float> d,
                      std::string label) {
    ray(v, iso, o, d, std::move(label), tol);
}
void CaseBuilder::ray(const std::shared_ptr<const AnyVolume>& v, float iso, Vec3<float> o, Vec3<float> d,
                      std::string label, const Tolerance& t) {
    Job j;
    j.volume = v;
    j.iso = iso;
    j.camera = truth::rayCamera(o, d);
    j.label = std::move(label);
    j.tol = t;
    jobs.push_back(std::move(j));
}
void CaseBuilder::image(const std::shared_ptr<const AnyVolume>& v, float iso, const CameraParams& cp, int w, int h,
                        std::string label) {
    image(v, iso, cp, w, h, std::move(label), tol);
}
void CaseBuilder::image(const std::shared_ptr<const AnyVolume>& v, float iso, const CameraParams& cp, int w, int h,
                        std::string label, const Tolerance& t) {
    Job j;
    j.volume = v;
    j.iso = iso;
    j.camera = orbitCamera(detail::halfExtentOf(*v), cp, w, h);
    j.orbit = true;
    j.orbitParams = cp;
    j.label = std::move(label);
    j.tol = t;
    jobs.push_back(std::move(j));
}
void CaseBuilder::require(bool ok, std::string what) {
    if (!ok) broken.push_back(std::move(what));
}

const std::vector<Case>& cases() {
    static const std::vector<Case> all = [] {
        std::vector<Case> v;
        detail::appendRayCases(v);
        detail::appendVolumeCases(v);
        detail::appendMaskCases(v);
        return v;
    }();
    return all;
}

const Case* findCase(const std::string& name) {
    for (const Case& c : cases())
        if (name == c.name) return &c;
    return nullptr;
}

void CaseResult::fail(const std::string& s) {
    ++failureCount;
    if (failures.size() < 12) failures.push_back(s);
}

namespace {

std::string fmtRay(const gt::D3& o, const gt::D3& d) {
    char b[160];
    std::snprintf(b, sizeof b, "o=(%.9g %.9g %.9g) d=(%.9g %.9g %.9g)", o[0], o[1], o[2], d[0], d[1], d[2]);
    return b;
}

std::string pixelLabel(const Job& j, int x, int y) {
    if (!j.orbit) return j.label;
    return j.label + " px(" + std::to_string(x) + "," + std::to_string(y) + ")";
}

// The caster's answer for one float or double ray, and (computed on demand)
// whether it is ill-conditioned at the job's probe.
struct PixelTruth {
    gt::D3 o{}, d{};
    gt::Hit hit;
    std::optional<bool> ill;
    bool illConditioned(const gt::BruteForceCaster& bf, Vec3<float> spacing, double probe, double tol) {
        if (!ill) ill = truth::illConditioned(bf, o, d, hit, spacing, probe, tol);
        return *ill;
    }
};

// One pixel through every exact renderer in precision T: checks 1-4 of
// harness/check/stability.h. Fills `outcomes` (registry order) and `pt`.
template <typename T, typename V>
void checkPrecision(CaseResult& r, const TestVolume<V>& vol, const gt::BruteForceCaster& bf, const Job& job,
                    int x, int y, bool countTruthHits, std::vector<Outcome>& outcomes, PixelTruth& pt) {
    const char* prec = sizeof(T) == 4 ? "float" : "double";
    const std::string label = pixelLabel(job, x, y);
    RenderParams p;
    p.iso = job.iso;
    outcomes.clear();
    const char* firstName = nullptr;
    truth::forEachTraversal([&](auto tr) {
        using Tr = decltype(tr);
        constexpr bool kOwnMasks = oct::detail::NeedsMasksTrait<Tr>::value;  // wide: the masks are its structure
        RenderParams own = p;
        if (kOwnMasks) own.cellMask = vol.cellMask(job.iso);
        Outcome o = vol.template render<Tr, T>(job.camera, own, x, y);
        std::string who = label + " " + Tr::kName + " [" + prec + "]";
        if (o.capHits != 0) r.fail(who + ": iteration cap hit " + std::to_string(o.capHits) + " times");
        if (job.tol.finite && !o.finiteColor())
            r.fail(who + ": non-finite colour " + std::to_string(o.color.r) + " " + std::to_string(o.color.g) + " " +
                   std::to_string(o.color.b) + " " + std::to_string(o.color.a));
        if (!outcomes.empty() && !o.sameAs(outcomes.front()))
            r.fail(who + ": differs from " + firstName + " (hit " + std::to_string(o.hit) + " vs " +
                   std::to_string(outcomes.front().hit) + ")");
        if (outcomes.empty()) firstName = Tr::kName;
        outcomes.push_back(o);
        // 5. With occupancy masks (core/cell_mask.h), the same outcome bit for bit.
        if constexpr (oct::detail::MasksTrait<Tr>::value && !kOwnMasks) {
            RenderParams masked = p;
            masked.cellMask = vol.cellMask(job.iso);
            const Outcome m = vol.template render<Tr, T>(job.camera, masked, x, y);
            if (!m.sameAs(o) || m.capHits != o.capHits)
                r.fail(who + ": with cell masks differs from without (hit " + std::to_string(m.hit) + " vs " +
                       std::to_string(o.hit) + ")");
        }
    });
    truth::cameraRay<T>(job.camera, x, y, pt.o, pt.d);
    pt.ill.reset();
    if (!job.tol.truth && !job.tol.upperFaceConvention) return;
    pt.hit = bf.cast(pt.o, pt.d);
    const Outcome& first = outcomes.front();
    const std::string who = label + " [" + std::string(prec) + "] " + fmtRay(pt.o, pt.d);
    if (job.tol.upperFaceConvention) {
        if (first.hit) r.fail(who + ": core/grid.h: a ray in the upper face plane must miss");
        if (!pt.hit.hit) r.fail(who + ": the caster's closed box must see the face");
        return;
    }
    if (countTruthHits) r.truthHits += pt.hit.hit;
    const bool isFloat = sizeof(T) == 4;
    const double depthTol = isFloat ? job.tol.depthFloat : job.tol.depthDouble;
    const double probe = isFloat ? job.tol.probeFloat : job.tol.probeDouble;
    double& tolSeen = isFloat ? r.tolFloat : r.tolDouble;
    tolSeen = std::max(tolSeen, depthTol);
    const Vec3<float> sp = vol.spacing();
    if (pt.hit.hit != first.hit) {
        if (pt.illConditioned(bf, sp, probe, depthTol)) {
            ++r.excused;
            return;
        }
        char b[160];
        std::snprintf(b, sizeof b, ": renderers %s, truth %s at (%.6f %.6f %.6f)", first.hit ? "hit" : "miss",
                      pt.hit.hit ? "hit" : "miss", pt.hit.p[0], pt.hit.p[1], pt.hit.p[2]);
        r.fail(who + b);
        return;
    }
    if (!pt.hit.hit) return;
    const double e = truth::distance3(first.q, pt.hit.p.data());
    if (e > depthTol && pt.illConditioned(bf, sp, probe, depthTol)) {
        ++r.excused;
        return;
    }
    double& worst = isFloat ? r.worstFloat : r.worstDouble;
    worst = std::max(worst, e);
    if (e > depthTol) {
        char b[200];
        std::snprintf(b, sizeof b, ": depth error %.3g cells (renderers %.6f %.6f %.6f, truth %.6f %.6f %.6f)", e,
                      first.q[0], first.q[1], first.q[2], pt.hit.p[0], pt.hit.p[1], pt.hit.p[2]);
        r.fail(who + b);
    }
}

std::vector<RendererKind> exactKinds() {
    std::vector<RendererKind> k;
    truth::forEachTraversal([&](auto tr) { k.push_back(kRendererOf<decltype(tr)>); });
    return k;
}

// The GPU image of each renderer against its CPU float twin and the caster.
// One GPU image of a case's job: a renderer, with or without occupancy
// masks; `cpu` indexes its CPU float twin among the exact renderers.
struct DeviceRun {
    RendererKind kind;
    bool masks;
    std::size_t cpu;
    std::string name;
};

void checkDevicePixel(CaseResult& r, const Job& job, int x, int y, const std::vector<DeviceImage>& images,
                      const std::vector<DeviceRun>& runs, const std::vector<Outcome>& cpuOut, PixelTruth& pt,
                      const gt::BruteForceCaster& bf, Vec3<float> spacing, const std::string& device) {
    const std::size_t px = (std::size_t(y) * std::size_t(job.camera.width) + std::size_t(x)) * 4;
    for (std::size_t i = 0; i < runs.size(); ++i) {
        ++r.deviceChecks;
        const float* c = &images[i].rgba[px];
        const bool hit = c[3] > 0.0f;
        const std::string who = pixelLabel(job, x, y) + " " + runs[i].name + " [" + device + "]";
        const uint64_t before = r.failureCount;
        const Outcome& twin = cpuOut[runs[i].cpu];
        if (job.tol.finite && !(std::isfinite(c[0]) && std::isfinite(c[1]) && std::isfinite(c[2]) && std::isfinite(c[3])))
            r.fail(who + ": non-finite colour");
        const float cc[4] = {twin.color.r, twin.color.g, twin.color.b, twin.color.a};
        double diff = 0;
        for (int k = 0; k < 4; ++k) diff = std::max(diff, double(std::fabs(c[k] - cc[k])));
        if (std::isfinite(diff)) r.maxColourDiff = std::max(r.maxColourDiff, diff);
        if (!(diff <= 1.0 / 255.0)) ++r.colourVsCpu;
        const bool checkTruth = job.tol.truth || job.tol.upperFaceConvention;
        const auto illCond = [&] {
            return checkTruth && pt.illConditioned(bf, spacing, job.tol.probeFloat, job.tol.depthFloat);
        };
        if (hit != twin.hit) {
            ++r.hitMissVsCpu;
            if (illCond()) ++r.hitMissVsCpuIllCond;
        }
        if (job.tol.upperFaceConvention && hit) r.fail(who + ": a ray in the upper face plane must miss");
        else if (job.tol.truth && hit != pt.hit.hit && !illCond())
            r.fail(who + ": " + (hit ? "hit" : "miss") + ", truth " + (pt.hit.hit ? "hit" : "miss") + " " +
                   fmtRay(pt.o, pt.d));
        if (r.failureCount != before) ++r.deviceFailures;
    }
}

}  // namespace

namespace {
template <typename V>
VoxelType voxelTypeOf() {
    if constexpr (std::is_same_v<V, uint8_t>) return VoxelType::U8;
    else if constexpr (std::is_same_v<V, int16_t>) return VoxelType::I16;
    else if constexpr (std::is_same_v<V, uint16_t>) return VoxelType::U16;
    else return VoxelType::F32;
}

}  // namespace

std::shared_ptr<const HostVolume> hostVolume(const AnyVolume& any) {
    return std::visit(
        [](const auto& v) {
            using V = typename std::decay_t<decltype(v.data())>::value_type;
            auto h = std::make_shared<HostVolume>();
            const Int3 d = v.dims();
            const Vec3<float> s = v.spacing();
            h->dims[0] = d.x, h->dims[1] = d.y, h->dims[2] = d.z;
            h->spacing[0] = s.x, h->spacing[1] = s.y, h->spacing[2] = s.z;
            h->type = voxelTypeOf<V>();
            h->data.resize(v.data().size() * sizeof(V));
            std::memcpy(h->data.data(), v.data().data(), h->data.size());
            h->source = "stability case volume";
            return std::shared_ptr<const HostVolume>(std::move(h));
        },
        any);
}

int macroLevels(const AnyVolume& v) {
    return std::visit([](const auto& t) { return t.layout().macroLevels; }, v);
}

CaseResult runCase(const Case& c, const RunOptions& o) {
    CaseResult r;
    r.name = c.name;
    r.device = o.device != nullptr;
    CaseBuilder b(c.tol);
    c.build(b);
    for (const std::string& s : b.broken) r.fail("precondition: " + s);
    const std::vector<RendererKind> kinds = exactKinds();
    // Through the device: every exact renderer, and again with occupancy
    // masks where it reads them; each against its CPU twin (the CPU's own
    // masked outcome equals the plain one, check 5).
    std::vector<DeviceRun> runs;
    for (std::size_t i = 0; i < kinds.size(); ++i) {
        runs.push_back({kinds[i], false, i, rendererName(kinds[i])});
        if (usesCellMasks(kinds[i])) runs.push_back({kinds[i], true, i, std::string(rendererName(kinds[i])) + "+masks"});
    }
    std::vector<Outcome> outF, outD;
    PixelTruth ptF, ptD;
    for (const Job& job : b.jobs) {
        const bool doFloat = job.tol.floatRays && o.floatRays, doDouble = job.tol.doubleRays && o.doubleRays;
        const bool onDevice = o.device && doFloat;  // the kernels trace float rays
        if (!doFloat && !doDouble) continue;
        std::vector<DeviceImage> images;
        bool onDeviceOk = onDevice;
        if (onDevice) {
            for (const DeviceRun& run : runs) {
                images.push_back(o.device->render(run.kind, job, run.masks));
                const DeviceImage& im = images.back();
                const std::string who = job.label + " " + run.name + " [" + o.device->label() + "]";
                if (!im.error.empty() || im.rgba.size() != std::size_t(job.pixels()) * 4) {
                    r.fail(who + ": no image: " + (im.error.empty() ? "wrong size" : im.error));
                    ++r.deviceFailures;
                    onDeviceOk = false;
                } else if (im.capHits) {
                    r.fail(who + ": iteration cap hit " + std::to_string(im.capHits) + " times");
                    ++r.deviceFailures;
                }
            }
        }
        std::visit(
            [&](const auto& vol) {
                const gt::BruteForceCaster bf = vol.caster(job.iso);
                for (int y = 0; y < job.camera.height; ++y)
                    for (int x = 0; x < job.camera.width; ++x) {
                        ++r.rays;
                        if (doFloat) checkPrecision<float>(r, vol, bf, job, x, y, !doDouble, outF, ptF);
                        if (doDouble) checkPrecision<double>(r, vol, bf, job, x, y, true, outD, ptD);
                        if (onDeviceOk)
                            checkDevicePixel(r, job, x, y, images, runs, outF, ptF, bf, vol.spacing(),
                                             o.device->label());
                    }
            },
            *job.volume);
    }
    // The minimum is of the full run's count (a precision left out sees fewer).
    if (o.floatRays && o.doubleRays && r.rays > 0 && c.minTruthHits > 0 && r.truthHits <= c.minTruthHits)
        r.fail("only " + std::to_string(r.truthHits) + " rays hit in the truth; the case needs more than " +
               std::to_string(c.minTruthHits) + " to mean anything");
    return r;
}

}  // namespace oct::stability
