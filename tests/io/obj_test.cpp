// OBJ reader: precision, every face kept, polygons, attributes, parts, errors.
#include <gtest/gtest.h>

#include "io_test_util.h"

namespace solidkit {
namespace {

using io::Format;
using test::expectError;
using test::readString;

// OpenMesh would round this to 1000000.125; the file's digits must survive.
TEST(ObjReader, KeepsFullDoublePrecision) {
    // note: 1.2345678901234567e-80 is near the smallest magnitude read (core/base/coordinate_range.h).
    const auto r = readString("v 1000000.1234567891 -0.1 1.2345678901234567e-80\nv 0 0 0\nv 1 1 1\nf 1 2 3\n", Format::Obj);
    EXPECT_EQ(r.mesh.positions[0].x, 1000000.1234567891);
    EXPECT_EQ(r.mesh.positions[0].y, -0.1);
    EXPECT_EQ(r.mesh.positions[0].z, 1.2345678901234567e-80);
}

TEST(ObjReader, PointCloudHasVerticesOnly) {
    const auto r = readString("# cloud\nv 0 0 0\nv 1 0 0\nv 0 1 0 0.5 0.5 0.5\n", Format::Obj);
    EXPECT_EQ(r.mesh.positions.size(), 3u);
    EXPECT_TRUE(r.mesh.triangles.empty());
}

// Four triangles on one edge make it non-manifold: all four must be kept
// (OpenMesh's read_mesh into a TriMesh drops such faces).
TEST(ObjReader, KeepsNonManifoldFaces) {
    const auto r = readString("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nv 0 0 -1\n"
                              "f 1 2 3\nf 2 1 4\nf 1 2 5\nf 2 1 6\nf 1 1 2\n",
                              Format::Obj);
    EXPECT_EQ(r.mesh.triangles.size(), 5u);
    EXPECT_EQ(r.mesh.triangles[4], (Triangle{0, 0, 1}));
}

TEST(ObjReader, NegativeIndicesAreRelative) {
    const auto r = readString("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\nv 5 5 5\nf -4 -1 -2\n", Format::Obj);
    ASSERT_EQ(r.mesh.triangles.size(), 2u);
    EXPECT_EQ(r.mesh.triangles[0], (Triangle{0, 1, 2}));
    EXPECT_EQ(r.mesh.triangles[1], (Triangle{0, 3, 2}));
}

TEST(ObjReader, PolygonsAreTriangulatedAndCounted) {
    // An L-shaped hexagon (non-convex) and a quad.
    const auto r = readString("v 1 1 0\nv 2 1 0\nv 2 2 0\nv 0 2 0\nv 0 0 0\nv 1 0 0\n"
                              "f 1 2 3 4 5 6\nf 5 6 1 4\n",
                              Format::Obj);
    EXPECT_EQ(r.mesh.triangles.size(), 6u);
    EXPECT_EQ(r.report.polygons, 2u);
    EXPECT_EQ(r.report.polygons_triangulated, 2u);
    EXPECT_EQ(r.report.nonconvex_polygons, 1u);
}

TEST(ObjReader, SeamsGetExtraVerticesAndUvsFlipToGltfConvention) {
    const auto r = readString("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvt 0.5 0.25\n"
                              "f 1/1 2/2 3/3\nf 2/4 4/2 3/3\n",
                              Format::Obj);
    // Vertex 2 (index 1) is used with vt 2 and vt 4: one extra vertex.
    EXPECT_EQ(r.mesh.positions.size(), 5u);
    EXPECT_EQ(r.report.seam_vertices, 1u);
    EXPECT_EQ(r.mesh.triangles[1][0], 4u);
    EXPECT_EQ(r.mesh.positions[4], r.mesh.positions[1]);
    ASSERT_EQ(r.mesh.uvs.size(), 5u);
    EXPECT_EQ(r.mesh.uvs[4][0], 0.5);
    EXPECT_EQ(r.mesh.uvs[4][1], 0.75);  // 1 - 0.25
}

TEST(ObjReader, NormalsOnlyCorners) {
    const auto r = readString("v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\n", Format::Obj);
    ASSERT_EQ(r.mesh.normals.size(), 3u);
    EXPECT_EQ(r.mesh.normals[2], (Vec3{0, 0, 1}));
    EXPECT_FALSE(r.mesh.hasUvs());
}

TEST(ObjReader, ObjectsAndGroupsArePartsAndRepeatedNamesMerge) {
    const auto r = readString("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\no lid\nf 1 3 2\ng body\nf 2 1 3\no lid\nf 3 2 1\n",
                              Format::Obj);
    ASSERT_EQ(r.mesh.parts.size(), 3u);
    EXPECT_EQ(r.mesh.parts[0].name, "lid");
    EXPECT_EQ(r.mesh.parts[1].name, "body");
    EXPECT_EQ(r.mesh.parts[2].name, "");  // faces before the first o/g
    EXPECT_EQ(r.mesh.triangle_parts, (std::vector<uint32_t>{2, 0, 1, 0}));
}

TEST(ObjReader, CrlfAndCommentsAndUnknownStatements) {
    const auto r = readString("# hi\r\nmtllib a.mtl\r\nv 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nusemtl m\r\ns off\r\nf 1 2 3\r\n", Format::Obj);
    EXPECT_EQ(r.mesh.triangles.size(), 1u);
}

TEST(ObjReader, IndexPastVertexListNamesTheLine) {
    expectError([] { readString("v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 1 2 9\n", Format::Obj, "bad.obj"); }, Errc::InvalidInput,
                "bad.obj: line 5: face indexes vertex 9 but the file defines 3");
}

TEST(ObjReader, RelativeIndexBeforeFirstVertex) {
    expectError([] { readString("v 0 0 0\nf -1 -2 -3\n", Format::Obj); }, Errc::InvalidInput, "line 2");
}

TEST(ObjReader, ZeroIndexIsAnError) {
    expectError([] { readString("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", Format::Obj); }, Errc::InvalidInput, "index 0");
}

TEST(ObjReader, NanAndInfinityAreRejectedWithTheLine) {
    expectError([] { readString("v 0 0 0\nv nan 0 0\n", Format::Obj); }, Errc::InvalidInput, "line 2");
    expectError([] { readString("v 0 0 inf\n", Format::Obj); }, Errc::InvalidInput, "NaN or infinite");
    expectError([] { readString("v 0 0 1e999\n", Format::Obj); }, Errc::InvalidInput, "line 1");
}

TEST(ObjReader, GarbageIsRejected) {
    expectError([] { readString(std::string("\x7f" "ELF\x02\x01\x01\0\0\0", 10), Format::Obj); }, Errc::InvalidInput,
                "not OBJ text");
    expectError([] { readString("v 1 2\n", Format::Obj); }, Errc::InvalidInput, "too few numbers");
    expectError([] { readString("v 1 2 x\n", Format::Obj); }, Errc::InvalidInput, "'x', not a number");
}

// Some exporters write line segments as two-corner `f` lines (a 125k-triangle game
// scene had 201): they are skipped with one warning that counts them, and every
// triangle is kept. One-corner and empty `f` lines (points, nothing) likewise.
TEST(ObjReader, TwoCornerFacesAreSkippedWithOneCountingWarning) {
    const auto r = readString("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
                              "f 1 2\nf 1 2 3\nf 2 3\nf 1 2 4\nf 3/1 4\nvt 0 0\nf 1 3 4\n",
                              Format::Obj);
    EXPECT_EQ(r.mesh.triangles, (std::vector<Triangle>{{0, 1, 2}, {0, 1, 3}, {0, 2, 3}}));
    EXPECT_EQ(r.report.polygons, 3u);
    EXPECT_EQ(r.report.warnings,
              (std::vector<std::string>{"skipped 3 two-corner `f` lines (line segments): solidkit reads surfaces"}));
}

TEST(ObjReader, PointAndLineStatementsAreCountedInWarnings) {
    const auto r = readString("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1\nf\nf 2\nl 1 2 3\np 1\np 2 3\nf 1 2 3\nf 1 2\n",
                              Format::Obj);
    EXPECT_EQ(r.mesh.triangles.size(), 1u);
    EXPECT_EQ(r.report.warnings,
              (std::vector<std::string>{"skipped 1 two-corner `f` line (a line segment): solidkit reads surfaces",
                                        "skipped 2 one-corner `f` lines (points): solidkit reads surfaces",
                                        "skipped 1 empty `f` line",
                                        "skipped 1 `l` line (a polyline): solidkit reads surfaces",
                                        "skipped 2 `p` lines (points): solidkit reads surfaces"}));
}

// A self-intersecting face (a pentagram {5/2}) is fanned, counted and warned of.
TEST(ObjReader, SelfIntersectingPolygonIsCountedAndWarned) {
    const auto r = readString("v 1 0 0\nv 0.309 0.951 0\nv -0.809 0.588 0\nv -0.809 -0.588 0\nv 0.309 -0.951 0\n"
                              "f 1 3 5 2 4\nf 1 2 3\n",
                              Format::Obj);
    EXPECT_EQ(r.mesh.triangles.size(), 4u);
    EXPECT_EQ(r.report.bad_polygons, 1u);
    EXPECT_EQ(r.report.warnings,
              (std::vector<std::string>{"fanned 1 self-intersecting or zero-area polygon into triangles that overlap or "
                                        "have no area (bad_polygons); fix that face in the source"}));
}

// A skipped line neither starts the pending part nor escapes index checks.
TEST(ObjReader, SkippedFacesStartNoPartAndKeepIndexChecks) {
    const auto r = readString("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\no edge\nf 1 2\n", Format::Obj);
    EXPECT_TRUE(r.mesh.parts.empty());
    expectError([] { readString("v 0 0 0\nv 1 0 0\nf 1 x\n", Format::Obj); }, Errc::InvalidInput,
                "line 3: face has 'x', not an index");
    expectError([] { readString("v 0 0 0\nf 0 1\n", Format::Obj); }, Errc::InvalidInput, "index 0");
}

}  // namespace
}  // namespace solidkit
