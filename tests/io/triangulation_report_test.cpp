// What the readers report about the polygons they triangulate: every face with
// more than three corners is counted, the non-convex ones, and the bad ones
// (self-intersecting or zero-area: fanned into overlapping triangles), the same
// way in every format that has polygons.
#include <gtest/gtest.h>

#include "io_test_util.h"

namespace solidkit {
namespace {

using io::Format;
using test::readString;

// A convex pentagon with integer corners, 1-based as in OBJ.
constexpr const char* kPentagonObj = "v 0 10 0\nv 10 3 0\nv 6 -8 0\nv -6 -8 0\nv -10 3 0\n";

// The pentagram {5/2} through those corners: every turn is left, twice around.
TEST(TriangulationReport, ObjPentagramIsOneBadPolygon) {
    const auto r = readString(std::string(kPentagonObj) + "f 1 3 5 2 4\n", Format::Obj);
    EXPECT_EQ(r.mesh.triangles.size(), 3u);
    EXPECT_EQ(r.report.polygons, 1u);
    EXPECT_EQ(r.report.polygons_triangulated, 1u);
    EXPECT_EQ(r.report.bad_polygons, 1u);
    EXPECT_EQ(r.report.nonconvex_polygons, 1u);  // a pentagram is not convex
}

// The same pentagon in order is convex: triangulated, nothing else.
TEST(TriangulationReport, ObjConvexPentagonIsNeitherNonConvexNorBad) {
    const auto r = readString(std::string(kPentagonObj) + "f 1 2 3 4 5\n", Format::Obj);
    EXPECT_EQ(r.mesh.triangles.size(), 3u);
    EXPECT_EQ(r.report.polygons_triangulated, 1u);
    EXPECT_EQ(r.report.nonconvex_polygons, 0u);
    EXPECT_EQ(r.report.bad_polygons, 0u);
}

// One face of each kind: a convex quad, an L-shape (ear-clipped), a bow-tie
// (edge 1-2 crosses edge 3-4) and the pentagram; plus a triangle, not counted.
TEST(TriangulationReport, ObjCountsEachKindOnce) {
    const std::string text = std::string(kPentagonObj) +
                             "v 20 0 0\nv 21 0 0\nv 21 1 0\nv 20 1 0\n"                    // 6-9: square
                             "v 31 1 0\nv 32 1 0\nv 32 2 0\nv 30 2 0\nv 30 0 0\nv 31 0 0\n"  // 10-15: L
                             "v 40 0 0\nv 41 1 0\nv 41 0 0\nv 40 1 0\nv 39 2 0\n"          // 16-20: bow-tie
                             "f 6 7 8 9\nf 10 11 12 13 14 15\nf 16 17 18 19 20\nf 1 3 5 2 4\nf 6 7 8\n";
    const auto r = readString(text, Format::Obj);
    EXPECT_EQ(r.mesh.triangles.size(), 2u + 4u + 3u + 3u + 1u);
    EXPECT_EQ(r.report.polygons, 5u);
    EXPECT_EQ(r.report.polygons_triangulated, 4u);
    EXPECT_EQ(r.report.nonconvex_polygons, 3u);  // the L, the bow-tie, the pentagram
    EXPECT_EQ(r.report.bad_polygons, 2u);        // the bow-tie, the pentagram
}

TEST(TriangulationReport, OffPentagramIsOneBadPolygon) {
    const auto r = readString("OFF\n5 1 0\n0 10 0\n10 3 0\n6 -8 0\n-6 -8 0\n-10 3 0\n5 0 2 4 1 3\n", Format::Off);
    EXPECT_EQ(r.mesh.triangles.size(), 3u);
    EXPECT_EQ(r.report.polygons_triangulated, 1u);
    EXPECT_EQ(r.report.bad_polygons, 1u);
}

TEST(TriangulationReport, PlyPentagramIsOneBadPolygon) {
    const auto r = readString("ply\nformat ascii 1.0\nelement vertex 5\nproperty double x\nproperty double y\n"
                              "property double z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                              "0 10 0\n10 3 0\n6 -8 0\n-6 -8 0\n-10 3 0\n5 0 2 4 1 3\n",
                              Format::Ply);
    EXPECT_EQ(r.mesh.triangles.size(), 3u);
    EXPECT_EQ(r.report.polygons_triangulated, 1u);
    EXPECT_EQ(r.report.bad_polygons, 1u);
}

}  // namespace
}  // namespace solidkit
