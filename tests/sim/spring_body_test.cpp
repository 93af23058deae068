// Soft bodies made from a mesh: the mesh's own edges and bending springs
// counted on a square of two triangles; the lattice's cells, points and
// springs counted in closed form on a cube, its mass lumped by volume, the
// cells it keeps and leaves out between two cubes, the mesh it carries
// moved exactly by any affine motion of its points, and a block dropped on
// the ground coming to rest with every vertex above it.
#include "sim/spring_body.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/base/error.h"

namespace solidkit::sim {
namespace {

// The box [lo, hi] as 12 outward triangles.
void addBox(Mesh& m, Vec3 lo, Vec3 hi) {
    const uint32_t base = static_cast<uint32_t>(m.positions.size());
    for (int i = 0; i < 8; ++i) m.positions.push_back({i & 1 ? hi.x : lo.x, i & 2 ? hi.y : lo.y, i & 4 ? hi.z : lo.z});
    const uint32_t quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
    for (const auto& q : quads) {
        m.triangles.push_back({base + q[0], base + q[1], base + q[2]});
        m.triangles.push_back({base + q[0], base + q[2], base + q[3]});
    }
}

Mesh box(Vec3 lo = {0, 0, 0}, Vec3 hi = {1, 1, 1}) {
    Mesh m;
    addBox(m, lo, hi);
    return m;
}

TEST(MeshBody, ASquareOfTwoTrianglesHasFiveEdgesAndOneBendingSpring) {
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    m.triangles = {{0, 1, 2}, {0, 2, 3}};
    const MeshBody edges = meshBody(m, false, {});
    EXPECT_EQ(edges.body.springs.size(), 5u);
    const MeshBody bending = meshBody(m, true, {});
    ASSERT_EQ(bending.body.springs.size(), 6u);
    EXPECT_EQ(bending.bending, 1u);
    const Spring& across = bending.body.springs.back();  // between the far corners 1 and 3
    EXPECT_EQ(std::min(across.a, across.b), 1u);
    EXPECT_EQ(std::max(across.a, across.b), 3u);
    EXPECT_DOUBLE_EQ(across.rest, std::sqrt(2.0));
    // Area lumping: corners 0 and 2 touch both triangles, 1 and 3 one.
    EXPECT_DOUBLE_EQ(edges.body.masses[0], 1.0 / 3);
    EXPECT_DOUBLE_EQ(edges.body.masses[1], 1.0 / 6);
}

TEST(LatticeBody, ACubeOfThreeCellsASideHasItsCountsInClosedForm) {
    SpringOptions options;
    options.mass = 2;
    const LatticeBody l = latticeBody(box(), 4, options);
    EXPECT_DOUBLE_EQ(l.spacing, 1.0 / 3);
    EXPECT_EQ(l.cells, (std::array<uint32_t, 3>{3, 3, 3}));
    EXPECT_EQ(l.kept_cells, 27u);
    EXPECT_EQ(l.body.positions.size(), 64u);
    // Edges: 3 axes x 3 cells x 4 x 4 lines; face squares: 3 x 4 x 3 x 3,
    // two diagonals each; body diagonals: 4 per cell.
    EXPECT_EQ(l.edge_springs, 144u);
    EXPECT_EQ(l.face_springs, 216u);
    EXPECT_EQ(l.body_springs, 108u);
    EXPECT_EQ(l.body.springs.size(), 144u + 216u + 108u);
    for (const Spring& s : l.body.springs) {
        const double r = s.rest / l.spacing;
        EXPECT_TRUE(std::fabs(r - 1) < 1e-12 || std::fabs(r - std::sqrt(2.0)) < 1e-12 || std::fabs(r - std::sqrt(3.0)) < 1e-12);
    }
    // Volume lumping: a corner point has an eighth of one cell, a point
    // inside eight eighths, so 8 times as much; the total is the mass.
    double total = 0, corner = 0, inner = 0;
    for (size_t i = 0; i < l.body.positions.size(); ++i) {
        total += l.body.masses[i];
        const Vec3 p = l.body.positions[i];
        if (length(p) < 1e-12) corner = l.body.masses[i];
        if (length(p - Vec3{1, 1, 1} / 3.0) < 1e-12) inner = l.body.masses[i];
    }
    EXPECT_NEAR(total, 2.0, 1e-12);
    EXPECT_NEAR(inner / corner, 8.0, 1e-12);
}

TEST(LatticeBody, KeepsTheCellsInsideTheMeshAndLeavesTheGapBetweenTwoCubes) {
    // Unit cubes at x in [0, 1] and [3, 4]: 9 points along x (spacing 0.5),
    // 2 cells along y and z. The cells over x in [1, 3] are outside both,
    // and the vertices at x = 1 and x = 3 take the cells inside.
    Mesh m;
    addBox(m, {0, 0, 0}, {1, 1, 1});
    addBox(m, {3, 0, 0}, {4, 1, 1});
    const LatticeBody l = latticeBody(m, 9, {});
    EXPECT_EQ(l.cells, (std::array<uint32_t, 3>{8, 2, 2}));
    EXPECT_EQ(l.kept_cells, 16u);
    EXPECT_EQ(l.body.positions.size(), 2u * 27u);
    for (const Vec3& p : l.body.positions) EXPECT_TRUE(p.x <= 1 + 1e-12 || p.x >= 3 - 1e-12) << p.x;
}

TEST(LatticeBody, CarriesTheMeshExactlyAtRestAndUnderAnAffineMotion) {
    Mesh m = box({-0.3, 0.1, 0.2}, {0.9, 0.6, 1.7});
    m.positions.push_back({0.25, 0.35, 1.1});  // a vertex inside a cell, on no triangle
    const LatticeBody l = latticeBody(m, 5, {});
    const std::vector<Vec3> rest = carriedPositions(l, l.body.positions);
    ASSERT_EQ(rest.size(), m.positions.size());
    for (size_t v = 0; v < rest.size(); ++v) EXPECT_LT(length(rest[v] - m.positions[v]), 1e-12);
    for (const auto& w : l.weights) {
        double sum = 0;
        for (double x : w) sum += x;
        EXPECT_NEAR(sum, 1.0, 1e-14);
    }
    // A rotation about an axis, a shear and a translation.
    const double c = std::cos(0.7), s = std::sin(0.7);
    const Mat3 turn{{{{c, -s, 0}, {s, c, 0}, {0, 0, 1}}}};
    const Mat3 shear{{{{1, 0.3, 0}, {0, 1, 0}, {0.2, 0, 1}}}};
    const AffineMap motion{turn * shear, {1.5, -2, 0.25}};
    std::vector<Vec3> moved;
    for (const Vec3& p : l.body.positions) moved.push_back(motion.apply(p));
    const std::vector<Vec3> carried = carriedPositions(l, moved);
    for (size_t v = 0; v < carried.size(); ++v) EXPECT_LT(length(carried[v] - motion.apply(m.positions[v])), 1e-12);
}

TEST(LatticeBody, ABlockDroppedOnTheGroundComesToRestAboveIt) {
    SpringOptions options;
    options.stiffness = 2000;
    options.damping = 2;
    LatticeBody l = latticeBody(box({0, 0, 0.5}, {1, 1, 1}), 5, options);
    l.body.gravity = {0, 0, -9.81};
    l.body.ground = 0.0;
    SoftStepOptions step_options;
    for (int i = 0; i < 400; ++i) step(l.body, 0.005, step_options);
    const SoftEnergy e = energyOf(l.body);
    EXPECT_LT(e.kinetic, 1e-6);
    for (const Vec3& p : carriedPositions(l, l.body.positions)) EXPECT_GE(p.z, 0.0);
    double lowest = 1;
    for (const Vec3& p : l.body.positions) lowest = std::min(lowest, p.z);
    EXPECT_EQ(lowest, 0.0);  // it reached the ground and stays on it
}

TEST(LatticeBody, RefusesLessThanTwoPointsAndAMeshWithNoExtent) {
    EXPECT_THROW(latticeBody(box(), 1, {}), Error);
    Mesh point;
    point.positions = {{1, 2, 3}};
    EXPECT_THROW(latticeBody(point, 4, {}), Error);
    EXPECT_THROW(latticeBody(Mesh{}, 4, {}), Error);
}

}  // namespace
}  // namespace solidkit::sim
