#include "harness/cpu/cpu_render.h"

#include "core/beam.h"
#include "core/coop.h"
#include "core/octree_build.h"
#include "core/scene.h"
#include "core/parallel.h"
#include "gpu/launch_config.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <map>
#include <mutex>
#include <type_traits>

namespace oct {

void CounterTotals::add(const RayCounters& c) {
    c.forEach([this](int i, uint32_t v) { sum[std::size_t(i)] += v; });
    deepestStack = std::max<uint64_t>(deepestStack, c.maxStackDepth);
}

void CounterTotals::merge(const CounterTotals& o) {
    for (int i = 0; i < kCount; ++i) sum[i] += o.sum[i];
    deepestStack = std::max(deepestStack, o.deepestStack);
}

uint64_t Frame::imageHash() const {
    uint64_t h = 1469598103934665603ull;
    const auto* p = reinterpret_cast<const unsigned char*>(rgba.data());
    for (std::size_t i = 0; i < rgba.size() * sizeof(float); ++i) {
        h ^= p[i];
        h *= 1099511628211ull;
    }
    return h;
}

namespace {

struct RecordingObserver : NullObserver {
    std::vector<Int3>* cells;
    std::vector<Int3>* holding;
    void macroCell(Int3 c) {
        if (cells) cells->push_back(c);
    }
    void cell(Int3 c, bool holdsIso) {
        if (holding && holdsIso) holding->push_back(c);
    }
};

template <typename V>
class PreparedVolumeT final : public PreparedVolume {
public:
    PreparedVolumeT(std::shared_ptr<const HostVolume> v, const OctreeLayout& l)
        : mVolume(std::move(v)), mView(makeView(*mVolume)), mTree(build(mView, l, mBuildMs)) {}

    const HostVolume& volume() const override { return *mVolume; }
    const OctreeLayout& layout() const override { return mTree.layout(); }
    double buildMs() const override { return mBuildMs; }
    const void* octreeNodes() const override { return mTree.nodes().data(); }

    std::array<double, 2> valueRange() const override {
        const V* d = mView.data;
        auto [lo, hi] = std::minmax_element(d, d + mVolume->voxelCount());
        return {double(*lo), double(*hi)};
    }

    CellMaskBuild cellMask(float iso) const override {
        const uint32_t key = cellMaskKey(iso);
        std::lock_guard<std::mutex> lock(mMasksMutex);
        auto it = mMasks.find(key);
        if (it == mMasks.end()) it = mMasks.emplace(key, buildMask(iso)).first;
        const MaskWords& m = it->second;
        return {makeCellMaskView(m.words.data(), mView.cells()), iso, m.words.size() * sizeof(uint64_t), m.buildMs};
    }

    PixelResult<float> traceRay(RendererKind kind, const Ray<float>& ray, const RenderParams& p,
                                std::vector<Int3>* macroCells, std::vector<Int3>* holdingCells,
                                float tStart) const override {
        // Verification rays are given in world space; the camera is unused.
        SceneT scene{mView, mTree.view(), Camera{}, withMasks(kind, p)};
        RecordingObserver obs{{}, macroCells, holdingCells};
        return withTraversal(kind, [&](auto traversal) {
            return oct::traceRay<decltype(traversal), float>(scene, ray, macroCells || holdingCells ? &obs : nullptr,
                                                             -1, tStart);
        });
    }

    std::vector<float> beamStarts(const Camera& camera, float iso, int tile) const override {
        std::vector<float> starts;
        fillBeamStarts(camera, iso, tile, 0, starts);
        return starts;
    }

    Frame renderCpu(RendererKind kind, const FrameSettings& s) const override {
        if (const LaunchProblem p = launchProblem(s.launch, isCooperative(kind), s.render.alpha))
            throw std::invalid_argument(p.reason);
        if (s.coopGroupLanes < 0 || s.coopGroupLanes > 32)
            throw std::invalid_argument("cooperative lanes per ray must be 1..32");
        return s.precision == Precision::Double ? render<double>(kind, s) : render<float>(kind, s);
    }

private:
    using SceneT = Scene<VolumeView<V>, OctreeView<V>>;

    // The frame through the kernel chooseKernel picks (core/spec.h): on the
    // CPU, the curated specs (with counters) exist for float rays and the
    // voxel types kSpecVoxel names.
    template <typename T>
    Frame render(RendererKind kind, const FrameSettings& s) const {
        SpecScene facts{mVolume->type, mTree.layout().depth, s.render.alpha, s.render.isoTest, true, "", s.launch.treeCache,
                        s.render.shading.lit};
        if (!std::is_same_v<T, float>) facts.extraReason = "double precision runs the generic kernel";
        KernelChoice choice = chooseKernel(facts, s.kernel);
        Frame f;
        bool ran = false;
        if constexpr (std::is_same_v<T, float> && kSpecVoxel<V>)
            if (choice.specialised)
                ran = withCuratedSpec<true>(choice.key, [&](auto spec) { f = renderWith<T, decltype(spec)>(kind, s); });
        if (!ran) f = renderWith<T, GenericSpec>(kind, s);
        f.kernel = choice;
        return f;
    }

    template <typename T, typename Spec>
    Frame renderWith(RendererKind kind, const FrameSettings& s) const {
        std::array<MinMax<V>, kCachedTopNodes> top{};  // the GPU's shared-memory copy (core/octree.h)
        auto tree = [&] {
            if constexpr (Spec::kTopCache) {
                fillCachedTop(mTree.view(), top.data(), 0, 1);
                return TopCachedTree<OctreeView<V>, V>{mTree.layout(), mTree.view(), top.data()};
            } else {
                return mTree.view();
            }
        }();
        auto scene = makeScene<Spec>(mView, tree, s.camera, s.width, s.height, withMasks(kind, s.render));
        std::vector<uint32_t> hints;  // the oracle's per-pixel first-hit macro cells: an untimed pre-pass
        if (needsOracleHints(kind)) {
            hints = oracleHints<T>(makeScene(mView, mTree.view(), s.camera, s.width, s.height, s.render), s);
            scene.params.oracleLeaves = hints.data();
        }
        Frame f;
        f.width = s.width;
        f.height = s.height;
        f.rgba.assign(std::size_t(s.width) * s.height * 4, 0.0f);
        if (s.recordHits) f.hitPoints.assign(std::size_t(s.width) * s.height * 3, std::nan(""));
        const int threads = threadCount(s);
        std::vector<CounterTotals> totals(threads);
        std::vector<uint64_t> hits(threads, 0);
        auto t0 = std::chrono::steady_clock::now();
        std::vector<float> starts;  // the beam's pre-pass, inside the frame's time (as on the GPU)
        if (const int tile = s.launch.beam; tile > 0) {
            fillBeamStarts(scene.camera, s.render.iso, tile, s.threads, starts);
            scene.params.beam = {starts.data(), tile, beamTiles(s.width, tile)};
        }
        auto store = [&](int t, int x, int y, const PixelResult<T>& r) {
            const std::size_t i = std::size_t(y) * s.width + x;
            float* px = &f.rgba[i * 4];
            px[0] = r.color.r;
            px[1] = r.color.g;
            px[2] = r.color.b;
            px[3] = r.color.a;
            hits[t] += r.hit ? 1 : 0;
            totals[t].add(r.counters);
            if (s.recordHits && r.hit)
                for (int a = 0; a < 3; ++a) f.hitPoints[i * 3 + a] = double(r.hitPoint[a]);
        };
        std::vector<uint64_t> deferred(threads, 0);
        bool shared = false;  // the cooperative path ran
        withTraversal(kind, [&](auto traversal) {
            using Tr = decltype(traversal);
            if constexpr (kCooperative<Tr>) {
                if (s.launch.coopBudget >= 0) {
                    shared = true;
                    parallelRows(s, [&](int t, int y) {
                        for (int x0 = 0; x0 < s.width; x0 += 32)
                            deferred[t] += cooperativeWarp<Tr, T>(scene, s, x0, y, [&](int x, const PixelResult<T>& r) {
                                store(t, x, y, r);
                            });
                    });
                    return;
                }
            }
            parallelRows(s, [&](int t, int y) {
                for (int x = 0; x < s.width; ++x) store(t, x, y, renderPixel<Tr, T>(scene, x, y));
            });
        });
        f.milliseconds = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        for (int t = 0; t < threads; ++t) {
            f.counters.merge(totals[t]);
            f.hitPixels += hits[t];
        }
        if (s.coopDeferred && shared) {
            *s.coopDeferred = 0;
            for (uint64_t d : deferred) *s.coopDeferred += d;
        }
        return f;
    }

    // Cooperative slow rays on the CPU (core/coop.h): the warp of the 32
    // pixels of row y from x0, every ray first alone, then each deferred one
    // by a group of emulated lanes sized as the kernel sizes it
    // (coopGroupLanes of the warp's deferred count) unless the settings fix
    // it. Calls out(x, result) per pixel; returns the deferred count.
    template <typename Tr, typename T, typename SceneX, typename Out>
    static int cooperativeWarp(const SceneX& scene, const FrameSettings& s, int x0, int y, Out&& out) {
        const uint32_t budget = uint32_t(s.launch.coopBudget);
        const int x1 = std::min(x0 + 32, s.width);
        int late[32], k = 0;
        RayCounters alone[32];
        for (int x = x0; x < x1; ++x) {
            const CoopResult<T> a = traceCoop<Tr, T, SceneX, EmulatedLanes<T>>(
                scene, scene.camera.template ray<T>(x, y), budget, nullptr, y * s.width + x, T(scene.params.beam.startAt(x, y)));
            if (a.deferred)
                alone[k] = a.pixel.counters, late[k++] = x;
            else
                out(x, a.pixel);
        }
        const int lanes = s.coopGroupLanes > 0 ? s.coopGroupLanes : coopGroupLanes(k);
        for (int i = 0; i < k; ++i) {
            EmulatedLanes<T> group;
            group.size = lanes;
            PixelResult<T> r = traceCoop<Tr, T>(scene, scene.camera.template ray<T>(late[i], y), budget, &group,
                                                y * s.width + late[i], T(scene.params.beam.startAt(late[i], y)))
                                   .pixel;
            r.counters = sumCounters(alone[i], r.counters);  // both phases' work
            out(late[i], r);
        }
        return k;
    }

    // Per pixel, the macro cell that holds the reference renderer's first
    // hit, or kNoOracleLeaf (variants/oracle/).
    template <typename T>
    static std::vector<uint32_t> oracleHints(const SceneT& scene, const FrameSettings& s) {
        std::vector<uint32_t> hints(std::size_t(s.width) * std::size_t(s.height), kNoOracleLeaf);
        parallelRows(s, [&](int, int y) {
            for (int x = 0; x < s.width; ++x) {
                LastMacroCellObserver last;
                PixelResult<T> r = renderPixel<ReferenceTraversal, T>(scene, x, y, &last);
                hints[std::size_t(y) * std::size_t(s.width) + std::size_t(x)] = r.hit ? last.leaf : kNoOracleLeaf;
            }
        });
        return hints;
    }

    // p with the masks of its isovalue where it asks for them and the
    // renderer reads them; otherwise p without any.
    RenderParams withMasks(RendererKind kind, RenderParams p) const {
        p.cellMask = readsCellMasks(kind, p) ? cellMask(p.iso).view : CellMaskView{};
        return p;
    }

    // The beam's starts of every tile (core/beam.h), tiles shared out among
    // `threads` threads (0: all).
    void fillBeamStarts(const Camera& camera, float iso, int tile, int threads, std::vector<float>& starts) const {
        if (tile < 1) throw std::invalid_argument("a beam tile is at least 1 pixel wide");
        const int tx = beamTiles(camera.width, tile), ty = beamTiles(camera.height, tile);
        starts.assign(std::size_t(tx) * std::size_t(ty), 0.0f);
        const OctreeView<V> tree = mTree.view();
        const Vec3<float> h = mView.halfExtent();
        parallelChunks(oct::threadCount(threads), ty, 1, [&](int, int64_t y, int64_t) {
            for (int x = 0; x < tx; ++x)
                starts[std::size_t(y) * std::size_t(tx) + std::size_t(x)] =
                    beamTileStart(tree, camera, tile, x, int(y), mView.spacing, h, iso);
        });
    }

    struct MaskWords {
        std::vector<uint64_t> words;
        double buildMs = 0;
    };
    MaskWords buildMask(float iso) const {
        const auto t0 = std::chrono::steady_clock::now();
        MaskWords m;
        m.words.assign(cellMaskLevels(mView.cells()).totalWords, 0);
        const OctreeView<V> tree = mTree.view();
        parallelChunks(oct::threadCount(0), cellMaskBricks(mView.cells()).z, 1, [&](int, int64_t z, int64_t) {
            cellMaskSlice(mView, tree, iso, int(z), m.words.data());
        });
        cellMaskUpperLevels(makeCellMaskView(m.words.data(), mView.cells()), m.words.data());
        m.buildMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        return m;
    }

    static int threadCount(const FrameSettings& s) { return oct::threadCount(s.threads); }

    // Calls row(thread, y) for every image row, rows shared out among
    // threadCount(s) threads (core/parallel.h).
    template <typename F>
    static void parallelRows(const FrameSettings& s, F&& row) {
        parallelChunks(threadCount(s), s.height, 1, [&](int t, int64_t y, int64_t) { row(t, int(y)); });
    }

    static HostOctree<V> build(const VolumeView<V>& view, const OctreeLayout& l, double& ms) {
        const auto t0 = std::chrono::steady_clock::now();
        HostOctree<V> tree(view, l);
        ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        return tree;
    }

    static VolumeView<V> makeView(const HostVolume& v) {
        VolumeView<V> view;
        view.data = reinterpret_cast<const V*>(v.data.data());
        view.dims = {int(v.dims[0]), int(v.dims[1]), int(v.dims[2])};
        view.spacing = {float(v.spacing[0]), float(v.spacing[1]), float(v.spacing[2])};
        return view;
    }

    std::shared_ptr<const HostVolume> mVolume;
    VolumeView<V> mView;
    double mBuildMs = 0;  // before mTree: build() sets it while mTree is initialised
    HostOctree<V> mTree;
    mutable std::mutex mMasksMutex;
    mutable std::map<uint32_t, MaskWords> mMasks;  // by the isovalue's bits
};

}  // namespace

std::unique_ptr<PreparedVolume> PreparedVolume::create(std::shared_ptr<const HostVolume> v, int macroLevels) {
    OctreeLayout l;
    Int3 dims{int(v->dims[0]), int(v->dims[1]), int(v->dims[2])};
    if (!makeOctreeLayout(dims, macroLevels, l))
        throw InputError(v->source + ": cannot build an octree with " + std::to_string(macroLevels) +
                         "-level macro cells (need 2..5 levels and at least 2 voxels per axis)");
    return withVoxelType(v->type, [&](auto tag) -> std::unique_ptr<PreparedVolume> {
        return std::make_unique<PreparedVolumeT<decltype(tag)>>(std::move(v), l);
    });
}

}  // namespace oct
