// Small synthetic volumes the exactness tests share (cell_mask_test,
// beam_test): sparse blobs, float data with NaN, +-Inf, -0.0 and values
// equal to the isovalue 2, and an int16 ramp; and the frame settings and
// camera frame those tests (and march_test, gpu_render_test) view them with.
#pragma once

#include "core/math.h"
#include "harness/cpu/cpu_render.h"
#include "io/volume_io.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <vector>

namespace oct::test {

template <typename V>
 std::shared_ptr<HostVolume> makeHost(Int3 dims, VoxelType type, const std::vector<V>& voxels, Vec3<float> sp) {
    auto v = std::make_shared<HostVolume>();
    v->dims[0] = dims.x, v->dims[1] = dims.y, v->dims[2] = dims.z;
    v->spacing[0] = sp.x, v->spacing[1] = sp.y, v->spacing[2] = sp.z;
    v->type = type;
    v->source = "mask test";
    const auto* bytes = reinterpret_cast<const uint8_t*>(voxels.data());
    v->data.assign(bytes, bytes + voxels.size() * sizeof(V));
    return v;
}

// A uint8 volume of unit spacing whose voxel (x, y, z) is value(x, y, z).
template <typename F>
std::shared_ptr<HostVolume> fieldU8(Int3 dims, F&& value) {
    std::vector<uint8_t> d(std::size_t(dims.x) * dims.y * dims.z);
    for (int z = 0; z < dims.z; ++z)
        for (int y = 0; y < dims.y; ++y)
            for (int x = 0; x < dims.x; ++x) d[(std::size_t(z) * dims.y + y) * dims.x + x] = value(x, y, z);
    return makeHost(dims, VoxelType::U8, d, {1, 1, 1});
}

// Sparse blobs over an empty background (uint8), non-multiple-of-4 dims.
inline std::shared_ptr<HostVolume> blobsU8(Int3 dims, uint32_t seed) {
    std::mt19937 rng(seed);
    std::vector<uint8_t> d(std::size_t(dims.x) * dims.y * dims.z, 0);
    for (int b = 0; b < std::max(1, dims.x * dims.y * dims.z / 400); ++b) {
        Int3 c{int(rng() % dims.x), int(rng() % dims.y), int(rng() % dims.z)};
        int r = 1 + int(rng() % 3);
        for (int z = std::max(0, c.z - r); z <= std::min(dims.z - 1, c.z + r); ++z)
            for (int y = std::max(0, c.y - r); y <= std::min(dims.y - 1, c.y + r); ++y)
                for (int x = std::max(0, c.x - r); x <= std::min(dims.x - 1, c.x + r); ++x)
                    d[(std::size_t(z) * dims.y + y) * dims.x + x] = uint8_t(100 + rng() % 156);
    }
    return makeHost(dims, VoxelType::U8, d, {1.0f, 1.3f, 0.6f});
}

// Float data with NaN, +-Inf, -0.0 and values equal to the isovalue.
inline std::shared_ptr<HostVolume> trickyFloat(Int3 dims, uint32_t seed) {
    std::mt19937 rng(seed);
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    std::vector<float> d(std::size_t(dims.x) * dims.y * dims.z);
    for (int z = 0; z < dims.z; ++z)
        for (int y = 0; y < dims.y; ++y)
            for (int x = 0; x < dims.x; ++x) {
                const float r = std::sqrt(float((x - dims.x / 2) * (x - dims.x / 2) + (y - dims.y / 2) * (y - dims.y / 2) +
                                                (z - dims.z / 2) * (z - dims.z / 2)));
                float v = 6.0f - r;
                switch (rng() % 40) {
                case 0: v = nan; break;
                case 1: v = inf; break;
                case 2: v = -inf; break;
                case 3: v = -0.0f; break;
                case 4: v = 0.0f; break;
                case 5: v = 2.0f; break;  // the isovalue below
                default: break;
                }
                d[(std::size_t(z) * dims.y + y) * dims.x + x] = v;
            }
    return makeHost(dims, VoxelType::F32, d, {1, 1, 1});
}

inline std::shared_ptr<HostVolume> rampI16(Int3 dims) {
    std::vector<int16_t> d(std::size_t(dims.x) * dims.y * dims.z);
    for (int z = 0; z < dims.z; ++z)
        for (int y = 0; y < dims.y; ++y)
            for (int x = 0; x < dims.x; ++x)
                d[(std::size_t(z) * dims.y + y) * dims.x + x] = int16_t((x * 37 + y * 11 - z * 23) % 200 - 100);
    return makeHost(dims, VoxelType::I16, d, {1, 1, 1});
}

// A w x h frame at orbit angle and elevation (degrees), isovalue iso; the rest FrameSettings' defaults.
inline FrameSettings frameSettings(int w, int h, float iso, float angle, float elevation) {
    FrameSettings s;
    s.width = w;
    s.height = h;
    s.camera.angleDeg = angle;
    s.camera.elevationDeg = elevation;
    s.render.iso = iso;
    return s;
}

// The data box's half extent as VolumeView computes it: the orbit camera's frame (core/camera.h).
inline Vec3<float> halfExtentOf(const HostVolume& v) {
    return {0.5f * float(v.dims[0] - 1) * float(v.spacing[0]), 0.5f * float(v.dims[1] - 1) * float(v.spacing[1]),
            0.5f * float(v.dims[2] - 1) * float(v.spacing[2])};
}

}  // namespace oct::test
