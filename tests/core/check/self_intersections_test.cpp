// findSelfIntersections: the tree's pair walk must find every intersecting pair
// that testing all pairs finds (random soups), each once, sorted, the same on
// any number of threads; constructed cases with counts worked out by hand; and
// degenerate triangles and welded neighbours are never reported. And
// crossingBodies: a body folded through itself winds twice around the volume
// it shares, a sliver's crossing does not.
#include "core/check/solid_check.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "core/exact/intersect.h"
#include "core/mass/mass.h"
#include "core/mesh/topology.h"
#include "support/shapes.h"

namespace solidkit {
namespace {

using namespace shapes;

// n triangles of size ~`size` at random in the unit cube, no shared vertices.
Mesh randomSoup(std::mt19937_64& rng, int n, double size) {
    std::uniform_real_distribution<double> u(0, 1), v(-1, 1);
    Mesh m;
    for (int i = 0; i < n; ++i) {
        const Vec3 c{u(rng), u(rng), u(rng)};
        const auto base = static_cast<uint32_t>(m.positions.size());
        for (int k = 0; k < 3; ++k) m.positions.push_back(c + Vec3{v(rng), v(rng), v(rng)} * size);
        m.triangles.push_back({base, base + 1, base + 2});
    }
    return m;
}

std::array<Vec3, 3> corners(const Mesh& m, uint32_t t) {
    return {m.positions[m.triangles[t][0]], m.positions[m.triangles[t][1]], m.positions[m.triangles[t][2]]};
}

TEST(SelfIntersections, RandomSoupsEqualEveryPairTested) {
    std::mt19937_64 rng(9);
    size_t total = 0;
    for (int trial = 0; trial < 6; ++trial) {
        const Mesh m = randomSoup(rng, 150 + 60 * trial, 0.12);
        const Weld weld = weldPositions(m.positions, 0);
        std::vector<TrianglePair> expected;
        for (uint32_t s = 0; s < m.triangles.size(); ++s)
            for (uint32_t t = s + 1; t < m.triangles.size(); ++t)
                if (trianglesIntersect(corners(m, s), m.triangles[s], corners(m, t), m.triangles[t])) expected.push_back({s, t});
        const Finding<TrianglePair> x = findSelfIntersections(m, weld, 1000000);
        EXPECT_EQ(x.count, expected.size()) << "trial " << trial;
        EXPECT_EQ(x.examples, expected) << "trial " << trial;
        // At most max_examples, the first in order.
        const Finding<TrianglePair> few = findSelfIntersections(m, weld, 5);
        EXPECT_EQ(few.count, expected.size());
        EXPECT_EQ(few.examples, std::vector<TrianglePair>(expected.begin(), expected.begin() + std::min<size_t>(5, expected.size())));
        // Any number of threads.
        EXPECT_EQ(findSelfIntersections(m, weld, 1000000, 1).examples, expected);
        EXPECT_EQ(findSelfIntersections(m, weld, 1000000, 3).examples, expected);
        total += expected.size();
    }
    EXPECT_GT(total, 400u);  // measured: 500
}

// k crossing pairs far apart: exactly k, each pair (2i, 2i + 1).
TEST(SelfIntersections, SeparateCrossingPairs) {
    Mesh m;
    const int k = 50;
    for (int i = 0; i < k; ++i) {
        const double x = 10.0 * i;
        const auto base = static_cast<uint32_t>(m.positions.size());
        m.positions.insert(m.positions.end(), {{x, 0, 0}, {x + 2, 0, 0}, {x + 1, 2, 0},         // in z = 0
                                               {x + 1, 1, -1}, {x + 1, 1, 1}, {x + 1, 3, 0}});  // through it, in x = const
        m.triangles.push_back({base, base + 1, base + 2});
        m.triangles.push_back({base + 3, base + 4, base + 5});
    }
    const Finding<TrianglePair> x = findSelfIntersections(m, weldPositions(m.positions, 0), 1000);
    ASSERT_EQ(x.count, static_cast<size_t>(k));
    for (uint32_t i = 0; i < k; ++i) EXPECT_EQ(x.examples[i], (TrianglePair{2 * i, 2 * i + 1}));
}

// A triangle whose corners weld together, or that is a segment, crosses
// nothing; neighbours that share a welded edge or vertex do not intersect.
TEST(SelfIntersections, DegenerateTrianglesAndWeldedNeighbours) {
    Mesh m;
    m.positions = {{0, 0, 0}, {2, 0, 0}, {1, 2, 0},     // a triangle in z = 0
                   {1, 1, -1}, {1, 1, 1}, {1 + 1e-13, 1, 1},  // through it, but two corners weld
                   {1, 0.5, -1}, {1, 0.5, 1}, {1, 0.5, 0}};   // through it, but a segment
    m.triangles = {{0, 1, 2}, {3, 4, 5}, {6, 7, 8}};
    EXPECT_EQ(findSelfIntersections(m, weldPositions(m.positions, 1e-9), 10).count, 0u);
    // Unwelded, the second one is a sliver across the first.
    EXPECT_EQ(findSelfIntersections(m, weldPositions(m.positions, 0), 10).examples, (std::vector<TrianglePair>{{0, 1}}));
    // A closed torus-like grid of many neighbours, and the empty mesh.
    const Mesh sphere = uvSphere(1, 40, 20);
    EXPECT_EQ(findSelfIntersections(sphere, weldPositions(sphere.positions, 1e-12), 10).count, 0u);
    const Mesh empty;
    EXPECT_EQ(findSelfIntersections(empty, weldPositions(empty.positions, 0), 10).count, 0u);
}

TEST(SelfIntersections, InterpenetratingAndTouchingBoxes) {
    using namespace shapes;
    // Two unit cubes, the second moved by (0.5, 0.5, 0.5): each of the first's
    // three far faces crosses the second's three near faces.
    Mesh m = box({0, 0, 0}, {1, 1, 1});
    append(m, box({0.5, 0.5, 0.5}, {1.5, 1.5, 1.5}));
    const Weld weld = weldPositions(m.positions, 1e-12);
    const Finding<TrianglePair> x = findSelfIntersections(m, weld, 100);
    EXPECT_GT(x.count, 0u);
    for (const TrianglePair& p : x.examples) {
        EXPECT_LT(p[0], 12u);  // one triangle from each cube
        EXPECT_GE(p[1], 12u);
    }
    // The same count on any number of threads.
    EXPECT_EQ(findSelfIntersections(m, weld, 100, 1).count, x.count);
    EXPECT_EQ(findSelfIntersections(m, weld, 100, 3).examples, x.examples);

    // Face to face, unwelded: coplanar overlapping triangles meet.
    Mesh touching = box({0, 0, 0}, {1, 1, 1});
    append(touching, box({0.25, 0.25, 1}, {0.75, 0.75, 2}));
    EXPECT_GT(findSelfIntersections(touching, weldPositions(touching.positions, 1e-12), 10).count, 0u);
    // Apart by 2^-40: nothing.
    Mesh apart = box({0, 0, 0}, {1, 1, 1});
    append(apart, box({0.25, 0.25, 1 + std::ldexp(1.0, -40)}, {0.75, 0.75, 2}));
    EXPECT_EQ(findSelfIntersections(apart, weldPositions(apart.positions, 0), 10).count, 0u);
    // Closed clean shapes have none.
    for (const Mesh& s : {uvSphere(1, 32, 16), prism(1, 2, 9)})
        EXPECT_EQ(findSelfIntersections(s, weldPositions(s.positions, 1e-12), 10).count, 0u);
}

// A copy of the unit cube turned 60° about its diagonal through the origin
// crosses the cube, and the two share only that corner: one body (by shared
// vertices), closed and oriented, folded through itself, whose shared volume
// the surface winds around twice.
TEST(CrossingBodies, ASurfaceFoldedThroughItselfWindsTwice) {
    Mesh m = box({0, 0, 0}, {1, 1, 1});
    Mesh turned = box({0, 0, 0}, {1, 1, 1});
    const Vec3 a = normalized(Vec3{1, 1, 1});
    const double c = 0.5, s = std::sqrt(3.0) / 2;  // cos, sin 60°
    for (Vec3& p : turned.positions) p = p * c + cross(a, p) * s + a * (dot(a, p) * (1 - c));
    append(m, turned);
    const Weld weld = weldPositions(m.positions, 1e-12);
    ASSERT_EQ(connectedComponents(m.triangles, weld).count, 1u);

    const CrossingBodies bodies_only = crossingBodies(m, weld);
    EXPECT_EQ(bodies_only.bodies, 1u);
    EXPECT_EQ(bodies_only.pairs, 0u);
    EXPECT_EQ(bodies_only.probes, 0u);  // one body: not looked at
    EXPECT_FALSE(bodies_only.overlaps());

    const CrossingBodies within = crossingBodies(m, weld, 0, /*within=*/true);
    EXPECT_EQ(within.pairs, 0u);
    EXPECT_GT(within.pairs_within, 0u);
    EXPECT_GT(within.probes, 0u);
    EXPECT_GT(within.wound_twice, 0u);
    EXPECT_TRUE(within.overlaps());
    // The same on any number of threads.
    const CrossingBodies one = crossingBodies(m, weld, 1, true);
    EXPECT_EQ(one.pairs_within, within.pairs_within);
    EXPECT_EQ(one.wound_twice, within.wound_twice);
}

// A box inside a box: nothing crosses, but the inner one, facing the same
// way, is inside the surface twice; facing the other way it is a cavity.
TEST(CrossingBodies, ABodyInsideAnotherFacingTheSameWayIsNested) {
    Mesh m = box({0, 0, 0}, {3, 3, 3});
    append(m, box({1, 1, 1}, {2, 2, 2}));
    const Weld weld = weldPositions(m.positions, 1e-12);
    const CrossingBodies x = crossingBodies(m, weld);
    EXPECT_EQ(x.bodies, 2u);
    EXPECT_EQ(x.pairs, 0u);
    EXPECT_EQ(x.nested, 1u);
    EXPECT_TRUE(x.overlaps());
    Mesh cavity = box({0, 0, 0}, {3, 3, 3});
    Mesh inner = box({1, 1, 1}, {2, 2, 2});
    for (Triangle& t : inner.triangles) std::swap(t[1], t[2]);
    append(cavity, inner);
    const CrossingBodies c = crossingBodies(cavity, weldPositions(cavity.positions, 1e-12));
    EXPECT_EQ(c.nested, 0u);
    EXPECT_FALSE(c.overlaps());
}

// A tetrahedron on the cube's corner (1, 1, 1) whose fourth corner dips 1e-5
// below the cube's top: one body that crosses itself, but what it encloses
// twice is far thinner than the probes' depth (1e-3 of the diagonal), as
// with the slivers of a tessellated CAD part: no probe is inside it twice.
TEST(CrossingBodies, ASliverCrossingEnclosesNothingTwice) {
    Mesh m = box({0, 0, 0}, {1, 1, 1});
    Mesh tip;
    tip.positions = {{1, 1, 1}, {0.5, 0.9, 1.3}, {0.9, 0.5, 1.3}, {0.7, 0.7, 1 - 1e-5}};
    tip.triangles = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
    if (signedVolume(tip.positions, tip.triangles) < 0)
        for (Triangle& t : tip.triangles) std::swap(t[1], t[2]);
    append(m, tip);
    const Weld weld = weldPositions(m.positions, 1e-12);
    ASSERT_EQ(connectedComponents(m.triangles, weld).count, 1u);
    const CrossingBodies x = crossingBodies(m, weld, 0, /*within=*/true);
    EXPECT_GT(x.pairs_within, 0u);
    EXPECT_GT(x.probes, 0u);
    EXPECT_EQ(x.wound_twice, 0u);
    EXPECT_FALSE(x.overlaps());
}

}  // namespace
}  // namespace solidkit
