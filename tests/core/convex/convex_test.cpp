// Convex polyhedron queries on shapes with known answers (an axis-aligned box,
// a regular octahedron), and the outside-distance walk against brute force.
#include "core/convex/convex.h"

#include <gtest/gtest.h>

#include <random>

#include "core/convex/hull.h"
#include "core/exact/predicates.h"

namespace solidkit {
namespace {

// The box [0,2] x [0,3] x [0,4] through the hull of its corners.
ConvexPolyhedron box() {
    std::vector<Vec3> p;
    for (int i = 0; i < 8; ++i) p.push_back({2.0 * (i & 1), 3.0 * ((i >> 1) & 1), 4.0 * ((i >> 2) & 1)});
    return convexHull(p).polyhedron;
}

TEST(Convex, FacePlanesAreOutwardUnitPlanes) {
    const ConvexPolyhedron c = box();
    ASSERT_EQ(c.faceCount(), 6u);
    for (const Plane& p : c.planes) {
        EXPECT_DOUBLE_EQ(length(p.n), 1.0);
        EXPECT_LT(p.signedDistance({1, 1.5, 2}), 0);  // the centre is below every plane
    }
    // Newell's normal does not depend on the origin: the same face far away has the same normal.
    std::vector<Vec3> far{{1e6, 1e6, 1e6}, {1e6 + 1, 1e6, 1e6}, {1e6 + 1, 1e6 + 1, 1e6}, {1e6, 1e6 + 1, 1e6}};
    const std::vector<uint32_t> quad{0, 1, 2, 3};
    const Plane p = facePlane(far, quad);
    EXPECT_EQ(p.n, (Vec3{0, 0, 1}));
    EXPECT_EQ(p.d, -1e6);
}

TEST(Convex, VolumeAreaAndContainment) {
    const ConvexPolyhedron c = box();
    EXPECT_DOUBLE_EQ(volume(c), 24.0);
    EXPECT_DOUBLE_EQ(area(c), 2 * (6 + 8 + 12));
    EXPECT_TRUE(contains(c, {1, 1, 1}));
    EXPECT_TRUE(contains(c, {2, 3, 4}));    // a corner: on the boundary
    EXPECT_FALSE(contains(c, {2.001, 1, 1}));
    EXPECT_TRUE(contains(c, {2.001, 1, 1}, 0.01));
    EXPECT_FALSE(contains(c, {1, 1, std::nan("")}));
    EXPECT_DOUBLE_EQ(maxPlaneDistance(c, {1, 1, 5}), 1.0);
    EXPECT_DOUBLE_EQ(maxPlaneDistance(c, {1, 1.5, 2}), -1.0);
}

TEST(Convex, SupportPoint) {
    const ConvexPolyhedron c = box();
    EXPECT_EQ(c.vertices()[support(c, {1, 1, 1})], (Vec3{2, 3, 4}));
    EXPECT_EQ(c.vertices()[support(c, {-1, -2, -3})], (Vec3{0, 0, 0}));
    EXPECT_EQ(c.vertices()[support(c, {1, -0.1, 1})], (Vec3{2, 0, 4}));
    // A tie (a whole face is farthest) picks the lowest vertex index.
    const uint32_t s = support(c, {0, 0, 1});
    for (uint32_t v = 0; v < s; ++v) EXPECT_LT(c.vertices()[v].z, 4.0);
}

TEST(Convex, RayEntersThroughTheFrontFacingPlane) {
    const ConvexPolyhedron c = box();
    const auto hit = raycast(c, {-1, 1, 1}, {1, 0, 0});
    ASSERT_TRUE(hit);
    EXPECT_DOUBLE_EQ(hit->t, 1.0);
    EXPECT_EQ(hit->normal, (Vec3{-1, 0, 0}));
    EXPECT_FALSE(hit->starts_inside);
    // A slanted ray: enters the top face at t = 1.
    const auto top = raycast(c, {1, 1, 5}, {0.5, 0.5, -1});
    ASSERT_TRUE(top);
    EXPECT_DOUBLE_EQ(top->t, 1.0);
    EXPECT_EQ(top->normal, (Vec3{0, 0, 1}));
    EXPECT_FALSE(raycast(c, {-1, 1, 1}, {-1, 0, 0}));          // pointing away
    EXPECT_FALSE(raycast(c, {-1, 5, 1}, {1, 0, 0}));           // passes beside
    EXPECT_FALSE(raycast(c, {-1, 1, 1}, {1, 0, 0}, 0, 0.5));   // stops short
    EXPECT_FALSE(raycast(c, {1, 1, 6}, {1, 0, 0}));            // parallel, above the top plane
    const auto inside = raycast(c, {1, 1, 1}, {1, 0, 0});
    ASSERT_TRUE(inside);
    EXPECT_TRUE(inside->starts_inside);
    EXPECT_EQ(inside->t, 0.0);
    const auto later = raycast(c, {-1, 1, 1}, {1, 0, 0}, 1.5);
    ASSERT_TRUE(later);  // t_min inside the box
    EXPECT_TRUE(later->starts_inside);
    EXPECT_EQ(later->t, 1.5);
}

TEST(Convex, SegmentClipTrimsBothEnds) {
    const ConvexPolyhedron c = box();
    const auto both = clipSegment(c, {-2, 1, 1}, {4, 1, 1});  // enters at x=0 (t=1/3), leaves at x=2 (t=2/3)
    ASSERT_TRUE(both);
    EXPECT_DOUBLE_EQ(both->t0, 1.0 / 3);
    EXPECT_DOUBLE_EQ(both->t1, 2.0 / 3);
    const auto inner = clipSegment(c, {0.5, 1, 1}, {1.5, 2, 3});
    ASSERT_TRUE(inner);
    EXPECT_EQ(inner->t0, 0.0);
    EXPECT_EQ(inner->t1, 1.0);
    const auto half = clipSegment(c, {1, 1, 2}, {1, 1, 6});
    ASSERT_TRUE(half);
    EXPECT_EQ(half->t0, 0.0);
    EXPECT_DOUBLE_EQ(half->t1, 0.5);
    EXPECT_FALSE(clipSegment(c, {3, 0, 0}, {3, 3, 4}));
    EXPECT_FALSE(clipSegment(c, {-2, 1, 1}, {-1, 1, 1}));  // on the line of a hit, short of the box
}

// Four faces: the cube map has far more cells than faces (most borrow a start).
TEST(Convex, OutsideDistanceOfATetrahedron) {
    const std::vector<Vec3> p{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    const ConvexPolyhedron c = convexHull(p).polyhedron;
    EXPECT_EQ(maxOutsideDistance(c, p), 0.0);
    const std::vector<Vec3> probes{{0.1, 0.1, 0.1}, {-0.5, 0.2, 0.2}, {0.2, -0.25, 0.2}, {0.1, 0.1, -2}};
    EXPECT_DOUBLE_EQ(maxOutsideDistance(c, probes), 2.0);
    EXPECT_EQ(maxOutsideDistance(c, {}), 0.0);
}

// The walk finds exactly the largest plane distance that testing every point
// against every plane finds, on hulls of random clouds with points inside,
// just outside and far outside.
TEST(Convex, OutsideDistanceEqualsBruteForce) {
    std::mt19937_64 rng(77);
    std::normal_distribution<double> g;
    std::uniform_real_distribution<double> u(0, 1);
    for (int trial = 0; trial < 60; ++trial) {
        std::vector<Vec3> cloud;
        const int n = 20 + trial * 10;
        for (int i = 0; i < n; ++i) cloud.push_back(normalized(Vec3{g(rng), g(rng), g(rng)}) * (trial % 2 ? 1.0 : std::cbrt(u(rng))));
        const ConvexPolyhedron c = convexHull(cloud).polyhedron;
        std::vector<Vec3> probes = cloud;
        for (int i = 0; i < 200; ++i) {
            const double r = (i % 3 == 0) ? 0.5 : (i % 3 == 1 ? 1.0 + 1e-3 * u(rng) : 1.0 + u(rng));
            probes.push_back(normalized(Vec3{g(rng), g(rng), g(rng)}) * r);
        }
        double brute = 0;
        for (const Vec3& p : probes) brute = std::max(brute, maxPlaneDistance(c, p));
        EXPECT_EQ(maxOutsideDistance(c, probes), brute) << "trial " << trial;
        double inside_only = 0;
        for (const Vec3& p : cloud) inside_only = std::max(inside_only, maxPlaneDistance(c, p));
        EXPECT_EQ(maxOutsideDistance(c, cloud), inside_only) << "trial " << trial;
        EXPECT_LT(inside_only, 1e-15) << "trial " << trial;
    }
}

// Hulls with faces of many corners (a torus's flat caps, a cylinder's, a
// cone's base and its apex of many faces): the walk crosses such a face by
// bisecting its fan rather than scanning it, and still finds exactly what
// every point against every plane finds, for the points, probes across the
// whole box and probes just above and below the caps.
TEST(Convex, OutsideDistanceEqualsBruteForceWithFacesOfManyCorners) {
    const double pi = std::acos(-1.0);
    std::vector<std::vector<Vec3>> clouds(3);
    for (int i = 0; i < 64; ++i)
        for (int j = 0; j < 32; ++j) {
            const double u = 2 * pi * i / 64, w = 2 * pi * j / 32;
            clouds[0].push_back({(1 + 0.4 * std::cos(w)) * std::cos(u), (1 + 0.4 * std::cos(w)) * std::sin(u), 0.4 * std::sin(w)});
        }
    for (int i = 0; i < 200; ++i) {
        const double u = 2 * pi * i / 200;
        clouds[1].push_back({std::cos(u), std::sin(u), -1});
        clouds[1].push_back({std::cos(u), std::sin(u), 1});
        clouds[2].push_back({std::cos(u), std::sin(u), 0});
    }
    clouds[2].push_back({0, 0, 2});
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-1, 1);
    for (size_t s = 0; s < clouds.size(); ++s) {
        const ConvexPolyhedron c = convexHull(clouds[s]).polyhedron;
        size_t largest = 0;
        for (size_t f = 0; f < c.faceCount(); ++f) largest = std::max(largest, c.boundary.face(f).size());
        ASSERT_GT(largest, 16u) << "shape " << s;
        std::vector<Vec3> probes = clouds[s];
        for (int i = 0; i < 3000; ++i) {
            const Vec3 p{1.5 * u(rng), 1.5 * u(rng), 2.5 * u(rng)};
            probes.push_back(p);
            // Just above or below a cap's plane (z = ±0.4, ±1 or 0).
            const double cap = s == 0 ? 0.4 : (s == 1 ? 1.0 : 0.0);
            probes.push_back({p.x * 0.9, p.y * 0.9, (i % 2 ? cap : -cap) + 1e-6 * u(rng)});
        }
        double brute = 0, inside_only = 0;
        for (const Vec3& p : probes) brute = std::max(brute, maxPlaneDistance(c, p));
        for (const Vec3& p : clouds[s]) inside_only = std::max(inside_only, maxPlaneDistance(c, p));
        EXPECT_EQ(maxOutsideDistance(c, probes), brute) << "shape " << s;
        EXPECT_EQ(maxOutsideDistance(c, clouds[s]), inside_only) << "shape " << s;
        // Each probe alone: a walk that stopped short on a cap would answer 0
        // for a point outside elsewhere, which the maximum over all hides.
        for (size_t i = 0; i < probes.size(); i += 7)
            ASSERT_EQ(maxOutsideDistance(c, std::span<const Vec3>(&probes[i], 1)), std::max(0.0, maxPlaneDistance(c, probes[i])))
                << "shape " << s << " probe " << i;
    }
}

// A hull face can be a sliver: three corners collinear to rounding but not
// exactly (a piece of the V-HACD chair cut by decompose had one, and a
// floating-point normal put hull points 5e-3 outside its plane). facePlane's
// normal is exact, rounded: on seeded slivers it is within a few ulps of the
// exact normal's direction, so that points a unit away are within about
// 1e-15 of where the exact plane puts them.
TEST(Convex, FacePlaneOfASliverPointsWhereTheExactNormalDoes) {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-1, 1), t(0.1, 0.9), exponent(-14, -8);
    for (int trial = 0; trial < 500; ++trial) {
        const Vec3 a{u(rng), u(rng), u(rng)}, b{u(rng), u(rng), u(rng)};
        const Vec3 c = a + (b - a) * t(rng) + Vec3{u(rng), u(rng), u(rng)} * std::pow(10.0, exponent(rng));
        const std::vector<Vec3> corners{a, b, c};
        const Plane p = facePlane(corners, std::vector<uint32_t>{0, 1, 2});
        // The exact normal's direction, from the exact cross product (rounded
        // once per coordinate: a relative error of 2^-52 at most).
        const Vec3 exact = normalized(exactCross(a, b, c));
        EXPECT_LE(length(p.n - exact), 1e-14) << "trial " << trial;
        // And so the face's plane keeps a point a unit below it below.
        const Vec3 below = a - exact;
        EXPECT_LT(p.signedDistance(below), -0.99) << "trial " << trial;
    }
}

}  // namespace
}  // namespace solidkit
