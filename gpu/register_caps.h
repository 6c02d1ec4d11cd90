// Register caps compiled for every renderer (thesis 6.1.2): 0 = none. Each
// non-zero cap is a separate kernel instantiation with __maxnreg__(cap); the
// uncapped kernel (0, always compiled) and the counting kernel carry no
// attribute. The list is CMake's OCTBENCH_REGISTER_CAPS (default "0"; the
// register-cap study passes its caps, e.g. "0;32;40;48;64;96;128"), written by
// gpu/CMakeLists.txt into the generated octbench_register_caps.h: nvcc splits
// a -D value at commas, so a compile definition cannot carry the list.
#pragma once

#include "octbench_register_caps.h"  // #define OCTBENCH_REGISTER_CAPS 0, 128, ...

namespace oct {

constexpr int kRegisterCaps[] = {OCTBENCH_REGISTER_CAPS};

constexpr bool registerCapCompiled(int cap) {
    for (int c : kRegisterCaps)
        if (c == cap) return true;
    return false;
}
static_assert(registerCapCompiled(0), "OCTBENCH_REGISTER_CAPS must contain 0 (no cap)");

}  // namespace oct
