// Ray queries against brute force with an independent intersector
// (Möller-Trumbore), and watertightness: rays aimed exactly at the vertices and
// edge midpoints of closed meshes never slip through and are never counted
// twice. (The tree's own tests are in tests/core/spatial.)
#include "core/query/raycast.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <random>

#include "support/shapes.h"

namespace solidkit {
namespace {

using namespace shapes;

TEST(Raycast, OneTriangleBarycentricsNormalAndSide) {
    const std::vector<Vec3> p{{0, 0, 0}, {2, 0, 0}, {0, 2, 0}};
    const std::vector<Triangle> t{{0, 1, 2}};
    const RayTracer tracer(p, t);
    const auto down = tracer.closest({{0.5, 0.25, 3}, {0, 0, -1}});
    ASSERT_TRUE(down);
    EXPECT_EQ(down->t, 3.0);
    EXPECT_EQ(down->u, 0.25);  // point = (1 - u - v)·a + u·b + v·c = (2u, 2v, 0)
    EXPECT_EQ(down->v, 0.125);
    EXPECT_EQ(down->normal, (Vec3{0, 0, 1}));
    EXPECT_TRUE(down->front);
    const auto up = tracer.closest({{0.5, 0.25, -1}, {0, 0, 2}});
    ASSERT_TRUE(up);
    EXPECT_EQ(up->t, 0.5);  // t is in lengths of the direction
    EXPECT_FALSE(up->front);
    EXPECT_FALSE(tracer.closest({{0.5, 0.25, 3}, {0, 0, -1}, 0, 2.5}));  // stops short
    EXPECT_FALSE(tracer.closest({{0.5, 0.25, 3}, {0, 0, -1}, 3.5}));     // starts past it
    EXPECT_FALSE(tracer.closest({{1.5, 1.5, 3}, {0, 0, -1}}));           // beside the hypotenuse
    EXPECT_FALSE(tracer.closest({{0.5, 0.25, 3}, {1, 0, 0}}));           // parallel
    EXPECT_TRUE(tracer.any({{0.5, 0.25, 3}, {0, 0, -1}}));
    EXPECT_EQ(tracer.count({{0.5, 0.25, 3}, {0, 0, -1}}), 1u);
}

// Möller-Trumbore, written independently of the watertight test; `margin` > 0
// says how far the hit is from the triangle's edges in barycentric terms.
bool mollerTrumbore(Vec3 o, Vec3 d, Vec3 a, Vec3 b, Vec3 c, double& t, double& margin) {
    const Vec3 e1 = b - a, e2 = c - a, pv = cross(d, e2);
    const double det = dot(e1, pv);
    if (std::fabs(det) < 1e-300) return false;
    const Vec3 tv = o - a;
    const double u = dot(tv, pv) / det;
    const Vec3 qv = cross(tv, e1);
    const double v = dot(d, qv) / det;
    t = dot(e2, qv) / det;
    margin = std::min({u, v, 1 - u - v});
    return margin >= 0;
}

struct Soup {
    std::vector<Vec3> p;
    std::vector<Triangle> t;
};

Soup randomSoup(std::mt19937_64& rng, int n) {
    std::uniform_real_distribution<double> u(-1, 1), s(0.05, 0.4);
    Soup soup;
    for (int i = 0; i < n; ++i) {
        const Vec3 c{u(rng), u(rng), u(rng)};
        const auto base = static_cast<uint32_t>(soup.p.size());
        for (int k = 0; k < 3; ++k) soup.p.push_back(c + Vec3{u(rng), u(rng), u(rng)} * s(rng));
        soup.t.push_back({base, base + 1, base + 2});
    }
    return soup;
}

// Every triangle of the soup the ray hits in [t_min, t_max], by t, tested with
// Möller-Trumbore; nullopt when the ray passes within 1e-9 (barycentric) of an
// edge, or a triangle's t is within t_margin(t) of an end of the interval:
// there the two intersectors may legitimately differ.
template <class Margin>
std::optional<std::vector<std::pair<double, uint32_t>>> bruteForceHits(const Soup& soup, const Ray& ray, Margin t_margin) {
    std::vector<std::pair<double, uint32_t>> hits;
    for (uint32_t t = 0; t < soup.t.size(); ++t) {
        double th = std::numeric_limits<double>::infinity(), margin = -1;
        const Triangle& tr = soup.t[t];
        const bool hit = mollerTrumbore(ray.origin, ray.direction, soup.p[tr[0]], soup.p[tr[1]], soup.p[tr[2]], th, margin);
        const double tol = t_margin(th);
        if (std::fabs(margin) < 1e-9 || std::fabs(th - ray.t_min) < tol || std::fabs(th - ray.t_max) < tol) return std::nullopt;
        if (hit && th >= ray.t_min && th <= ray.t_max) hits.push_back({th, t});
    }
    std::sort(hits.begin(), hits.end());
    return hits;
}

// Closest, any, all and count equal testing every triangle, on random soups and
// rays; rays that pass within 1e-9 (barycentric) of an edge are left out of the
// comparison, since there the two intersectors may legitimately differ.
TEST(Raycast, QueriesEqualBruteForce) {
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-1.5, 1.5);
    size_t compared = 0, hits = 0;
    for (int trial = 0; trial < 20; ++trial) {
        const Soup soup = randomSoup(rng, 50 + 40 * trial);
        BvhOptions options;
        options.spatial_splits = trial % 2 == 1;  // every other soup through the SBVH
        const RayTracer tracer(soup.p, soup.t, options);
        for (int r = 0; r < 500; ++r) {
            Ray ray{{u(rng), u(rng), u(rng)}, normalized(Vec3{u(rng), u(rng), u(rng)})};
            if (r % 3 == 0) ray.t_max = 1.0;
            std::optional<std::vector<std::pair<double, uint32_t>>> brute = bruteForceHits(soup, ray, [](double) { return 1e-9; });
            if (!brute) continue;
            const std::vector<std::pair<double, uint32_t>>& expected = *brute;
            ++compared;
            const std::vector<RayHit> all = tracer.all(ray);
            ASSERT_EQ(all.size(), expected.size()) << "trial " << trial << " ray " << r;
            for (size_t i = 0; i < all.size(); ++i) {
                EXPECT_EQ(all[i].triangle, expected[i].second);
                EXPECT_NEAR(all[i].t, expected[i].first, 1e-12);
            }
            EXPECT_EQ(tracer.count(ray), expected.size());
            EXPECT_EQ(tracer.any(ray), !expected.empty());
            const auto closest = tracer.closest(ray);
            ASSERT_EQ(closest.has_value(), !expected.empty());
            if (closest) {
                ++hits;
                EXPECT_EQ(closest->triangle, expected[0].second);
                EXPECT_EQ(closest->t, all[0].t);
            }
        }
    }
    EXPECT_GT(compared, 9000u);
    EXPECT_GT(hits, 1000u);
}

// The batch queries (rays walked interleaved) against brute force, on soups
// stored in float (coordinates exactly floats) and in double, with the rays the
// float box test must widen for: origins that are not floats, directions with
// exact zeros or components 2^-60 of the largest, direction lengths from 2^-500
// to 2^500, and intervals that are empty or end before the soup.
TEST(Raycast, BatchesEqualBruteForce) {
    std::mt19937_64 rng(23);
    std::uniform_real_distribution<double> u(-1.5, 1.5);
    size_t compared = 0, hits = 0;
    for (int trial = 0; trial < 8; ++trial) {
        Soup soup = randomSoup(rng, 300);
        if (trial % 2 == 0)
            for (Vec3& p : soup.p) p = {static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z)};
        const RayTracer tracer(soup.p, soup.t);
        std::vector<Ray> rays;
        for (int r = 0; r < 2000; ++r) {
            Vec3 d{u(rng), u(rng), u(rng)};
            const int kind = r % 5;
            if (kind == 1) d[r % 3] = 0;                                  // exactly parallel to a plane
            if (kind == 2) d[r % 3] = std::ldexp(d[r % 3], -60);         // almost parallel
            if (kind == 3) d = d * std::ldexp(1.0, (r % 2 ? 500 : -500));  // t in tiny or huge units
            Ray ray{{u(rng), u(rng), u(rng)}, d};
            if (r % 7 == 0) ray.t_max = std::ldexp(1.0, kind == 3 ? (r % 2 ? -500 : 500) : 0);
            if (r % 11 == 0) ray.t_min = 2 * ray.t_max;  // empty
            rays.push_back(ray);
        }
        std::vector<std::optional<RayHit>> closest(rays.size());
        std::vector<uint8_t> any(rays.size());
        std::vector<uint32_t> count(rays.size());
        std::vector<std::vector<RayHit>> all(rays.size());
        tracer.closest(rays, closest);
        tracer.any(rays, any);
        tracer.count(rays, count);
        tracer.all(rays, all);
        for (size_t r = 0; r < rays.size(); ++r) {
            const Ray& ray = rays[r];
            // t is in direction lengths from 2^-500 to 2^500 here: a relative margin.
            std::optional<std::vector<std::pair<double, uint32_t>>> brute =
                bruteForceHits(soup, ray, [](double th) { return 1e-9 * std::max(std::fabs(th), 1e-300); });
            if (!brute) continue;
            const std::vector<std::pair<double, uint32_t>>& expected = *brute;
            ++compared;
            ASSERT_EQ(count[r], expected.size()) << "trial " << trial << " ray " << r;
            ASSERT_EQ(all[r].size(), expected.size());
            for (size_t i = 0; i < expected.size(); ++i) EXPECT_EQ(all[r][i].triangle, expected[i].second);
            EXPECT_EQ(any[r] != 0, !expected.empty());
            ASSERT_EQ(closest[r].has_value(), !expected.empty());
            if (closest[r]) {
                ++hits;
                EXPECT_EQ(closest[r]->triangle, expected[0].second);
                EXPECT_EQ(closest[r]->t, all[r][0].t);
                const auto single = tracer.closest(ray);
                ASSERT_TRUE(single);
                EXPECT_EQ(single->t, closest[r]->t);
            }
        }
    }
    EXPECT_GT(compared, 12000u);
    EXPECT_GT(hits, 2000u);
}

// Ray origins that float cannot hold: one beyond its range (every box is
// entered), and one that rounding to float moves away from a triangle by more
// than the ray's whole interval.
TEST(Raycast, OriginsThatFloatCannotHold) {
    const Mesh m = box({-1, -1, -1}, {1, 1, 1});
    const RayTracer tracer(m.positions, m.triangles);
    EXPECT_EQ(tracer.count(Ray{{1e39, 0.25, 0.5}, {-1, 0, 0}}), 2u);
    EXPECT_EQ(tracer.count(Ray{{-1e39, 0.25, 0.5}, {-1, 0, 0}}), 0u);
    // A triangle in the plane x = 1000, where floats are 2^-14 apart. The
    // origin 3.1e-5 in front of it rounds to 1000 + 2^-14: from there the
    // plane is 6.1e-5 away, beyond t_max = 4e-5. The exact ray hits at 3.1e-5.
    const std::vector<Vec3> p{{1000, 0, 0}, {1000, 1, 0}, {1000, 0, 1}};
    const std::vector<Triangle> t{{0, 1, 2}};
    const RayTracer wall(p, t);
    Ray close{{1000 + 3.1e-5, 0.25, 0.25}, {-1, 0, 0}};
    close.t_max = 4e-5;
    const auto hit = wall.closest(close);
    ASSERT_TRUE(hit);
    EXPECT_NEAR(hit->t, 3.1e-5, 1e-12);
}

// A leaf with more triangles than a node's 16-bit count holds (70,000 copies
// of one triangle, one centroid: the build cannot split them) is sliced.
TEST(Raycast, LeavesLongerThanANodeSlotHolds) {
    std::vector<Vec3> p{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    std::vector<Triangle> t(70000, Triangle{0, 1, 2});
    const RayTracer tracer(p, t);
    EXPECT_EQ(tracer.count(Ray{{0.25, 0.25, 1}, {0, 0, -1}}), 70000u);
    const auto hit = tracer.closest(Ray{{0.25, 0.25, 1}, {0, 0, -1}});
    ASSERT_TRUE(hit);
    EXPECT_EQ(hit->triangle, 0u);  // equal t: the lowest index
}

// Triangles at exponentially growing distances, binned in two halves of the
// extent, make a very deep tree (each level peels off the farthest one or two),
// deeper than the traversal's 64-entry stack: the rest must spill, not be lost.
TEST(Raycast, DeepTreesSpillTheStack) {
    std::vector<Vec3> p;
    std::vector<Triangle> t;
    for (int i = 0; i < 300; ++i) {
        const double x = std::ldexp(1.0, i / 2) * (i % 2 ? 1.5 : 1.0);
        const auto base = static_cast<uint32_t>(p.size());
        p.push_back({x, -1, -1}), p.push_back({x, 1, -1}), p.push_back({x, 0, 1});
        t.push_back({base, base + 1, base + 2});
    }
    const RayTracer tracer(p, t, BvhOptions{1, 2, 1.0});
    // The tracer's tree is this one (the build is deterministic), collapsed
    // and without its binary nodes.
    const TriangleTree tree(p, t, BvhOptions{1, 2, 1.0});
    size_t depth = 0;
    {
        std::vector<std::pair<uint32_t, size_t>> stack{{0, 1}};
        while (!stack.empty()) {
            const auto [n, d] = stack.back();
            stack.pop_back();
            depth = std::max(depth, d);
            if (!tree.node(n).leaf()) stack.push_back({tree.node(n).start, d + 1}), stack.push_back({tree.node(n).start + 1, d + 1});
        }
    }
    EXPECT_EQ(tracer.binaryNodeCount(), tree.nodeCount());
    EXPECT_GT(depth, 64u);
    const Ray along{{0, 0.1, 0}, {1, 0, 0}};
    EXPECT_EQ(tracer.count(along), 300u);
    const Ray back{{std::ldexp(1.0, 152), 0.1, 0}, {-1, 0, 0}};  // t differs for the farthest few
    const auto first = tracer.closest(back);
    ASSERT_TRUE(first);
    EXPECT_EQ(first->triangle, 299u);
}

// The tracer keeps the eight-wide tree, the slot order and the corners, each
// allocated at its size, and not the binary tree it was collapsed from.
TEST(RayTracer, HoldsTheWideTreeAndCornersAtTheirSizes) {
    const Mesh sphere = uvSphere(1.0, 200, 100);
    const RayTracer tracer(sphere.positions, sphere.triangles);
    const RayTracer::Bytes held = tracer.bytes();
    EXPECT_EQ(held.tree.binary_nodes, 0u);
    EXPECT_GT(tracer.binaryNodeCount(), 0u);
    EXPECT_EQ(held.tree.wide_nodes, tracer.wideNodeCount() * sizeof(WideTree::Node));
    EXPECT_EQ(held.tree.order, tracer.slotCount() * sizeof(uint32_t));
    EXPECT_EQ(tracer.slotCount(), sphere.triangles.size());
    // Every ray query still works on it.
    const Ray down{{0.01, 0.02, 5}, {0, 0, -1}};
    EXPECT_TRUE(tracer.any(down));
    EXPECT_EQ(tracer.count(down), 2u);
}

// The closed meshes of the watertightness tests, in several placements.
std::vector<Mesh> closedMeshes() {
    std::vector<Mesh> meshes{box({-1, -2, -0.5}, {1, 2, 0.5}), uvSphere(1.0, 24, 12), prism(1.0, 2.0, 7), regularTetrahedron(2.0)};
    Mesh far = uvSphere(3.0, 16, 9);
    transform(far, Mat3::identity(), {1e3, -2e3, 5e2});
    meshes.push_back(far);
    return meshes;
}

Vec3 centroid(const Mesh& m) {
    Vec3 c;
    for (const Vec3& p : m.positions) c += p;
    return c / static_cast<double>(m.positions.size());
}

// Rays from outside through a vertex or an edge midpoint, towards a point
// inside (these shapes are convex): exactly two crossings, and the first hit no
// later than the target. Rays from inside towards the same targets: exactly one
// crossing, and a back face first.
TEST(Raycast, WatertightAtVerticesAndEdges) {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(-1, 1), w(0.05, 0.95);
    size_t rays = 0;
    for (const Mesh& m : closedMeshes())
      for (const bool spatial : {false, true}) {
        BvhOptions options;
        options.spatial_splits = spatial;
        const RayTracer tracer(m.positions, m.triangles, options);
        std::vector<Vec3> targets = m.positions;
        for (const Triangle& t : m.triangles)
            for (int k = 0; k < 3; ++k) targets.push_back((m.positions[t[k]] + m.positions[t[(k + 1) % 3]]) * 0.5);
        const Vec3 c = centroid(m);
        Aabb box;
        for (const Vec3& p : m.positions) box.grow(p);
        const double size = box.diagonal();
        for (const Vec3& target : targets)
            for (int r = 0; r < 12; ++r) {
                // An interior point near the centre, and an origin beyond the target on its line.
                const Vec3 inner = c + Vec3{u(rng), u(rng), u(rng)} * (0.05 * size);
                const Vec3 origin = target + (target - inner) * (0.5 + 2 * w(rng));
                const Ray in{origin, target - origin};
                ++rays;
                const std::vector<RayHit> hits = tracer.all(in);
                ASSERT_EQ(hits.size(), 2u) << "through " << target.x << ' ' << target.y << ' ' << target.z;
                EXPECT_TRUE(hits[0].front);
                EXPECT_FALSE(hits[1].front);
                EXPECT_LE(hits[0].t, 1 + 1e-9);
                const Ray out{inner, target - inner};
                const std::vector<RayHit> exits = tracer.all(out);
                ASSERT_EQ(exits.size(), 1u);
                EXPECT_FALSE(exits[0].front);
                const auto first = tracer.closest(out);
                ASSERT_TRUE(first);
                EXPECT_FALSE(first->front);
                EXPECT_NEAR(first->t, 1.0, 1e-9);
            }
      }
    EXPECT_GT(rays, 20000u);
}

// Axis-aligned rays exactly along a box's faces' grid lines meet edges and
// vertices with exactly zero edge functions: still two crossings per ray.
TEST(Raycast, ExactlyThroughEdgesOfAGrid) {
    const Mesh m = box({0, 0, 0}, {4, 4, 4});
    BvhOptions spatial;
    spatial.spatial_splits = true;
    for (const RayTracer& tracer : {RayTracer(m.positions, m.triangles), RayTracer(m.positions, m.triangles, spatial)})
    for (int i = 0; i <= 8; ++i)
        for (int j = 0; j <= 8; ++j) {
            const double a = i * 0.5, b = j * 0.5;
            for (const Ray& ray : {Ray{{a, b, -1}, {0, 0, 1}}, Ray{{a, -1, b}, {0, 1, 0}}, Ray{{-1, a, b}, {1, 0, 0}},
                                   Ray{{a, b, 5}, {0, 0, -1}}, Ray{{a, b, -1}, {1e-3, 2e-3, 1}}}) {
                const size_t n = tracer.count(ray);
                const bool interior = a > 0 && a < 4 && b > 0 && b < 4;
                if (interior) {
                    EXPECT_EQ(n, 2u) << a << ' ' << b;
                } else {
                    EXPECT_TRUE(n == 0 || n == 2) << a << ' ' << b << ": " << n;  // along the box's side: parity kept
                }
            }
        }
}

}  // namespace
}  // namespace solidkit
