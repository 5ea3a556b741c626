#pragma once

#include <cmath>

#include "sim/core/host_device.h"

namespace fluid {

// A plain float3 that works unchanged in host code and CUDA kernels (glm is host-only here).
struct Vec3 {
    float x = 0.0f, y = 0.0f, z = 0.0f;

    FS_HD constexpr Vec3() = default;
    FS_HD constexpr Vec3(float x_, float y_, float z_) : x(x_), y(y_), z(z_) {}

    FS_HD float& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
    FS_HD float operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }

    FS_HD Vec3& operator+=(const Vec3& o) { x += o.x; y += o.y; z += o.z; return *this; }
    FS_HD Vec3& operator-=(const Vec3& o) { x -= o.x; y -= o.y; z -= o.z; return *this; }
    FS_HD Vec3& operator*=(float s) { x *= s; y *= s; z *= s; return *this; }
};

FS_HD inline Vec3 operator+(Vec3 a, const Vec3& b) { return a += b; }
FS_HD inline Vec3 operator-(Vec3 a, const Vec3& b) { return a -= b; }
FS_HD inline Vec3 operator-(const Vec3& a) { return {-a.x, -a.y, -a.z}; }
FS_HD inline Vec3 operator*(Vec3 a, float s) { return a *= s; }
FS_HD inline Vec3 operator*(float s, Vec3 a) { return a *= s; }
FS_HD inline Vec3 operator/(const Vec3& a, float s) { return {a.x / s, a.y / s, a.z / s}; }
FS_HD inline bool operator==(const Vec3& a, const Vec3& b) {
    return a.x == b.x && a.y == b.y && a.z == b.z;
}

FS_HD inline float dot(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
FS_HD inline Vec3 cross(const Vec3& a, const Vec3& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
FS_HD inline float lengthSquared(const Vec3& a) { return dot(a, a); }
FS_HD inline float length(const Vec3& a) { return std::sqrt(dot(a, a)); }
FS_HD inline Vec3 minVec(const Vec3& a, const Vec3& b) {
    return {std::fmin(a.x, b.x), std::fmin(a.y, b.y), std::fmin(a.z, b.z)};
}
FS_HD inline Vec3 maxVec(const Vec3& a, const Vec3& b) {
    return {std::fmax(a.x, b.x), std::fmax(a.y, b.y), std::fmax(a.z, b.z)};
}
FS_HD inline bool isFinite(const Vec3& a) {
    return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z);
}

// Axis-aligned box in metres.
struct Aabb {
    Vec3 lo, hi;
    FS_HD Vec3 size() const { return hi - lo; }
    FS_HD Vec3 center() const { return (lo + hi) * 0.5f; }
};

}  // namespace fluid
