// What the ground-truth tests and the stability suite (harness/check/stability.h,
// `octbench stability`) judge renderers with: a volume with its octree built
// from core/ directly (no PreparedVolume), a volume accessor that records
// where the renderer shaded its first crossing (the hit point, which
// PixelResult does not carry), the exact traversals as one type list, the
// brute-force caster (truth/ground_truth.h) set up for the same scene, and the
// 1x1 camera that casts one arbitrary world ray through renderPixel.
#pragma once

#include "core/camera.h"
#include "core/octree_build.h"
#include "core/render.h"
#include "truth/ground_truth.h"
#include "variants/variants.h"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

namespace oct::truth {

// Every exact renderer that traces lone rays (variants/variants.h), in the
// registry's order.
template <typename F, typename... Ts>
void forEachExactTraversal(F&& f, TypeList<Ts...>) {
    auto one = [&](auto t) {
        using T = decltype(t);
        if constexpr (detail::ExactTrait<T>::value && !detail::HintsTrait<T>::value) f(t);
    };
    (one(Ts{}), ...);
}
template <typename F>
void forEachTraversal(F&& f) {
    forEachExactTraversal(f, Traversals{});
}

// Where the renderer shaded its first crossing: RayContext::shadeCrossing calls
// scene.volume.gradient(q) with the hit point q in cell coordinates.
struct ShadeRecord {
    bool has = false;
    double q[3] = {0, 0, 0};
};

// VolumeView's twin (the same voxel(), hence the same corners and sampling) that
// records the first gradient() call. The renderers are templates on the
// accessor, as on the GPU, so this changes nothing they compute.
template <typename V>
struct RecordingVolume : VolumeSampling<RecordingVolume<V>> {
    const V* data = nullptr;
    Int3 dims{0, 0, 0};
    Vec3<float> spacing{1, 1, 1};
    ShadeRecord* record = nullptr;

    using Voxel = V;
    V voxel(int x, int y, int z) const {
        return data[(std::size_t(z) * std::size_t(dims.y) + std::size_t(y)) * std::size_t(dims.x) + std::size_t(x)];
    }
    template <typename T>
    Vec3<T> gradient(Vec3<T> p) const {
        if (record && !record->has) {
            record->has = true;
            for (int a = 0; a < 3; ++a) record->q[a] = double(p[a]);
        }
        return VolumeSampling<RecordingVolume<V>>::template gradient<T>(p);
    }
};

struct Outcome {
    bool hit = false;
    RGBA color{0, 0, 0, 0};
    double q[3] = {0, 0, 0};  // first shaded point, cell coordinates (when hit)
    uint32_t capHits = 0;
    bool finiteColor() const {
        return std::isfinite(color.r) && std::isfinite(color.g) && std::isfinite(color.b) && std::isfinite(color.a);
    }
    bool sameAs(const Outcome& o) const {
        return hit == o.hit && std::memcmp(&color, &o.color, sizeof color) == 0 &&
               std::memcmp(q, o.q, sizeof q) == 0;
    }
};

// A volume of voxel type V with its min/max octree.
template <typename V>
class TestVolume {
public:
    TestVolume(std::vector<V> voxels, Int3 dims, Vec3<float> spacing, int macroLevels = 3)
        : mData(std::move(voxels)), mDims(dims), mSpacing(spacing) {
        VolumeView<V> view;
        view.data = mData.data();
        view.dims = dims;
        view.spacing = spacing;
        OctreeLayout l;
        if (!makeOctreeLayout(dims, macroLevels, l)) throw std::runtime_error("cannot build an octree");
        mTree = std::make_unique<HostOctree<V>>(view, l);
    }

    Int3 dims() const { return mDims; }
    Vec3<float> spacing() const { return mSpacing; }
    const std::vector<V>& data() const { return mData; }
    const OctreeLayout& layout() const { return mTree->layout(); }
    Vec3<float> halfExtent() const { return view().halfExtent(); }

    VolumeView<V> view() const {
        VolumeView<V> v;
        v.data = mData.data();
        v.dims = mDims;
        v.spacing = mSpacing;
        return v;
    }
    RecordingVolume<V> recording(ShadeRecord* r) const {
        RecordingVolume<V> v;
        v.data = mData.data();
        v.dims = mDims;
        v.spacing = mSpacing;
        v.record = r;
        return v;
    }

    // The brute-force caster of this volume; spacing and half extent are the
    // floats the renderers place the box with, widened (a double half extent
    // would shift the box by up to half an ulp, ~1e-6 cell at 18 units).
    gt::BruteForceCaster caster(double iso) const {
        Vec3<float> h = halfExtent();
        gt::D3 half{double(h.x), double(h.y), double(h.z)};
        return gt::BruteForceCaster::fromVoxels(mData.data(), {mDims.x, mDims.y, mDims.z},
                                                {double(mSpacing.x), double(mSpacing.y), double(mSpacing.z)}, iso,
                                                &half);
    }

    // The occupancy masks of isovalue iso (core/cell_mask.h), built by the
    // renderers' own cellMaskWord on first use and kept; thread-safe.
    CellMaskView cellMask(float iso) const {
        std::lock_guard<std::mutex> lock(mMasks->mutex);
        std::vector<uint64_t>& w = mMasks->words[cellMaskKey(iso)];
        const Int3 cells{mDims.x - 1, mDims.y - 1, mDims.z - 1}, b = cellMaskBricks(cells);
        if (w.empty()) {
            w.resize(cellMaskLevels(cells).totalWords);
            for (int z = 0; z < b.z; ++z) cellMaskSlice(view(), mTree->view(), iso, z, w.data());
            cellMaskUpperLevels(makeCellMaskView(w.data(), cells), w.data());
        }
        return makeCellMaskView(w.data(), cells);
    }

    // renderPixel<Tr, T> of pixel (x, y) through `camera`; the hit point is
    // recorded by the accessor.
    template <typename Tr, typename T>
    Outcome render(const Camera& camera, const RenderParams& p, int x, int y) const {
        ShadeRecord rec;
        Scene<RecordingVolume<V>, OctreeView<V>> scene{recording(&rec), mTree->view(), camera, p};
        PixelResult<T> r = renderPixel<Tr, T>(scene, x, y);
        Outcome o;
        o.hit = r.hit;
        o.color = r.color;
        o.capHits = r.counters.capHits;
        if (rec.has)
            for (int a = 0; a < 3; ++a) o.q[a] = rec.q[a];
        return o;
    }

    // The same pixel through the plain VolumeView (what the CPU renderer
    // runs): its colour must equal the recording accessor's.
    template <typename Tr, typename T>
    PixelResult<T> renderPlain(const Camera& camera, const RenderParams& p, int x, int y) const {
        Scene<VolumeView<V>, OctreeView<V>> scene{view(), mTree->view(), camera, p};
        return renderPixel<Tr, T>(scene, x, y);
    }

private:
    std::vector<V> mData;
    Int3 mDims;
    Vec3<float> mSpacing;
    std::unique_ptr<HostOctree<V>> mTree;
    struct MaskCache {
        std::mutex mutex;
        std::map<uint32_t, std::vector<uint64_t>> words;  // by the isovalue's bits
    };
    std::shared_ptr<MaskCache> mMasks = std::make_shared<MaskCache>();
};

// A camera whose only pixel (1x1 image) is the ray from `o` along
// normalize(d): Camera::ray() gives d = normalize(forward) at the centre of a
// 1x1 image, so arbitrary rays go through renderPixel itself.
inline Camera rayCamera(Vec3<float> o, Vec3<float> d) {
    Camera c;
    c.eye = o;
    c.forward = d;
    // -0.0, so that forward + right * 0 + up * 0 keeps the sign of a zero
    // component of d (+0.0 would turn -0.0 into +0.0).
    c.right = {-0.0f, -0.0f, -0.0f};
    c.up = {-0.0f, -0.0f, -0.0f};
    c.tanHalfFov = 1.0f;
    c.width = c.height = 1;
    return c;
}

// The world ray renderPixel<., T> casts for pixel (x, y), widened to double.
template <typename T>
inline void cameraRay(const Camera& c, int x, int y, gt::D3& o, gt::D3& d) {
    Ray<T> r = c.template ray<T>(x, y);
    for (int a = 0; a < 3; ++a) {
        o[a] = double(r.o[a]);
        d[a] = double(r.d[a]);
    }
}

inline double distance3(const double* a, const double* b) {
    double s = 0;
    for (int i = 0; i < 3; ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
    return std::sqrt(s);
}

// Whether the caster's answer for the ray (o, d) is ill-conditioned at eps
// cells: moving the origin by +-eps cells along any axis flips its hit/miss
// or moves its hit by more than tol cells.
inline bool illConditioned(const gt::BruteForceCaster& bf, const gt::D3& o, const gt::D3& d, const gt::Hit& h0,
                           Vec3<float> spacing, double eps, double tol) {
    for (int a = 0; a < 3; ++a)
        for (double sgn : {-1.0, 1.0}) {
            gt::D3 o2 = o;
            o2[a] += sgn * eps * double(spacing[a]);
            gt::Hit h = bf.cast(o2, d);
            if (h.hit != h0.hit) return true;
            if (h.hit && distance3(h.p.data(), h0.p.data()) > tol) return true;
        }
    return false;
}

}  // namespace oct::truth
