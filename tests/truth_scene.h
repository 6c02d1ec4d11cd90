// The tests' side of harness/check/truth_scene.h (the recording accessor, the test
// volume, the ray camera, the caster's set-up, shared with `octbench
// stability`): the shared data directory, the Marschner-Lobb voxels and a
// loaded volume of any voxel type as a TestVolume.
#pragma once

#include "harness/data_dir.h"
#include "harness/scenes.h"
#include "harness/check/truth_scene.h"
#include "io/volume_io.h"

#include <cstring>
#include <string>
#include <utility>
#include <vector>

namespace truth {

using namespace oct;
using namespace oct::truth;

// ../shared/data: $OCTBENCH_DATA if set, else the path CMake compiled in.
inline std::string sharedDataDir() { return dataDirectory(); }

// Marschner & Lobb 1994's test signal on n^3 float voxels: the generator
// behind builtin:marschner-lobb (harness/scenes.h).
inline std::vector<float> marschnerLobb(int n) {
    HostVolume h = makeMarschnerLobb(n);
    std::vector<float> v(h.voxelCount());
    std::memcpy(v.data(), h.data.data(), v.size() * sizeof(float));
    return v;
}

// Calls f(TestVolume<V>&) for a loaded HostVolume of any voxel type.
template <typename F>
void withLoaded(const HostVolume& h, int macroLevels, F&& f) {
    Int3 dims{int(h.dims[0]), int(h.dims[1]), int(h.dims[2])};
    Vec3<float> sp{float(h.spacing[0]), float(h.spacing[1]), float(h.spacing[2])};
    auto go = [&](auto tag) {
        using V = decltype(tag);
        std::vector<V> v(h.voxelCount());
        std::memcpy(v.data(), h.data.data(), h.byteSize());
        TestVolume<V> tv(std::move(v), dims, sp, macroLevels);
        f(tv);
    };
    switch (h.type) {
        case VoxelType::U8: go(uint8_t{}); break;
        case VoxelType::I16: go(int16_t{}); break;
        case VoxelType::U16: go(uint16_t{}); break;
        case VoxelType::F32: go(float{}); break;
    }
}

}  // namespace truth
