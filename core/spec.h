// Kernel specialisation (issue 10): what a scene's kernel carries, fixed at
// compile time. The generic kernel decides at run time between opaque and
// transparent compositing and between the exact and the linear test, sizes
// its stacks for the deepest tree (kMaxTreeDepth) and keeps the per-ray
// counters; a specialised kernel has each of these as a constant, so what a
// scene does not use is not in its code. Scene<Vol, Tree, Spec> carries the
// spec; RayContext (core/render.h) and the traversals read it only through
// the members below, so the generic and every specialised kernel run the same
// source and give bit-identical images (the constants are the run-time
// values the scene has, never different ones).
//
// The mechanism is a curated set of template instantiations with a dispatch
// table (CuratedSpecs, withCuratedSpec), not run-time compilation: our
// kernels include the C++ standard library, which NVRTC does not ship, and
// every instantiation is compiled, tested on the CPU and measured ahead of
// time. The set is small on purpose (docs/design.md, "Kernel
// specialisation": its compile-time and binary-size cost).
#pragma once

#include "core/isosurface.h"
#include "core/octree.h"
#include "core/voxel_type.h"

#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

namespace oct {

enum class Compositing : uint8_t { Runtime, Opaque, Transparent };
// Which isosurface test: fixed, or RenderParams::isoTest at run time.
enum class IsoChoice : uint8_t { Runtime, Exact, Linear };
// Shading: fixed lit (headlight Blinn-Phong of the gradient), fixed flat (the
// surface colour, no gradient read), or ShadingParams::lit at run time.
enum class ShadeChoice : uint8_t { Runtime, Lit, Flat };

// A counter that counts nothing: the field type of a specialised kernel's
// per-ray counters when they are left out (core/render.h, BasicRayCounters).
struct NoCount {
    OCT_HOSTDEV NoCount& operator++() { return *this; }
    OCT_HOSTDEV NoCount& operator+=(uint32_t) { return *this; }
    OCT_HOSTDEV operator uint32_t() const { return 0; }
};

// TopCache: the top tree levels pre-cached (core/octree.h TopCachedTree;
// thesis 5.4.1, table 6.5).
template <Compositing C, IsoChoice I, int MaxDepth, bool Count, bool TopCache = false,
          ShadeChoice S = ShadeChoice::Runtime>
struct KernelSpec {
    static_assert(MaxDepth >= 1 && MaxDepth <= kMaxTreeDepth, "stacks are sized for at most kMaxTreeDepth levels");
    static constexpr Compositing kCompositing = C;
    static constexpr IsoChoice kIsoTest = I;
    // Stacks hold MaxDepth - 1 levels; the scene's tree may be no deeper.
    static constexpr int kMaxDepth = MaxDepth;
    static constexpr bool kCount = Count;
    static constexpr bool kTopCache = TopCache;
    static constexpr ShadeChoice kShading = S;
    static constexpr bool kGeneric = C == Compositing::Runtime && I == IsoChoice::Runtime &&
                                     MaxDepth == kMaxTreeDepth && Count && !TopCache && S == ShadeChoice::Runtime;

    // Opaque (first crossing ends the ray) for an opacity `alpha` per crossing.
    OCT_HOSTDEV static constexpr bool opaque(float alpha) {
        return C == Compositing::Opaque ? true : C == Compositing::Transparent ? false : alpha >= 1.0f;
    }
    // The opacity of one crossing: 1 when fixed opaque (the scene's own value).
    OCT_HOSTDEV static constexpr float alpha(float a) { return C == Compositing::Opaque ? 1.0f : a; }
    OCT_HOSTDEV static constexpr IsoTest isoTest(IsoTest t) {
        return I == IsoChoice::Exact ? IsoTest::Exact : I == IsoChoice::Linear ? IsoTest::Linear : t;
    }
    // Whether a crossing is shaded (reads the gradient), for ShadingParams::lit.
    OCT_HOSTDEV static constexpr bool lit(bool l) {
        return S == ShadeChoice::Lit ? true : S == ShadeChoice::Flat ? false : l;
    }
};

// The generic kernel: everything decided at run time, the baseline of
// `--kernel generic`.
using GenericSpec = KernelSpec<Compositing::Runtime, IsoChoice::Runtime, kMaxTreeDepth, true>;

// A spec by value: what the dispatcher picks and the stats report.
struct SpecKey {
    Compositing compositing = Compositing::Runtime;
    IsoChoice isoTest = IsoChoice::Runtime;
    int maxDepth = kMaxTreeDepth;
    bool count = true;
    bool topCache = false;
    ShadeChoice shading = ShadeChoice::Runtime;
    bool operator==(const SpecKey& o) const {
        return compositing == o.compositing && isoTest == o.isoTest && maxDepth == o.maxDepth && count == o.count &&
               topCache == o.topCache && shading == o.shading;
    }
};

template <typename Spec>
constexpr SpecKey specKey() {
    return {Spec::kCompositing, Spec::kIsoTest, Spec::kMaxDepth, Spec::kCount, Spec::kTopCache, Spec::kShading};
}

template <typename... Ts>
struct SpecList {};

// The curated set: opaque with either test and transparent with the exact
// one, stacks for trees of at most 7 levels (every shipped volume at L >= 3;
// 256 cells on a side with 4-cell macro cells) or 9 (up to 1024 at L = 3),
// all lit. The thesis' configuration (opaque, exact, lit) also with the top
// tree levels pre-cached (table 6.5), and opaque exact also flat (no
// gradient: a traversal-only frame). Count is false for the GPU's timed
// kernels and true on the CPU, whose frames report the counters.
constexpr ShadeChoice kLit = ShadeChoice::Lit, kFlat = ShadeChoice::Flat;
template <bool Count>
using CuratedSpecs = SpecList<KernelSpec<Compositing::Opaque, IsoChoice::Exact, 7, Count, false, kLit>,
                              KernelSpec<Compositing::Opaque, IsoChoice::Linear, 7, Count, false, kLit>,
                              KernelSpec<Compositing::Transparent, IsoChoice::Exact, 7, Count, false, kLit>,
                              KernelSpec<Compositing::Opaque, IsoChoice::Exact, 9, Count, false, kLit>,
                              KernelSpec<Compositing::Opaque, IsoChoice::Linear, 9, Count, false, kLit>,
                              KernelSpec<Compositing::Transparent, IsoChoice::Exact, 9, Count, false, kLit>,
                              KernelSpec<Compositing::Opaque, IsoChoice::Exact, 7, Count, true, kLit>,
                              KernelSpec<Compositing::Opaque, IsoChoice::Exact, 9, Count, true, kLit>,
                              KernelSpec<Compositing::Opaque, IsoChoice::Exact, 7, Count, false, kFlat>,
                              KernelSpec<Compositing::Opaque, IsoChoice::Exact, 9, Count, false, kFlat>>;
constexpr int kSpecDepths[] = {7, 9};
// Voxel types with specialised kernels: those of the shipped volumes. The
// trait and the run-time test must name the same types.
template <typename V>
constexpr bool kSpecVoxel = std::is_same_v<V, uint8_t> || std::is_same_v<V, int16_t>;
constexpr bool isSpecVoxelType(VoxelType t) { return t == VoxelType::U8 || t == VoxelType::I16; }

// Calls f(Spec{}) for the curated spec equal to key and returns true, or
// returns false when the set has none.
template <typename F, typename S, typename... Ss>
bool withSpecIn(const SpecKey& key, SpecList<S, Ss...>, F&& f) {
    if (specKey<S>() == key) {
        f(S{});
        return true;
    }
    if constexpr (sizeof...(Ss) > 0)
        return withSpecIn(key, SpecList<Ss...>{}, f);
    else
        return false;
}
template <bool Count, typename F>
bool withCuratedSpec(const SpecKey& key, F&& f) {
    return withSpecIn(key, CuratedSpecs<Count>{}, f);
}

// What `--kernel` asks for: the specialised kernel when the curated set has
// one for the scene, else the generic one (Auto); always the generic one
// (Generic, the baseline).
enum class KernelRequest : uint8_t { Auto, Generic };

// The kernel that runs a scene, and why.
struct KernelChoice {
    SpecKey key;                     // the generic spec's key when generic
    bool specialised = false;
    std::string name;                // e.g. "opaque-exact-d7-nocount", or "generic"
    std::vector<std::string> leftOut;  // what the specialised kernel does not carry
    std::string reason;              // why this kernel
};

inline std::string specName(const SpecKey& k) {
    if (k == specKey<GenericSpec>()) return "generic";
    std::string n = k.compositing == Compositing::Opaque        ? "opaque"
                    : k.compositing == Compositing::Transparent ? "transparent"
                                                                : "any-compositing";
    n += k.isoTest == IsoChoice::Exact ? "-exact" : k.isoTest == IsoChoice::Linear ? "-linear" : "-any-test";
    n += "-d" + std::to_string(k.maxDepth);
    if (k.topCache) n += "-topcache";
    if (k.shading == ShadeChoice::Flat) n += "-flat";
    if (k.shading == ShadeChoice::Runtime) n += "-any-shading";
    if (!k.count) n += "-nocount";
    return n;
}

// The facts of a scene that decide its kernel. `extraReason` is set by a
// backend with conditions of its own (e.g. the GPU's placement and register
// cap): when non-empty, the generic kernel runs for that reason.
struct SpecScene {
    VoxelType type = VoxelType::U8;
    int depth = 1;       // the scene's tree depth
    float alpha = 1.0f;  // RenderParams::alpha
    IsoTest isoTest = IsoTest::Exact;
    bool count = true;   // whether the kernel must count
    std::string extraReason;
    bool topCache = false;  // the top tree levels pre-cached (--tree-cache shared)
    bool lit = true;        // ShadingParams::lit
};

inline KernelChoice chooseKernel(const SpecScene& s, KernelRequest request) {
    KernelChoice c;
    c.key = specKey<GenericSpec>();
    c.name = "generic";
    auto generic = [&](std::string why) {
        c.reason = std::move(why);
        return c;
    };
    if (request == KernelRequest::Generic) return generic("--kernel generic");
    if (!s.extraReason.empty()) return generic(s.extraReason);
    if (!isSpecVoxelType(s.type)) return generic(std::string("no specialised kernels for voxel type ") + voxelTypeName(s.type));
    int depth = 0;
    for (int d : kSpecDepths)
        if (depth == 0 && s.depth <= d) depth = d;
    if (depth == 0) return generic("no specialised kernels for trees of " + std::to_string(s.depth) + " levels");
    const bool opaque = s.alpha >= 1.0f;
    SpecKey k{opaque ? Compositing::Opaque : Compositing::Transparent,
              s.isoTest == IsoTest::Exact ? IsoChoice::Exact : IsoChoice::Linear, depth, s.count, s.topCache,
              s.lit ? ShadeChoice::Lit : ShadeChoice::Flat};
    if (!withCuratedSpec<true>({k.compositing, k.isoTest, k.maxDepth, true, k.topCache, k.shading}, [](auto) {}))
        return generic("no specialised kernel for " + specName(k));
    c.key = k;
    c.specialised = true;
    c.name = specName(k);
    c.leftOut.push_back(opaque ? "transparent compositing" : "the opaque-only path");
    c.leftOut.push_back(k.isoTest == IsoChoice::Exact ? "the linear test" : "the exact test");
    if (depth < kMaxTreeDepth)
        c.leftOut.push_back("stacks for trees of " + std::to_string(depth + 1) + ".." + std::to_string(kMaxTreeDepth) +
                            " levels");
    if (!k.count) c.leftOut.push_back("per-ray counters");
    if (!k.topCache) c.leftOut.push_back("the shared-memory tree pre-cache");
    c.leftOut.push_back(s.lit ? "the unlit (flat) path" : "shading (the gradient's fetches and Blinn-Phong per crossing)");
    c.reason = "the curated set has a kernel for this scene";
    return c;
}

}  // namespace oct
