// What every reader refuses at the edge, in one shared place each: UTF-16/UTF-32
// text, coordinates outside the range the exact predicates handle, counts past
// the 32-bit index limit, and headers that declare more than the file holds.
// Every expected number here is worked out by hand from the bytes of the test.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "core/base/coordinate_range.h"
#include "io/records.h"
#include "io/readers.h"
#include "io_test_util.h"

namespace solidkit {
namespace {

using io::Format;
using test::expectError;
using test::readString;

using test::put;

// `text` (ASCII) as UTF-16 or UTF-32 bytes, with or without a byte-order mark.
std::string wide(const std::string& text, int width, bool big_endian, bool bom) {
    std::string out;
    auto unit = [&](uint32_t c) {
        for (int i = 0; i < width; ++i) {
            const int shift = 8 * (big_endian ? width - 1 - i : i);
            out.push_back(static_cast<char>((c >> shift) & 0xFF));
        }
    };
    if (bom) unit(0xFEFF);
    for (char c : text) unit(static_cast<unsigned char>(c));
    return out;
}

const char* const kObjTriangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

// ---- UTF-16 and UTF-32 ------------------------------------------------------

TEST(ReadEdge, Utf16And32TextIsNamedForEveryTextReader) {
    const std::string off = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    const std::string ply = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                            "property float z\nend_header\n0 0 0\n";
    const std::string stl = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
                            "endloop\nendfacet\nendsolid t\n";
    const struct {
        Format format;
        std::string text;
    } files[] = {{Format::Obj, kObjTriangle}, {Format::Off, off}, {Format::Ply, ply}, {Format::Stl, stl},
                 {Format::Xyz, "1 2 3\n"}};
    for (const auto& f : files) {
        const std::string what = std::string(io::formatName(f.format));
        expectError([&] { readString(wide(f.text, 2, false, true), f.format, "w." + what); }, Errc::InvalidInput,
                    "w." + what + ": is UTF-16 text (little-endian); save it as UTF-8 or ASCII");
        expectError([&] { readString(wide(f.text, 2, true, true), f.format, "w"); }, Errc::InvalidInput,
                    "w: is UTF-16 text (big-endian)");
        expectError([&] { readString(wide(f.text, 4, false, true), f.format, "w"); }, Errc::InvalidInput,
                    "w: is UTF-32 text (little-endian)");
        expectError([&] { readString(wide(f.text, 4, true, true), f.format, "w"); }, Errc::InvalidInput,
                    "w: is UTF-32 text (big-endian)");
        // Without a byte-order mark, the NUL bytes between ASCII characters tell.
        expectError([&] { readString(wide(f.text, 2, false, false), f.format, "w"); }, Errc::InvalidInput,
                    "w: is UTF-16 text (little-endian)");
        expectError([&] { readString(wide(f.text, 2, true, false), f.format, "w"); }, Errc::InvalidInput,
                    "w: is UTF-16 text (big-endian)");
    }
}

TEST(ReadEdge, Utf16RecordsAreNamed) {
    for (const io::RecordFormat format : {io::RecordFormat::Text, io::RecordFormat::Ndjson}) {
        expectError([&] { io::parseRays(wide("0 0 0 0 0 1\n", 2, false, true), format, "r.txt"); }, Errc::InvalidInput,
                    "r.txt: is UTF-16 text (little-endian); save it as UTF-8 or ASCII");
        expectError([&] { io::parsePoints(wide("[0, 0, 0]\n", 2, true, true), format, "p.txt"); }, Errc::InvalidInput,
                    "p.txt: is UTF-16 text (big-endian)");
    }
}

// A UTF-8 byte-order mark is dropped; on today's main it glued itself to the
// first keyword, so an OBJ's first vertex was skipped as an unknown statement.
TEST(ReadEdge, Utf8ByteOrderMarkIsDropped) {
    const std::string bom = "\xEF\xBB\xBF";
    const auto obj = readString(bom + kObjTriangle, Format::Obj);
    EXPECT_EQ(obj.mesh.positions.size(), 3u);
    EXPECT_EQ(obj.mesh.triangles.size(), 1u);
    EXPECT_TRUE(obj.report.warnings.empty());
    EXPECT_EQ(readString(bom + "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", Format::Off).mesh.triangles.size(), 1u);
    EXPECT_EQ(readString(bom + "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                               "property float z\nend_header\n4 5 6\n",
                         Format::Ply)
                  .mesh.positions[0],
              (Vec3{4, 5, 6}));
    EXPECT_EQ(readString(bom + "1 2 3\n", Format::Xyz).mesh.positions.size(), 1u);
    EXPECT_EQ(io::parsePoints(bom + "[1, 2, 3]\n", io::RecordFormat::Ndjson, "p").size(), 1u);
}

// ---- the coordinate range ---------------------------------------------------

TEST(ReadEdge, CoordinateRangeConstants) {
    EXPECT_EQ(kMaxCoordinate, 1e100);
    EXPECT_EQ(kMinNonzeroCoordinate, 1e-80);
    EXPECT_TRUE(inCoordinateRange(0.0));
    EXPECT_TRUE(inCoordinateRange(-0.0));
    EXPECT_TRUE(inCoordinateRange(1e100));
    EXPECT_TRUE(inCoordinateRange(-1e-80));
    EXPECT_TRUE(inCoordinateRange(1.4e-45));  // the smallest float32 subnormal: real exports have them
    EXPECT_FALSE(inCoordinateRange(std::nextafter(1e100, 2e100)));
    EXPECT_FALSE(inCoordinateRange(-std::nextafter(1e-80, 0.0)));
    EXPECT_FALSE(inCoordinateRange(std::numeric_limits<double>::quiet_NaN()));
}

TEST(ReadEdge, CoordinatesOutsideTheRangeAreRefused) {
    expectError([] { readString("v 0 0 0\nv 1 3e120 0\n", Format::Obj, "big.obj"); }, Errc::InvalidInput,
                "big.obj: vertex 2 has coordinate 3e+120, outside the range solidkit computes exactly (|x| <= 1e100); "
                "rescale the mesh");
    expectError([] { readString("1 2 -1e101\n", Format::Xyz, "big.xyz"); }, Errc::InvalidInput,
                "big.xyz: vertex 1 has coordinate -1e+101, outside the range");
    expectError([] { readString("OFF\n2 0 0\n0 0 0\n1e-90 0 0\n", Format::Off, "tiny.off"); }, Errc::InvalidInput,
                "tiny.off: vertex 2 has coordinate 1e-90, below the smallest nonzero magnitude solidkit computes "
                "exactly (1e-80); rescale the mesh, or round such coordinates to 0");
    // At the limits, and zero of either sign, are read.
    const auto r = readString("v 1e100 -1e100 0\nv 1e-80 -1e-80 -0\nv 1.4e-45 0 0\n", Format::Obj);
    EXPECT_EQ(r.mesh.positions[0].x, 1e100);
    EXPECT_EQ(r.mesh.positions[1].y, -1e-80);
}

// ---- the 32-bit index limit -------------------------------------------------

TEST(ReadEdge, IndexLimitIsTwoToThe31MinusOne) {
    EXPECT_EQ(io::detail::kMaxMeshElements, 2147483647u);
    io::detail::checkIndexLimit(2147483647u, "vertices", "m");
    expectError([] { io::detail::checkIndexLimit(2147483648u, "vertices", "m.obj"); }, Errc::InvalidInput,
                "m.obj: has 2147483648 vertices, more than the 2147483647 solidkit's 32-bit indices allow; split the "
                "mesh into smaller files");
}

// The header counts are refused before the file size is compared with them.
TEST(ReadEdge, HeadersPastTheIndexLimitAreRefused) {
    expectError([] { readString("OFF\n2147483648 0 0\n", Format::Off, "a.off"); }, Errc::InvalidInput,
                "a.off: has 2147483648 vertices, more than the 2147483647");
    expectError([] { readString("OFF\n3 2147483648 0\n0 0 0\n1 0 0\n0 1 0\n", Format::Off, "a.off"); },
                Errc::InvalidInput, "a.off: has 2147483648 faces");
    expectError([] { readString("ply\nformat binary_little_endian 1.0\nelement vertex 2147483648\nproperty float x\n"
                                "property float y\nproperty float z\nend_header\n", Format::Ply, "a.ply"); },
                Errc::InvalidInput, "a.ply: has 2147483648 vertices");
    expectError([] { readString("ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nproperty float y\n"
                                "property float z\nelement face 4294967295\nproperty list uchar int vertex_indices\n"
                                "end_header\n", Format::Ply, "a.ply"); },
                Errc::InvalidInput, "a.ply: has 4294967295 faces");
}

// ---- allocation bounded by the file -----------------------------------------

// Every count fits the file on its own; together they do not.
TEST(ReadEdge, OffCountsAreCheckedTogether) {
    // 10 vertices need 10 x 6 bytes and 10 faces 10 x 2: 80 bytes, 79 without
    // the last separator; 60 bytes follow the counts.
    std::string off = "OFF\n10 10 0\n";
    off += std::string(59, ' ') + "\n";
    expectError([&] { readString(off, Format::Off, "c.off"); }, Errc::InvalidInput,
                "c.off: line 2: declares 10 vertices and 10 faces, more than the file holds: they need at least 79 "
                "bytes of text (6 a vertex, 2 a face), and 60 follow; the file is truncated or its header is wrong");
}

TEST(ReadEdge, PlyCountsAreCheckedTogetherAgainstTheSmallestRows) {
    // Binary: a vertex row is 3 floats (12 bytes), a face row at least its
    // uchar count (1 byte). 4 vertices and 20 faces need 48 + 20 = 68 bytes; the
    // body has 60, enough for each count alone (4 x 12, 20 x 1).
    const std::string head = "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\n"
                             "property float y\nproperty float z\nelement face 20\n"
                             "property list uchar int vertex_indices\nend_header\n";
    const std::string body(60, '\0');
    expectError([&] { readString(head + body, Format::Ply, "c.ply"); }, Errc::InvalidInput,
                "c.ply: header declares more than the file holds: the file ends after " +
                    std::to_string(head.size() + 60) + " bytes, at least 8 bytes short of the " +
                    std::to_string(head.size()) + " + 4 × 12 + 20 × 1 it declares (every list empty); the file is "
                    "truncated");
    // ASCII: two bytes a value at least. 3 vertex rows of 3 values and 2 face
    // rows of (at least) 1 need 22 bytes, 21 without the last separator.
    const std::string ascii = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                              "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n"
                              "0 0 0 1 0 0 0 1 0 3\n";
    expectError([&] { readString(ascii, Format::Ply, "a.ply"); }, Errc::InvalidInput,
                "a.ply: header declares more than the file holds: 3 'vertex' rows of 3 values, 2 'face' rows of 1 "
                "value need at least 21 bytes of text (a digit and a separator a value), and 20 follow the header; "
                "the file is truncated, or its header is wrong");
}

// A 1 MB file whose header declares a billion rows is refused from the header.
TEST(ReadEdge, AMegabyteNeverAllocatesGigabytes) {
    std::string ply = "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\nproperty double x\n"
                      "property double y\nproperty double z\nend_header\n";
    const size_t header = ply.size();
    ply.resize(1 << 20, '\0');
    expectError([&] { readString(ply, Format::Ply, "m.ply"); }, Errc::InvalidInput,
                "m.ply: header declares more than the file holds: the file ends after 1048576 bytes, " +
                    std::to_string(24000000000ull - (1048576 - header)) + " bytes short of the " +
                    std::to_string(header) + " + 1000000000 × 24 it declares");
    std::string off = "OFF\n300000000 300000000 0\n";
    off.resize(1 << 20, ' ');
    expectError([&] { readString(off, Format::Off, "m.off"); }, Errc::InvalidInput,
                "m.off: line 2: declares 300000000 vertices and 300000000 faces, more than the file holds");
}

}  // namespace
}  // namespace solidkit
