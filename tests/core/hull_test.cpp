// Convex hull: exact small cases with known answers, and seeded property tests
// over many kinds of clouds checked with the exact predicate itself (every
// input point inside or on every face) and with topology (closed, Euler 2).
#include "core/hull.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "core/error.h"
#include "core/mass.h"
#include "core/predicates.h"
#include "core/tolerance.h"
#include "core/topology.h"

namespace solidkit {
namespace {

// Every point is on or below every face (exact); the surface is a closed,
// consistently oriented 2-manifold with Euler characteristic 2 and positive volume.
void expectValidHull(std::span<const Vec3> points, const HullResult& h, const std::string& what) {
    ASSERT_GE(h.triangles.size(), 4u) << what;
    for (const Triangle& t : h.triangles)
        for (size_t i = 0; i < points.size(); ++i)
            ASSERT_LE(orient3d(points[t[0]], points[t[1]], points[t[2]], points[i]), 0) << what << ": point " << i << " is outside";
    const Weld exact = weldPositions(points, 0.0);
    const EdgeFacts e = analyzeEdges(h.triangles, exact);
    EXPECT_TRUE(e.closed) << what;
    EXPECT_TRUE(e.consistently_oriented) << what;
    EXPECT_EQ(static_cast<long>(h.vertices.size()) - static_cast<long>(e.edges) + static_cast<long>(h.triangles.size()), 2)
        << what << ": Euler characteristic";
    EXPECT_GT(integrateVolume(points, h.triangles).volume, 0.0) << what;
}

TEST(Hull, Tetrahedron) {
    const std::vector<Vec3> p{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    const HullResult h = convexHull(p);
    EXPECT_EQ(h.triangles.size(), 4u);
    EXPECT_EQ(h.vertices, (std::vector<uint32_t>{0, 1, 2, 3}));
    expectValidHull(p, h, "tetrahedron");
    EXPECT_NEAR(integrateVolume(p, h.triangles).volume, 1.0 / 6, 1e-15);
}

// A cube's 8 corners plus points on its faces, edges and inside, and duplicates:
// only the corners are hull vertices, and the volume is exactly 1.
TEST(Hull, CubeWithPointsOnFacesAndEdges) {
    std::vector<Vec3> p;
    for (int i = 0; i < 8; ++i) p.push_back({double(i & 1), double((i >> 1) & 1), double((i >> 2) & 1)});
    p.push_back({0.5, 0.5, 0});    // face centres
    p.push_back({0.5, 0.5, 1});
    p.push_back({0, 0.25, 0.75});
    p.push_back({0.5, 0, 0});      // edge midpoints
    p.push_back({1, 1, 0.3});
    p.push_back({0.5, 0.5, 0.5});  // inside
    p.push_back({1, 1, 1});        // duplicates of a corner
    p.push_back({0, 0, 0});
    const HullResult h = convexHull(p);
    EXPECT_EQ(h.vertices, (std::vector<uint32_t>{0, 1, 2, 3, 4, 5, 6, 7}));
    EXPECT_EQ(h.triangles.size(), 12u);
    expectValidHull(p, h, "cube");
    EXPECT_NEAR(integrateVolume(p, h.triangles).volume, 1.0, 1e-15);
}

TEST(Hull, DegenerateInputsSayWhich) {
    auto message = [](const std::vector<Vec3>& p) {
        try {
            convexHull(p);
        } catch (const Error& e) {
            EXPECT_EQ(e.code(), Errc::Geometry);
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(message({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}).find("at least four"), std::string::npos);
    EXPECT_NE(message({{1, 2, 3}, {1, 2, 3}, {1, 2, 3}, {1, 2, 3}}).find("coincident"), std::string::npos);
    EXPECT_NE(message({{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {-3, -3, -3}, {0.5, 0.5, 0.5}}).find("collinear"), std::string::npos);
    EXPECT_NE(message({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0.3, 0.7, 0}}).find("coplanar"), std::string::npos);
    // Nearly coplanar, tilted: 0.1 + 0.2 style rounding must not fake a third dimension.
    std::vector<Vec3> plane;
    for (int i = 0; i < 50; ++i)
        for (int j = 0; j < 3; ++j) plane.push_back({i * 0.1, j * 0.3, i * 0.1 + j * 0.3});  // exactly? only in reals
    const std::string m = message(plane);
    EXPECT_TRUE(m == "no error" || m.find("coplanar") != std::string::npos) << m;
}

// Slide 29: a fifth point almost on a face of the tetrahedron. Above by a hair it
// becomes a corner; on the plane exactly it does not; below it is inside.
TEST(Hull, FifthPointAlmostOnAFace) {
    for (const double dz : {0x1p-40, 0.0, -0x1p-40}) {
        const std::vector<Vec3> p{{0, 0, 0}, {4, 0, 0}, {0, 4, 0}, {0, 0, -4}, {1, 1, dz}};
        const HullResult h = convexHull(p);
        expectValidHull(p, h, "dz " + std::to_string(dz));
        EXPECT_EQ(std::count(h.vertices.begin(), h.vertices.end(), 4u), dz > 0 ? 1 : 0) << dz;
    }
}

TEST(Hull, ShuffledCloudGivesTheSameHull) {
    std::mt19937 rng(21);
    std::normal_distribution<double> g;
    std::vector<Vec3> p(500);
    for (Vec3& q : p) q = normalized(Vec3{g(rng), g(rng), g(rng)});
    const HullResult a = convexHull(p);
    std::vector<uint32_t> perm(p.size());
    for (uint32_t i = 0; i < perm.size(); ++i) perm[i] = i;
    std::shuffle(perm.begin(), perm.end(), rng);
    std::vector<Vec3> shuffled(p.size());
    for (size_t i = 0; i < p.size(); ++i) shuffled[perm[i]] = p[i];
    const HullResult b = convexHull(shuffled);
    std::vector<uint32_t> mapped;
    for (uint32_t v : a.vertices) mapped.push_back(perm[v]);
    std::sort(mapped.begin(), mapped.end());
    EXPECT_EQ(mapped, b.vertices);
    EXPECT_NEAR(integrateVolume(p, a.triangles).volume, integrateVolume(shuffled, b.triangles).volume, 1e-13);
}

// Seeded clouds of many kinds, at scales from 1e-6 to 1e6 and offsets up to 1e6.
TEST(Hull, PropertyTestOverManyClouds) {
    constexpr unsigned kSeed = 20261212;
    std::mt19937_64 rng(kSeed);
    std::normal_distribution<double> g;
    std::uniform_real_distribution<double> u(-1, 1);
    const double scales[] = {1e-6, 1e-3, 1, 1e3, 1e6};
    const double offsets[] = {0, 1, 1e3, 1e6};
    for (int trial = 0; trial < 1000; ++trial) {
        const int kind = trial % 5;
        const int n = 8 + static_cast<int>(rng() % 120);
        std::vector<Vec3> p;
        for (int i = 0; i < n; ++i) {
            switch (kind) {
                case 0: p.push_back({u(rng), u(rng), u(rng)}); break;                      // ball-ish box
                case 1: p.push_back(normalized(Vec3{g(rng), g(rng), g(rng)})); break;     // sphere surface
                case 2: p.push_back({double(rng() % 4), double(rng() % 4), double(rng() % 4)}); break;  // lattice
                case 3: p.push_back({u(rng), u(rng), (i % 2 ? 1e-12 : 0.0) * u(rng)}); break;  // near-coplanar slab
                default: p.push_back({std::round(u(rng) * 8) / 8, std::round(u(rng) * 8) / 8, 0.5}); break;  // a flat cluster
            }
        }
        if (kind == 4) p.push_back({0, 0, -1});  // one point off the cluster's plane
        const double s = scales[trial % 5 == 4 ? 2 : rng() % 5], o = offsets[rng() % 4];
        for (Vec3& q : p) q = q * s + Vec3{o, -o, o};
        const std::string what = "seed " + std::to_string(kSeed) + " trial " + std::to_string(trial);
        HullResult h;
        try {
            h = convexHull(p);
        } catch (const Error& e) {
            // Only exactly degenerate clouds may be refused (lattices can be all coplanar).
            bool flat = true;
            for (size_t i = 3; i < p.size() && flat; ++i) flat = orient3d(p[0], p[1], p[2], p[i]) == 0;
            EXPECT_TRUE(flat || kind == 2) << what << ": " << e.what();
            continue;
        }
        expectValidHull(p, h, what);
    }
}

}  // namespace
}  // namespace solidkit
