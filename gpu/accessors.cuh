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
// hardware's fixed-point coordinate rounding never picks a neighbour. The
// reconstruction (corners, sample, gradient) is VolumeView's, from
// VolumeSampling.
template <typename V>
struct TexVolumeView : VolumeSampling<TexVolumeView<V>> {
    using Voxel = V;
    cudaTextureObject_t tex = 0;
    Int3 dims{0, 0, 0};
    Vec3<float> spacing{1, 1, 1};

    OCT_HOSTDEV V voxel(int x, int y, int z) const {
#ifdef __CUDA_ARCH__
        return tex3D<V>(tex, float(x) + 0.5f, float(y) + 0.5f, float(z) + 0.5f);
#else
        (void)x, (void)y, (void)z;
        return V(0);  // never called: the host renders through VolumeView
#endif
    }

    // VolumeSampling's cornerVoxels with each axis' two texel centres as x +
    // 0.5 and x + 1.5 from one conversion: the same coordinates bit for bit
    // (x + 1.5 is exact in float for x < 2^23 - 2; textures are at most
    // 16384 texels on a side), two instructions
    // fewer per axis in every cell step.
    OCT_HOSTDEV CellVoxels<V> cornerVoxels(Int3 c) const {
        CellVoxels<V> r;
#ifdef __CUDA_ARCH__
        const float x0 = float(c.x) + 0.5f, y0 = float(c.y) + 0.5f, z0 = float(c.z) + 0.5f;
        const float x[2] = {x0, x0 + 1.0f}, y[2] = {y0, y0 + 1.0f}, z[2] = {z0, z0 + 1.0f};
        OCT_UNROLL for (int k = 0; k < 2; ++k)
            OCT_UNROLL for (int j = 0; j < 2; ++j)
                OCT_UNROLL for (int i = 0; i < 2; ++i) r.v[i + 2 * j + 4 * k] = tex3D<V>(tex, x[i], y[j], z[k]);
#else
        (void)c;
        for (V& v : r.v) v = V(0);  // never called, as voxel()
#endif
        return r;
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
    using Voxel = V;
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
    OCT_HOSTDEV bool mayContain(int level, Int3 c, float iso) const { return holds(node(level, c), iso); }
};

}  // namespace oct
