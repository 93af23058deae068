// OFF, PLY and STL readers: layouts, precision, and malformed input.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "core/base/error.h"
#include "io/readers.h"
#include "io_test_util.h"

namespace solidkit {
namespace {

using io::Format;
using test::expectError;
using test::readString;

using test::put;

// ---- OFF --------------------------------------------------------------------

// Every text reader's numbers go through parseDouble (text_scan.h), plain
// decimals by its fast path: random decimals of 1 to 19 digits with the
// point anywhere, and the fast path's edges, read by OFF, ASCII PLY and XYZ
// as std::from_chars reads them.
TEST(TextReaders, DecimalsAreTheCorrectlyRoundedDouble) {
    std::vector<std::string> numbers = test::fastPathDecimals(6000, 11, 19, true);
    for (const char* n : {"1e5", "2.5E-3"}) numbers.push_back(n);  // and two for std::from_chars
    while (numbers.size() % 3 != 0) numbers.push_back("7");
    const size_t n = numbers.size() / 3;
    std::string rows;
    for (size_t i = 0; i < n; ++i) rows += numbers[3 * i] + " " + numbers[3 * i + 1] + " " + numbers[3 * i + 2] + "\n";
    const std::string off = "OFF\n" + std::to_string(n) + " 0 0\n" + rows;
    const std::string ply = "ply\nformat ascii 1.0\nelement vertex " + std::to_string(n) +
                            "\nproperty double x\nproperty double y\nproperty double z\nelement face 0\n"
                            "property list uchar int vertex_indices\nend_header\n" + rows;
    for (const auto& [text, format] : {std::pair{off, Format::Off}, std::pair{ply, Format::Ply}, std::pair{rows, Format::Xyz}}) {
        const auto r = readString(text, format);
        ASSERT_EQ(r.mesh.positions.size(), n) << static_cast<int>(format);
        for (size_t i = 0; i < n; ++i)
            for (int k = 0; k < 3; ++k) {
                std::string_view digits = numbers[3 * i + static_cast<size_t>(k)];
                if (digits[0] == '+') digits.remove_prefix(1);
                double expected = 0;
                ASSERT_EQ(std::from_chars(digits.data(), digits.data() + digits.size(), expected).ec, std::errc()) << digits;
                ASSERT_EQ(r.mesh.positions[i][k], expected) << digits << " read as " << static_cast<int>(format);
                ASSERT_EQ(std::signbit(r.mesh.positions[i][k]), std::signbit(expected)) << digits;
            }
    }
}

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
    // Long enough for its counts (3 x 6 + 2 bytes), but two comment lines hold them.
    expectError([] { readString("OFF\n3 1 0\n0 0 0\n1 0 0\n# padding padding\n", Format::Off); }, Errc::InvalidInput,
                "ends after 2 of 3 vertices");
    expectError([] { readString("OFF\n3 1 0\n0 0 0\n1 0 0\n", Format::Off); }, Errc::InvalidInput, "more than the file holds");
    expectError([] { readString("OFF\n3000000000 1 0\n", Format::Off); }, Errc::InvalidInput,
                "has 3000000000 vertices, more than the 2147483647 solidkit's 32-bit indices allow");
    expectError([] { readString("PLY\n", Format::Off); }, Errc::InvalidInput, "OFF header");
    expectError([] { readString("OFF\n1 0 0\nnan 0 0\n", Format::Off); }, Errc::InvalidInput, "NaN");
    // A comment where the face should be; nothing after the counts at all.
    expectError([] { readString("OFF\n0 1 0\n# no face\n", Format::Off); }, Errc::InvalidInput, "ends after 0 of 1 faces");
    EXPECT_TRUE(readString("OFF\n0 0 0", Format::Off).mesh.positions.empty());
}

// Faces of one or two corners (points, line segments) and empty ones are
// skipped with one warning; every triangle is kept.
TEST(OffReader, FacesOfFewerThanThreeCornersAreSkippedWithAWarning) {
    const auto r = readString("OFF\n4 5 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n2 0 1\n3 0 1 2\n1 3\n0\n3 0 1 3\n", Format::Off);
    EXPECT_EQ(r.mesh.triangles, (std::vector<Triangle>{{0, 1, 2}, {0, 1, 3}}));
    EXPECT_EQ(r.report.warnings,
              (std::vector<std::string>{
                  "skipped 3 faces with fewer than three corners (points or line segments): solidkit reads surfaces"}));
    expectError([] { readString("OFF\n2 1 0\n0 0 0\n1 0 0\n2 0 5\n", Format::Off); }, Errc::InvalidInput,
                "face indexes vertex 5 but the file has 2");
}

// An OFF text of every kind of line: comments (whole and trailing), blank
// and CRLF lines, colour values, triangles, quads and pentagons, short faces,
// and lines after the last face (ignored).
std::string everyOffLine() {
    std::string s = "OFF\n# generated\n\n";
    const int rows = 10, columns = 6;
    s += std::to_string(rows * columns) + " " + std::to_string((rows - 1) * (columns - 1) + 3) + " 0\n";
    for (int i = 0; i < rows * columns; ++i) {
        s += std::to_string(i % columns) + ".25 " + std::to_string(i / columns) + " " + std::to_string(i * 0.001);
        s += i % 7 == 0 ? "   # a vertex\r\n" : i % 5 == 0 ? " 255 0 0\n\n" : "\n";
        if (i % 11 == 0) s += "# between vertices\n   \t\n";
    }
    for (int r = 0; r + 1 < rows; ++r)
        for (int c = 0; c + 1 < columns; ++c) {
            const int a = r * columns + c, b = a + 1, d = a + columns, e = d + 1;
            if ((r + c) % 3 == 0) s += "4 " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(e) + " " + std::to_string(d) + "\n";
            else if ((r + c) % 3 == 1) s += "3 " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(e) + " 0 0 255 # t\n";
            else s += "5 " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(e) + " " + std::to_string(d) + " " + std::to_string(a) + "\n\n";
        }
    s += "2 0 1\n1 4\n0\n";
    s += "3 0 1 2\nthis line is past the last face\n";
    return s;
}

std::string offError(const std::string& text, size_t range_bytes, int threads) {
    try {
        io::detail::readOff(text, "cut.off", {threads, range_bytes, 0});
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

// The OFF body is parsed in ranges of lines at once (readers.h, TextSplit):
// cut anywhere, down to a range per line, it reads what one range reads,
// and its error is the first one in the file, with its line.
TEST(OffReader, CutIntoRangesAnywhereItReadsTheSameAndTheFirstError) {
    const std::string text = everyOffLine();
    const io::ReadResult whole = io::detail::readOff(text, "cut.off", {1, text.size(), 0});
    EXPECT_EQ(whole.mesh.positions.size(), 60u);
    EXPECT_EQ(whole.report.warnings.size(), 1u);
    ASSERT_GT(whole.mesh.triangles.size(), 45u);
    for (const size_t range : {1, 2, 7, 40, 333, 4096})
        for (const int threads : {1, 2, 3}) {
            const io::ReadResult r = io::detail::readOff(text, "cut.off", {threads, range, 0});
            const std::string what = "ranges of " + std::to_string(range) + " bytes, " + std::to_string(threads) + " threads";
            EXPECT_EQ(r.mesh.positions, whole.mesh.positions) << what;
            EXPECT_EQ(r.mesh.triangles, whole.mesh.triangles) << what;
            EXPECT_EQ(r.report.warnings, whole.report.warnings) << what;
            EXPECT_EQ(r.report.polygons_triangulated, whole.report.polygons_triangulated) << what;
        }
    // Each error at its line, with a later error and the truncation after it:
    // whatever the cut, the first one is reported.
    const size_t vertex_line = 5;  // "0.25 0 0   # a vertex"
    std::vector<std::string> lines;
    for (size_t at = 0; at < text.size();) {
        const size_t nl = text.find('\n', at);
        lines.push_back(text.substr(at, nl - at + 1));
        at = nl + 1;
    }
    ASSERT_EQ(lines[vertex_line - 1].substr(0, 4), "0.25");
    auto with = [&](size_t line, const std::string& replacement) {
        std::vector<std::string> copy = lines;
        copy[line - 1] = replacement;
        std::string out;
        for (const std::string& l : copy) out += l;
        return out;
    };
    const size_t face_line =
        static_cast<size_t>(std::find(lines.begin(), lines.end(), "4 0 1 7 6\n") - lines.begin()) + 1;  // the first face
    ASSERT_LE(face_line, lines.size());
    const std::vector<std::pair<std::string, std::string>> cases = {
        {with(vertex_line, "1 2 x\n"), "cut.off: line 5: vertex has 'x', not a number; fix the line"},
        {with(vertex_line, "1 2\n"), "cut.off: line 5: vertex has fewer than 3 coordinates"},
        {with(face_line, "3 0 1 60\n"), "cut.off: line " + std::to_string(face_line) + ": face indexes vertex 60 but the file has 60 (0-based)"},
        {with(face_line, "4 0 1 2\n"), "cut.off: line " + std::to_string(face_line) + ": face declares 4 corners but lists 3"},
        {with(face_line, "-1 0 1 2\n"), "cut.off: line " + std::to_string(face_line) + ": face has -1 corners"},
        {text.substr(0, text.find("2 0 1\n")), "cut.off: ends after "},
    };
    for (const auto& [bad, message] : cases) {
        const std::string one = offError(bad, bad.size(), 1);
        EXPECT_EQ(one.substr(0, message.size()), message);
        const std::string later = bad.substr(0, bad.find("2 0 1\n"));  // and the truncation after it
        for (const size_t range : {1, 5, 64, 1000})
            for (const int threads : {1, 2}) {
                EXPECT_EQ(offError(bad, range, threads), one) << message << " in ranges of " << range;
                EXPECT_EQ(offError(later, range, threads), offError(later, later.size(), 1)) << message << " in ranges of " << range;
            }
    }
}

// ---- PLY --------------------------------------------------------------------

// Blender 2.47 wrote "Created by Blender" without `comment`: warned and skipped,
// as assimp and trimesh do.
TEST(PlyReader, HeaderLinesThatAreNotKeywordsAreSkippedWithAWarning) {
    const auto r = readString("ply\nformat ascii 1.0\nCreated by Blender\nelement vertex 3\nproperty float x\n"
                              "property float y\nproperty float z\nby hand, too\nelement face 1\n"
                              "property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
                              Format::Ply);
    EXPECT_EQ(r.mesh.positions.size(), 3u);
    EXPECT_EQ(r.mesh.triangles.size(), 1u);
    EXPECT_EQ(r.report.warnings, (std::vector<std::string>{"skipped 2 PLY header lines that start with no PLY keyword "
                                                           "(first: line 3, 'Created by Blender')"}));
}

TEST(PlyReader, FacesOfFewerThanThreeCornersAreSkippedWithAWarning) {
    const auto r = readString("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                              "property float z\nelement face 3\nproperty list uchar int vertex_indices\nend_header\n"
                              "0 0 0\n1 0 0\n0 1 0\n2 0 1\n3 0 1 2\n0\n",
                              Format::Ply);
    EXPECT_EQ(r.mesh.triangles, (std::vector<Triangle>{{0, 1, 2}}));
    EXPECT_EQ(r.report.warnings,
              (std::vector<std::string>{
                  "skipped 2 faces with fewer than three corners (points or line segments): solidkit reads surfaces"}));
}

// A binary body that ends early says how many bytes are missing, not what the
// misaligned bytes decode to (pond.0.ply of assimp's test models, 69 bytes short,
// read as "vertex 714 has a NaN coordinate").
TEST(PlyReader, TruncatedBinaryBodySaysHowManyBytesAreMissing) {
    // Rows of 3 floats and a uchar: 13 bytes; 4 rows are 52 bytes.
    const std::string head = "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\n"
                             "property float y\nproperty float z\nproperty uchar red\nend_header\n";
    expectError([&] { readString(head + std::string(47, '\0'), Format::Ply, "cut.ply"); }, Errc::InvalidInput,
                "cut.ply: header declares more than the file holds: the file ends after " +
                    std::to_string(head.size() + 47) + " bytes, 5 bytes short of the " + std::to_string(head.size()) +
                    " + 4 × 13 it declares; the file is truncated");
    // Lists: two triangles of a uchar count and three uint indices, 13 bytes
    // each; the second has 7 of them: 2 bytes of its second index and all of its
    // third are missing.
    std::string bin = "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty uchar x\nproperty uchar y\n"
                      "property uchar z\nelement face 2\nproperty list uchar uint vertex_indices\nend_header\n";
    bin += std::string("\0\0\0\1\0\0\0\1\0", 9);
    bin += std::string("\3\0\0\0\0\0\0\0\1\0\0\0\2", 13);
    bin += std::string("\3\0\0\0\2\0\0", 7);
    expectError([&] { readString(bin, Format::Ply, "lists.ply"); }, Errc::InvalidInput,
                "lists.ply: ends after " + std::to_string(bin.size()) +
                    " bytes, inside face 1 of 2: at least 6 bytes short of what its header declares; the file is "
                    "truncated");
}

TEST(PlyReader, ListLengthThatIsNotACountIsNamed) {
    // The header declares a list the rows do not have (assimp's issue623.ply).
    expectError([] { readString("ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                                "property float z\nproperty list uchar uint vertex_indices\nend_header\n"
                                "0 0 0\n1.5 0 0 0 0 0\n", Format::Ply, "l.ply"); },
                Errc::InvalidInput,
                "l.ply: vertex 0: list 'vertex_indices' has length 1.5, not a count; the body does not match the header");
}

TEST(PlyReader, BytesAfterTheLastElementAreReported) {
    std::string bin = "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty uchar x\nproperty uchar y\n"
                      "property uchar z\nend_header\n";
    bin += std::string("\1\2\3junk", 7);
    const auto r = readString(bin, Format::Ply);
    EXPECT_EQ(r.mesh.positions, (std::vector<Vec3>{{1, 2, 3}}));
    EXPECT_EQ(r.report.warnings,
              (std::vector<std::string>{"4 bytes after the last element its header declares were ignored"}));
    // Blank lines after an ASCII body are no data.
    EXPECT_TRUE(readString("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                           "property float z\nend_header\n1 2 3\n\n\r\n",
                           Format::Ply)
                    .report.warnings.empty());
}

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
        auto putBytes = [&](auto v) { put(bin, v, big); };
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

// Binary records in the machine's byte order are read in bulk, the other
// order value by value: the same mesh, and the same error at the same record,
// from either (the bulk path hands a record that breaks a rule to the other).
TEST(PlyReader, BothByteOrdersReadTheSameMeshAndTheSameErrors) {
    // A 20 x 20 grid of float32 vertices, two triangles a cell (uchar count, int indices).
    const auto file = [](bool big, int bad_face, int nan_vertex, bool cut) {
        std::string bin = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                          " 1.0\nelement vertex 400\nproperty float x\nproperty float y\nproperty float z\n"
                          "element face 722\nproperty list uchar int vertex_indices\nend_header\n";
        auto putBytes = [&](auto v) { put(bin, v, big); };
        for (int v = 0; v < 400; ++v) {
            putBytes(v == nan_vertex ? std::numeric_limits<float>::quiet_NaN() : static_cast<float>(v % 20) * 0.25f);
            putBytes(static_cast<float>(v / 20) * 0.5f);
            putBytes(static_cast<float>(v % 7) * 0.125f);
        }
        for (int f = 0, row = 0; row < 19; ++row)
            for (int col = 0; col < 19; ++col)
                for (int half = 0; half < 2; ++half, ++f) {
                    const int a = row * 20 + col;
                    const std::array<int32_t, 3> t = half == 0 ? std::array<int32_t, 3>{a, a + 1, a + 21}
                                                               : std::array<int32_t, 3>{a, a + 21, a + 20};
                    putBytes(uint8_t{3});
                    for (int k = 0; k < 3; ++k) putBytes(f == bad_face && k == 1 ? int32_t{-2} : t[static_cast<size_t>(k)]);
                }
        if (cut) bin.resize(bin.size() - 5);
        return bin;
    };
    const auto little = readString(file(false, -1, -1, false), Format::Ply);
    const auto big = readString(file(true, -1, -1, false), Format::Ply);
    ASSERT_EQ(little.mesh.triangles.size(), 722u);
    EXPECT_EQ(little.mesh.positions, big.mesh.positions);
    EXPECT_EQ(little.mesh.triangles, big.mesh.triangles);
    EXPECT_EQ(little.mesh.triangles[423], (Triangle{11 * 20 + 2, 11 * 20 + 2 + 21, 11 * 20 + 2 + 20}));
    EXPECT_EQ(little.mesh.positions[37], (Vec3{17 * 0.25, 1 * 0.5, 2 * 0.125}));
    for (const bool order : {false, true}) {
        expectError([&] { readString(file(order, 500, -1, false), Format::Ply, "g.ply"); }, Errc::InvalidInput,
                    "g.ply: face 500 indexes vertex -2 but the file has 400; fix the index");
        expectError([&] { readString(file(order, -1, 123, false), Format::Ply, "g.ply"); }, Errc::InvalidInput,
                    "g.ply: vertex 123 has a NaN or infinite coordinate");
        expectError([&] { readString(file(order, -1, -1, true), Format::Ply, "g.ply"); }, Errc::InvalidInput,
                    "inside face 721 of 722: at least 5 bytes short of what its header declares; the file is truncated");
    }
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
    // 3 rows of 3 doubles (72 bytes) and a face of at least its uchar count: 73 bytes, 40 there.
    expectError([&] { readString(head + std::string(40, '\0'), Format::Ply, "cut.ply"); }, Errc::InvalidInput,
                "cut.ply: header declares more than the file holds: the file ends after " +
                    std::to_string(head.size() + 40) + " bytes, at least 33 bytes short of the " +
                    std::to_string(head.size()) + " + 3 × 24 + 1 × 1 it declares (every list empty); the file is "
                    "truncated");
    expectError([] { readString("ply\nformat ascii 1.0\nelement vertex 1\n", Format::Ply); }, Errc::InvalidInput,
                "no 'end_header'");
    expectError([] { readString("ply\nformat ascii 1.0\nelement vertex 99999999999\nproperty float x\nproperty float y\n"
                                "property float z\nend_header\n0 0 0\n", Format::Ply); },
                Errc::InvalidInput, "has 99999999999 vertices, more than the 2147483647");
    expectError([] { readString("ply\nformat ascii 1.0\nelement vertex 9999\nproperty float x\nproperty float y\n"
                                "property float z\nend_header\n0 0 0\n", Format::Ply); },
                Errc::InvalidInput, "need at least 59993 bytes of text (a digit and a separator a value), and 6 follow");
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

// A truncated binary STL whose header starts with "solid" is binary, not ASCII:
// its first bytes are not text.
TEST(StlReader, TruncatedOrPaddedBinarySaysWhatTheHeaderDeclares) {
    std::string cut = binaryStl({{0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 0, 0, 1, 0, 0, 0, 1, 0}}, "solid but binary");
    cut.resize(cut.size() - 30);
    expectError([&] { readString(cut, Format::Stl, "cut.stl"); }, Errc::InvalidInput,
                "cut.stl: ends after 154 bytes, 30 bytes short of the 84 + 50 × 2 its header declares; the file is "
                "truncated");
    std::string padded = binaryStl({{0, 0, 0, 1, 0, 0, 0, 1, 0}});
    padded += std::string(1000, '\0');
    expectError([&] { readString(padded, Format::Stl, "pad.stl"); }, Errc::InvalidInput,
                "pad.stl: has 1134 bytes, but its header declares 1 triangle: 84 + 50 × 1 = 134 bytes; the file "
                "is corrupt or not a binary STL");
}

TEST(StlReader, Errors) {
    std::string cut = binaryStl({{0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 0, 0, 1, 0, 0, 0, 1, 0}});
    cut.resize(cut.size() - 7);
    expectError([&] { readString(cut, Format::Stl, "cut.stl"); }, Errc::InvalidInput,
                "cut.stl: ends after 177 bytes, 7 bytes short of the 84 + 50 × 2 its header declares; the file is "
                "truncated");
    expectError([] { readString("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n", Format::Stl); },
                Errc::InvalidInput, "ends inside a facet");
    expectError([] { readString("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 nan\n", Format::Stl); },
                Errc::InvalidInput, "line 5");
    expectError([] { readString("hello", Format::Stl); }, Errc::InvalidInput, "too short");
}

}  // namespace
}  // namespace solidkit
