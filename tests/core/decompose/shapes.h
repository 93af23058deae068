// Closed test solids with known hulls and volumes, for the decomposition tests.
#pragma once

#include <cmath>
#include <numbers>
#include <vector>

#include "core/mesh/mesh.h"

namespace solidkit::shapes {

// The prism over a counter-clockwise polygon star-shaped from its first
// corner, from z = 0 to z = h: the caps fanned from corner 0, two triangles
// per side, all outward.
inline Mesh prism(const std::vector<std::array<double, 2>>& polygon, double h, Vec3 shift = {}) {
    Mesh m;
    const uint32_t n = static_cast<uint32_t>(polygon.size());
    for (double z : {0.0, h})
        for (const auto& p : polygon) m.positions.push_back(Vec3{p[0], p[1], z} + shift);
    for (uint32_t i = 1; i + 1 < n; ++i) {
        m.triangles.push_back({0, i + 1, i});          // bottom, facing -z
        m.triangles.push_back({n, n + i, n + i + 1});  // top, facing +z
    }
    for (uint32_t i = 0; i < n; ++i) {
        const uint32_t j = (i + 1) % n;
        m.triangles.push_back({i, j, n + j});
        m.triangles.push_back({i, n + j, n + i});
    }
    return m;
}

inline Mesh box(Vec3 lo, Vec3 hi) {
    return prism({{lo.x, lo.y}, {hi.x, lo.y}, {hi.x, hi.y}, {lo.x, hi.y}}, hi.z - lo.z, {0, 0, lo.z});
}

// The L of side 2 and arm width 1, 1 high: volume 3; its hull is the
// pentagon prism of area 3.5, and the inner corner edge lies 1/√2 from the
// hull's face x + y = 3.
inline Mesh lShape() { return prism({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}, 1); }

// The square ring: [0, 3]² less the hole [1, 2]², from z = 0 to z = h;
// volume 8h. No three convex pieces make it (each side of the hole needs a
// piece of its own), and four boxes do: its best decomposition is four.
inline Mesh squareRing(double h) {
    Mesh m;
    const double outer[4][2] = {{0, 0}, {3, 0}, {3, 3}, {0, 3}}, inner[4][2] = {{1, 1}, {2, 1}, {2, 2}, {1, 2}};
    // Corners: outer 0-3 and inner 4-7 at z = 0, the same + 8 at z = h.
    for (double z : {0.0, h}) {
        for (const auto& p : outer) m.positions.push_back({p[0], p[1], z});
        for (const auto& p : inner) m.positions.push_back({p[0], p[1], z});
    }
    for (uint32_t i = 0; i < 4; ++i) {
        const uint32_t j = (i + 1) % 4;
        const uint32_t o = i, oj = j, in = 4 + i, inj = 4 + j;
        m.triangles.push_back({o, inj, oj});  // bottom, facing -z
        m.triangles.push_back({o, in, inj});
        m.triangles.push_back({8 + o, 8 + oj, 8 + inj});  // top, facing +z
        m.triangles.push_back({8 + o, 8 + inj, 8 + in});
        m.triangles.push_back({o, oj, 8 + oj});  // outer wall, facing out
        m.triangles.push_back({o, 8 + oj, 8 + o});
        m.triangles.push_back({in, 8 + inj, inj});  // inner wall, facing the hole
        m.triangles.push_back({in, 8 + in, 8 + inj});
    }
    return m;
}

// A UV sphere of radius r: `rings` bands of `segments` quads, poles fanned.
inline Mesh sphere(double r, uint32_t segments, uint32_t rings) {
    Mesh m;
    m.positions.push_back({0, 0, -r});
    for (uint32_t i = 1; i < rings; ++i) {
        const double theta = std::numbers::pi * i / rings - std::numbers::pi / 2;
        for (uint32_t j = 0; j < segments; ++j) {
            const double phi = 2 * std::numbers::pi * j / segments;
            m.positions.push_back({r * std::cos(theta) * std::cos(phi), r * std::cos(theta) * std::sin(phi), r * std::sin(theta)});
        }
    }
    m.positions.push_back({0, 0, r});
    const uint32_t top = static_cast<uint32_t>(m.positions.size() - 1);
    auto at = [&](uint32_t ring, uint32_t j) { return 1 + (ring - 1) * segments + j % segments; };
    for (uint32_t j = 0; j < segments; ++j) {
        m.triangles.push_back({0, at(1, j + 1), at(1, j)});
        m.triangles.push_back({top, at(rings - 1, j), at(rings - 1, j + 1)});
        for (uint32_t i = 1; i + 1 < rings; ++i) {
            m.triangles.push_back({at(i, j), at(i, j + 1), at(i + 1, j + 1)});
            m.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i + 1, j)});
        }
    }
    return m;
}

}  // namespace solidkit::shapes
