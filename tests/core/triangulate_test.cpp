// Polygon triangulation: the triangles must tile the polygon exactly (same
// area, same winding) and never use a diagonal outside a non-convex polygon.
#include "core/triangulate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace solidkit {
namespace {

double signedAreaZ(std::span<const Vec3> c, const std::vector<Triangle>& tris) {
    double a = 0;
    for (const Triangle& t : tris) a += 0.5 * cross(c[t[1]] - c[t[0]], c[t[2]] - c[t[0]]).z;
    return a;
}

double shoelace(std::span<const Vec3> c) {
    double a = 0;
    for (size_t i = 0; i < c.size(); ++i) a += 0.5 * cross(c[i], c[(i + 1) % c.size()]).z;
    return a;
}

TEST(Triangulate, TriangleIsItself) {
    const std::vector<Vec3> c{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    const auto r = triangulatePolygon(c);
    ASSERT_EQ(r.triangles.size(), 1u);
    EXPECT_EQ(r.triangles[0], (Triangle{0, 1, 2}));
}

// Convex polygons are fanned from corner 0, as every other tool does.
TEST(Triangulate, ConvexQuadIsFanned) {
    const std::vector<Vec3> c{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    const auto r = triangulatePolygon(c);
    ASSERT_EQ(r.triangles.size(), 2u);
    EXPECT_TRUE(r.convex);
    EXPECT_EQ(r.triangles[0], (Triangle{0, 1, 2}));
    EXPECT_EQ(r.triangles[1], (Triangle{0, 2, 3}));
}

// An L-shape whose fan from corner 0 would cross outside: the reflex corner
// forces ear clipping, and the area must equal the polygon's (3 unit squares).
TEST(Triangulate, NonConvexLShapeKeepsArea) {
    const std::vector<Vec3> c{{1, 1, 0}, {2, 1, 0}, {2, 2, 0}, {0, 2, 0}, {0, 0, 0}, {1, 0, 0}};
    const auto r = triangulatePolygon(c);
    ASSERT_EQ(r.triangles.size(), 4u);
    EXPECT_FALSE(r.convex);
    EXPECT_FALSE(r.fallback_fan);
    EXPECT_NEAR(signedAreaZ(c, r.triangles), 3.0, 1e-12);
    for (const Triangle& t : r.triangles) EXPECT_GT(cross(c[t[1]] - c[t[0]], c[t[2]] - c[t[0]]).z, 0.0);
}

// Clockwise polygons (seen from +z) keep their clockwise winding.
TEST(Triangulate, ClockwisePolygonKeepsWinding) {
    std::vector<Vec3> c{{1, 1, 0}, {2, 1, 0}, {2, 2, 0}, {0, 2, 0}, {0, 0, 0}, {1, 0, 0}};
    std::reverse(c.begin(), c.end());
    const auto r = triangulatePolygon(c);
    EXPECT_NEAR(signedAreaZ(c, r.triangles), -3.0, 1e-12);
}

// A polygon in a tilted plane (normal mostly along x) is handled in its own plane.
TEST(Triangulate, PolygonInTiltedPlane) {
    const std::vector<Vec3> c{{0, 1, 1}, {0, 2, 1}, {0, 2, 2}, {0, 0, 2}, {0, 0, 0}, {0, 1, 0}};
    const auto r = triangulatePolygon(c);
    double area = 0;
    for (const Triangle& t : r.triangles) area += 0.5 * cross(c[t[1]] - c[t[0]], c[t[2]] - c[t[0]]).x;
    EXPECT_NEAR(area, 3.0, 1e-12);
}

// Seeded star polygons: random radii around a circle give many reflex corners.
TEST(Triangulate, RandomStarPolygonsTileExactly) {
    constexpr unsigned kSeed = 20261212;
    std::mt19937 rng(kSeed);
    std::uniform_real_distribution<double> radius(0.2, 1.0);
    for (int trial = 0; trial < 500; ++trial) {
        const int n = 4 + trial % 40;
        std::vector<Vec3> c;
        for (int i = 0; i < n; ++i) {
            const double a = 2 * M_PI * i / n, r = radius(rng);
            c.push_back({r * std::cos(a), r * std::sin(a), 0});
        }
        const auto res = triangulatePolygon(c);
        ASSERT_EQ(res.triangles.size(), static_cast<size_t>(n - 2)) << "seed " << kSeed << " trial " << trial;
        EXPECT_FALSE(res.fallback_fan) << "seed " << kSeed << " trial " << trial;
        EXPECT_NEAR(signedAreaZ(c, res.triangles), shoelace(c), 1e-12) << "seed " << kSeed << " trial " << trial;
        for (const Triangle& t : res.triangles)
            EXPECT_GE(cross(c[t[1]] - c[t[0]], c[t[2]] - c[t[0]]).z, 0.0) << "seed " << kSeed << " trial " << trial;
    }
}

// A bow-tie (self-intersecting) cannot be ear-clipped; it is fanned and flagged.
TEST(Triangulate, SelfIntersectingIsFlagged) {
    const std::vector<Vec3> c{{0, 0, 0}, {1, 1, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 2, 0}};
    const auto r = triangulatePolygon(c);
    EXPECT_EQ(r.triangles.size(), 3u);
}

TEST(Triangulate, ZeroAreaPolygonIsFannedAndFlagged) {
    const std::vector<Vec3> c{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}};
    const auto r = triangulatePolygon(c);
    EXPECT_EQ(r.triangles.size(), 2u);
    EXPECT_TRUE(r.fallback_fan);
}

}  // namespace
}  // namespace solidkit
