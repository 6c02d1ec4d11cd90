// The registry of renderers: one traversal struct per variant folder.
// Adding a variant = a folder with its header, one enum value, one line in
// each table below (see README, "Adding a variant").
#pragma once

#include "variants/dda/dda.h"
#include "variants/reference/reference.h"

#include <cstdint>

namespace oct {

enum class RendererKind : uint8_t { Dda, Reference };

constexpr RendererKind kAllRenderers[] = {RendererKind::Dda, RendererKind::Reference};

inline const char* rendererName(RendererKind k) {
    switch (k) {
        case RendererKind::Dda: return DdaTraversal::kName;
        case RendererKind::Reference: return ReferenceTraversal::kName;
    }
    return "?";
}

// Calls f(TraversalStruct{}) for kind k, so callers instantiate templates on
// the traversal type without naming each variant.
template <typename F>
decltype(auto) withTraversal(RendererKind k, F&& f) {
    switch (k) {
        case RendererKind::Dda: return f(DdaTraversal{});
        case RendererKind::Reference: break;
    }
    return f(ReferenceTraversal{});
}

}  // namespace oct
