// Voxel scalar types octbench reads (thesis 5.2.1 stores 8- and 16-bit data;
// float32 is added for simulation volumes).
#pragma once

#include "core/hostdev.h"

#include <cstddef>
#include <cstdint>

namespace oct {

enum class VoxelType : uint8_t { U8, I16, U16, F32 };

OCT_HOSTDEV constexpr std::size_t voxelBytes(VoxelType t) {
    return t == VoxelType::U8 ? 1 : (t == VoxelType::F32 ? 4 : 2);
}

inline const char* voxelTypeName(VoxelType t) {
    switch (t) {
        case VoxelType::U8: return "uint8";
        case VoxelType::I16: return "int16";
        case VoxelType::U16: return "uint16";
        case VoxelType::F32: return "float32";
    }
    return "?";
}

}  // namespace oct
