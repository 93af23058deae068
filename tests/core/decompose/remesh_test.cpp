// rebuildClosedSurface: the result is a closed, manifold, outward solid
// (check's solid check), on analytic shapes it lies within the bound its cell
// gives of the true solid (never outside it beyond that), and it is the same
// on any thread count.
#include "core/decompose/remesh.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/base/error.h"
#include "core/check/solid_check.h"
#include "core/mass/mass.h"
#include "shapes.h"

namespace solidkit {
namespace {

// The unit cube with its top face (z = 1) missing.
Mesh openCube() {
    Mesh m = shapes::box({0, 0, 0}, {1, 1, 1});
    std::vector<Triangle> kept;
    for (const Triangle& t : m.triangles) {
        const bool top = m.positions[t[0]].z == 1 && m.positions[t[1]].z == 1 && m.positions[t[2]].z == 1;
        if (!top) kept.push_back(t);
    }
    EXPECT_EQ(kept.size(), m.triangles.size() - 2);
    m.triangles = kept;
    return m;
}

void expectSolid(const Mesh& m) {
    ASSERT_FALSE(m.triangles.empty());
    SolidCheckOptions o;
    o.weld_tolerance = 0;  // the crossing vertices are distinct positions: no weld needed
    o.self_intersections = false;
    const SolidCheck c = checkSolid(m, o);
    EXPECT_EQ(c.boundary_edges.count, 0u);
    EXPECT_EQ(c.nonmanifold_edges.count, 0u);
    EXPECT_EQ(c.nonmanifold_vertices.count, 0u);
    EXPECT_EQ(c.misoriented_edges.count, 0u);
    EXPECT_EQ(c.inward_components.count, 0u);
    EXPECT_EQ(c.degenerate_triangles.count, 0u);
}

// Distance from p to the unit cube [0, 1]³ when outside it (0 inside).
double outsideUnitCube(Vec3 p) {
    const double dx = std::max({0.0, -p.x, p.x - 1}), dy = std::max({0.0, -p.y, p.y - 1}), dz = std::max({0.0, -p.z, p.z - 1});
    return std::sqrt(dx * dx + dy * dy + dz * dz);
}

// Distance from p to the unit cube's boundary.
double toUnitCubeBoundary(Vec3 p) {
    const double out = outsideUnitCube(p);
    if (out > 0) return out;
    return std::min({p.x, 1 - p.x, p.y, 1 - p.y, p.z, 1 - p.z});
}

// The bound a cell of side h gives: every crossing vertex lies on a grid edge
// (of length up to √3 h) that the true surface crosses, within edge / 2^steps of a crossing, and every
// point of a triangle within a tetrahedron's diameter (the cube's diagonal,
// √3 h) of its corners.
double cellBound(double h) { return std::sqrt(3.0) * h; }

TEST(Remesh, OpenCubeIsClosedAcrossItsHoleWithoutGrowing) {
    const Mesh m = openCube();
    RemeshOptions o;
    o.cell = 0.037;  // off the cube's faces: no grid point on z = 0 or 1
    const RemeshResult r = rebuildClosedSurface(m.positions, m.triangles, o);
    expectSolid(r.mesh);
    EXPECT_FALSE(r.shell);
    EXPECT_FALSE(r.capped);
    EXPECT_EQ(r.components, 1u);
    // The winding number is exactly 1/2 on the hole's plane inside the square
    // (the missing face subtends a half-space there): the solid is the cube.
    // Volume: the faces are placed within cell / 2^6, and the twelve edges
    // and the corners are chamfered by at most a cell's square per unit length.
    const double h = r.cell;
    const double v = signedVolume(r.mesh.positions, r.mesh.triangles);
    EXPECT_NEAR(v, 1.0, 6 * h / 64 + 12 * h * h) << "volume " << v;
    EXPECT_NEAR(r.volume, v, 1e-12);
    // No outward offset: every vertex within the bound of the true solid;
    // and every vertex near its boundary.
    double worst_out = 0, worst_off = 0;
    for (const Vec3& p : r.mesh.positions) {
        worst_out = std::max(worst_out, outsideUnitCube(p));
        worst_off = std::max(worst_off, toUnitCubeBoundary(p));
    }
    EXPECT_LE(worst_out, std::sqrt(3.0) * h / 64 + 1e-12);  // the bisection's error only (on an edge of up to √3 h)
    EXPECT_LE(worst_off, cellBound(h));

    // Distances both ways against the input: the input lies within the bound
    // of the rebuilt surface; the rebuilt one reaches 0.5 from the input at the
    // middle of the hole (the nearest wall), and no farther.
    ConcavityOptions sampling;
    sampling.unit = 0.5;
    const SurfaceGap gap = surfaceGap(m.positions, m.triangles, r.mesh.positions, r.mesh.triangles, sampling, 2);
    EXPECT_LE(gap.a_to_b, cellBound(h));
    EXPECT_GT(gap.b_to_a, 0.45);
    EXPECT_LE(gap.b_to_a, 0.5 + h / 64);
}

TEST(Remesh, ClosedSphereStaysWithinTheCellOfItsRadius) {
    // A fine UV sphere: its facets lie within r (1 - cos(π/64)) < 1.3e-3 r of the true sphere.
    const double radius = 1.0;
    const Mesh m = shapes::sphere(radius, 128, 64);
    RemeshOptions o;
    o.cell = 0.05;
    const RemeshResult r = rebuildClosedSurface(m.positions, m.triangles, o);
    expectSolid(r.mesh);
    double worst = 0;
    for (const Vec3& p : r.mesh.positions) worst = std::max(worst, std::fabs(length(p) - radius));
    EXPECT_LE(worst, r.cell / 64 + 1.3e-3);
    const double v = signedVolume(r.mesh.positions, r.mesh.triangles);
    const double exact = 4.0 / 3.0 * std::numbers::pi;
    // Chords of the crossing polygons cut at most the sagitta of a cell-long chord (h² / 8r) over the area 4π.
    EXPECT_NEAR(v, exact, 4 * std::numbers::pi * (r.cell * r.cell / (8 * radius) + r.cell / 64 + 1.3e-3));
}

TEST(Remesh, AnInwardSurfaceGivesTheSameSolid) {
    Mesh m = shapes::box({0, 0, 0}, {1, 1, 1});
    for (Triangle& t : m.triangles) std::swap(t[1], t[2]);
    RemeshOptions o;
    o.cell = 0.037;
    const RemeshResult r = rebuildClosedSurface(m.positions, m.triangles, o);
    expectSolid(r.mesh);
    EXPECT_NEAR(r.volume, 1.0, 6 * r.cell / 64 + 12 * r.cell * r.cell);
}

TEST(Remesh, ALooseTriangleBecomesAShellOfTwoCells) {
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    m.triangles = {{0, 1, 2}};
    RemeshOptions o;
    o.cell = 0.05;
    const RemeshResult r = rebuildClosedSurface(m.positions, m.triangles, o);
    EXPECT_TRUE(r.shell);
    const double h = 2 * r.cell;
    EXPECT_EQ(r.shell_half_width, h);
    expectSolid(r.mesh);
    EXPECT_EQ(r.components, 1u);
    // Every vertex at the shell's half-width from the triangle, within the
    // bisection's error; the triangle within that and a cell's bound of it.
    ConcavityOptions sampling;
    sampling.unit = 0.5;
    const SurfaceGap gap = surfaceGap(m.positions, m.triangles, r.mesh.positions, r.mesh.triangles, sampling, 1);
    EXPECT_LE(gap.b_to_a, h + r.cell / 64 + 1e-12);
    EXPECT_LE(gap.a_to_b, h + cellBound(r.cell));
    // The points within h of the triangle: Steiner's formula, 2h·area +
    // (π h² / 2)·perimeter + (4/3) π h³; the chords of its rounded rims (radius
    // two cells) cut it by a few percent.
    const double steiner = 2 * h * 0.5 + std::numbers::pi * h * h / 2 * (2 + std::sqrt(2.0)) + 4.0 / 3 * std::numbers::pi * h * h * h;
    EXPECT_NEAR(r.volume, steiner, 0.05 * steiner);
}

TEST(Remesh, AnOpenSheetBesideASolidGetsAShellAndTheSolidDoesNot) {
    // The unit cube, and a loose unit square at z = 0.5 beside it (x in [2, 3]):
    // |w| < 1/2 all around the square, so the winding-number solid misses it.
    Mesh m = shapes::box({0, 0, 0}, {1, 1, 1});
    const uint32_t base = static_cast<uint32_t>(m.positions.size());
    m.positions.insert(m.positions.end(), {{2, 0, 0.5}, {3, 0, 0.5}, {3, 1, 0.5}, {2, 1, 0.5}});
    m.triangles.push_back({base, base + 1, base + 2});
    m.triangles.push_back({base, base + 2, base + 3});
    RemeshOptions o;
    o.cell = 0.037;
    const RemeshResult r = rebuildClosedSurface(m.positions, m.triangles, o);
    expectSolid(r.mesh);
    EXPECT_TRUE(r.shell);
    EXPECT_EQ(r.shell_triangles, 2u);  // the cube's twelve are not missed
    EXPECT_EQ(r.components, 2u);
    const double h = r.cell, half = r.shell_half_width;
    EXPECT_EQ(half, 2 * h);
    // The cube's part is the cube (its vertices within the bound of its
    // boundary), the square's a slab of half-width 2h: no vertex farther out.
    for (const Vec3& p : r.mesh.positions) {
        if (p.x < 1.5) {
            EXPECT_LE(outsideUnitCube(p), std::sqrt(3.0) * h / 64 + 1e-12);
        } else {
            const double dx = std::max({0.0, 2 - p.x, p.x - 3}), dy = std::max({0.0, -p.y, p.y - 1}), dz = p.z - 0.5;
            EXPECT_LE(std::sqrt(dx * dx + dy * dy + dz * dz), half + std::sqrt(3.0) * h / 64 + 1e-12);
        }
    }
}

TEST(Remesh, TwoCubesAreTwoComponentsAndTheCapGrowsTheCell) {
    Mesh a = shapes::box({0, 0, 0}, {1, 1, 1});
    const Mesh b = shapes::box({2, 0, 0}, {3, 1, 1});
    const uint32_t base = static_cast<uint32_t>(a.positions.size());
    a.positions.insert(a.positions.end(), b.positions.begin(), b.positions.end());
    for (Triangle t : b.triangles) a.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
    RemeshOptions o;
    o.cell = 0.01;
    o.max_grid_points = 20000;
    const RemeshResult r = rebuildClosedSurface(a.positions, a.triangles, o);
    EXPECT_TRUE(r.capped);
    EXPECT_GT(r.cell, o.cell);
    EXPECT_LE(r.grid_points[0] * r.grid_points[1] * r.grid_points[2], o.max_grid_points);
    expectSolid(r.mesh);
    EXPECT_EQ(r.components, 2u);
    EXPECT_EQ(r.dropped_components, 0u);
}

TEST(Remesh, SameOutputOnAnyThreadCount) {
    const Mesh m = openCube();
    RemeshOptions o;
    o.cell = 0.03;
    o.threads = 1;
    const RemeshResult one = rebuildClosedSurface(m.positions, m.triangles, o);
    o.threads = 3;
    const RemeshResult three = rebuildClosedSurface(m.positions, m.triangles, o);
    ASSERT_EQ(one.mesh.positions.size(), three.mesh.positions.size());
    ASSERT_EQ(one.mesh.triangles, three.mesh.triangles);
    for (size_t i = 0; i < one.mesh.positions.size(); ++i) {
        EXPECT_EQ(one.mesh.positions[i].x, three.mesh.positions[i].x);
        EXPECT_EQ(one.mesh.positions[i].y, three.mesh.positions[i].y);
        EXPECT_EQ(one.mesh.positions[i].z, three.mesh.positions[i].z);
    }
}

TEST(Remesh, RefusesACellThatIsNotALength) {
    const Mesh m = openCube();
    RemeshOptions o;
    o.cell = 0;
    EXPECT_THROW(rebuildClosedSurface(m.positions, m.triangles, o), Error);
}

}  // namespace
}  // namespace solidkit
