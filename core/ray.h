// Rays and the robust ray/box slab test (pbrt-v4 Bounds3::IntersectP; Ize,
// "Robust BVH ray traversal", JCGT 2(2) 2013).
#pragma once

#include "core/math.h"

#include <limits>

namespace oct {

template <typename T>
struct Ray {
    Vec3<T> o, d;
};

// gamma(n) = n*eps / (1 - n*eps), eps = half an ulp of 1 (pbrt-v4 3.9.1).
template <typename T>
OCT_HOSTDEV constexpr T gammaBound(int n) {
    return (T(n) * (std::numeric_limits<T>::epsilon() / 2)) / (T(1) - T(n) * (std::numeric_limits<T>::epsilon() / 2));
}

template <typename T>
struct BoxHit {
    bool hit;
    T t0, t1;
};

// Slab test of r against [lo, hi] restricted to t in [tMin, tMax]. The near
// and far planes are chosen by the sign bit of the inverse direction
// (Williams et al. 2005), so -0.0 gives -inf and picks its planes like a
// negative direction, and a swap never sees a NaN. A NaN from 0*inf (origin
// on a slab plane, parallel ray) never updates t0/t1 because each update is
// a comparison that is false for NaN. tFar is widened by 1 + 2*gamma(3) so
// that rounding never turns a hit into a miss (pbrt-v4).
template <typename T>
OCT_HOSTDEV BoxHit<T> intersectBox(const Ray<T>& r, Vec3<T> lo, Vec3<T> hi, T tMin, T tMax) {
    T t0 = tMin, t1 = tMax;
    for (int a = 0; a < 3; ++a) {
        T inv = T(1) / r.d[a];
        bool neg = std::signbit(inv);
        T tNear = ((neg ? hi[a] : lo[a]) - r.o[a]) * inv;
        T tFar = ((neg ? lo[a] : hi[a]) - r.o[a]) * inv;
        tFar *= T(1) + T(2) * gammaBound<T>(3);
        t0 = tNear > t0 ? tNear : t0;
        t1 = tFar < t1 ? tFar : t1;
        if (t0 > t1) return {false, t0, t1};
    }
    return {true, t0, t1};
}

}  // namespace oct
