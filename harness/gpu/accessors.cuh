// Texture-backed twins of VolumeView and OctreeView (core/volume.h,
// core/octree.h): the same member functions, so Scene<Vol, Tree> and every
// traversal run unchanged on them. Device code only reads the textures; the
// host pass of nvcc sees stubs.
#pragma once

#include "core/octree.h"
#include "core/volume.h"

#include <cuda_runtime.h>

namespace oct {

// Volume in a 3D CUDA array: point sampling, unnormalised coordinates, clamp.
// Voxel (x,y,z) is texel (x,y,z), read at its centre (x+0.5) so the
// hardware's fixed-point coordinate rounding never picks a neighbour.
// corners/sample/gradient repeat VolumeView's arithmetic exactly (they call
// at(), which differs); keep them in step with core/volume.h.
template <typename V>
struct TexVolumeView {
    cudaTextureObject_t tex = 0;
    Int3 dims{0, 0, 0};
    Vec3<float> spacing{1, 1, 1};

    OCT_HOSTDEV Int3 cells() const { return {dims.x - 1, dims.y - 1, dims.z - 1}; }

    OCT_HOSTDEV float at(int x, int y, int z) const {
#ifdef __CUDA_ARCH__
        return float(tex3D<V>(tex, float(x) + 0.5f, float(y) + 0.5f, float(z) + 0.5f));
#else
        (void)x, (void)y, (void)z;
        return 0.0f;  // never called: the host renders through VolumeView
#endif
    }

    template <typename T>
    OCT_HOSTDEV CellCorners<T> corners(Int3 c) const {
        CellCorners<T> r;
        for (int k = 0; k < 2; ++k)
            for (int j = 0; j < 2; ++j)
                for (int i = 0; i < 2; ++i) r.v[i + 2 * j + 4 * k] = T(at(c.x + i, c.y + j, c.z + k));
        return r;
    }

    template <typename T>
    OCT_HOSTDEV T sample(Vec3<T> p) const {
        Int3 c;
        Vec3<T> f;
        for (int a = 0; a < 3; ++a) {
            T q = tclamp(p[a], T(0), T(dims[a] - 1));
            int i = int(q);
            if (i > dims[a] - 2) i = dims[a] - 2;
            c[a] = i;
            f[a] = q - T(i);
        }
        return trilinear(corners<T>(c), f);
    }

    template <typename T>
    OCT_HOSTDEV Vec3<T> gradient(Vec3<T> p) const {
        Vec3<T> g;
        for (int a = 0; a < 3; ++a) {
            Vec3<T> lo = p, hi = p;
            lo[a] -= T(0.5);
            hi[a] += T(0.5);
            g[a] = (sample(hi) - sample(lo)) / T(spacing[a]);
        }
        return g;
    }

    OCT_HOSTDEV Vec3<float> halfExtent() const {
        return {0.5f * float(dims.x - 1) * spacing.x, 0.5f * float(dims.y - 1) * spacing.y,
                0.5f * float(dims.z - 1) * spacing.z};
    }
};

// One node's (min, max) as one texel (thesis 5.2.1: "uchar2 for 8-bit data,
// ushort2 for 16-bit data"), so a node is one fetch.
template <typename V>
struct NodeTexel;
template <>
struct NodeTexel<uint8_t> {
    using Type = uchar2;
};
template <>
struct NodeTexel<int16_t> {
    using Type = short2;
};
template <>
struct NodeTexel<uint16_t> {
    using Type = ushort2;
};
template <>
struct NodeTexel<float> {
    using Type = float2;
};
template <typename V>
using NodeTexelT = typename NodeTexel<V>::Type;
static_assert(sizeof(uchar2) == sizeof(MinMax<uint8_t>) && sizeof(short2) == sizeof(MinMax<int16_t>) &&
                  sizeof(float2) == sizeof(MinMax<float>),
              "a node texel must have MinMax's layout: the host copies nodes byte for byte");

// Octree in a 2D CUDA array of width layout.width2D at layout.index2D(linear)
// (thesis 5.2.1), point sampled; the values are read as stored, not
// normalised, so mayContain compares exactly what OctreeView compares.
template <typename V>
struct TexOctreeView {
    OctreeLayout layout;
    cudaTextureObject_t tex = 0;

    OCT_HOSTDEV MinMax<V> node(int level, Int3 c) const {
#ifdef __CUDA_ARCH__
        OctreeLayout::Index2D i = layout.index2D(layout.linearIndex(level, c));
        NodeTexelT<V> t = tex2D<NodeTexelT<V>>(tex, float(i.x) + 0.5f, float(i.y) + 0.5f);
        return {V(t.x), V(t.y)};
#else
        (void)level, (void)c;
        return {V(1), V(0)};  // never called: the host renders through OctreeView
#endif
    }
    OCT_HOSTDEV bool mayContain(int level, Int3 c, float iso) const {
        MinMax<V> n = node(level, c);
        return float(n.lo) <= iso && iso <= float(n.hi);
    }
};

}  // namespace oct
