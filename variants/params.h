// The knobs a renderer declares that it reads from RenderParams, beyond the
// ones every renderer shares (iso, the iso test, compositing, shading): its
// traversal's `kParams`, an array of RendererParam. The harness builds every
// per-renderer piece from them (variants.h's rendererParams): the options of
// render, run and verify (--KEY, '_' written '-'), the bench's axes, name
// and label, and the keys of the JSON and CSV results. A renderer with a new
// knob is a RenderParams field plus one entry in its own header.
#pragma once

#include "core/render.h"

#include <cstdint>
#include <cstdio>
#include <string>

namespace oct {

struct RendererParam {
    enum class Type : uint8_t { Real, Integer, Flag };
    const char* key;   // results and label key; the option is --key with '-' for '_'
    const char* tag;   // the bench name's token: tag then value ("thr0.01")
    const char* help;  // the option's help, after "RENDERER: "
    Type type;
    float RenderParams::*real;
    int RenderParams::*integer;
    bool RenderParams::*flag;
    double min, max;   // Real, Integer: the accepted range (inclusive)
    bool alwaysNamed;  // the bench name carries it at its default value too

    static constexpr RendererParam makeReal(const char* key, const char* tag, const char* help, float RenderParams::*m,
                                            double min, double max, bool alwaysNamed = false) {
        return {key, tag, help, Type::Real, m, nullptr, nullptr, min, max, alwaysNamed};
    }
    static constexpr RendererParam makeInteger(const char* key, const char* tag, const char* help,
                                               int RenderParams::*m, int min, int max, bool alwaysNamed = false) {
        return {key, tag, help, Type::Integer, nullptr, m, nullptr, double(min), double(max), alwaysNamed};
    }
    static constexpr RendererParam makeFlag(const char* key, const char* tag, const char* help, bool RenderParams::*m,
                                            bool alwaysNamed = false) {
        return {key, tag, help, Type::Flag, nullptr, nullptr, m, 0, 1, alwaysNamed};
    }

    double get(const RenderParams& p) const {
        return type == Type::Real ? double(p.*real) : type == Type::Integer ? double(p.*integer) : (p.*flag ? 1 : 0);
    }
    void set(RenderParams& p, double v) const {
        if (type == Type::Real) p.*real = float(v);
        else if (type == Type::Integer) p.*integer = int(v);
        else p.*flag = v != 0;
    }
    bool isDefault(const RenderParams& p) const { return get(p) == get(RenderParams{}); }
    // Whether v may be set: in [min, max], a whole number for Integer, 0 or 1 for Flag.
    bool accepts(double v) const {
        if (!(v >= min && v <= max)) return false;
        return type == Type::Real || v == double(int64_t(v));
    }
    // The value as results and names print it: %g, or a whole number.
    std::string text(const RenderParams& p) const { return number(get(p)); }
    // The accepted range, as an error message names it: "[0, 64]".
    std::string range() const { return "[" + number(min) + ", " + number(max) + "]"; }
    // v as this knob's values print: %g (Real), a whole number (Integer, Flag).
    std::string number(double v) const {
        char b[32];
        if (type == Type::Real) std::snprintf(b, sizeof b, "%g", v);
        else std::snprintf(b, sizeof b, "%d", int(v));
        return b;
    }
    std::string option() const {
        std::string o = std::string("--") + key;
        for (char& c : o)
            if (c == '_') c = '-';
        return o;
    }
};

}  // namespace oct
