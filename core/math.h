// Small vector math shared by CPU and GPU code. Scalar type T is float for
// the renderers and double for error measurements.
#pragma once

#include "core/hostdev.h"

#include <cmath>
#include <cstdint>

namespace oct {

template <typename T>
struct Vec3 {
    T x, y, z;

    OCT_HOSTDEV constexpr T operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
    OCT_HOSTDEV T& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
    // For an index known only at run time (see Int3::set).
    OCT_HOSTDEV void set(int i, T v) {
        x = i == 0 ? v : x;
        y = i == 1 ? v : y;
        z = i == 2 ? v : z;
    }
};

template <typename T>
OCT_HOSTDEV OCT_INLINE Vec3<T> operator+(Vec3<T> a, Vec3<T> b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
template <typename T>
OCT_HOSTDEV OCT_INLINE Vec3<T> operator-(Vec3<T> a, Vec3<T> b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
template <typename T>
OCT_HOSTDEV OCT_INLINE Vec3<T> operator-(Vec3<T> a) { return {-a.x, -a.y, -a.z}; }
template <typename T>
OCT_HOSTDEV OCT_INLINE Vec3<T> operator*(Vec3<T> a, T s) { return {a.x * s, a.y * s, a.z * s}; }
template <typename T>
OCT_HOSTDEV OCT_INLINE Vec3<T> operator*(T s, Vec3<T> a) { return {a.x * s, a.y * s, a.z * s}; }
template <typename T>
OCT_HOSTDEV OCT_INLINE Vec3<T> mul(Vec3<T> a, Vec3<T> b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
template <typename T>
OCT_HOSTDEV OCT_INLINE T dot(Vec3<T> a, Vec3<T> b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
template <typename T>
OCT_HOSTDEV OCT_INLINE Vec3<T> cross(Vec3<T> a, Vec3<T> b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
template <typename T>
OCT_HOSTDEV OCT_INLINE T length(Vec3<T> a) { return std::sqrt(dot(a, a)); }
template <typename T>
OCT_HOSTDEV OCT_INLINE Vec3<T> normalize(Vec3<T> a) {
    T len = length(a);
    return len > T(0) ? a * (T(1) / len) : a;
}
template <typename U, typename T>
OCT_HOSTDEV OCT_INLINE Vec3<U> vcast(Vec3<T> a) { return {U(a.x), U(a.y), U(a.z)}; }

template <typename T>
OCT_HOSTDEV OCT_INLINE T minOf(T a, T b) { return a < b ? a : b; }
template <typename T>
OCT_HOSTDEV OCT_INLINE T maxOf(T a, T b) { return a > b ? a : b; }
template <typename T>
OCT_HOSTDEV OCT_INLINE T clampTo(T v, T lo, T hi) { return v < lo ? lo : (v > hi ? hi : v); }
// x / s, the division left out where s is 1 (x / 1 is x exactly): a voxel
// spacing, 1 on most data. On the GPU an IEEE division is a sequence of
// about ten instructions with a slow path; the test on a value that every
// thread shares is one, and it does not diverge.
template <typename T>
OCT_HOSTDEV OCT_INLINE T divideBySpacing(T x, T s) { return s == T(1) ? x : x / s; }

struct Int3 {
    int32_t x, y, z;
    OCT_HOSTDEV constexpr int32_t operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
    OCT_HOSTDEV int32_t& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
    // For an index known only at run time: selects, where a reference from
    // operator[] would put the struct in GPU local memory.
    OCT_HOSTDEV void set(int i, int32_t v) {
        x = i == 0 ? v : x;
        y = i == 1 ? v : y;
        z = i == 2 ? v : z;
    }
};
OCT_HOSTDEV OCT_INLINE bool operator==(Int3 a, Int3 b) { return a.x == b.x && a.y == b.y && a.z == b.z; }
OCT_HOSTDEV OCT_INLINE bool operator!=(Int3 a, Int3 b) { return !(a == b); }

struct RGBA {
    float r, g, b, a;
};

}  // namespace oct
