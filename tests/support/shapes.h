// Meshes with known geometry for the tests: every one closed and outward.
#pragma once

#include <cmath>
#include <numbers>

#include "core/mesh/mesh.h"

namespace solidkit::shapes {

// Axis-aligned box [lo, hi], 12 outward triangles.
inline Mesh box(Vec3 lo, Vec3 hi) {
    Mesh m;
    for (int i = 0; i < 8; ++i)
        m.positions.push_back({(i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z});
    m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                   {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    return m;
}

// Regular tetrahedron with edge `a`, centred on the origin.
inline Mesh regularTetrahedron(double a) {
    const double s = a / (2 * std::sqrt(2.0));
    Mesh m;
    m.positions = {{s, s, s}, {s, -s, -s}, {-s, s, -s}, {-s, -s, s}};
    m.triangles = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
    return m;
}

// UV sphere of radius r: `slices` around the axis, `stacks` from pole to pole;
// the caps are triangle fans, the bands quads split in two.
inline Mesh uvSphere(double r, int slices, int stacks) {
    Mesh m;
    m.positions.push_back({0, 0, r});
    for (int i = 1; i < stacks; ++i) {
        const double theta = std::numbers::pi * i / stacks;
        for (int j = 0; j < slices; ++j) {
            const double phi = 2 * std::numbers::pi * j / slices;
            m.positions.push_back({r * std::sin(theta) * std::cos(phi), r * std::sin(theta) * std::sin(phi), r * std::cos(theta)});
        }
    }
    m.positions.push_back({0, 0, -r});
    const auto ring = [slices](int i, int j) { return static_cast<uint32_t>(1 + (i - 1) * slices + (j % slices)); };
    const auto south = static_cast<uint32_t>(m.positions.size() - 1);
    for (int j = 0; j < slices; ++j) m.triangles.push_back({0, ring(1, j), ring(1, j + 1)});
    for (int i = 1; i + 1 < stacks; ++i)
        for (int j = 0; j < slices; ++j) {
            m.triangles.push_back({ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)});
            m.triangles.push_back({ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)});
        }
    for (int j = 0; j < slices; ++j) m.triangles.push_back({south, ring(stacks - 1, j + 1), ring(stacks - 1, j)});
    return m;
}

// Regular n-gon prism (a polyhedral cylinder) of circumradius r, from z = 0 to h.
inline Mesh prism(double r, double h, int n) {
    Mesh m;
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < n; ++j) {
            const double phi = 2 * std::numbers::pi * j / n;
            m.positions.push_back({r * std::cos(phi), r * std::sin(phi), k * h});
        }
    const auto nn = static_cast<uint32_t>(n);
    for (uint32_t j = 0; j < nn; ++j) {
        const uint32_t a = j, b = (j + 1) % nn;
        m.triangles.push_back({a, b, b + nn});
        m.triangles.push_back({a, b + nn, a + nn});
    }
    for (uint32_t j = 1; j + 1 < nn; ++j) {
        m.triangles.push_back({0, j + 1, j});            // bottom, facing -z
        m.triangles.push_back({nn, nn + j, nn + j + 1});  // top, facing +z
    }
    return m;
}

inline void transform(Mesh& m, const Mat3& rotation, Vec3 offset, double scale = 1.0) {
    for (Vec3& p : m.positions) p = rotation * p * scale + offset;
}

}  // namespace solidkit::shapes
