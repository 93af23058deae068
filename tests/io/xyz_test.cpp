// XYZ point clouds: what the reader accepts, every error with its line, and the
// writer's exact round trip.
#include <gtest/gtest.h>

#include <cmath>

#include "io_test_util.h"

namespace solidkit {
namespace {

using io::Format;
using test::expectError;
using test::readString;

std::string encode(const Mesh& mesh, io::WriteReport* report = nullptr) {
    io::WriteReport local;
    return io::encodeMesh(mesh, Format::Xyz, {}, report ? *report : local);
}

TEST(XyzReader, ReadsPointsAtFullPrecision) {
    const auto r = readString("1000000.1234567891 0.1 1.2345678901234567e-80\n-0.0 +2 -3.5e2\n", Format::Xyz);
    ASSERT_EQ(r.mesh.positions.size(), 2u);
    EXPECT_EQ(r.mesh.positions[0], (Vec3{1000000.1234567891, 0.1, 1.2345678901234567e-80}));
    EXPECT_EQ(r.mesh.positions[1], (Vec3{0.0, 2.0, -350.0}));
    EXPECT_TRUE(std::signbit(r.mesh.positions[1].x));  // the file's "-0.0" is kept as read
    EXPECT_TRUE(r.mesh.triangles.empty());
    EXPECT_EQ(r.report.format, Format::Xyz);
    EXPECT_EQ(r.report.encoding, "ascii");
    EXPECT_EQ(r.report.reader, "solidkit");
    EXPECT_EQ(r.report.file_vertices, 2u);
    EXPECT_EQ(r.report.polygons, 0u);
}

TEST(XyzReader, SkipsCommentsAndBlankLinesAcceptsTabsAndCrlf) {
    const auto r = readString("# scan 1\r\n\r\n   # indented comment\n1\t2\t3\r\n \t \n  4  5 \t 6  \n#\n7 8 9", Format::Xyz);
    ASSERT_EQ(r.mesh.positions.size(), 3u);
    EXPECT_EQ(r.mesh.positions[0], (Vec3{1, 2, 3}));
    EXPECT_EQ(r.mesh.positions[1], (Vec3{4, 5, 6}));
    EXPECT_EQ(r.mesh.positions[2], (Vec3{7, 8, 9}));  // no final newline
}

TEST(XyzReader, StdinNameInMessages) {
    // readMesh("-") reads std::cin into memory and names it "<stdin>" from there on.
    const auto r = io::readMeshFromMemory("0 0 0\n1 1 1\n", Format::Xyz, "<stdin>");
    EXPECT_EQ(r.mesh.positions.size(), 2u);
    expectError([] { io::readMeshFromMemory("0 0 0\n1 1\n", Format::Xyz, "<stdin>"); }, Errc::InvalidInput,
                "<stdin>: line 2: expected three numbers x y z, found 2");
}

TEST(XyzReader, WrongColumnCountsNameTheLine) {
    expectError([] { readString("1 2 3\n1\n", Format::Xyz, "a.xyz"); }, Errc::InvalidInput,
                "a.xyz: line 2: expected three numbers x y z, found 1; give x y z");
    expectError([] { readString("1 2\n", Format::Xyz, "a.xyz"); }, Errc::InvalidInput,
                "a.xyz: line 1: expected three numbers x y z, found 2");
    expectError([] { readString("# c\n\n1 2 3\n4 5 6\n\n0 0 0\n1 2 3 255\n", Format::Xyz, "a.xyz"); }, Errc::InvalidInput,
                "a.xyz: line 7: expected three numbers x y z, found 4; keep x y z only");
    expectError([] { readString("1 2 3 4 5 6\n", Format::Xyz, "a.xyz"); }, Errc::InvalidInput, "line 1: expected three numbers x y z, found 6");
    // A trailing comment is extra columns: only whole-line comments are comments.
    expectError([] { readString("1 2 3 # note\n", Format::Xyz); }, Errc::InvalidInput, "line 1: expected three numbers x y z, found 5");
}

TEST(XyzReader, NonNumbersAndNonFiniteValuesNameTheLine) {
    expectError([] { readString("0 0 0\nX Y Z\n", Format::Xyz, "b.xyz"); }, Errc::InvalidInput,
                "b.xyz: line 2: point has 'X', not a number; fix the line");
    expectError([] { readString("0 0 0\n0 0 0\n1 2 3x\n", Format::Xyz); }, Errc::InvalidInput, "line 3: point has '3x', not a number");
    expectError([] { readString("1,5 2 3\n", Format::Xyz); }, Errc::InvalidInput, "line 1: point has '1,5', not a number");
    expectError([] { readString("0 0 0\nnan 0 0\n", Format::Xyz); }, Errc::InvalidInput,
                "line 2: point has a NaN or infinite value 'nan'");
    expectError([] { readString("0 inf 0\n", Format::Xyz); }, Errc::InvalidInput, "line 1: point has a NaN or infinite value 'inf'");
    expectError([] { readString("0 0 -infinity\n", Format::Xyz); }, Errc::InvalidInput, "line 1: point has a NaN or infinite");
    expectError([] { readString("\n1e999 0 0\n", Format::Xyz); }, Errc::InvalidInput,
                "line 2: point has '1e999', outside the range of a double");
    expectError([] { readString(std::string("\x7f" "ELF\x02\x01\x01\0\0\0", 10), Format::Xyz); }, Errc::InvalidInput,
                "line 1: expected three numbers x y z, found 1");
}

TEST(XyzReader, NoPointsIsAnError) {
    expectError([] { readString("", Format::Xyz, "e.xyz"); }, Errc::InvalidInput, "e.xyz: is empty");
    expectError([] { readString("# only a comment\n\n  \r\n", Format::Xyz, "c.xyz"); }, Errc::InvalidInput, "c.xyz: has no points");
}

TEST(XyzWriter, RoundTripsAwkwardDoublesExactly) {
    Mesh cloud;
    cloud.positions = {{1e-300, 4.9e-324, -1.7976931348623157e308}};
    EXPECT_EQ(encode(cloud), "1e-300 5e-324 -1.7976931348623157e+308\n");  // shortest round-trip digits
    // Read back, within the coordinate range the readers accept (core/base/coordinate_range.h).
    cloud.positions = {{1.2345678901234567e-80, 0.1, 1000000.1234567891}, {-0.0, -1e-80, -1e100},
                       {0.30000000000000004, -2.5, 123456789012345678.0}};
    io::WriteReport report;
    const std::string bytes = encode(cloud, &report);
    EXPECT_EQ(report.encoding, "ascii");
    EXPECT_TRUE(report.dropped.empty());
    EXPECT_EQ(bytes.substr(0, bytes.find('\n')), "1.2345678901234567e-80 0.1 1000000.1234567891");
    const auto back = io::readMeshFromMemory(bytes, Format::Xyz, "back.xyz");
    EXPECT_EQ(back.mesh.positions, cloud.positions);
    // Like every solidkit text writer, -0 is written as 0 (equal as a double; the sign is not kept).
    EXPECT_FALSE(std::signbit(back.mesh.positions[1].x));
}

TEST(XyzWriter, DropsTrianglesAndAttributesAndSaysSo) {
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    m.triangles = {{0, 1, 2}};
    m.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
    io::WriteReport report;
    EXPECT_EQ(encode(m, &report), "0 0 0\n1 0 0\n0 1 0\n");
    EXPECT_EQ(report.dropped, (std::vector<std::string>{"triangles", "normals"}));

    Mesh cloud;
    cloud.positions = m.positions;
    io::WriteReport clean;
    encode(cloud, &clean);
    EXPECT_TRUE(clean.dropped.empty());
}

TEST(XyzFormat, NameAndExtension) {
    EXPECT_EQ(io::formatName(Format::Xyz), "xyz");
    EXPECT_EQ(io::parseFormat(".XYZ"), Format::Xyz);
    EXPECT_EQ(io::formatFromPath("scan.xyz"), Format::Xyz);
    EXPECT_EQ(io::allFormatNames().back(), "xyz");
    EXPECT_EQ(io::parseFormat("xyzw"), std::nullopt);
}

}  // namespace
}  // namespace solidkit
