// A seeded random uint8 volume for the renderer tests (render_test, coop_test):
// anisotropic spacing; smooth: a noisy blob (surfaces with structure), else
// uniform noise (most macro cells non-empty, most cells holding the isovalue).
#pragma once

#include "core/math.h"
#include "io/volume_io.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <random>
#include <vector>

// The voxels, x fastest: smooth, a noisy blob; else uniform noise.
inline std::vector<uint8_t> randomVoxels(oct::Int3 dims, uint32_t seed, bool smooth) {
    std::vector<uint8_t> v(std::size_t(dims.x) * std::size_t(dims.y) * std::size_t(dims.z));
    std::mt19937 rng(seed);
    for (int z = 0; z < dims.z; ++z)
        for (int y = 0; y < dims.y; ++y)
            for (int x = 0; x < dims.x; ++x) {
                float r = std::sqrt(float((x - dims.x / 2) * (x - dims.x / 2) + (y - dims.y / 3) * (y - dims.y / 3) +
                                          (z - dims.z / 2) * (z - dims.z / 2)));
                int val = smooth ? int(255 - 12 * r) + int(rng() % 40) : int(rng() % 256);
                v[(std::size_t(z) * dims.y + y) * dims.x + x] = uint8_t(std::clamp(val, 0, 255));
            }
    return v;
}

inline std::shared_ptr<oct::HostVolume> randomVolume(oct::Int3 dims, uint32_t seed, bool smooth) {
    auto v = std::make_shared<oct::HostVolume>();
    v->dims[0] = dims.x, v->dims[1] = dims.y, v->dims[2] = dims.z;
    v->type = oct::VoxelType::U8;
    v->spacing[0] = 1.0, v->spacing[1] = 0.7, v->spacing[2] = 1.9;
    v->source = "random";
    v->data = randomVoxels(dims, seed, smooth);
    return v;
}
