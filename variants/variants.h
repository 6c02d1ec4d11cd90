// The registry of renderers: one type list of traversal structs (pbrt-v4's
// TaggedPointer habit), from which the renderer index, the list of all
// renderers, name lookup and dispatch are generated. Adding a variant = its
// folder (header and .cu), one #include and one entry in Traversals below,
// and one octbench_add_variant() line in variants/CMakeLists.txt (README,
// "Adding a variant").
#pragma once

#include "core/coop.h"
#include "variants/dda/dda.h"
#include "variants/esvo/esvo.h"
#include "variants/fullstack/fullstack.h"
#include "variants/march/march.h"
#include "variants/parentstore/parentstore.h"
#include "variants/reference/reference.h"
#include "variants/skipstore/skipstore.h"
#include "variants/oracle/oracle.h"
#include "variants/params.h"
#include "variants/stackless/stackless.h"
#include "variants/stackless_thesis/stackless_thesis.h"
#include "variants/wide/wide.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <type_traits>
#include <vector>

namespace oct {

template <typename... Ts>
struct TypeList {
    static constexpr std::size_t size = sizeof...(Ts);
};

// Every renderer, in the order tables and `--renderer all` list them.
using Traversals = TypeList<DdaTraversal, ReferenceTraversal, FullStackTraversal, ParentStoreTraversal,
                            SkipStoreTraversal, StacklessTraversal, StacklessThesisTraversal, WideTraversal,
                            EsvoTraversal, MarchTraversal, OracleTraversal>;

namespace detail {
template <std::size_t I, typename L>
struct TypeAt;
template <std::size_t I, typename T, typename... Ts>
struct TypeAt<I, TypeList<T, Ts...>> : TypeAt<I - 1, TypeList<Ts...>> {};
template <typename T, typename... Ts>
struct TypeAt<0, TypeList<T, Ts...>> {
    using type = T;
};

template <typename T, typename L>
struct IndexOf;
template <typename T, typename... Ts>
struct IndexOf<T, TypeList<T, Ts...>> : std::integral_constant<std::size_t, 0> {};
template <typename T, typename U, typename... Ts>
struct IndexOf<T, TypeList<U, Ts...>> : std::integral_constant<std::size_t, 1 + IndexOf<T, TypeList<Ts...>>::value> {};
}  // namespace detail

// A renderer: its traversal's position in Traversals.
enum class RendererKind : uint8_t {};
constexpr int kRendererCount = int(Traversals::size);

template <typename Traversal>
constexpr RendererKind kRendererOf = RendererKind(detail::IndexOf<Traversal, Traversals>::value);

// The two renderers the harness treats specially: `reference` is what every
// image and macro-cell sequence is compared with; `dda` walks cells, not
// macro cells, so only its colour is compared ray by ray.
constexpr RendererKind kReferenceRenderer = kRendererOf<ReferenceTraversal>;
constexpr RendererKind kDdaRenderer = kRendererOf<DdaTraversal>;

constexpr std::array<RendererKind, kRendererCount> kAllRenderers = [] {
    std::array<RendererKind, kRendererCount> a{};
    for (int i = 0; i < kRendererCount; ++i) a[std::size_t(i)] = RendererKind(i);
    return a;
}();

// Calls f(TraversalStruct{}) for kind k, so callers instantiate templates on
// the traversal type without naming each variant.
template <std::size_t I = 0, typename F>
decltype(auto) withTraversal(RendererKind k, F&& f) {
    if constexpr (I + 1 < Traversals::size)
        if (std::size_t(k) != I) return withTraversal<I + 1>(k, std::forward<F>(f));
    return f(typename detail::TypeAt<I, Traversals>::type{});
}

inline const char* rendererName(RendererKind k) {
    return withTraversal(k, [](auto t) { return decltype(t)::kName; });
}

// The renderer called `name` (e.g. "stackless", "stackless-thesis"); false
// when there is none.
inline bool findRenderer(const char* name, RendererKind& out) {
    for (RendererKind k : kAllRenderers)
        if (std::strcmp(name, rendererName(k)) == 0) {
            out = k;
            return true;
        }
    return false;
}

namespace detail {
template <typename T, typename = void>
struct ExactTrait : std::true_type {};
template <typename T>
struct ExactTrait<T, std::void_t<decltype(T::kExact)>> : std::bool_constant<T::kExact> {};
template <typename T, typename = void>
struct HintsTrait : std::false_type {};
template <typename T>
struct HintsTrait<T, std::void_t<decltype(T::kNeedsOracleHints)>> : std::bool_constant<T::kNeedsOracleHints> {};
template <typename T, typename = void>
struct MasksTrait : std::true_type {};
template <typename T>
struct MasksTrait<T, std::void_t<decltype(T::kCellMasks)>> : std::bool_constant<T::kCellMasks> {};
template <typename T, typename = void>
struct NeedsMasksTrait : std::false_type {};
template <typename T>
struct NeedsMasksTrait<T, std::void_t<decltype(T::kNeedsCellMasks)>> : std::bool_constant<T::kNeedsCellMasks> {};
template <typename T, typename = void>
struct TreeLeavesTrait : std::true_type {};
template <typename T>
struct TreeLeavesTrait<T, std::void_t<decltype(T::kTreeLeaves)>> : std::bool_constant<T::kTreeLeaves> {};
template <typename T, typename = void>
struct SamplesTrait : std::false_type {};
template <typename T>
struct SamplesTrait<T, std::void_t<decltype(T::kSamples)>> : std::bool_constant<T::kSamples> {};
}  // namespace detail

// The knobs a renderer declares (its traversal's kParams; variants/params.h),
// in declaration order; empty for most.
struct RendererParams {
    const RendererParam* first = nullptr;
    std::size_t count = 0;
    const RendererParam* begin() const { return first; }
    const RendererParam* end() const { return first + count; }
    bool empty() const { return count == 0; }
};

namespace detail {
template <typename T, typename = void>
struct ParamsTrait {
    static RendererParams get() { return {}; }
};
template <typename T>
struct ParamsTrait<T, std::void_t<decltype(T::kParams)>> {
    static RendererParams get() { return {T::kParams, std::size(T::kParams)}; }
};
}  // namespace detail

// Exact renderers give the reference's image bit for bit; the equivalence
// tests and `--renderer all`'s identity check hold them to it. The others
// (`stackless-thesis`: the thesis' float threshold; `march`: fixed-step
// sampling) are compared with the
// reference and their differences reported, not required to vanish.
// A traversal says `static constexpr bool kExact = false;` to opt out.
inline bool isExact(RendererKind k) {
    return withTraversal(k, [](auto t) { return detail::ExactTrait<decltype(t)>::value; });
}

// The oracle renders an image only with per-pixel hints from a reference
// pre-pass (RenderParams::oracleLeaves); it cannot trace a lone ray, so
// ray-by-ray verification leaves it out.
inline bool needsOracleHints(RendererKind k) {
    return withTraversal(k, [](auto t) { return detail::HintsTrait<decltype(t)>::value; });
}

// Whether the renderer reads occupancy masks when they are asked for
// (RenderParams::cellMasks, core/cell_mask.h): every one but those that say
// `static constexpr bool kCellMasks = false;`: dda, the plain baseline every
// comparison is against, and march, which samples instead of testing cells.
inline bool usesCellMasks(RendererKind k) {
    return withTraversal(k, [](auto t) { return detail::MasksTrait<decltype(t)>::value; });
}
// Whether the masks are the renderer's own structure, read whatever
// RenderParams::cellMasks says (`wide`, whose occupancy tree they are).
inline bool needsCellMasks(RendererKind k) {
    return withTraversal(k, [](auto t) { return detail::NeedsMasksTrait<decltype(t)>::value; });
}
// Whether a render of renderer k reads masks: they are asked for
// (RenderParams::cellMasks) and k reads them, or k always does.
inline bool readsCellMasks(RendererKind k, bool asked) { return (asked && usesCellMasks(k)) || needsCellMasks(k); }
inline bool readsCellMasks(RendererKind k, const RenderParams& p) { return readsCellMasks(k, p.cellMasks); }
// Whether the renderer enters the octree's macro cells, so that its sequence
// of them is the reference's (verification compares them): every one but
// dda (cells) and wide (the masks' 4^3-cell bricks), which verification
// holds to the reference's sequence of holding cells instead.
inline bool walksTreeLeaves(RendererKind k) {
    return withTraversal(k, [](auto t) { return detail::TreeLeavesTrait<decltype(t)>::value; });
}

inline RendererParams rendererParams(RendererKind k) {
    return withTraversal(k, [](auto t) { return detail::ParamsTrait<decltype(t)>::get(); });
}

// Every renderer's knobs, in registry order: the columns of results that
// hold any renderer's rows (`octbench error`'s CSV).
inline std::vector<const RendererParam*> allRendererParams() {
    std::vector<const RendererParam*> all;
    for (RendererKind k : kAllRenderers)
        for (const RendererParam& p : rendererParams(k)) all.push_back(&p);
    return all;
}

// Copies every renderer's declared knobs from `knobs` into `to` (nothing
// else of `knobs` is read).
inline void applyRendererParams(RenderParams& to, const RenderParams& knobs) {
    for (const RendererParam* p : allRendererParams()) p->set(to, p->get(knobs));
}

// A renderer that samples the field at fixed steps (`march`, kSamples)
// instead of testing cells: it has no iso test (RenderParams::isoTest) and
// no cell steps to record.
inline bool samplesField(RendererKind k) {
    return withTraversal(k, [](auto t) { return detail::SamplesTrait<decltype(t)>::value; });
}

// Whether the renderer has a cooperative slow-ray mode (core/coop.h): every
// one that walks macro cells one after another.
inline bool isCooperative(RendererKind k) {
    return withTraversal(k, [](auto t) { return kCooperative<decltype(t)>; });
}

// Bytes of traversal stack per ray for a tree of `depth` levels (the
// thesis' figures are at depth 10); 0 for the renderers without a stack.
inline uint32_t stackBytes(RendererKind k, int depth) {
    return withTraversal(k, [depth](auto t) { return decltype(t)::stackBytes(depth); });
}

}  // namespace oct
