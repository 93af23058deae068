// Weld, edge incidence and components, on meshes whose facts are known by hand.
#include "core/mesh/topology.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <map>
#include <random>
#include <utility>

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

// The rule on threads, on enough vertices for a part per thread: copies,
// near copies (some in reach, some not) and fresh points, against the rule
// computed plainly (a map of tolerance-sized cells, every neighbour scanned).
TEST(Topology, WeldOnThreadsMatchesTheRuleInIndexOrder) {
    constexpr unsigned kSeed = 11;
    std::mt19937 rng(kSeed);
    std::uniform_int_distribution<int> lattice(0, 59);
    std::uniform_real_distribution<double> unit(0, 1), near(-0.2, 0.2);
    std::vector<Vec3> p;
    for (int i = 0; i < 150000; ++i) {
        const double kind = unit(rng);
        if (i > 0 && kind < 0.3) {
            p.push_back(p[rng() % p.size()]);
        } else if (i > 0 && kind < 0.4) {
            const Vec3 q = p[rng() % p.size()];
            p.push_back({q.x + near(rng), q.y + near(rng), q.z + near(rng)});
        } else {
            p.push_back({lattice(rng) + 0.5 * unit(rng), lattice(rng) + 0.5 * unit(rng), lattice(rng) + 0.5 * unit(rng)});
        }
    }
    const double tol = 0.25;
    std::map<std::array<int64_t, 3>, std::vector<uint32_t>> cells;  // representatives by cell of size tol
    std::vector<uint32_t> expected(p.size());
    size_t merged = 0;
    for (uint32_t i = 0; i < p.size(); ++i) {
        const std::array<int64_t, 3> c{static_cast<int64_t>(std::floor(p[i].x / tol)),
                                       static_cast<int64_t>(std::floor(p[i].y / tol)),
                                       static_cast<int64_t>(std::floor(p[i].z / tol))};
        uint32_t best = i;
        for (int64_t dx = -1; dx <= 1; ++dx)
            for (int64_t dy = -1; dy <= 1; ++dy)
                for (int64_t dz = -1; dz <= 1; ++dz) {
                    const auto it = cells.find({c[0] + dx, c[1] + dy, c[2] + dz});
                    if (it == cells.end()) continue;
                    for (uint32_t r : it->second)
                        if (r < best && lengthSquared(p[r] - p[i]) < tol * tol) best = r;
                }
        expected[i] = best;
        if (best == i)
            cells[c].push_back(i);
        else
            ++merged;
    }
    ASSERT_GT(merged, 45000u);
    for (const int threads : {1, 2, 3}) {
        const Weld w = weldPositions(p, tol, threads);
        EXPECT_EQ(w.representative, expected) << "seed " << kSeed << ", " << threads << " threads";
        EXPECT_EQ(w.merged, merged) << threads << " threads";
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

// The vertex a weld picks (topology.h): the lowest-indexed earlier
// representative closer than the tolerance, without chaining through a vertex
// that was itself welded away, and not the nearest one.
TEST(Topology, WeldPicksTheLowestRepresentativeInReachWithoutChaining) {
    const std::vector<Vec3> chain = {{0, 0, 0}, {0.9, 0, 0}, {1.8, 0, 0}};
    EXPECT_EQ(weldPositions(chain, 1.0).representative, (std::vector<uint32_t>{0, 0, 2}));
    // Vertex 2 is nearer to 1 (0.7) than to 0 (0.8); both are representatives: 0 wins.
    const std::vector<Vec3> two = {{0, 0, 0}, {1.5, 0, 0}, {0.8, 0, 0}};
    const Weld w = weldPositions(two, 1.0);
    EXPECT_EQ(w.representative, (std::vector<uint32_t>{0, 1, 0}));
    EXPECT_EQ(w.merged, 1u);
    // Strictly closer: at exactly the tolerance, apart.
    const std::vector<Vec3> edge = {{0, 0, 0}, {0.5, 0, 0}};
    EXPECT_EQ(weldPositions(edge, 0.5).representative, (std::vector<uint32_t>{0, 1}));
    // Exact weld: each onto its first occurrence, -0 equal to +0.
    const std::vector<Vec3> exact = {{1, 2, 3}, {0, -0.0, 0}, {1, 2, 3}, {-0.0, 0, 0}};
    EXPECT_EQ(weldPositions(exact, 0.0).representative, (std::vector<uint32_t>{0, 1, 0, 1}));
}

// Edge keys must be exact for every uint32 vertex id. The welded ids are what the
// edge index sees, so a weld whose representatives lie at and above 2^31 tests
// the keys without 2^31 positions in memory. (The old key (lo << 33) | ... lost
// bit 31 of lo: edge (2^31 + 1, 2^31 + 2) became edge (1, 2^31 + 2).)
Weld weldOnto(std::vector<uint32_t> ids) {
    Weld w;
    w.representative = std::move(ids);
    return w;
}

// A tetrahedron, outward: closed, oriented, 6 edges.
const std::vector<Triangle> kTetrahedron = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};

TEST(Topology, EdgeKeysKeepEveryBitOfHighVertexIds) {
    constexpr uint32_t kHalf = 1u << 31;
    const std::vector<std::vector<uint32_t>> id_sets = {
        {1, 2, kHalf + 1, kHalf + 2},              // collides under lo << 33
        {0, kHalf, kHalf + 1, UINT32_MAX},         // 0 and 2^31 both as the lower end
        {kHalf, kHalf + 1, UINT32_MAX - 1, UINT32_MAX},
        {UINT32_MAX - 3, UINT32_MAX - 2, UINT32_MAX - 1, UINT32_MAX},
    };
    for (const auto& ids : id_sets) {
        const EdgeFacts e = analyzeEdges(kTetrahedron, weldOnto(ids));
        EXPECT_EQ(e.edges, 6u) << ids[0] << " " << ids[1] << " " << ids[2] << " " << ids[3];
        EXPECT_EQ(e.boundary_edges, 0u);
        EXPECT_EQ(e.nonmanifold_edges, 0u);
        EXPECT_EQ(e.misoriented_edges, 0u);
        EXPECT_TRUE(e.closed);
        EXPECT_TRUE(e.consistently_oriented);
        EXPECT_EQ(countFlippedTriangles(kTetrahedron, weldOnto(ids)), 0u);
    }
    // One triangle flipped: found on high ids as on low ones.
    std::vector<Triangle> flipped = kTetrahedron;
    std::swap(flipped[2][0], flipped[2][1]);
    const Weld high = weldOnto({1, 2, kHalf + 1, kHalf + 2});
    EXPECT_EQ(analyzeEdges(flipped, high).misoriented_edges, 3u);
    EXPECT_EQ(countFlippedTriangles(flipped, high), 1u);
}

// Random triangles over ids spread across the whole uint32 range (and packed
// near 2^31 and 2^32, where the old key collided): edge counts match a
// brute-force map of (min, max) -> (forward, backward) uses.
TEST(Topology, EdgeFactsMatchBruteForceOverTheWholeIdRange) {
    constexpr uint32_t kSeed = 12;
    std::mt19937 rng(kSeed);
    for (int round = 0; round < 50; ++round) {
        std::vector<uint32_t> ids(40);
        for (size_t i = 0; i < ids.size(); ++i) {
            const uint32_t base = i % 3 == 0 ? 0u : i % 3 == 1 ? (1u << 31) : UINT32_MAX - 64;
            ids[i] = round % 2 == 0 ? base + static_cast<uint32_t>(rng() % 64) : static_cast<uint32_t>(rng());
        }
        std::vector<Triangle> triangles(200);
        for (Triangle& t : triangles)
            for (uint32_t& v : t) v = static_cast<uint32_t>(rng() % ids.size());
        std::map<std::pair<uint32_t, uint32_t>, std::pair<size_t, size_t>> uses;
        size_t degenerate = 0;
        for (const Triangle& t : triangles) {
            const uint32_t v[3] = {ids[t[0]], ids[t[1]], ids[t[2]]};
            if (v[0] == v[1] || v[1] == v[2] || v[2] == v[0]) ++degenerate;
            for (int k = 0; k < 3; ++k) {
                const uint32_t a = v[k], b = v[(k + 1) % 3];
                if (a == b) continue;
                auto& u = uses[{std::min(a, b), std::max(a, b)}];
                (a < b ? u.first : u.second) += 1;
            }
        }
        size_t boundary = 0, nonmanifold = 0, misoriented = 0;
        for (const auto& [edge, u] : uses) {
            boundary += u.first + u.second == 1;
            nonmanifold += u.first + u.second >= 3;
            misoriented += u.first > 1 || u.second > 1;
        }
        const EdgeFacts e = analyzeEdges(triangles, weldOnto(ids));
        ASSERT_EQ(e.edges, uses.size()) << "seed " << kSeed << ", round " << round;
        ASSERT_EQ(e.boundary_edges, boundary) << "seed " << kSeed << ", round " << round;
        ASSERT_EQ(e.nonmanifold_edges, nonmanifold) << "seed " << kSeed << ", round " << round;
        ASSERT_EQ(e.misoriented_edges, misoriented) << "seed " << kSeed << ", round " << round;
        ASSERT_EQ(e.degenerate_triangles, degenerate) << "seed " << kSeed << ", round " << round;
    }
}


// The facts without an index, split over vertex ranges by thread: a grid
// torus of 132,000 vertices (two ranges of 2^16 and more) with triangles
// flipped, doubled, dropped and welded flat, against counts kept by brute
// force, on 1, 2 and 3 threads.
TEST(Topology, EdgeFactsOnThreadsMatchBruteForceOnALargeSurface) {
    constexpr uint32_t kU = 400, kV = 330;
    auto id = [&](uint32_t i, uint32_t j) { return (i % kU) * kV + j % kV; };
    std::vector<Triangle> triangles;
    for (uint32_t i = 0; i < kU; ++i)
        for (uint32_t j = 0; j < kV; ++j) {
            triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
            triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        }
    std::mt19937 rng(11);
    for (size_t k = 0; k < 300; ++k) {
        Triangle& t = triangles[rng() % triangles.size()];
        switch (k % 3) {
            case 0: std::swap(t[1], t[2]); break;            // flipped
            case 1: triangles.push_back(t); break;           // doubled: non-manifold edges
            case 2: t = triangles.back(), triangles.pop_back(); break;  // dropped: holes
        }
    }
    std::vector<uint32_t> ids(kU * kV);
    for (uint32_t v = 0; v < ids.size(); ++v) ids[v] = v;
    for (size_t k = 0; k < 200; ++k) {  // welded onto a lower neighbour: degenerate triangles
        const uint32_t v = 1 + static_cast<uint32_t>(rng() % (ids.size() - 1));
        ids[v] = ids[v - 1];
    }
    std::map<std::pair<uint32_t, uint32_t>, std::pair<size_t, size_t>> uses;
    size_t degenerate = 0;
    for (const Triangle& t : triangles) {
        const uint32_t v[3] = {ids[t[0]], ids[t[1]], ids[t[2]]};
        if (v[0] == v[1] || v[1] == v[2] || v[2] == v[0]) ++degenerate;
        for (int k = 0; k < 3; ++k) {
            const uint32_t a = v[k], b = v[(k + 1) % 3];
            if (a == b) continue;
            auto& u = uses[{std::min(a, b), std::max(a, b)}];
            (a < b ? u.first : u.second) += 1;
        }
    }
    size_t boundary = 0, nonmanifold = 0, misoriented = 0, unbalanced = 0;
    for (const auto& [edge, u] : uses) {
        boundary += u.first + u.second == 1;
        nonmanifold += u.first + u.second >= 3;
        misoriented += u.first > 1 || u.second > 1;
        unbalanced += u.first != u.second;
    }
    ASSERT_GT(boundary, 0u);
    ASSERT_GT(nonmanifold, 0u);
    ASSERT_GT(misoriented, 0u);
    for (const int threads : {1, 2, 3}) {
        const EdgeFacts e = analyzeEdges(triangles, weldOnto(ids), threads);
        EXPECT_EQ(e.edges, uses.size()) << threads << " threads";
        EXPECT_EQ(e.boundary_edges, boundary) << threads << " threads";
        EXPECT_EQ(e.nonmanifold_edges, nonmanifold) << threads << " threads";
        EXPECT_EQ(e.misoriented_edges, misoriented) << threads << " threads";
        EXPECT_EQ(e.unbalanced_edges, unbalanced) << threads << " threads";
        EXPECT_EQ(e.degenerate_triangles, degenerate) << threads << " threads";
        EXPECT_FALSE(e.closed);
        EXPECT_FALSE(e.consistently_oriented);
        EXPECT_FALSE(e.watertight);
    }
    // The torus as made: closed and oriented, on every thread count.
    std::vector<Triangle> closed;
    for (uint32_t i = 0; i < kU; ++i)
        for (uint32_t j = 0; j < kV; ++j) {
            closed.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
            closed.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        }
    std::vector<uint32_t> identity(kU * kV);
    for (uint32_t v = 0; v < identity.size(); ++v) identity[v] = v;
    for (const int threads : {1, 2, 3}) {
        const EdgeFacts e = analyzeEdges(closed, weldOnto(identity), threads);
        EXPECT_EQ(e.edges, 3u * kU * kV) << threads << " threads";  // V - E + F = 0 on a torus
        EXPECT_TRUE(e.closed) << threads << " threads";
        EXPECT_TRUE(e.consistently_oriented) << threads << " threads";
        EXPECT_TRUE(e.watertight) << threads << " threads";
    }
}


// The exact weld on threads (parts by hash, 2^16 positions and more each):
// every position onto its first occurrence, found by brute force, with
// repeats far apart in index order and -0 as +0, on 1, 2 and 3 threads.
TEST(Topology, ExactWeldOnThreadsIsTheFirstOccurrence) {
    std::mt19937 rng(13);
    std::vector<Vec3> positions;
    for (size_t i = 0; i < 200000; ++i) {
        const double x = static_cast<double>(rng() % 5000), y = static_cast<double>(rng() % 40);
        positions.push_back(Vec3{x == 0 && i % 2 ? -0.0 : x, y, 0.25});
    }
    std::map<std::pair<double, double>, uint32_t> first;
    std::vector<uint32_t> expected(positions.size());
    size_t merged = 0;
    for (uint32_t i = 0; i < positions.size(); ++i) {
        const auto [it, fresh] = first.try_emplace({positions[i].x + 0.0, positions[i].y}, i);
        expected[i] = it->second;
        merged += !fresh;
    }
    ASSERT_GT(merged, 0u);
    for (const int threads : {1, 2, 3}) {
        const Weld w = weldPositions(positions, 0, threads);
        EXPECT_EQ(w.representative, expected) << threads << " threads";
        EXPECT_EQ(w.merged, merged) << threads << " threads";
    }
}

}  // namespace
}  // namespace solidkit
