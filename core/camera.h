// Perspective camera orbiting the volume centre about the y axis: the
// thesis' FPS protocol rotates the dataset in 360 steps of 1 degree (6.1).
#pragma once

#include "core/math.h"
#include "core/ray.h"

namespace oct {

constexpr float kPi = 3.14159265358979323846f;

struct Camera {
    Vec3<float> eye, forward, right, up;  // world space, orthonormal basis
    float tanHalfFov;
    int width, height;

    // Primary ray through the centre of pixel (x, y); row 0 is the top.
    template <typename T>
    OCT_HOSTDEV Ray<T> ray(int x, int y) const {
        T aspect = T(width) / T(height);
        T u = (T(2) * (T(x) + T(0.5)) / T(width) - T(1)) * aspect * T(tanHalfFov);
        T v = (T(1) - T(2) * (T(y) + T(0.5)) / T(height)) * T(tanHalfFov);
        Vec3<T> d = vcast<T>(forward) + vcast<T>(right) * u + vcast<T>(up) * v;
        return {vcast<T>(eye), normalize(d)};
    }
};

struct CameraParams {
    float angleDeg = 0.0f;     // orbit angle about +y
    float fovDeg = 45.0f;      // vertical field of view
    float distance = 0.0f;     // eye distance from the centre; 0 = auto
    float elevationDeg = 0.0f; // raises the eye above the orbit plane
};

// The eye looks at the origin (the volume centre) from
// distance * (sin a cos e, sin e, cos a cos e). With distance 0 it is chosen
// so the bounding sphere of the volume spans 80% of the frame height.
inline Camera orbitCamera(Vec3<float> halfExtent, const CameraParams& p, int width, int height) {
    float a = p.angleDeg * kPi / 180.0f, e = p.elevationDeg * kPi / 180.0f;
    float half = 0.5f * p.fovDeg * kPi / 180.0f;
    float radius = length(halfExtent);
    float dist = p.distance > 0.0f ? p.distance : radius / (0.8f * std::sin(half));
    Camera c;
    c.eye = Vec3<float>{std::sin(a) * std::cos(e), std::sin(e), std::cos(a) * std::cos(e)} * dist;
    c.forward = normalize(-c.eye);
    c.right = normalize(cross(c.forward, Vec3<float>{0, 1, 0}));
    c.up = cross(c.right, c.forward);
    c.tanHalfFov = std::tan(half);
    c.width = width;
    c.height = height;
    return c;
}

}  // namespace oct
