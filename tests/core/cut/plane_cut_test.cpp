// cutByPlane and cropByPlanes on shapes with known answers: volumes from
// geometry (half a cube, a prism's slice), cap areas from the exact section
// polygon (a regular n-gon where the plane runs through a ring of vertices),
// loop counts from topology (a torus cut through its hole: two nested loops;
// along its axis: two disks), and every output a solid by the core's check.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "core/base/error.h"
#include "core/base/tolerance.h"
#include "core/check/solid_check.h"
#include "core/cut/plane_cut.h"
#include "core/mass/mass.h"
#include "support/shapes.h"

namespace solidkit {
namespace {

double volumeOf(const Mesh& m) { return m.triangles.empty() ? 0.0 : integrateVolume(m.positions, m.triangles).volume; }

::testing::AssertionResult isSolid(const Mesh& m) {
    if (m.triangles.empty()) return ::testing::AssertionFailure() << "no triangles";
    SolidCheckOptions options;
    options.weld_tolerance = absoluteTolerance(bounds(m));
    const SolidCheck c = checkSolid(m, options);
    if (c.solid()) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "boundary edges " << c.boundary_edges.count << ", non-manifold edges "
                                         << c.nonmanifold_edges.count << ", misoriented " << c.misoriented_edges.count
                                         << ", inward " << c.inward_components.count << ", self-intersections "
                                         << c.self_intersections.count;
}

// A torus around the z axis: `rings` around the axis, `sides` around the tube,
// both even, so that z = 0 and y = 0 run through rings of vertices.
Mesh torus(double big, double small, int rings, int sides) {
    Mesh m;
    for (int i = 0; i < rings; ++i)
        for (int j = 0; j < sides; ++j) {
            const double u = 2 * std::numbers::pi * i / rings, v = 2 * std::numbers::pi * j / sides;
            const double r = big + small * std::cos(v);
            // Exact zeros where the angles are multiples of a half turn.
            const double su = (2 * i == rings || i == 0) ? 0.0 : std::sin(u);
            const double sv = (2 * j == sides || j == 0) ? 0.0 : std::sin(v);
            m.positions.push_back({r * std::cos(u), r * su, small * sv});
        }
    auto id = [&](int i, int j) { return static_cast<uint32_t>((i % rings) * sides + (j % sides)); };
    for (int i = 0; i < rings; ++i)
        for (int j = 0; j < sides; ++j) {
            m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
            m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
        }
    return m;
}

double regularPolygonArea(double circumradius, int n) {
    return 0.5 * n * circumradius * circumradius * std::sin(2 * std::numbers::pi / n);
}

TEST(PlaneCut, UnitCubeInHalves) {
    const Mesh cube = shapes::box({0, 0, 0}, {1, 1, 1});
    const PlaneCut cut = cutByPlane(cube, Plane{{1, 0, 0}, -0.5});
    EXPECT_DOUBLE_EQ(volumeOf(cut.below), 0.5);
    EXPECT_DOUBLE_EQ(volumeOf(cut.above), 0.5);
    EXPECT_EQ(cut.cap.loops, 1u);
    EXPECT_DOUBLE_EQ(cut.cap.area, 1.0);
    EXPECT_TRUE(isSolid(cut.below));
    EXPECT_TRUE(isSolid(cut.above));
    for (const Vec3& p : cut.below.positions) EXPECT_LE(p.x, 0.5);
    for (const Vec3& p : cut.above.positions) EXPECT_GE(p.x, 0.5);
    // The cap is its own part, after the surface.
    ASSERT_EQ(cut.below.parts.size(), 2u);
    EXPECT_EQ(cut.below.parts[1].name, "cap");
}

TEST(PlaneCut, AlongItsOwnFaceKeepsTheCubeWholeWithoutCap) {
    const Mesh cube = shapes::box({0, 0, 0}, {1, 1, 1});
    for (const auto& [plane, below_whole] : {std::pair{Plane{{1, 0, 0}, -1}, true}, std::pair{Plane{{1, 0, 0}, 0}, false},
                                             std::pair{Plane{{0, 0, -1}, 0}, true}}) {
        const PlaneCut cut = cutByPlane(cube, plane);
        const Mesh& whole = below_whole ? cut.below : cut.above;
        const Mesh& none = below_whole ? cut.above : cut.below;
        EXPECT_EQ(whole.triangles.size(), 12u);
        EXPECT_TRUE(none.triangles.empty());
        EXPECT_EQ(cut.cap.loops, 0u);
        EXPECT_EQ(cut.edges_cut, 0u);
        EXPECT_TRUE(isSolid(whole));
        EXPECT_DOUBLE_EQ(volumeOf(whole), 1.0);
    }
}

TEST(PlaneCut, ThroughOppositeEdgesOfACube) {
    // x = y runs through two vertical edges and cuts the cube's face diagonals.
    const Mesh cube = shapes::box({0, 0, 0}, {1, 1, 1});
    const PlaneCut cut = cutByPlane(cube, Plane{{1, -1, 0}, 0});
    EXPECT_DOUBLE_EQ(volumeOf(cut.below) + volumeOf(cut.above), 1.0);
    EXPECT_NEAR(volumeOf(cut.below), 0.5, 1e-15);
    EXPECT_NEAR(cut.cap.area, std::sqrt(2.0), 1e-15);
    EXPECT_TRUE(isSolid(cut.below));
    EXPECT_TRUE(isSolid(cut.above));
}

TEST(PlaneCut, SphereThroughItsEquatorGivesTheRegularPolygon) {
    // stacks even: the equator is a ring of `slices` vertices at z = cos(π/2)·r,
    // which is not exactly 0 in double; the plane is put through it exactly.
    const int slices = 48;
    const Mesh sphere = shapes::uvSphere(2.0, slices, 24);
    const double z = sphere.positions[1 + 11 * slices].z;  // ring 12 of 23: the equator
    const PlaneCut cut = cutByPlane(sphere, Plane{{0, 0, 1}, -z});
    EXPECT_EQ(cut.edges_cut, 0u);
    EXPECT_EQ(cut.vertices_on_plane, static_cast<size_t>(slices));
    EXPECT_EQ(cut.cap.loops, 1u);
    EXPECT_NEAR(cut.cap.area, regularPolygonArea(2.0, slices), 1e-12);
    EXPECT_NEAR(volumeOf(cut.below) + volumeOf(cut.above), volumeOf(sphere), 1e-12);
    EXPECT_TRUE(isSolid(cut.below));
    EXPECT_TRUE(isSolid(cut.above));
}

TEST(PlaneCut, SphereOffItsVerticesApproachesTheCircle) {
    const Mesh sphere = shapes::uvSphere(1.0, 256, 128);
    const PlaneCut cut = cutByPlane(sphere, Plane{normalized({0.3, -0.2, 1}), 0.01});
    const double r2 = 1.0 - 0.01 * 0.01;
    EXPECT_EQ(cut.cap.loops, 1u);
    EXPECT_NEAR(cut.cap.area, std::numbers::pi * r2, 2e-3);  // polygonal section of a polygonal sphere
    EXPECT_NEAR(volumeOf(cut.below) + volumeOf(cut.above), volumeOf(sphere), 1e-12);
    EXPECT_TRUE(isSolid(cut.below));
    EXPECT_TRUE(isSolid(cut.above));
}

TEST(PlaneCut, TorusThroughItsHoleGivesAnAnnulus) {
    const int rings = 64, sides = 32;
    const Mesh t = torus(3.0, 1.0, rings, sides);
    const PlaneCut cut = cutByPlane(t, Plane{{0, 0, 1}, 0});  // z = 0: through two rings of vertices
    EXPECT_EQ(cut.cap.loops, 2u);
    EXPECT_EQ(cut.edges_cut, 0u);
    EXPECT_NEAR(cut.cap.area, regularPolygonArea(4.0, rings) - regularPolygonArea(2.0, rings), 1e-12);
    EXPECT_TRUE(isSolid(cut.below));
    EXPECT_TRUE(isSolid(cut.above));
    EXPECT_NEAR(volumeOf(cut.below), volumeOf(cut.above), 1e-12);
}

TEST(PlaneCut, TorusAlongItsAxisGivesTwoDisks) {
    const int rings = 64, sides = 32;
    const Mesh t = torus(3.0, 1.0, rings, sides);
    const PlaneCut cut = cutByPlane(t, Plane{{0, 1, 0}, 0});  // y = 0: through two tube sections
    EXPECT_EQ(cut.cap.loops, 2u);
    EXPECT_NEAR(cut.cap.area, 2 * regularPolygonArea(1.0, sides), 1e-12);
    EXPECT_TRUE(isSolid(cut.below));
    EXPECT_TRUE(isSolid(cut.above));
}

TEST(PlaneCut, TiltedTorusCutsOffTheCircleEverywhere) {
    std::mt19937_64 rng(14);
    std::uniform_real_distribution<double> u(-1, 1);
    const Mesh t = torus(3.0, 1.0, 96, 48);
    const double whole = volumeOf(t);
    for (int i = 0; i < 20; ++i) {
        const Plane p{normalized({u(rng), u(rng), u(rng)}), 2.5 * u(rng)};
        const PlaneCut cut = cutByPlane(t, p);
        EXPECT_NEAR(volumeOf(cut.below) + volumeOf(cut.above), whole, 1e-9 * whole) << i;
        if (!cut.below.triangles.empty()) {
            EXPECT_TRUE(isSolid(cut.below)) << i;
        }
        if (!cut.above.triangles.empty()) {
            EXPECT_TRUE(isSolid(cut.above)) << i;
        }
    }
}

TEST(PlaneCut, ThinWallGivesASliverLoop) {
    // A wall 1e-7 thick, cut across at a slant: the cap is a loop 1e-7 wide.
    Mesh wall = shapes::box({0, 0, 0}, {1e-7, 1, 1});
    const PlaneCut cut = cutByPlane(wall, Plane{normalized({0.2, 0.3, 1}), -0.5});
    EXPECT_EQ(cut.cap.loops, 1u);
    EXPECT_TRUE(isSolid(cut.below));
    EXPECT_TRUE(isSolid(cut.above));
    EXPECT_NEAR(volumeOf(cut.below) + volumeOf(cut.above), 1e-7, 1e-22);
    // A grid of thin walls (a comb): one sliver loop per tooth.
    Mesh comb;
    for (int i = 0; i < 8; ++i) append(comb, shapes::box({i * 0.1, 0, 0}, {i * 0.1 + 1e-6, 1, 1}));
    const PlaneCut teeth = cutByPlane(comb, Plane{normalized({0.1, 0.2, 1}), -0.5});
    EXPECT_EQ(teeth.cap.loops, 8u);
    EXPECT_TRUE(isSolid(teeth.below));
    EXPECT_TRUE(isSolid(teeth.above));
}

TEST(PlaneCut, MissingPlaneKeepsEverythingOnOneSide) {
    const Mesh cube = shapes::box({0, 0, 0}, {1, 1, 1});
    const PlaneCut cut = cutByPlane(cube, Plane{{0, 1, 0}, -5});
    EXPECT_EQ(cut.below.triangles.size(), 12u);
    EXPECT_TRUE(cut.above.triangles.empty());
    EXPECT_EQ(cut.cap.loops, 0u);
}

TEST(PlaneCut, RejectsADegeneratePlane) {
    const Mesh cube = shapes::box({0, 0, 0}, {1, 1, 1});
    EXPECT_THROW(cutByPlane(cube, Plane{{0, 0, 0}, 1}), Error);
    EXPECT_THROW(cutByPlane(cube, Plane{{std::nan(""), 0, 1}, 1}), Error);
}

TEST(PlaneCut, CarriesAttributesAndGivesTheCapItsOwn) {
    Mesh cube = shapes::box({0, 0, 0}, {2, 2, 2});
    for (const Vec3& p : cube.positions) {
        cube.normals.push_back(normalized(p - Vec3{1, 1, 1}));
        cube.uvs.push_back({p.x / 2, p.y / 2});
    }
    CutOptions options;
    options.cap_uv_scale = 0.5;
    const PlaneCut cut = cutByPlane(cube, Plane{{0, 0, 1}, -1}, options);
    ASSERT_TRUE(isSolid(cut.below));  // cap vertices are copies at the same points: welded
    const Mesh& b = cut.below;
    ASSERT_EQ(b.normals.size(), b.positions.size());
    ASSERT_EQ(b.uvs.size(), b.positions.size());
    size_t cap_triangles = 0;
    for (size_t t = 0; t < b.triangles.size(); ++t) {
        if (b.triangle_parts[t] != 1) continue;
        ++cap_triangles;
        for (uint32_t v : b.triangles[t]) {
            EXPECT_EQ(b.normals[v].z, 1.0);
            EXPECT_EQ(b.positions[v].z, 1.0);
        }
    }
    EXPECT_EQ(cap_triangles, cut.cap.triangles);
    // UVs on the cap: projection on the plane's frame over 0.5, so the 2 x 2 cap spans 4 units.
    double umin = 1e9, umax = -1e9;
    for (size_t t = 0; t < b.triangles.size(); ++t)
        if (b.triangle_parts[t] == 1)
            for (uint32_t v : b.triangles[t]) umin = std::min(umin, b.uvs[v][0]), umax = std::max(umax, b.uvs[v][0]);
    EXPECT_NEAR(umax - umin, 4.0, 1e-12);
}

TEST(PlaneCut, IsDeterministic) {
    const Mesh t = torus(3.0, 1.0, 96, 48);
    const Plane p{normalized({0.2, 0.5, 0.7}), 0.3};
    const PlaneCut a = cutByPlane(t, p), b = cutByPlane(t, p);
    EXPECT_EQ(a.below.positions, b.below.positions);
    EXPECT_EQ(a.below.triangles, b.below.triangles);
    EXPECT_EQ(a.above.triangles, b.above.triangles);
}

// A prism along x, from 0 to `length` in `segments` rings, over a polygon in
// the yz plane (counter-clockwise seen from +x, star-shaped from its first
// corner: the end faces are fans from it).
Mesh prismAlongX(const std::vector<std::array<double, 2>>& polygon, double length, int segments) {
    Mesh m;
    const uint32_t np = static_cast<uint32_t>(polygon.size());
    for (int j = 0; j <= segments; ++j)
        for (const auto& [y, z] : polygon) m.positions.push_back({length * j / segments, y, z});
    auto id = [&](int j, uint32_t i) { return static_cast<uint32_t>(j) * np + i % np; };
    for (int j = 0; j < segments; ++j)
        for (uint32_t i = 0; i < np; ++i) {
            m.triangles.push_back({id(j, i), id(j, i + 1), id(j + 1, i + 1)});
            m.triangles.push_back({id(j, i), id(j + 1, i + 1), id(j + 1, i)});
        }
    for (uint32_t i = 1; i + 1 < np; ++i) {
        m.triangles.push_back({id(0, 0), id(0, i + 1), id(0, i)});
        m.triangles.push_back({id(segments, 0), id(segments, i), id(segments, i + 1)});
    }
    return m;
}

// The solid check `solidkit check --require solid` runs (at its default
// weld tolerance, with the self-intersection pass).
::testing::AssertionResult isSolidLikeCheck(const Mesh& m) {
    if (m.triangles.empty()) return ::testing::AssertionFailure() << "no triangles";
    SolidCheckOptions options;
    options.weld_tolerance = absoluteTolerance(bounds(m), kDefaultRelTol);
    const SolidCheck c = checkSolid(m, options);
    if (c.solid()) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "boundary edges " << c.boundary_edges.count << ", non-manifold edges "
                                         << c.nonmanifold_edges.count << ", bow-tie vertices " << c.nonmanifold_vertices.count
                                         << ", degenerate " << c.degenerate_triangles.count << ", self-intersections "
                                         << c.self_intersections.count;
}

Mesh asCut(const Mesh& m, const PlaneCut& cut) {
    Mesh out = m;
    for (const auto& [v, p] : cut.moved) out.positions[v] = p;
    return out;
}

TEST(PlaneCut, ValleyEdgeOnThePlaneGivesSolids) {
    // A 3 x 1 x 1 box with a V-groove along x on top, its bottom edge (four
    // vertices) exactly on z = 0.5 and both groove faces above it: the exact
    // above side is two prisms that meet along that edge. Pushed up off the
    // plane, the groove's vertices leave a slab of the push's thickness under
    // it: one solid above, the box's lower half below.
    const Mesh grooved = prismAlongX({{0.5, 0.5}, {0, 1}, {0, 0}, {1, 0}, {1, 1}}, 3, 3);
    ASSERT_TRUE(isSolidLikeCheck(grooved));
    ASSERT_NEAR(volumeOf(grooved), 3 * 0.75, 1e-15);
    CutOptions options;
    options.snap_distance = absoluteTolerance(bounds(grooved));
    for (const Plane& plane : {Plane{{0, 0, 1}, -0.5}, Plane{{0, 0, -1}, 0.5}}) {
        const PlaneCut cut = cutByPlane(grooved, plane, options);
        const bool up = plane.n.z > 0;
        const Mesh& lower = up ? cut.below : cut.above;
        const Mesh& upper = up ? cut.above : cut.below;
        EXPECT_TRUE(isSolidLikeCheck(lower));
        EXPECT_TRUE(isSolidLikeCheck(upper));
        EXPECT_FALSE(cut.moved.empty());
        EXPECT_EQ(cut.vertices_snapped, cut.moved.size());
        for (const auto& [v, p] : cut.moved) {
            EXPECT_EQ(grooved.positions[v].z, 0.5) << v;  // only the groove's bottom moves, up
            EXPECT_NEAR(p.z, 0.5 + 4 * options.snap_distance, 1e-15) << v;
        }
        EXPECT_NEAR(volumeOf(lower), 1.5, 1e-14);
        EXPECT_NEAR(volumeOf(upper), 0.75, 3 * 4 * options.snap_distance);
        EXPECT_NEAR(volumeOf(lower) + volumeOf(upper), volumeOf(asCut(grooved, cut)), 1e-14);
    }
    // Without a snap distance the cut stays exact: the prisms meet along the edge.
    const PlaneCut exact = cutByPlane(grooved, Plane{{0, 0, 1}, -0.5});
    EXPECT_TRUE(exact.moved.empty());
    EXPECT_FALSE(isSolidLikeCheck(exact.above));
}

// A box [-1, 1]^2 x [-2, 0] whose top is a saddle fanned from its centre c
// (0, 0, 0): edge midpoints (±1, 0, h) and (0, ±1, -h), corners at z = 0. On
// z = 0 the section is the two diagonals, crossing at c: the solid is below
// the plane where |y| > |x| and reaches above it in two wedges (|x| > |y|,
// volume h / 3 each) that meet only at c.
Mesh saddleBox(double h) {
    Mesh m;
    m.positions = {{0, 0, 0},  {1, 0, h},   {1, 1, 0},   {0, 1, -h},  {-1, 1, 0},  {-1, 0, h},  {-1, -1, 0},
                   {0, -1, -h}, {1, -1, 0}, {1, 1, -2},  {-1, 1, -2}, {-1, -1, -2}, {1, -1, -2}};
    for (uint32_t i = 0; i < 8; ++i) m.triangles.push_back({0, 1 + i, 1 + (i + 1) % 8});
    // Walls, each a fan from its top midpoint: x = 1, y = 1, x = -1, y = -1.
    const uint32_t walls[4][5] = {{1, 8, 12, 9, 2}, {3, 2, 9, 10, 4}, {5, 4, 10, 11, 6}, {7, 6, 11, 12, 8}};
    for (const auto& w : walls)
        for (int i = 1; i + 1 < 5; ++i) m.triangles.push_back({w[0], w[i], w[i + 1]});
    m.triangles.push_back({9, 12, 11});
    m.triangles.push_back({9, 11, 10});
    return m;
}

TEST(PlaneCut, SaddleVertexOnThePlaneGivesSolids) {
    const double h = 0.5;
    const Mesh saddle = saddleBox(h);
    ASSERT_TRUE(isSolidLikeCheck(saddle));
    ASSERT_NEAR(volumeOf(saddle), 8, 1e-14);
    CutOptions options;
    options.snap_distance = absoluteTolerance(bounds(saddle));
    const double push = 4 * options.snap_distance;
    for (const Plane& plane : {Plane{{0, 0, 1}, 0}, Plane{{0, 0, -1}, 0}}) {
        const PlaneCut cut = cutByPlane(saddle, plane, options);
        const bool up = plane.n.z > 0;
        const Mesh& lower = up ? cut.below : cut.above;
        const Mesh& upper = up ? cut.above : cut.below;
        EXPECT_TRUE(isSolidLikeCheck(lower));
        EXPECT_TRUE(isSolidLikeCheck(upper));
        // Only c moves: its neighbours are two above, two below and four on
        // the plane, a tie, so it goes below (the wedges above part there).
        ASSERT_EQ(cut.moved.size(), 1u);
        EXPECT_EQ(cut.vertices_snapped, 1u);
        EXPECT_EQ(cut.moved[0].first, 0u);
        EXPECT_NEAR(cut.moved[0].second.z, up ? -push : push, 1e-15);
        EXPECT_NEAR(volumeOf(upper), 2 * h / 3, 4 * push);
        EXPECT_NEAR(volumeOf(lower), 8 - 2 * h / 3, 4 * push);
        EXPECT_NEAR(volumeOf(lower) + volumeOf(upper), volumeOf(asCut(saddle, cut)), 1e-14);
    }
    const PlaneCut exact = cutByPlane(saddle, Plane{{0, 0, 1}, 0});
    EXPECT_TRUE(exact.moved.empty());
    EXPECT_FALSE(isSolidLikeCheck(exact.above));
}

TEST(PlaneCut, PitTouchingThePlaneGivesSolids) {
    // A box [-1, 1]^2 x [-1, 1] with a square pyramidal pit from its top
    // (opening [-0.5, 0.5]^2 at z = 1, apex at the origin): on z = 0 the apex
    // touches the cap of the upper side from above, at a point inside a cap
    // triangle. Pushed up, the apex leaves the cap: the lower side is the
    // box's lower half, the upper side its upper half less the pit.
    Mesh pit;
    pit.positions = {{-1, -1, 1},   {1, -1, 1},   {1, 1, 1},  {-1, 1, 1},  {-0.5, -0.5, 1}, {0.5, -0.5, 1}, {0.5, 0.5, 1},
                     {-0.5, 0.5, 1}, {0, 0, 0},   {-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1}};
    const uint32_t apex = 8;
    for (uint32_t i = 0; i < 4; ++i) {
        const uint32_t j = (i + 1) % 4;
        pit.triangles.push_back({i, j, 4 + j});       // the top, a ring around the opening
        pit.triangles.push_back({i, 4 + j, 4 + i});
        pit.triangles.push_back({4 + i, 4 + j, apex});  // the pit
        pit.triangles.push_back({i, 9 + i, 9 + j});     // the walls
        pit.triangles.push_back({i, 9 + j, j});
    }
    pit.triangles.push_back({9, 11, 10});
    pit.triangles.push_back({9, 12, 11});
    ASSERT_TRUE(isSolidLikeCheck(pit));
    ASSERT_NEAR(volumeOf(pit), 8 - 1.0 / 3, 1e-14);
    CutOptions options;
    options.snap_distance = absoluteTolerance(bounds(pit));
    const PlaneCut cut = cutByPlane(pit, Plane{{0, 0, 1}, 0}, options);
    EXPECT_TRUE(isSolidLikeCheck(cut.below));
    EXPECT_TRUE(isSolidLikeCheck(cut.above));
    ASSERT_EQ(cut.moved.size(), 1u);
    EXPECT_EQ(cut.moved[0].first, apex);
    EXPECT_NEAR(cut.moved[0].second.z, 4 * options.snap_distance, 1e-15);
    EXPECT_NEAR(volumeOf(cut.below), 4, 1e-14);
    EXPECT_NEAR(volumeOf(cut.above), 4 - 1.0 / 3, 4 * options.snap_distance);
    EXPECT_NEAR(volumeOf(cut.below) + volumeOf(cut.above), volumeOf(asCut(pit, cut)), 1e-14);
    // Without a snap distance the apex stays on the cap.
    const PlaneCut exact = cutByPlane(pit, Plane{{0, 0, 1}, 0});
    EXPECT_TRUE(exact.moved.empty());
    EXPECT_FALSE(isSolidLikeCheck(exact.above));
}

TEST(CropByPlanes, BoxOfACubeKeepsTheBoxAndRemovesClosedPieces) {
    const Mesh cube = shapes::box({0, 0, 0}, {1, 1, 1});
    // Keep [0.25, 0.75]^2 x [0, 0.5]: five planes cut, z = 0 runs along a face.
    const std::vector<Plane> planes = {{{1, 0, 0}, -0.75}, {{-1, 0, 0}, 0.25}, {{0, 1, 0}, -0.75},
                                       {{0, -1, 0}, 0.25}, {{0, 0, 1}, -0.5},  {{0, 0, -1}, 0}};
    const Crop crop = cropByPlanes(cube, planes);
    EXPECT_DOUBLE_EQ(volumeOf(crop.kept), 0.5 * 0.5 * 0.5);
    EXPECT_TRUE(isSolid(crop.kept));
    double removed = 0;
    for (const Mesh& piece : crop.removed) {
        EXPECT_TRUE(isSolid(piece));
        removed += volumeOf(piece);
    }
    EXPECT_NEAR(volumeOf(crop.kept) + removed, 1.0, 1e-15);
    EXPECT_EQ(crop.removed.size(), 5u);  // z = 0 removes nothing
    ASSERT_EQ(crop.caps.size(), 6u);
    EXPECT_EQ(crop.caps[5].loops, 0u);
    // Kept: one part for the surface, one for every cap.
    ASSERT_EQ(crop.kept.parts.size(), 2u);
}

TEST(CropByPlanes, SamePlaneTwiceCutsOnce) {
    const Mesh cube = shapes::box({0, 0, 0}, {1, 1, 1});
    const std::vector<Plane> planes = {{{1, 0, 0}, -0.5}, {{1, 0, 0}, -0.5}};
    const Crop crop = cropByPlanes(cube, planes);
    EXPECT_DOUBLE_EQ(volumeOf(crop.kept), 0.5);
    EXPECT_EQ(crop.removed.size(), 1u);
    EXPECT_EQ(crop.caps[1].loops, 0u);  // the second cut runs along the first one's cap
    EXPECT_TRUE(isSolid(crop.kept));
}

TEST(CropByPlanes, ManyPlanesMakeThePolytopeWithItsCornersOnly) {
    // A cube cropped by 200 planes tangent to a sphere inside it is the
    // polytope they bound: generic planes, every one a face, three at each
    // corner, so Euler's formula gives V = 2F - 4 corners and, each face
    // triangulated from its corners, 2V - 4 triangles. Each cut crosses the
    // fans of earlier caps; the points it makes on their edges lie where two
    // planes meet, and a crop that kept them would have more vertices (and,
    // compounding over 200 planes, caps of many thousand slivers).
    const Mesh box = shapes::box({0, 0, 0}, {1, 1, 1});
    const Vec3 centre{0.5, 0.5, 0.5};
    const double r = 0.3;
    const size_t faces = 200;
    std::vector<Plane> planes;
    for (size_t k = 0; k < faces; ++k) {  // a Fibonacci sphere of directions
        const double z = 1 - (2 * static_cast<double>(k) + 1) / static_cast<double>(faces);
        const double phi = static_cast<double>(k) * std::numbers::pi * (3 - std::sqrt(5.0));
        const Vec3 n{std::sqrt(1 - z * z) * std::cos(phi), std::sqrt(1 - z * z) * std::sin(phi), z};
        planes.push_back({n, -dot(n, centre) - r});
    }
    const Crop crop = cropByPlanes(box, planes);
    EXPECT_TRUE(isSolid(crop.kept));
    std::vector<char> used(crop.kept.positions.size(), 0);
    for (const Triangle& t : crop.kept.triangles)
        for (const uint32_t v : t) used[v] = 1;
    const size_t corners = static_cast<size_t>(std::count(used.begin(), used.end(), char{1}));
    EXPECT_EQ(corners, 2 * faces - 4);
    EXPECT_EQ(crop.kept.triangles.size(), 2 * corners - 4);
    // Its volume: more than the sphere's, and less than a cube around it.
    EXPECT_GT(volumeOf(crop.kept), 4.0 / 3.0 * std::numbers::pi * r * r * r);
    EXPECT_LT(volumeOf(crop.kept), 1.05 * 4.0 / 3.0 * std::numbers::pi * r * r * r);
}

TEST(CropByPlanes, BoxOfATorusAgreesWithCutsOneAfterAnother) {
    // cropByPlanes cuts only the triangles each plane can change; cutting the
    // whole kept side by one plane after the other is the definition. Both on
    // a torus with normals, UVs and two parts, by a tilted box whose planes
    // cut the tube, its caps and each other, with a snap distance: the same
    // volumes, cap areas and loops per plane, the same attributes and parts,
    // every piece a solid.
    Mesh t = torus(3.0, 1.0, 96, 48);
    for (const Vec3& p : t.positions) {
        t.normals.push_back(normalized(p));
        t.uvs.push_back({p.x / 8 + 0.5, p.y / 8 + 0.5});
    }
    t.parts = {Part{"inner"}, Part{"outer"}};
    for (const Triangle& tri : t.triangles) t.triangle_parts.push_back(length(t.positions[tri[0]]) > 3 ? 1 : 0);
    const std::vector<Plane> planes = {{normalized({1, 0.1, 0}), -2.5},  {normalized({-1, 0, 0.2}), -1.0},
                                       {normalized({0, 1, 0.1}), -2.0},  {normalized({0.1, -1, 0}), -3.5},
                                       {normalized({0, 0.2, 1}), -0.6},  {normalized({0, 0, -1}), -0.5}};
    CutOptions options;
    options.snap_distance = 1e-9;
    const Crop crop = cropByPlanes(t, planes, options);

    Mesh kept = t;
    std::vector<Mesh> removed;
    std::vector<PlaneCut> cuts;
    for (const Plane& p : planes) {
        PlaneCut cut = cutByPlane(kept, p, options);
        if (!cut.above.triangles.empty()) removed.push_back(cut.above);
        kept = cut.below;
        cuts.push_back(std::move(cut));
    }
    EXPECT_NEAR(volumeOf(crop.kept), volumeOf(kept), 1e-12 * volumeOf(t));
    EXPECT_GT(volumeOf(crop.kept), 0.05 * volumeOf(t));
    EXPECT_TRUE(isSolid(crop.kept));
    ASSERT_EQ(crop.removed.size(), removed.size());
    for (size_t k = 0; k < removed.size(); ++k) {
        EXPECT_NEAR(volumeOf(crop.removed[k]), volumeOf(removed[k]), 1e-12 * volumeOf(t)) << k;
        EXPECT_TRUE(isSolid(crop.removed[k])) << k;
    }
    ASSERT_EQ(crop.caps.size(), planes.size());
    for (size_t i = 0; i < planes.size(); ++i) {
        EXPECT_EQ(crop.caps[i].loops, cuts[i].cap.loops) << i;
        EXPECT_GT(crop.caps[i].loops, 0u) << i;
        EXPECT_NEAR(crop.caps[i].area, cuts[i].cap.area, 1e-12 * cuts[i].cap.area) << i;
    }
    std::vector<std::string> names, expected;
    for (const Part& p : crop.kept.parts) names.push_back(p.name);
    for (const Part& p : kept.parts) expected.push_back(p.name);
    EXPECT_EQ(names, expected);
    ASSERT_EQ(crop.kept.normals.size(), crop.kept.positions.size());
    ASSERT_EQ(crop.kept.uvs.size(), crop.kept.positions.size());
    ASSERT_EQ(crop.kept.triangle_parts.size(), crop.kept.triangles.size());
    // Cap triangles carry the cap's normal: ±n of some plane, never the surface's.
    size_t cap_triangles = 0;
    for (size_t f = 0; f < crop.kept.triangles.size(); ++f) {
        if (crop.kept.parts[crop.kept.triangle_parts[f]].name != "cap") continue;
        ++cap_triangles;
        const Vec3 n = crop.kept.normals[crop.kept.triangles[f][0]];
        EXPECT_TRUE(std::any_of(planes.begin(), planes.end(), [&](const Plane& p) { return length(n - p.n) < 1e-12; })) << f;
    }
    EXPECT_GT(cap_triangles, 0u);
    // The same crop again: the same bytes.
    const Crop again = cropByPlanes(t, planes, options);
    EXPECT_EQ(again.kept.positions, crop.kept.positions);
    EXPECT_EQ(again.kept.triangles, crop.kept.triangles);
    // Each removed piece's volume as signedVolume of its mesh, exactly; and
    // the same numbers where the pieces are not built.
    ASSERT_EQ(crop.removed_volumes.size(), crop.removed.size());
    for (size_t k = 0; k < crop.removed.size(); ++k)
        EXPECT_EQ(crop.removed_volumes[k], signedVolume(crop.removed[k].positions, crop.removed[k].triangles)) << k;
    CutOptions volumes_only = options;
    volumes_only.removed_meshes = false;
    const Crop lean = cropByPlanes(t, planes, volumes_only);
    EXPECT_TRUE(lean.removed.empty());
    EXPECT_EQ(lean.removed_volumes, crop.removed_volumes);
    EXPECT_EQ(lean.removed_plane, crop.removed_plane);
    EXPECT_EQ(lean.kept.triangles, crop.kept.triangles);
}

}  // namespace
}  // namespace solidkit
