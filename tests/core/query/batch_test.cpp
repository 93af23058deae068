// traceRays and classifyPoints: the batched queries against analytic answers on
// a unit cube, and the same results on one thread and on three.
#include "core/query/batch.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <random>
#include <utility>

#include "support/shapes.h"

namespace solidkit {
namespace {

// Inside the unit cube, by the coordinates.
bool inUnitCube(Vec3 p) { return p.x > 0 && p.x < 1 && p.y > 0 && p.y < 1 && p.z > 0 && p.z < 1; }

// Distance from p to the surface of the unit cube, analytically.
double distanceToUnitCube(Vec3 p) {
    if (inUnitCube(p)) return std::min({p.x, 1 - p.x, p.y, 1 - p.y, p.z, 1 - p.z});
    const Vec3 q{std::clamp(p.x, 0.0, 1.0), std::clamp(p.y, 0.0, 1.0), std::clamp(p.z, 0.0, 1.0)};
    return length(p - q);
}

// Random points around the cube, kept off its surface by more than `margin`
// (the answer near a face is not what this test is about), plus points on it.
std::vector<Vec3> probes(uint64_t seed, size_t n, double margin) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-0.5, 1.5), face(0.25, 0.75);
    std::vector<Vec3> points;
    while (points.size() < n) {
        if (points.size() % 10 == 0) {  // on the bottom or the top face
            points.push_back({face(rng), face(rng), (rng() % 2) ? 0.0 : 1.0});
            continue;
        }
        const Vec3 p{u(rng), u(rng), u(rng)};
        if (distanceToUnitCube(p) > margin) points.push_back(p);
    }
    return points;
}

Mesh inward(Mesh m) {
    for (Triangle& t : m.triangles) std::swap(t[1], t[2]);
    return m;
}

TEST(Batch, ClassifyPointsMatchesTheCubeByBothMethods) {
    const Mesh cube = shapes::box({0, 0, 0}, {1, 1, 1});
    const WindingNumber winding(cube.positions, cube.triangles);
    const RayTracer tracer(cube.positions, cube.triangles);
    const double tol = 1e-9;
    const std::vector<Vec3> points = probes(41, 9000, 1e-3);
    for (const RayTracer* ray : {static_cast<const RayTracer*>(nullptr), &tracer}) {
        const std::vector<PointClass> c = classifyPoints(Containment{winding, ray, false, tol}, points, 0);
        ASSERT_EQ(c.size(), points.size());
        for (size_t i = 0; i < points.size(); ++i) {
            const bool on = distanceToUnitCube(points[i]) <= tol;
            EXPECT_EQ(c[i].on_surface, on) << (ray ? "ray" : "winding") << " point " << i;
            if (on) continue;
            const bool inside = inUnitCube(points[i]);
            EXPECT_EQ(c[i].inside, inside) << (ray ? "ray" : "winding") << " point " << i;
            EXPECT_NEAR(c[i].winding, inside ? 1.0 : 0.0, 1e-6) << (ray ? "ray" : "winding") << " point " << i;
        }
    }
}

// An inward surface with `inward` set gives the outward surface's classes (its
// winding number, negated); unset, the winding number is -1 inside.
TEST(Batch, ClassifyPointsTurnsAnInwardSurfaceOutward) {
    const Mesh cube = inward(shapes::box({0, 0, 0}, {1, 1, 1}));
    const WindingNumber winding(cube.positions, cube.triangles);
    const std::vector<Vec3> points = probes(42, 3000, 1e-3);
    const std::vector<PointClass> turned = classifyPoints(Containment{winding, nullptr, true, 1e-9}, points, 2);
    const std::vector<PointClass> raw = classifyPoints(Containment{winding, nullptr, false, 1e-9}, points, 2);
    for (size_t i = 0; i < points.size(); ++i) {
        if (distanceToUnitCube(points[i]) <= 1e-9) continue;
        const bool inside = inUnitCube(points[i]);
        EXPECT_EQ(turned[i].inside, inside) << i;
        EXPECT_NEAR(turned[i].winding, inside ? 1.0 : 0.0, 1e-6) << i;
        EXPECT_FALSE(raw[i].inside) << i;
        EXPECT_NEAR(raw[i].winding, inside ? -1.0 : 0.0, 1e-6) << i;
        EXPECT_FALSE(std::signbit(turned[i].winding) && turned[i].winding == 0) << "0 - 0 is +0: " << i;
    }
}

TEST(Batch, ClassifyPointsIsTheSameOnOneAndThreeThreads) {
    const Mesh sphere = shapes::uvSphere(1, 24, 12);
    const WindingNumber winding(sphere.positions, sphere.triangles);
    const RayTracer tracer(sphere.positions, sphere.triangles);
    const std::vector<Vec3> points = probes(43, 10000, 0);  // several chunks of work
    for (const RayTracer* ray : {static_cast<const RayTracer*>(nullptr), &tracer}) {
        const std::vector<PointClass> one = classifyPoints(Containment{winding, ray, false, 1e-3}, points, 1);
        const std::vector<PointClass> three = classifyPoints(Containment{winding, ray, false, 1e-3}, points, 3);
        ASSERT_EQ(one.size(), three.size());
        for (size_t i = 0; i < one.size(); ++i) {
            ASSERT_EQ(one[i].inside, three[i].inside) << i;
            ASSERT_EQ(std::bit_cast<uint64_t>(one[i].winding), std::bit_cast<uint64_t>(three[i].winding)) << i;
            ASSERT_EQ(one[i].on_surface, three[i].on_surface) << i;
        }
    }
}

// Rays along +z from below the cube at (x, y): through it (entering at t = 1,
// leaving at t = 2) when 0 < x, y < 1, past it otherwise.
std::vector<Ray> verticalRays(uint64_t seed, size_t n) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-0.5, 1.5);
    std::vector<Ray> rays;
    while (rays.size() < n) {
        const double x = u(rng), y = u(rng);
        if (std::fabs(x - std::round(x)) < 1e-6 || std::fabs(y - std::round(y)) < 1e-6) continue;  // off the edges
        rays.push_back({{x, y, -1}, {0, 0, 1}});
    }
    return rays;
}

bool through(const Ray& r) { return r.origin.x > 0 && r.origin.x < 1 && r.origin.y > 0 && r.origin.y < 1; }

TEST(Batch, TraceRaysMatchesTheCubeForEveryQuery) {
    const Mesh cube = shapes::box({0, 0, 0}, {1, 1, 1});
    const RayTracer tracer(cube.positions, cube.triangles);
    const std::vector<Ray> rays = verticalRays(44, 9000);
    size_t expected_hits = 0;
    for (const Ray& r : rays) expected_hits += through(r);

    const RayResults closest = traceRays(tracer, rays, RayQuery::Closest, 0);
    const RayResults any = traceRays(tracer, rays, RayQuery::Any, 0);
    const RayResults all = traceRays(tracer, rays, RayQuery::All, 0);
    const RayResults count = traceRays(tracer, rays, RayQuery::Count, 0);
    ASSERT_EQ(closest.closest.size(), rays.size());
    ASSERT_EQ(any.count.size(), rays.size());
    ASSERT_EQ(all.all.size(), rays.size());
    ASSERT_EQ(count.count.size(), rays.size());
    for (const RayResults* r : {&closest, &any, &all, &count}) EXPECT_EQ(r->hits, expected_hits);
    for (size_t i = 0; i < rays.size(); ++i) {
        const bool hit = through(rays[i]);
        ASSERT_EQ(closest.closest[i].has_value(), hit) << i;
        EXPECT_EQ(any.count[i], hit ? 1u : 0u) << i;
        EXPECT_EQ(count.count[i], hit ? 2u : 0u) << i;
        ASSERT_EQ(all.all[i].size(), hit ? 2u : 0u) << i;
        if (!hit) continue;
        EXPECT_DOUBLE_EQ(closest.closest[i]->t, 1.0) << i;
        EXPECT_TRUE(closest.closest[i]->front) << "entering through the bottom face, against its normal: " << i;
        EXPECT_DOUBLE_EQ(closest.closest[i]->normal.z, -1.0) << i;
        EXPECT_DOUBLE_EQ(all.all[i][0].t, 1.0) << i;
        EXPECT_DOUBLE_EQ(all.all[i][1].t, 2.0) << i;
        EXPECT_FALSE(all.all[i][1].front) << "leaving through the top face: " << i;
    }
}

TEST(Batch, TraceRaysIsTheSameOnOneAndThreeThreads) {
    const Mesh sphere = shapes::uvSphere(1, 32, 16);
    const RayTracer tracer(sphere.positions, sphere.triangles);
    std::mt19937_64 rng(45);
    std::uniform_real_distribution<double> u(-2, 2);
    std::vector<Ray> rays(20000);  // several chunks of work
    for (Ray& r : rays) r = {{u(rng), u(rng), u(rng)}, {u(rng), u(rng), u(rng)}};
    const auto same = [](const RayHit& a, const RayHit& b) {
        return a.t == b.t && a.triangle == b.triangle && a.u == b.u && a.v == b.v && a.normal == b.normal && a.front == b.front;
    };
    for (RayQuery q : {RayQuery::Closest, RayQuery::Any, RayQuery::All, RayQuery::Count}) {
        const RayResults one = traceRays(tracer, rays, q, 1), three = traceRays(tracer, rays, q, 3);
        EXPECT_EQ(one.hits, three.hits);
        EXPECT_GT(one.hits, 0u);
        ASSERT_EQ(one.count, three.count);
        ASSERT_EQ(one.closest.size(), three.closest.size());
        for (size_t i = 0; i < one.closest.size(); ++i) {
            ASSERT_EQ(one.closest[i].has_value(), three.closest[i].has_value()) << i;
            if (one.closest[i]) {
                ASSERT_TRUE(same(*one.closest[i], *three.closest[i])) << i;
            }
        }
        ASSERT_EQ(one.all.size(), three.all.size());
        for (size_t i = 0; i < one.all.size(); ++i) {
            ASSERT_EQ(one.all[i].size(), three.all[i].size()) << i;
            for (size_t k = 0; k < one.all[i].size(); ++k) ASSERT_TRUE(same(one.all[i][k], three.all[i][k])) << i;
        }
    }
}

}  // namespace
}  // namespace solidkit
