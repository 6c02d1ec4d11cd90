// What the stability cases (stability_cases_rays.cpp, stability_cases_volumes.cpp,
// stability_cases_masks.cpp)
// share: building their small volumes and placing rays in cell coordinates.
// Internal to the suite; the registry is harness/check/stability.h.
#pragma once

#include "harness/check/stability.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace oct::stability::detail {

using VolumePtr = std::shared_ptr<const AnyVolume>;

inline Vec3<float> halfExtentOf(const AnyVolume& v) {
    return std::visit([](const auto& t) { return t.halfExtent(); }, v);
}
inline Vec3<float> spacingOf(const AnyVolume& v) {
    return std::visit([](const auto& t) { return t.spacing(); }, v);
}

// Cell-space point -> world (world = cell * spacing - halfExtent), in float.
inline Vec3<float> world(const VolumePtr& vol, double cx, double cy, double cz) {
    Vec3<float> h = halfExtentOf(*vol), s = spacingOf(*vol);
    return {float(cx) * s.x - h.x, float(cy) * s.y - h.y, float(cz) * s.z - h.z};
}

template <typename V, typename F>
TestVolume<V> makeVolume(Int3 dims, F&& f, Vec3<float> spacing = {1, 1, 1}, int macroLevels = 3) {
    std::vector<V> v(std::size_t(dims.x) * dims.y * dims.z);
    for (int z = 0; z < dims.z; ++z)
        for (int y = 0; y < dims.y; ++y)
            for (int x = 0; x < dims.x; ++x) v[(std::size_t(z) * dims.y + y) * dims.x + x] = V(f(x, y, z));
    return TestVolume<V>(std::move(v), dims, spacing, macroLevels);
}

// 21x19x17 floats: distance to (10, 9, 8), so a sphere of radius iso; the
// half extent (10, 9, 8) is integral, so lattice points are exact in float.
inline TestVolume<float> blob() {
    return makeVolume<float>({21, 19, 17}, [](int x, int y, int z) {
        return std::sqrt(double((x - 10) * (x - 10) + (y - 9) * (y - 9) + (z - 8) * (z - 8)));
    });
}
constexpr float kBlobIso = 6.3f;

inline TestVolume<uint8_t> smoothU8(Int3 dims, uint32_t seed, Vec3<float> spacing = {1, 1, 1}) {
    std::mt19937 rng(seed);
    return makeVolume<uint8_t>(dims, [&](int x, int y, int z) {
        double r = std::sqrt(double((x - dims.x / 2) * (x - dims.x / 2) + (y - dims.y / 3) * (y - dims.y / 3) +
                                    (z - dims.z / 2) * (z - dims.z / 2)));
        return std::clamp(int(255 - 24 * r) + int(rng() % 40), 0, 255);
    }, spacing);
}

// 15x13x11 floats: `inside` in a ball of radius^2 20 about (7, 6, 5), their
// mean in a shell to radius^2 30, `outside` beyond.
inline TestVolume<float> scaledBlob(float inside, float outside) {
    return makeVolume<float>({15, 13, 11}, [&](int x, int y, int z) {
        int r2 = (x - 7) * (x - 7) + (y - 6) * (y - 6) + (z - 5) * (z - 5);
        return r2 < 20 ? inside : (r2 < 30 ? 0.5f * (inside + outside) : outside);
    });
}

// Unit direction along axis a with the given sign, the other two components
// given (0.0, -0.0 or a tilt).
inline Vec3<float> axisDir(int a, float sign, float other1, float other2) {
    Vec3<float> d{0, 0, 0};
    d[a] = sign;
    d[(a + 1) % 3] = other1;
    d[(a + 2) % 3] = other2;
    return d;
}

inline std::string num(double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    return b;
}

void appendRayCases(std::vector<Case>& out);
void appendVolumeCases(std::vector<Case>& out);
void appendMaskCases(std::vector<Case>& out);

}  // namespace oct::stability::detail
