// Budgeted hulls: the budgets hold exactly, inner corners are input points,
// outer results contain every input point, volume is monotone in the budget,
// the polar dual turns an icosahedron into a dodecahedron and back, and the
// result depends on the point set only.
#include "core/convex/simplify_hull.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "core/exact/predicates.h"
#include "core/base/tolerance.h"

namespace solidkit {
namespace {

std::vector<Vec3> sphereCloud(size_t n, uint64_t seed, double squash = 1.0) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> g;
    std::vector<Vec3> p;
    for (size_t i = 0; i < n; ++i) {
        const Vec3 v = normalized(Vec3{g(rng), g(rng), g(rng)});
        p.push_back({v.x, v.y * squash, v.z * 0.5});
    }
    return p;
}

double diagonal(std::span<const Vec3> p) {
    Aabb box;
    for (const Vec3& v : p) box.grow(v);
    return box.diagonal();
}

TEST(SimplifyHull, InnerBudgetsHoldAndCornersAreInputPoints) {
    const std::vector<Vec3> points = sphereCloud(3000, 1);
    const ConvexHull full = convexHull(points);
    double last_volume = 0;
    for (size_t n : {4, 8, 16, 32, 64, 128}) {
        HullBudget budget;
        budget.max_vertices = n;
        const SimplifiedHull s = simplifyHull(full, SimplifyMode::Inner, budget);
        EXPECT_EQ(s.polyhedron.vertices().size(), n);
        ASSERT_EQ(s.vertex_source.size(), n);
        for (size_t k = 0; k < n; ++k) EXPECT_EQ(s.polyhedron.vertices()[k], points[s.vertex_source[k]]);
        const double v = volume(s.polyhedron);
        EXPECT_GE(v, last_volume) << n;  // a larger budget is a superset of corners
        EXPECT_LE(v, volume(full.polyhedron) * (1 + 1e-12));
        last_volume = v;
        const HullDistances d = hullDistances(s.polyhedron, full.polyhedron);
        EXPECT_LE(d.result_to_full, 1e-12);  // inside the full hull
        EXPECT_GT(d.full_to_result, 0);
    }
}

TEST(SimplifyHull, OuterResultsContainEveryPoint) {
    const std::vector<Vec3> points = sphereCloud(3000, 2, 0.7);
    const ConvexHull full = convexHull(points);
    double last_volume = INFINITY;
    for (size_t n : {8, 16, 32, 64}) {
        HullBudget budget;
        budget.max_vertices = n;
        const SimplifiedHull s = simplifyHull(full, SimplifyMode::Outer, budget);
        EXPECT_LE(s.polyhedron.vertices().size(), n);
        EXPECT_GE(s.polyhedron.vertices().size(), n - 3) << "the budget is spent, up to a step";
        // Against the exact hull of the corners as they are written, not the copied planes.
        EXPECT_EQ(countOutside(convexHull(s.polyhedron.vertices()).polyhedron, points), 0u) << n;
        // Every plane is one of the full hull's.
        for (size_t f = 0; f < s.plane_source.size(); ++f) {
            EXPECT_EQ(s.polyhedron.planes[f].n, full.polyhedron.planes[s.plane_source[f]].n);
            EXPECT_EQ(s.polyhedron.planes[f].d, full.polyhedron.planes[s.plane_source[f]].d);
        }
        const double v = volume(s.polyhedron);
        EXPECT_LE(v, last_volume * (1 + 1e-12)) << n;  // more planes cut more away
        EXPECT_GE(v, volume(full.polyhedron) * (1 - 1e-12));
        last_volume = v;
        const HullDistances d = hullDistances(s.polyhedron, full.polyhedron);
        EXPECT_LE(d.full_to_result, 1e-9 * diagonal(points));
        EXPECT_GT(d.result_to_full, 0);
    }
}

// A frustum whose four side planes meet at one apex, off every axis (dyadic
// coordinates, so the top corners halve exactly and the sides are planar):
// at a budget of five corners the top plane goes, and the apex must be one
// corner where four planes meet, not two corners a rounding apart (the dual
// points of the four sides are coplanar only before rounding).
TEST(SimplifyHull, OuterMergesCornersWhereFourPlanesMeet) {
    const Vec3 apex{0.125, 0.25, 2};
    const std::vector<Vec3> base = {{-1, -1, 0}, {1.5, -1, 0}, {1, 1.25, 0}, {-1.25, 1, 0}};
    std::vector<Vec3> points = base;
    for (const Vec3& b : base) points.push_back((b + apex) * 0.5);
    const ConvexHull full = convexHull(points);
    ASSERT_EQ(full.polyhedron.faceCount(), 6u);
    const SimplifiedHull s = simplifyHull(full, SimplifyMode::Outer, HullBudget{5, 0, 0, 0});
    ASSERT_EQ(s.polyhedron.vertices().size(), 5u);
    EXPECT_EQ(s.polyhedron.faceCount(), 5u);
    EXPECT_EQ(maxFacesPerVertex(s.polyhedron), 4u);
    double nearest = INFINITY;
    for (const Vec3& v : s.polyhedron.vertices()) nearest = std::min(nearest, length(v - apex));
    EXPECT_LE(nearest, 1e-15);
    EXPECT_GE(s.corners_merged, 1u);
    EXPECT_EQ(countOutside(convexHull(s.polyhedron.vertices()).polyhedron, points), 0u);
}

// Written corners are on or above every plane of their faces (exactly), so
// rounding moves no face inward; with float32 corners the same holds for the
// float32 values, which are what a binary STL stores. A full hull returned
// unchanged for a float32 format gets the same treatment.
TEST(SimplifyHull, OuterCornersArePushedPastTheirRounding) {
    const std::vector<Vec3> points = sphereCloud(2000, 7, 0.8);
    const ConvexHull full = convexHull(points);
    for (bool float32 : {false, true}) {
        SimplifyOptions options;
        options.float32_corners = float32;
        const SimplifiedHull s = simplifyHull(full, SimplifyMode::Outer, HullBudget{32, 0, 0, 0}, options);
        const ConvexPolyhedron& c = s.polyhedron;
        for (size_t f = 0; f < c.faceCount(); ++f) {
            const std::span<const uint32_t> plane_face = full.polyhedron.boundary.face(s.plane_source[f]);
            const std::vector<Vec3>& fp = full.polyhedron.vertices();
            for (uint32_t v : c.boundary.face(f)) {
                EXPECT_GE(orient3d(fp[plane_face[0]], fp[plane_face[1]], fp[plane_face[2]], c.vertices()[v]), 0) << float32 << " face " << f;
                if (float32) {
                    for (int k = 0; k < 3; ++k) EXPECT_EQ(c.vertices()[v][k], static_cast<double>(static_cast<float>(c.vertices()[v][k])));
                }
            }
        }
        EXPECT_GT(s.max_corner_push, 0.0);
        EXPECT_LT(s.max_corner_push, float32 ? 1e-5 : 1e-13);
        EXPECT_EQ(countOutside(convexHull(c.vertices()).polyhedron, points), 0u) << float32;
    }
    SimplifyOptions options;
    options.float32_corners = true;
    const SimplifiedHull u = simplifyHull(full, SimplifyMode::Outer, HullBudget{100000, 0, 0, 0}, options);
    ASSERT_TRUE(u.unchanged);
    for (const Vec3& v : u.polyhedron.vertices())
        for (int k = 0; k < 3; ++k) EXPECT_EQ(v[k], static_cast<double>(static_cast<float>(v[k])));
    EXPECT_GT(u.max_corner_push, 0.0);
    EXPECT_EQ(countOutside(convexHull(u.polyhedron.vertices()).polyhedron, points), 0u);
}

// planeSideAtMeet against orient3d: planes through one double point P meet
// exactly at P, so the side of a fourth plane there is orient3d at P. Planes
// through P itself (side 0, only the exact path can tell) and planes one ulp
// off it, on coordinates that are not dyadic.
TEST(PlaneMeet, SideAtMeetMatchesOrient3dAtACommonPoint) {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-1, 1);
    auto rv = [&] { return Vec3{u(rng), u(rng), u(rng)}; };
    int zeros = 0, nonzeros = 0;
    for (int trial = 0; trial < 300; ++trial) {
        const Vec3 p = rv() * 10.0;
        auto through = [&] { return PointPlane{p, p + rv(), p + rv()}; };
        const PointPlane q0 = through(), q1 = through(), q2 = through();
        ASSERT_TRUE(planesMeetInOnePoint(q0, q1, q2)) << "seed 11, trial " << trial;
        Vec3 m;
        ASSERT_TRUE(planeMeet(q0, q1, q2, m));
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(m[k], p[k], 8 * std::ldexp(1.0, std::ilogb(std::fabs(p[k])) - 52)) << trial;
        PointPlane w = through();
        if (trial % 2 == 1) w.a.x = std::nextafter(w.a.x, trial % 4 == 1 ? 1e300 : -1e300);
        const int side = planeSideAtMeet(q0, q1, q2, w);
        EXPECT_EQ(side, orient3d(w.a, w.b, w.c, p)) << "seed 11, trial " << trial;
        (side == 0 ? zeros : nonzeros)++;
    }
    EXPECT_GT(zeros, 100);
    EXPECT_GT(nonzeros, 100);
    // Dependent normals: three planes through one line.
    const Vec3 a{0.1, 0.2, 0.3}, b{0.7, -0.4, 0.9};
    EXPECT_FALSE(planesMeetInOnePoint({a, b, {1, 2, 3}}, {a, b, {-2, 0.5, 1}}, {a, b, {0.3, 0.3, -7}}));
    Vec3 m{9, 9, 9};
    EXPECT_FALSE(planeMeet({a, b, {1, 2, 3}}, {a, b, {-2, 0.5, 1}}, {a, b, {0.3, 0.3, -7}}, m));
    EXPECT_EQ(m, (Vec3{9, 9, 9}));
    // Far from the origin and large: scaled by a power of two inside, no overflow.
    const Vec3 far{3e40, -1e41, 7e40};
    const PointPlane f0{far, far + Vec3{1e40, 0, 0}, far + Vec3{0, 1e40, 0}}, f1{far, far + Vec3{0, 1e40, 0}, far + Vec3{0, 0, 1e40}},
        f2{far, far + Vec3{0, 0, 1e40}, far + Vec3{1e40, 0, 0}}, f3{far, far + Vec3{1e40, 2e40, 0}, far + Vec3{0, 3e40, 1e40}};
    EXPECT_EQ(planeSideAtMeet(f0, f1, f2, f3), 0);
}

TEST(SimplifyHull, PlaneBudgetsAndEnginePresetsHold) {
    const std::vector<Vec3> points = sphereCloud(5000, 3);
    const ConvexHull full = convexHull(points);
    for (SimplifyMode mode : {SimplifyMode::Inner, SimplifyMode::Outer}) {
        for (size_t planes : {6, 12, 24, 48}) {
            HullBudget budget;
            budget.max_planes = planes;
            const SimplifiedHull s = simplifyHull(full, mode, budget);
            EXPECT_LE(s.polyhedron.faceCount(), planes);
        }
        // PhysX's GPU limits: 64 corners, 64 polygons, 32 polygons per corner.
        HullBudget gpu{64, 64, 32, 0};
        const SimplifiedHull s = simplifyHull(full, mode, gpu);
        EXPECT_LE(s.polyhedron.vertices().size(), 64u);
        EXPECT_LE(s.polyhedron.faceCount(), 64u);
        EXPECT_LE(maxFacesPerVertex(s.polyhedron), 32u);
        // A corner limit of 3 planes: only simple corners.
        HullBudget simple{40, 0, 3, 0};
        EXPECT_LE(maxFacesPerVertex(simplifyHull(full, mode, simple).polyhedron), 3u);
    }
}

// The engines' documented limits (PhysX PxConvexMeshDesc and its GPU
// hulls, Jolt's cMaxPointsInHull); an unknown name has none.
TEST(SimplifyHull, EngineBudgets) {
    auto same = [](const std::optional<HullBudget>& b, size_t v, size_t p, size_t f) {
        return b && b->max_vertices == v && b->max_planes == p && b->max_faces_per_vertex == f && b->max_error == 0;
    };
    EXPECT_TRUE(same(engineBudget("physx"), 255, 255, 0));
    EXPECT_TRUE(same(engineBudget("physx-gpu"), 64, 64, 32));
    EXPECT_TRUE(same(engineBudget("jolt"), 256, 0, 0));
    EXPECT_FALSE(engineBudget("bullet").has_value());
    EXPECT_FALSE(engineBudget("").has_value());
}

TEST(SimplifyHull, ErrorBudgetStopsEarly) {
    const std::vector<Vec3> points = sphereCloud(3000, 4);
    const ConvexHull full = convexHull(points);
    const double e = 0.02 * diagonal(points);
    for (SimplifyMode mode : {SimplifyMode::Inner, SimplifyMode::Outer}) {
        HullBudget budget;
        budget.max_error = e;
        const SimplifiedHull s = simplifyHull(full, mode, budget);
        const HullDistances d = hullDistances(s.polyhedron, full.polyhedron);
        EXPECT_LE(mode == SimplifyMode::Inner ? d.full_to_result : d.result_to_full, e);
        EXPECT_LT(s.polyhedron.vertices().size(), full.polyhedron.vertices().size());
    }
}

TEST(SimplifyHull, WithinBudgetIsUnchanged) {
    std::vector<Vec3> cube;
    for (int i = 0; i < 8; ++i) cube.push_back({double(i & 1), double((i >> 1) & 1), double((i >> 2) & 1)});
    cube.push_back({0.5, 0.5, 0.5});
    const ConvexHull full = convexHull(cube);
    for (SimplifyMode mode : {SimplifyMode::Inner, SimplifyMode::Outer}) {
        const SimplifiedHull s = simplifyHull(full, mode, HullBudget{8, 6, 3, 0});
        EXPECT_TRUE(s.unchanged);
        EXPECT_EQ(s.polyhedron.vertices(), full.polyhedron.vertices());
        EXPECT_EQ(s.polyhedron.boundary.corners, full.polyhedron.boundary.corners);
    }
}

TEST(SimplifyHull, PolarDualOfAnIcosahedronIsADodecahedron) {
    const double g = (1 + std::sqrt(5.0)) / 2;
    std::vector<Vec3> ico;
    for (double a : {-1.0, 1.0})
        for (double b : {-g, g}) ico.push_back({0, a, b}), ico.push_back({a, b, 0}), ico.push_back({b, 0, a});
    const ConvexHull hull = convexHull(ico);
    ASSERT_EQ(hull.polyhedron.vertices().size(), 12u);
    ASSERT_EQ(hull.polyhedron.faceCount(), 20u);
    const ConvexPolyhedron dodeca = polarDual(hull.polyhedron, {0, 0, 0});
    EXPECT_EQ(dodeca.vertices().size(), 20u);
    ASSERT_EQ(dodeca.faceCount(), 12u);
    for (size_t f = 0; f < 12; ++f) {
        EXPECT_EQ(dodeca.boundary.face(f).size(), 5u);
        for (uint32_t v : dodeca.boundary.face(f)) EXPECT_NEAR(dodeca.planes[f].signedDistance(dodeca.vertices()[v]), 0, 1e-12);
    }
    // Its corners are the duals n / h of the icosahedron's planes, all at one radius.
    for (const Vec3& v : dodeca.vertices()) EXPECT_NEAR(length(v), length(dodeca.vertices()[0]), 1e-12);
    // And back: the icosahedron's corners.
    const ConvexPolyhedron back = polarDual(dodeca, {0, 0, 0});
    ASSERT_EQ(back.vertices().size(), 12u);
    EXPECT_EQ(back.faceCount(), 20u);
    for (size_t k = 0; k < 12; ++k) {
        double nearest = INFINITY;
        for (const Vec3& v : ico) nearest = std::min(nearest, length(back.vertices()[k] - v));
        EXPECT_LT(nearest, 1e-12);
    }
}

TEST(SimplifyHull, DependsOnThePointSetOnly) {
    std::vector<Vec3> points = sphereCloud(2000, 5, 0.8);
    const ConvexHull full = convexHull(points);
    std::mt19937_64 rng(9);
    std::vector<Vec3> shuffled = points;
    std::shuffle(shuffled.begin(), shuffled.end(), rng);
    const ConvexHull full2 = convexHull(shuffled);
    for (SimplifyMode mode : {SimplifyMode::Inner, SimplifyMode::Outer}) {
        const HullBudget budget{24, 0, 0, 0};
        const SimplifiedHull a = simplifyHull(full, mode, budget), b = simplifyHull(full2, mode, budget);
        EXPECT_EQ(a.polyhedron.vertices(), b.polyhedron.vertices());
        EXPECT_EQ(a.polyhedron.boundary.corners, b.polyhedron.boundary.corners);
        const SimplifiedHull again = simplifyHull(full, mode, budget);
        EXPECT_EQ(again.polyhedron.vertices(), a.polyhedron.vertices());
    }
}

}  // namespace
}  // namespace solidkit
