// Weld, edge incidence and components, on meshes whose facts are known by hand.
#include "core/topology.h"

#include <gtest/gtest.h>

#include <random>

namespace solidkit {
namespace {

// A unit cube: 8 corners, 12 outward triangles. Closed, oriented, one component.
Mesh cube(Vec3 offset = {}) {
    Mesh m;
    for (int i = 0; i < 8; ++i) m.positions.push_back(Vec3{double(i & 1), double((i >> 1) & 1), double((i >> 2) & 1)} + offset);
    m.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                   {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    return m;
}

TEST(Topology, CubeIsClosedAndOriented) {
    const Mesh m = cube();
    const TopologySummary s = summarizeTopology(m, kDefaultRelTol);
    EXPECT_TRUE(s.edges.closed);
    EXPECT_TRUE(s.edges.consistently_oriented);
    EXPECT_EQ(s.edges.edges, 18u);  // V - E + F = 2: 8 - 18 + 12
    EXPECT_EQ(s.edges.boundary_edges, 0u);
    EXPECT_EQ(s.edges.nonmanifold_edges, 0u);
    EXPECT_EQ(s.components, 1u);
    EXPECT_EQ(s.positions_unique, 8u);
}

TEST(Topology, RemovingATriangleOpensThreeEdges) {
    Mesh m = cube();
    m.triangles.pop_back();
    const TopologySummary s = summarizeTopology(m, kDefaultRelTol);
    EXPECT_FALSE(s.edges.closed);
    EXPECT_TRUE(s.edges.consistently_oriented);
    EXPECT_EQ(s.edges.boundary_edges, 3u);
}

TEST(Topology, FlippedTriangleIsInconsistent) {
    Mesh m = cube();
    std::swap(m.triangles[3][0], m.triangles[3][1]);
    const TopologySummary s = summarizeTopology(m, kDefaultRelTol);
    EXPECT_TRUE(s.edges.closed);  // closedness ignores direction
    EXPECT_FALSE(s.edges.consistently_oriented);
    EXPECT_EQ(s.edges.misoriented_edges, 3u);
}

// A triangle soup cube (every corner written per triangle, as STL does) with
// each copy moved by far less than the tolerance: closed only after the weld.
TEST(Topology, WeldClosesNearlyCoincidentCopies) {
    const Mesh indexed = cube({1e6, -1e6, 3});
    Mesh soup;
    double jitter = 5e-10;  // a few ulps at 1e6, below the 1.7e-9 tolerance
    for (const Triangle& t : indexed.triangles) {
        const auto base = static_cast<uint32_t>(soup.positions.size());
        for (uint32_t v : t) {
            soup.positions.push_back(indexed.positions[v] + Vec3{jitter, 0, 0});
            jitter = -jitter;
        }
        soup.triangles.push_back({base, base + 1, base + 2});
    }
    const TopologySummary welded = summarizeTopology(soup, kDefaultRelTol);
    EXPECT_TRUE(welded.edges.closed);
    EXPECT_EQ(welded.welded_vertices, 36u - 8u);
    const TopologySummary exact = summarizeTopology(soup, 0.0);
    EXPECT_FALSE(exact.edges.closed);
}

// Points further apart than the tolerance must never be merged.
TEST(Topology, WeldKeepsDistinctPositions) {
    std::vector<Vec3> p{{0, 0, 0}, {1e-3, 0, 0}, {0, 0, 0}, {1, 1, 1}};
    const Weld w = weldPositions(p, 1e-4);
    EXPECT_EQ(w.representative, (std::vector<uint32_t>{0, 1, 0, 3}));
    EXPECT_EQ(w.merged, 1u);
}

// Seeded: the grid weld must equal the brute-force definition
// (first earlier representative within tolerance).
TEST(Topology, WeldMatchesBruteForce) {
    constexpr unsigned kSeed = 7;
    std::mt19937 rng(kSeed);
    std::uniform_int_distribution<int> cell(0, 20);
    std::uniform_real_distribution<double> jitter(-0.3, 0.3);
    std::vector<Vec3> p;
    for (int i = 0; i < 3000; ++i) p.push_back({cell(rng) + jitter(rng), cell(rng) + jitter(rng), cell(rng) * 0.5});
    const double tol = 0.25;
    const Weld w = weldPositions(p, tol);
    std::vector<uint32_t> reps;
    for (size_t i = 0; i < p.size(); ++i) {
        uint32_t best = static_cast<uint32_t>(i);
        for (uint32_t r : reps)
            if (r < best && lengthSquared(p[r] - p[i]) < tol * tol) best = r;
        if (best == i) reps.push_back(best);
        ASSERT_EQ(w.representative[i], best) << "seed " << kSeed << " point " << i;
    }
}

TEST(Topology, NonManifoldEdgeAndDegenerateTriangle) {
    // Three triangles on one edge (0,1), plus a triangle with a repeated corner.
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
    m.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}, {2, 2, 4}};
    const TopologySummary s = summarizeTopology(m, kDefaultRelTol);
    EXPECT_EQ(s.edges.nonmanifold_edges, 1u);
    EXPECT_EQ(s.edges.degenerate_triangles, 1u);
    EXPECT_FALSE(s.edges.closed);
    EXPECT_FALSE(s.edges.consistently_oriented);  // (0,1) is used twice in one direction
}

TEST(Topology, TwoCubesAreTwoComponents) {
    Mesh m = cube();
    append(m, cube({5, 0, 0}));
    EXPECT_EQ(summarizeTopology(m, kDefaultRelTol).components, 2u);
}

TEST(Topology, PointCloudHasNoEdgesAndIsNotClosed) {
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}};
    const TopologySummary s = summarizeTopology(m, kDefaultRelTol);
    EXPECT_FALSE(s.edges.closed);
    EXPECT_EQ(s.edges.edges, 0u);
    EXPECT_EQ(s.components, 0u);
}

}  // namespace
}  // namespace solidkit
