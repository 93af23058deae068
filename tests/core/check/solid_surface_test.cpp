// solidSurface: the solid precondition of massprops and inside, on small
// meshes whose facts are known by construction.
#include "core/check/solid_surface.h"

#include <gtest/gtest.h>

#include <utility>

#include "core/mass/mass.h"
#include "support/shapes.h"

namespace solidkit {
namespace {

Mesh unitCube() { return shapes::box({0, 0, 0}, {1, 1, 1}); }

TEST(SolidSurface, AClosedOutwardCubeIsASolidAsGiven) {
    const Mesh cube = unitCube();
    const SolidSurface s = solidSurface(cube, 1e-9);
    EXPECT_TRUE(s.solid);
    EXPECT_FALSE(s.inward);
    EXPECT_EQ(s.edges.boundary_edges, 0u);
    EXPECT_EQ(s.flipped_triangles, 0u);
    EXPECT_EQ(s.welded, cube.triangles);
}

TEST(SolidSurface, AnInwardCubeIsTurnedOutward) {
    Mesh cube = unitCube();
    for (Triangle& t : cube.triangles) std::swap(t[1], t[2]);
    const SolidSurface s = solidSurface(cube, 1e-9);
    EXPECT_TRUE(s.solid);
    EXPECT_TRUE(s.inward);
    ASSERT_EQ(s.welded.size(), 12u);
    EXPECT_DOUBLE_EQ(integrateVolume(cube.positions, s.welded).volume, 1.0);
}

TEST(SolidSurface, AnOpenCubeIsNotASolid) {
    Mesh cube = unitCube();
    cube.triangles.pop_back();  // one triangle of the last face gone: a hole with three edges
    const SolidSurface s = solidSurface(cube, 1e-9);
    EXPECT_FALSE(s.solid);
    EXPECT_EQ(s.edges.boundary_edges, 3u);
    EXPECT_EQ(s.edges.nonmanifold_edges, 0u);
    EXPECT_EQ(s.flipped_triangles, 0u);
    EXPECT_TRUE(s.welded.empty());
}

TEST(SolidSurface, OneFlippedTriangleIsCounted) {
    Mesh cube = unitCube();
    std::swap(cube.triangles[4][1], cube.triangles[4][2]);
    const SolidSurface s = solidSurface(cube, 1e-9);
    EXPECT_FALSE(s.solid);
    EXPECT_TRUE(s.edges.closed);
    EXPECT_FALSE(s.edges.consistently_oriented);
    EXPECT_EQ(s.flipped_triangles, 1u);
}

TEST(SolidSurface, NoTrianglesIsNoSolid) {
    const Mesh empty;
    EXPECT_FALSE(solidSurface(empty, 1e-9).solid);
}

// A cube whose corner 7 is repeated, moved by less than the weld tolerance, in
// the triangles of two faces: open as given, closed after the weld, and the
// welded triangles use the representative. A sliver triangle whose corners weld
// together is dropped from them.
TEST(SolidSurface, TheWeldClosesACrackAndDropsCollapsedTriangles) {
    Mesh cube = unitCube();
    cube.positions.push_back(cube.positions[7] + Vec3{1e-12, 0, 0});  // vertex 8, a copy of 7
    for (size_t t : {2u, 3u, 6u, 7u})
        for (uint32_t& v : cube.triangles[t]) v = v == 7 ? 8 : v;
    cube.triangles.push_back({7, 8, 7});  // collapses onto vertex 7
    EXPECT_FALSE(solidSurface(cube, 0).solid) << "exact positions only: the copy leaves a crack";
    const SolidSurface s = solidSurface(cube, 1e-9);
    EXPECT_TRUE(s.solid);
    EXPECT_FALSE(s.inward);
    ASSERT_EQ(s.welded.size(), 12u) << "the collapsed triangle is dropped";
    EXPECT_EQ(s.welded, unitCube().triangles);
}

}  // namespace
}  // namespace solidkit
