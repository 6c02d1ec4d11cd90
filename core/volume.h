// Volume view: a non-owning, device-copyable window onto voxel data.
// Voxel (i,j,k) sits at cell-space point (i,j,k); trilinear cell (i,j,k) spans
// [i,i+1]x[j,j+1]x[k,k+1]. World space is cell space scaled by the voxel
// spacing and centred on the origin, so anisotropic volumes keep their shape.
#pragma once

#include "core/math.h"
#include "core/isosurface.h"

#include <cstddef>
#include <type_traits>

namespace oct {

// The 8 corner voxels of a trilinear cell as stored, v[i + 2j + 4k] =
// rho_ijk in the volume's own voxel type.
template <typename V>
struct CellVoxels {
    V v[8];

    // Their range, in the voxel type: the empty-cell test (render.h) needs
    // no conversion of the eight values, only of these two. Converting is
    // exact and monotone for every voxel type (core/voxel_type.h), so
    // T(float(lo)) is the minimum of the converted corners, bit for bit.
    // Integers reduce as a tree (three dependent steps, not seven: integer
    // min and max are associative); floats in the corners' order, the order
    // that decides what a NaN corner does.
    OCT_HOSTDEV V lo() const { return reduce([](V a, V b) { return minOf(a, b); }); }
    OCT_HOSTDEV V hi() const { return reduce([](V a, V b) { return maxOf(a, b); }); }

    template <typename F>
    OCT_HOSTDEV V reduce(F f) const {
        if constexpr (std::is_integral_v<V>) {
            return f(f(f(v[0], v[1]), f(v[2], v[3])), f(f(v[4], v[5]), f(v[6], v[7])));
        } else {
            V m = v[0];
            OCT_UNROLL for (int i = 1; i < 8; ++i) m = f(m, v[i]);
            return m;
        }
    }
    // The corner values in the arithmetic type T: the values every accessor's
    // at() gives (float), then T.
    template <typename T>
    OCT_HOSTDEV CellCorners<T> as() const {
        CellCorners<T> r;
        OCT_UNROLL for (int i = 0; i < 8; ++i) r.v[i] = T(float(v[i]));
        return r;
    }
};

// The reconstruction every volume accessor shares (CRTP): Derived provides
// the type Voxel, voxel(x, y, z) (the stored value), dims and spacing.
// VolumeView reads plain memory; the GPU's TexVolumeView
// (gpu/accessors.cuh) reads a 3D texture.
template <typename Derived>
struct VolumeSampling {
    OCT_HOSTDEV const Derived& self() const { return static_cast<const Derived&>(*this); }
    OCT_HOSTDEV Int3 cells() const { return {self().dims.x - 1, self().dims.y - 1, self().dims.z - 1}; }

    // Voxel (x, y, z) as a float: every reconstruction reads the data as this.
    OCT_HOSTDEV float at(int x, int y, int z) const { return float(self().voxel(x, y, z)); }

    // The 8 corner voxels of trilinear cell c, as stored (an accessor may
    // have its own, reading the same values).
    OCT_HOSTDEV auto cornerVoxels(Int3 c) const {
        CellVoxels<typename Derived::Voxel> r;
        OCT_UNROLL for (int k = 0; k < 2; ++k)
            OCT_UNROLL for (int j = 0; j < 2; ++j)
                OCT_UNROLL for (int i = 0; i < 2; ++i) r.v[i + 2 * j + 4 * k] = self().voxel(c.x + i, c.y + j, c.z + k);
        return r;
    }

    // The 8 corner values of trilinear cell c, v[i + 2j + 4k] = rho_ijk.
    template <typename T>
    OCT_HOSTDEV CellCorners<T> corners(Int3 c) const {
        return self().cornerVoxels(c).template as<T>();
    }

    // Trilinear reconstruction at cell-space point p (clamped to the data).
    template <typename T>
    OCT_HOSTDEV T sample(Vec3<T> p) const {
        const Int3 dims = self().dims;
        Int3 c;
        Vec3<T> f;
        OCT_UNROLL for (int a = 0; a < 3; ++a) {
            // A NaN coordinate (march's crossing between NaN samples) reads
            // voxel 0, not memory outside the data: !(p >= 0) catches it.
            T q = !(p[a] >= T(0)) ? T(0) : minOf(p[a], T(dims[a] - 1));
            int i = int(q);
            if (i > dims[a] - 2) i = dims[a] - 2;
            c[a] = i;
            f[a] = q - T(i);
        }
        return trilinear(corners<T>(c), f);
    }

    // Central-difference gradient of the trilinear field, in world units
    // (thesis 5.4.2 shades with the volume gradient).
    template <typename T>
    OCT_HOSTDEV Vec3<T> gradient(Vec3<T> p) const {
        Vec3<T> g;
        OCT_UNROLL for (int a = 0; a < 3; ++a) {
            Vec3<T> lo = p, hi = p;
            lo[a] -= T(0.5);
            hi[a] += T(0.5);
            g[a] = divideBySpacing(sample(hi) - sample(lo), T(self().spacing[a]));
        }
        return g;
    }

    // Half the world-space extent of the data box; world = cell * spacing - half.
    OCT_HOSTDEV Vec3<float> halfExtent() const {
        const Int3 d = self().dims;
        const Vec3<float> s = self().spacing;
        return {0.5f * float(d.x - 1) * s.x, 0.5f * float(d.y - 1) * s.y, 0.5f * float(d.z - 1) * s.z};
    }
};

template <typename V>
struct VolumeView : VolumeSampling<VolumeView<V>> {
    using Voxel = V;
    const V* data = nullptr;
    Int3 dims{0, 0, 0};            // voxels per axis, each >= 2
    Vec3<float> spacing{1, 1, 1};  // world units per voxel step

    OCT_HOSTDEV V voxel(int x, int y, int z) const {
        return data[(std::size_t(z) * std::size_t(dims.y) + std::size_t(y)) * std::size_t(dims.x) + std::size_t(x)];
    }
};

}  // namespace oct
