// Point-triangle distance against analytic answers: a point over the face, off
// each edge and beyond each vertex, on the triangle, and degenerate triangles
// (a segment, a point); then random triangles against a second formulation
// (the plane distance where the projection is inside, else the nearest edge).
#include "core/spatial/distance.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace solidkit {
namespace {

const Vec3 kA{0, 0, 0}, kB{1, 0, 0}, kC{0, 1, 0};

double d2(Vec3 p) { return pointTriangleDistanceSquared(p, kA, kB, kC); }

TEST(PointTriangleDistance, FaceRegion) {
    EXPECT_DOUBLE_EQ(d2({0.25, 0.25, 2}), 4.0);
    EXPECT_DOUBLE_EQ(d2({0.25, 0.25, -3}), 9.0);
    EXPECT_DOUBLE_EQ(d2({0.1, 0.7, 0.5}), 0.25);
}

TEST(PointTriangleDistance, EdgeRegions) {
    EXPECT_DOUBLE_EQ(d2({0.5, -2, 1}), 5.0);      // off ab: nearest (0.5, 0, 0)
    EXPECT_DOUBLE_EQ(d2({-3, 0.5, -4}), 25.0);    // off ca: nearest (0, 0.5, 0)
    EXPECT_DOUBLE_EQ(d2({1.5, 1.5, 2}), 6.0);     // off bc: nearest (0.5, 0.5, 0), 1 out along (1, 1, 0)/√2 times √2
    EXPECT_DOUBLE_EQ(d2({0.75, 0.75, 0}), 0.125);  // off bc in the plane: nearest (0.5, 0.5, 0)
}

TEST(PointTriangleDistance, VertexRegions) {
    EXPECT_DOUBLE_EQ(d2({-1, -2, 3}), 14.0);  // beyond a
    EXPECT_DOUBLE_EQ(d2({2, -1, 1}), 3.0);    // beyond b
    EXPECT_DOUBLE_EQ(d2({-1, 2, 2}), 6.0);    // beyond c
    EXPECT_DOUBLE_EQ(d2({-1, -1, 0}), 2.0);   // beyond a in the plane
}

TEST(PointTriangleDistance, OnTheTriangle) {
    for (const Vec3 p : {kA, kB, kC, Vec3{0.5, 0, 0}, Vec3{0.5, 0.5, 0}, Vec3{0, 0.5, 0}, Vec3{0.2, 0.3, 0}})
        EXPECT_LE(d2(p), 1e-30) << p.x << ' ' << p.y;
}

TEST(PointTriangleDistance, DegenerateTriangles) {
    // Collinear corners: the segment (0, 0, 0)-(2, 0, 0), in either corner order.
    const Vec3 a{0, 0, 0}, b{1, 0, 0}, c{2, 0, 0};
    for (const auto& [x, y, z] : {std::array{a, b, c}, std::array{c, a, b}, std::array{b, c, a}}) {
        EXPECT_DOUBLE_EQ(pointTriangleDistanceSquared({1, 1, 0}, x, y, z), 1.0);
        EXPECT_DOUBLE_EQ(pointTriangleDistanceSquared({3, 0, 0}, x, y, z), 1.0);
        EXPECT_DOUBLE_EQ(pointTriangleDistanceSquared({-1, 1, 1}, x, y, z), 3.0);
        EXPECT_DOUBLE_EQ(pointTriangleDistanceSquared({1.5, 0, 0}, x, y, z), 0.0);
    }
    // Two corners the same: the segment (0, 0, 0)-(0, 2, 0).
    EXPECT_DOUBLE_EQ(pointTriangleDistanceSquared({1, 1, 0}, {0, 0, 0}, {0, 0, 0}, {0, 2, 0}), 1.0);
    EXPECT_DOUBLE_EQ(pointTriangleDistanceSquared({0, 3, 2}, {0, 2, 0}, {0, 0, 0}, {0, 0, 0}), 5.0);
    // All three the same: a point.
    EXPECT_DOUBLE_EQ(pointTriangleDistanceSquared({1, 2, 3}, {1, 1, 1}, {1, 1, 1}, {1, 1, 1}), 5.0);
}

double segmentSquared(Vec3 p, Vec3 s, Vec3 e) {
    const Vec3 d = e - s;
    const double t = std::clamp(dot(p - s, d) / dot(d, d), 0.0, 1.0);
    return lengthSquared(p - (s + d * t));
}

// Where p's projection onto the plane is inside the triangle (all three edge
// normals agree), the plane distance; else the nearest of the three edges.
double reference(Vec3 p, Vec3 a, Vec3 b, Vec3 c) {
    const Vec3 n = cross(b - a, c - a);
    const Vec3 q = p - n * (dot(p - a, n) / dot(n, n));
    const double u = dot(cross(b - a, q - a), n), v = dot(cross(c - b, q - b), n), w = dot(cross(a - c, q - c), n);
    if (u >= 0 && v >= 0 && w >= 0) return lengthSquared(p - q);
    return std::min({segmentSquared(p, a, b), segmentSquared(p, b, c), segmentSquared(p, c, a)});
}

TEST(PointTriangleDistance, RandomTrianglesAgreeWithASecondFormulation) {
    std::mt19937_64 rng(8);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int trial = 0; trial < 20000; ++trial) {
        const Vec3 a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)}, c{u(rng), u(rng), u(rng)};
        const Vec3 p = Vec3{u(rng), u(rng), u(rng)} * 2.0;
        const double expected = reference(p, a, b, c);
        ASSERT_NEAR(pointTriangleDistanceSquared(p, a, b, c), expected, 1e-9 * (1 + expected)) << "trial " << trial;
    }
}

}  // namespace
}  // namespace solidkit
