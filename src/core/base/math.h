// solidkit core math: small double value types and free functions.
//
// Conventions (docs/conventions.md, "Types and conventions"): everything is double; planes are n·x + d = 0
// with |n| = 1 and the positive side where n points; matrices are row-major.
// Comparisons are written so that NaN makes them fail.
#pragma once

#include <array>
#include <cmath>
#include <limits>

namespace solidkit {

struct Vec3 {
    double x = 0, y = 0, z = 0;

    constexpr double operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
    constexpr double& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
    friend constexpr bool operator==(Vec3, Vec3) = default;
};

constexpr Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
constexpr Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
constexpr Vec3 operator-(Vec3 a) { return {-a.x, -a.y, -a.z}; }
constexpr Vec3 operator*(Vec3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
constexpr Vec3 operator*(double s, Vec3 a) { return a * s; }
constexpr Vec3 operator/(Vec3 a, double s) { return {a.x / s, a.y / s, a.z / s}; }
constexpr Vec3& operator+=(Vec3& a, Vec3 b) { return a = a + b; }
constexpr Vec3& operator-=(Vec3& a, Vec3 b) { return a = a - b; }

constexpr double dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
constexpr Vec3 cross(Vec3 a, Vec3 b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double length(Vec3 a) { return std::sqrt(dot(a, a)); }
constexpr double lengthSquared(Vec3 a) { return dot(a, a); }
constexpr Vec3 min(Vec3 a, Vec3 b) {
    return {a.x < b.x ? a.x : b.x, a.y < b.y ? a.y : b.y, a.z < b.z ? a.z : b.z};
}
constexpr Vec3 max(Vec3 a, Vec3 b) {
    return {a.x > b.x ? a.x : b.x, a.y > b.y ? a.y : b.y, a.z > b.z ? a.z : b.z};
}
// Unit vector along `a`; the zero vector stays zero (callers test the length first
// where direction matters).
inline Vec3 normalized(Vec3 a) {
    const double len = length(a);
    return len > 0 ? a / len : Vec3{};
}
// Each coordinate rounded to the nearest float32 (what glTF, GLB and binary
// STL store); p is a float32 point when this returns it unchanged.
inline Vec3 roundedToFloat32(Vec3 p) {
    return {static_cast<double>(static_cast<float>(p.x)), static_cast<double>(static_cast<float>(p.y)),
            static_cast<double>(static_cast<float>(p.z))};
}
inline bool isFinite(Vec3 a) { return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z); }
// Lexicographic order on (x, y, z): the one order on points wherever one is
// needed (the lowest point of a set, canonical rotations, sums in a fixed
// order). A strict weak order for points without NaN; -0 and +0 are equal.
// note: written as one expression, not as `if (a.x != b.x) return a.x < b.x; ...`
// (the same answer for every input, NaN included): GCC 12 compiled that form
// into a loop-carried chain that made the hull seed's lowest-point pass over a
// million points 8 ms slower (bench/before_after.py, hull row).
constexpr bool lexLess(Vec3 a, Vec3 b) {
    return a.x < b.x || (a.x == b.x && (a.y < b.y || (a.y == b.y && a.z < b.z)));
}

// Row-major 3x3 matrix.
struct Mat3 {
    std::array<std::array<double, 3>, 3> m{};

    static constexpr Mat3 identity() { return Mat3{{{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}}}; }
    constexpr std::array<double, 3>& operator[](int r) { return m[static_cast<size_t>(r)]; }
    constexpr const std::array<double, 3>& operator[](int r) const { return m[static_cast<size_t>(r)]; }
    friend constexpr bool operator==(const Mat3&, const Mat3&) = default;
};

constexpr Vec3 operator*(const Mat3& a, Vec3 v) {
    return {a[0][0] * v.x + a[0][1] * v.y + a[0][2] * v.z, a[1][0] * v.x + a[1][1] * v.y + a[1][2] * v.z,
            a[2][0] * v.x + a[2][1] * v.y + a[2][2] * v.z};
}
constexpr Mat3 operator*(const Mat3& a, const Mat3& b) {
    Mat3 r;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) r[i][j] = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
    return r;
}
constexpr Mat3 operator+(const Mat3& a, const Mat3& b) {
    Mat3 r;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) r[i][j] = a[i][j] + b[i][j];
    return r;
}
constexpr Mat3 transpose(const Mat3& a) {
    Mat3 r;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) r[i][j] = a[j][i];
    return r;
}
constexpr double determinant(const Mat3& a) {
    return dot(Vec3{a[0][0], a[0][1], a[0][2]},
               cross(Vec3{a[1][0], a[1][1], a[1][2]}, Vec3{a[2][0], a[2][1], a[2][2]}));
}

// Unit quaternion (x, y, z, w), w the scalar part; rotates v as q v q*.
struct Quat {
    double x = 0, y = 0, z = 0, w = 1;
    friend constexpr bool operator==(Quat, Quat) = default;
};

constexpr Quat operator*(Quat a, Quat b) {
    return {a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y, a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
            a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w, a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z};
}
// Rotation matrix of a quaternion; `q` need not be unit (it is normalised here).
Mat3 toMatrix(Quat q);

// Oriented plane n·x + d = 0 with |n| = 1; the positive side is where n points.
struct Plane {
    Vec3 n;
    double d = 0;
    double signedDistance(Vec3 p) const { return dot(n, p) + d; }
};

// Axis-aligned box; an empty box has min > max (so NaN-free inputs grow it).
struct Aabb {
    Vec3 lo{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
            std::numeric_limits<double>::infinity()};
    Vec3 hi{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
            -std::numeric_limits<double>::infinity()};

    bool empty() const { return !(lo.x <= hi.x && lo.y <= hi.y && lo.z <= hi.z); }
    void grow(Vec3 p) {
        lo = min(lo, p);
        hi = max(hi, p);
    }
    Vec3 extent() const { return empty() ? Vec3{} : hi - lo; }
    // Length of the diagonal; 0 for an empty box or a single point.
    double diagonal() const { return empty() ? 0.0 : length(hi - lo); }
};

inline Mat3 toMatrix(Quat q) {
    const double n = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
    const double s = n > 0 ? 2.0 / n : 0.0;
    const double xx = q.x * q.x * s, yy = q.y * q.y * s, zz = q.z * q.z * s;
    const double xy = q.x * q.y * s, xz = q.x * q.z * s, yz = q.y * q.z * s;
    const double wx = q.w * q.x * s, wy = q.w * q.y * s, wz = q.w * q.z * s;
    return Mat3{{{{1 - yy - zz, xy - wz, xz + wy}, {xy + wz, 1 - xx - zz, yz - wx}, {xz - wy, yz + wx, 1 - xx - yy}}}};
}

}  // namespace solidkit
