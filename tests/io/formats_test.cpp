// OFF, PLY and STL readers: layouts, precision, and malformed input.
#include <gtest/gtest.h>

#include <cstring>

#include "io_test_util.h"

namespace solidkit {
namespace {

using io::Format;
using test::expectError;
using test::readString;

template <class T>
void put(std::string& s, T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    s.append(b, sizeof(T));
}

// ---- OFF --------------------------------------------------------------------

TEST(OffReader, ReadsPolygonsCommentsAndDoubles) {
    const auto r = readString("OFF\n# a comment\n5 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.1234567890123456789 0 1\n"
                              "4 0 1 2 3\n3 0 1 4 255 0 0\n",
                              Format::Off);
    EXPECT_EQ(r.mesh.positions.size(), 5u);
    EXPECT_EQ(r.mesh.triangles.size(), 3u);
    EXPECT_EQ(r.report.polygons_triangulated, 1u);
    EXPECT_EQ(r.mesh.positions[4].x, 0.1234567890123456789);
}

TEST(OffReader, CountsOnTheHeaderLineAndColourVertices) {
    const auto r = readString("COFF 3 1 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n3 0 1 2\n", Format::Off);
    EXPECT_EQ(r.mesh.triangles.size(), 1u);
    EXPECT_EQ(r.mesh.positions[1], (Vec3{1, 0, 0}));
}

TEST(OffReader, Errors) {
    expectError([] { readString("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", Format::Off, "t.off"); }, Errc::InvalidInput,
                "t.off: line 6: face indexes vertex 3");
    expectError([] { readString("OFF\n3 1 0\n0 0 0\n1 0 0\n", Format::Off); }, Errc::InvalidInput, "ends after 2 of 3 vertices");
    expectError([] { readString("OFF\n3000000000 1 0\n", Format::Off); }, Errc::InvalidInput, "more than the file holds");
    expectError([] { readString("PLY\n", Format::Off); }, Errc::InvalidInput, "OFF header");
    expectError([] { readString("OFF\n1 0 0\nnan 0 0\n", Format::Off); }, Errc::InvalidInput, "NaN");
}

// ---- PLY --------------------------------------------------------------------

// OpenMesh reads `property double` as float32; the own parser keeps doubles.
TEST(PlyReader, AsciiAndBinaryDoublesAreExact) {
    const std::string ascii =
        "ply\nformat ascii 1.0\ncomment x\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
        "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
        "1000000.1234567891 0 0\n0 1 0\n0 0 1\n3 0 1 2\n";
    auto r = readString(ascii, Format::Ply);
    EXPECT_EQ(r.mesh.positions[0].x, 1000000.1234567891);
    EXPECT_EQ(r.mesh.triangles.size(), 1u);

    for (const bool big : {false, true}) {
        std::string bin = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                          " 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\n"
                          "property uchar flags\nelement face 1\nproperty list uchar uint vertex_indices\n"
                          "property float quality\nend_header\n";
        auto putBytes = [&](auto v) {
            char b[sizeof v];
            std::memcpy(b, &v, sizeof v);
            if (big) std::reverse(b, b + sizeof v);
            bin.append(b, sizeof v);
        };
        const double coords[9] = {1000000.1234567891, 0, 0, 0, 1, 0, 0, 0, 1};
        for (int v = 0; v < 3; ++v) {
            for (int k = 0; k < 3; ++k) putBytes(coords[v * 3 + k]);
            putBytes(uint8_t{7});
        }
        putBytes(uint8_t{3});
        for (uint32_t i : {0u, 1u, 2u}) putBytes(i);
        putBytes(0.5f);
        r = readString(bin, Format::Ply);
        EXPECT_EQ(r.report.reader, "solidkit");
        EXPECT_EQ(r.mesh.positions[0].x, 1000000.1234567891) << (big ? "big" : "little") << " endian";
        EXPECT_EQ(r.mesh.triangles[0], (Triangle{0, 1, 2}));
    }
}

TEST(PlyReader, Float32BinaryKeepsEveryFace) {
    std::string bin = "ply\nformat binary_little_endian 1.0\nelement vertex 5\nproperty float x\nproperty float y\n"
                      "property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n";
    const float c[15] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1};
    for (float f : c) put(bin, f);
    // Three faces on edge (0,1): non-manifold, which an OpenMesh TriMesh would refuse.
    for (const auto& f : {std::array<int32_t, 3>{0, 1, 2}, {1, 0, 3}, {0, 1, 4}, {2, 3, 4}}) {
        put(bin, uint8_t{3});
        for (int32_t i : f) put(bin, i);
    }
    const auto r = readString(bin, Format::Ply);
    EXPECT_EQ(r.mesh.triangles.size(), 4u);
    EXPECT_EQ(r.mesh.positions.size(), 5u);
    EXPECT_EQ(r.mesh.triangles[2], (Triangle{0, 1, 4}));
}

TEST(PlyReader, PointCloud) {
    const auto r = readString("ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                              "property float z\nend_header\n1 2 3\n4 5 6\n",
                              Format::Ply);
    EXPECT_EQ(r.mesh.positions.size(), 2u);
    EXPECT_TRUE(r.mesh.triangles.empty());
}

TEST(PlyReader, Errors) {
    const std::string head = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
                             "property double z\nelement face 1\nproperty list uchar uint vertex_indices\nend_header\n";
    expectError([&] { readString(head + std::string(40, '\0'), Format::Ply, "cut.ply"); }, Errc::InvalidInput,
                "cut.ply: body ends inside vertex");
    expectError([] { readString("ply\nformat ascii 1.0\nelement vertex 1\n", Format::Ply); }, Errc::InvalidInput,
                "no 'end_header'");
    expectError([] { readString("ply\nformat ascii 1.0\nelement vertex 99999999999\nproperty float x\nproperty float y\n"
                                "property float z\nend_header\n0 0 0\n", Format::Ply); },
                Errc::InvalidInput, "more than the file holds");
    expectError([] { readString("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                                "0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", Format::Ply); },
                Errc::InvalidInput, "face 0 indexes vertex 7 but the file has 3");
    expectError([] { readString("solid x\n", Format::Ply); }, Errc::InvalidInput, "does not start with 'ply'");
    expectError([] { readString("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                                "property float z\nend_header\n0 nan 0\n", Format::Ply); },
                Errc::InvalidInput, "NaN");
}

TEST(PlyReader, TruncatedFloat32BinaryIsAnError) {
    std::string bin = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
    for (int i = 0; i < 9; ++i) put(bin, 0.5f * static_cast<float>(i));
    put(bin, uint8_t{3});
    put(bin, int32_t{0});
    expectError([&] { readString(bin, Format::Ply, "short.ply"); }, Errc::InvalidInput, "short.ply");
}

// ---- STL --------------------------------------------------------------------

std::string binaryStl(const std::vector<std::array<float, 9>>& tris, const char* header = "binary") {
    std::string s(80, ' ');
    std::memcpy(s.data(), header, std::strlen(header));
    put(s, static_cast<uint32_t>(tris.size()));
    for (const auto& t : tris) {
        for (int i = 0; i < 3; ++i) put(s, 0.0f);
        for (float f : t) put(s, f);
        put(s, uint16_t{0});
    }
    return s;
}

TEST(StlReader, BinaryKeepsDegenerateTrianglesAndMergesEqualCorners) {
    // The second triangle has two equal corners; it must still be read.
    const auto r = readString(binaryStl({{0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 0, 0, 0, 0, 0, 0, 1, 0}}), Format::Stl);
    EXPECT_EQ(r.mesh.triangles.size(), 2u);
    EXPECT_EQ(r.mesh.positions.size(), 3u);
}

// Many exporters start binary files with "solid": the size decides.
TEST(StlReader, BinaryStartingWithSolid) {
    const auto r = readString(binaryStl({{0, 0, 0, 1, 0, 0, 0, 1, 0}}, "solid but binary"), Format::Stl);
    EXPECT_EQ(r.report.encoding, "binary");
    EXPECT_EQ(r.mesh.triangles.size(), 1u);
}

TEST(StlReader, AsciiKeepsDoublesAndSolidsBecomeParts) {
    const auto r = readString("solid a\nfacet normal 0 0 1\nouter loop\nvertex 0.1234567890123456 0 0\nvertex 1 0 0\n"
                              "vertex 0 1 0\nendloop\nendfacet\nendsolid a\nsolid b\nfacet normal 0 0 1\nouter loop\n"
                              "vertex 0 0 1\nvertex 1 0 1\nvertex 0 1 1\nendloop\nendfacet\nendsolid b\n",
                              Format::Stl);
    EXPECT_EQ(r.mesh.positions[0].x, 0.1234567890123456);
    ASSERT_EQ(r.mesh.parts.size(), 2u);
    EXPECT_EQ(r.mesh.parts[1].name, "b");
    EXPECT_EQ(r.mesh.triangle_parts, (std::vector<uint32_t>{0, 1}));
}

TEST(StlReader, Errors) {
    std::string cut = binaryStl({{0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 0, 0, 1, 0, 0, 0, 1, 0}});
    cut.resize(cut.size() - 7);
    expectError([&] { readString(cut, Format::Stl, "cut.stl"); }, Errc::InvalidInput,
                "cut.stl: binary STL header declares 2 triangles (184 bytes) but the file has 177 bytes");
    expectError([] { readString("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n", Format::Stl); },
                Errc::InvalidInput, "ends inside a facet");
    expectError([] { readString("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 nan\n", Format::Stl); },
                Errc::InvalidInput, "line 5");
    expectError([] { readString("hello", Format::Stl); }, Errc::InvalidInput, "too short");
}

}  // namespace
}  // namespace solidkit
