// The registry of renderers: one traversal struct per variant folder.
// Adding a variant = a folder with its header (and its .cu kernel file), one
// enum value, one line in each table below (see README, "Adding a variant").
#pragma once

#include "variants/dda/dda.h"
#include "variants/fullstack/fullstack.h"
#include "variants/parentstore/parentstore.h"
#include "variants/reference/reference.h"
#include "variants/skipstore/skipstore.h"
#include "variants/stackless/stackless.h"

#include <cstdint>

namespace oct {

enum class RendererKind : uint8_t { Dda, Reference, FullStack, ParentStore, SkipStore, Stackless };

constexpr RendererKind kAllRenderers[] = {RendererKind::Dda,         RendererKind::Reference,
                                          RendererKind::FullStack,   RendererKind::ParentStore,
                                          RendererKind::SkipStore,   RendererKind::Stackless};

// Calls f(TraversalStruct{}) for kind k, so callers instantiate templates on
// the traversal type without naming each variant.
template <typename F>
decltype(auto) withTraversal(RendererKind k, F&& f) {
    switch (k) {
        case RendererKind::Dda: return f(DdaTraversal{});
        case RendererKind::Reference: return f(ReferenceTraversal{});
        case RendererKind::FullStack: return f(FullStackTraversal{});
        case RendererKind::ParentStore: return f(ParentStoreTraversal{});
        case RendererKind::SkipStore: return f(SkipStoreTraversal{});
        case RendererKind::Stackless: break;
    }
    return f(StacklessTraversal{});
}

inline const char* rendererName(RendererKind k) {
    return withTraversal(k, [](auto t) { return decltype(t)::kName; });
}

// Bytes of traversal stack per ray for a tree of `depth` levels (the
// thesis' figures are at depth 10); 0 for the renderers without a stack.
inline uint32_t stackBytes(RendererKind k, int depth) {
    return withTraversal(k, [depth](auto t) { return decltype(t)::stackBytes(depth); });
}

}  // namespace oct
