// Headlight Blinn-Phong shading of the isosurface and front-to-back
// compositing with early ray termination (thesis 5.4.2).
#pragma once

#include "core/math.h"

#include <limits>

namespace oct {

struct ShadingParams {
    // false: every crossing takes `color` unlit, and no gradient is read (a
    // mask of the surface: what a traversal-only benchmark needs; `--shading
    // flat`). Its specialised kernels carry no gradient code (core/spec.h).
    bool lit = true;
    Vec3<float> color{0.90f, 0.82f, 0.70f};
    float ambient = 0.12f, diffuse = 0.78f, specular = 0.35f, shininess = 32.0f;
};

// Light at the eye: the half vector equals the view vector. Two-sided, so the
// normal is flipped towards the viewer. A gradient without a direction --
// zero, or not finite because the central differences read a NaN or Inf
// voxel (such cells themselves are empty: no isovalue lies in their corner
// range) -- shades as facing it, so no NaN reaches the image.
template <typename T>
OCT_HOSTDEV Vec3<T> shadeHeadlight(Vec3<T> gradient, Vec3<T> rayDir, const ShadingParams& s) {
    Vec3<T> v = -rayDir;
    T len = length(gradient);
    Vec3<T> n = (len > T(0) && len < std::numeric_limits<T>::infinity()) ? gradient * (T(1) / len) : v;
    T ndotv = dot(n, v);
    if (ndotv < T(0)) ndotv = -ndotv;
    T spec = std::pow(ndotv, T(s.shininess));
    T k = T(s.ambient) + T(s.diffuse) * ndotv;
    return {T(s.color.x) * k + T(s.specular) * spec, T(s.color.y) * k + T(s.specular) * spec,
            T(s.color.z) * k + T(s.specular) * spec};
}

// Front-to-back "over": one isosurface crossing of opacity alpha.
template <typename T>
OCT_HOSTDEV void compositeOver(RGBA& acc, Vec3<T> c, float alpha) {
    float w = (1.0f - acc.a) * alpha;
    acc.r += w * float(c.x);
    acc.g += w * float(c.y);
    acc.b += w * float(c.z);
    acc.a += w;
}

}  // namespace oct
