// Every pair of a set of convex parts: a 3 x 3 x 3 grid of unit cubes, which
// touch face to face (square manifolds of area 1), edge to edge (segments of
// length 1) and corner to corner (points), counted in closed form; the same
// grid of cubes grown so that every neighbour overlaps by a known depth; a
// margin that takes in the next cubes but one; and the thread count.
#include "core/contact/all_pairs.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <vector>

#include "core/convex/hull.h"

namespace solidkit {
namespace {

// Cubes of side `side` centred on the points of {0, 1, 2}^3.
std::vector<ConvexShape> grid(double side) {
    std::vector<ConvexShape> parts;
    for (int x = 0; x < 3; ++x)
        for (int y = 0; y < 3; ++y)
            for (int z = 0; z < 3; ++z) {
                std::vector<Vec3> p;
                for (int i = 0; i < 8; ++i)
                    p.push_back(Vec3{double(x), double(y), double(z)} +
                                Vec3{(i & 1) - 0.5, ((i >> 1) & 1) - 0.5, ((i >> 2) & 1) - 0.5} * side);
                parts.push_back(makeConvexShape(convexHull(p).polyhedron));
            }
    return parts;
}

Vec3 cell(uint32_t i) { return {double(i / 9), double(i / 3 % 3), double(i % 3)}; }

// How many coordinates of two cells differ (by 1 for neighbours): 1 face,
// 2 edge, 3 corner neighbours.
int differing(uint32_t i, uint32_t j) {
    const Vec3 d = cell(i) - cell(j);
    return (d.x != 0) + (d.y != 0) + (d.z != 0);
}

bool neighbours(uint32_t i, uint32_t j) {
    const Vec3 d = cell(i) - cell(j);
    return std::abs(d.x) <= 1 && std::abs(d.y) <= 1 && std::abs(d.z) <= 1;
}

double length(const std::vector<Vec3>& p) { return p.size() == 2 ? solidkit::length(p[1] - p[0]) : 0; }

double area(const std::vector<Vec3>& p) {
    Vec3 s;
    for (size_t i = 0; i < p.size(); ++i) s += cross(p[i], p[(i + 1) % p.size()]);
    return solidkit::length(s) / 2;
}

// Neighbouring pairs of a 3 x 3 x 3 grid: along one axis 2 x 3 x 3 per
// axis; along two, 2 x 2 x 3 per sign pattern (2) and axis pair (3); along
// three, 2 x 2 x 2 per sign pattern (4).
constexpr size_t kFaceNeighbours = 3 * 18, kEdgeNeighbours = 3 * 2 * 12, kCornerNeighbours = 4 * 8;

TEST(AllPairs, UnitCubesOnAGridTouchByFacesEdgesAndCorners) {
    const AllPairs found = allPairs(grid(1.0), {}, 0);
    ASSERT_EQ(found.near.size(), kFaceNeighbours + kEdgeNeighbours + kCornerNeighbours);
    size_t faces = 0, edges = 0, corners = 0;
    for (const PartContact& p : found.near) {
        ASSERT_LT(p.a, p.b);
        ASSERT_TRUE(neighbours(p.a, p.b)) << p.a << " " << p.b;
        const Contact& c = p.contact;
        EXPECT_EQ(c.state, Contact::State::Touching) << p.a << " " << p.b;
        EXPECT_EQ(c.distance, 0);
        EXPECT_EQ(c.depth, 0);
        switch (differing(p.a, p.b)) {
            case 1:
                ++faces;
                ASSERT_EQ(c.manifold.kind, ContactManifold::Kind::Polygon);
                EXPECT_NEAR(area(c.manifold.points), 1.0, 1e-7);
                break;
            case 2:
                ++edges;
                ASSERT_EQ(c.manifold.kind, ContactManifold::Kind::Segment);
                EXPECT_NEAR(length(c.manifold.points), 1.0, 1e-7);
                break;
            default:
                ++corners;
                EXPECT_EQ(c.manifold.kind, ContactManifold::Kind::Point);
        }
    }
    EXPECT_EQ(faces, kFaceNeighbours);
    EXPECT_EQ(edges, kEdgeNeighbours);
    EXPECT_EQ(corners, kCornerNeighbours);
    EXPECT_EQ(found.gjk_exhausted, 0u);
}

TEST(AllPairs, GrownCubesOverlapTheirNeighboursByTheGrowth) {
    // Side 1.01: neighbours along an axis overlap by 0.01 in it, so moving
    // one by 0.01 along it separates them, and no shorter move does (any
    // neighbour, along one, two or three axes).
    const AllPairs found = allPairs(grid(1.01), {}, 0);
    ASSERT_EQ(found.near.size(), kFaceNeighbours + kEdgeNeighbours + kCornerNeighbours);
    for (const PartContact& p : found.near) {
        EXPECT_EQ(p.contact.state, Contact::State::Overlapping) << p.a << " " << p.b;
        EXPECT_NEAR(p.contact.depth, 0.01, 1e-12) << p.a << " " << p.b;
    }
}

TEST(AllPairs, AMarginTakesInTheCubesOneApart) {
    // Cubes of side 0.5 on the unit grid are 0.5 apart from their face
    // neighbours and farther from the rest (edge neighbours 0.5 * sqrt 2).
    const std::vector<ConvexShape> parts = grid(0.5);
    EXPECT_TRUE(allPairs(parts, {}, 0.49).near.empty());
    const AllPairs found = allPairs(parts, {}, 0.6);
    ASSERT_EQ(found.near.size(), kFaceNeighbours);
    for (const PartContact& p : found.near) {
        EXPECT_EQ(differing(p.a, p.b), 1);
        EXPECT_EQ(p.contact.state, Contact::State::Apart);
        EXPECT_NEAR(p.contact.distance, 0.5, 1e-12);
    }
}

TEST(AllPairs, TheAnswerDoesNotDependOnTheThreadCount) {
    const std::vector<ConvexShape> parts = grid(1.01);
    const AllPairs one = allPairs(parts, {}, 0, {}, 1), two = allPairs(parts, {}, 0, {}, 2);
    ASSERT_EQ(one.near.size(), two.near.size());
    EXPECT_EQ(one.candidates, two.candidates);
    for (size_t k = 0; k < one.near.size(); ++k) {
        EXPECT_EQ(one.near[k].a, two.near[k].a);
        EXPECT_EQ(one.near[k].b, two.near[k].b);
        EXPECT_EQ(one.near[k].contact.depth, two.near[k].contact.depth);
        EXPECT_EQ(one.near[k].contact.manifold.points.size(), two.near[k].contact.manifold.points.size());
    }
}

}  // namespace
}  // namespace solidkit
