// OBJ reader: precision, every face kept, polygons, attributes, parts, errors.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <unistd.h>

#include <charconv>
#include <filesystem>
#include <fstream>
#include <optional>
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

// A text that uses everything the reader knows, over a few hundred lines:
// relative and absolute indices of all three lists, polygons, seams, parts
// named before faces and before nothing, short faces, comments, CRLF, blank
// lines, unknown and skipped statements.
std::string everyStatement() {
    std::string s = "# every statement\r\nmtllib m.mtl\n\n";
    for (int block = 0; block < 12; ++block) {
        const int b = block * 8;  // vertices before this block
        for (int i = 0; i < 8; ++i)
            s += "v " + std::to_string(block * 1.25 + i * 0.1) + " " + std::to_string(i % 3) + ".0625 " +
                 std::to_string(-i) + "e-3\n";
        s += "vt 0." + std::to_string(block) + " 0.5\nvt 0.25 0." + std::to_string(block) + "\nvn 0 0 1\n";
        if (block % 3 == 0) s += "o part" + std::to_string(block % 2) + "\n";
        if (block % 4 == 1) s += "g\n";
        if (block == 5) s += "o named_but_empty\n";
        s += "usemtl a\ns 1\n   \t\n";
        s += "f " + std::to_string(b + 1) + " " + std::to_string(b + 2) + " " + std::to_string(b + 3) + "\n";
        s += "f -8 -7 -5 -6\n";  // a quad, relative
        s += "f " + std::to_string(b + 5) + "/1 " + std::to_string(b + 6) + "/-1 " + std::to_string(b + 7) + "/2/1\r\n";
        s += "f -3//-1 -2//1 -1//-1\n";
        s += "f 1 2\nf 3\nf\nl 1 2 3\np 4\nvp 0.5\nfrobnicate 3\n";
        if (block > 0) s += "f " + std::to_string(b) + " " + std::to_string(b + 1) + " -1 -3 -5\n";  // a pentagon across blocks
    }
    return s;
}

void expectSameRead(const io::ReadResult& a, const io::ReadResult& b, const std::string& what) {
    EXPECT_EQ(a.mesh.positions, b.mesh.positions) << what;
    EXPECT_EQ(a.mesh.triangles, b.mesh.triangles) << what;
    EXPECT_EQ(a.mesh.uvs, b.mesh.uvs) << what;
    EXPECT_EQ(a.mesh.normals, b.mesh.normals) << what;
    EXPECT_EQ(a.mesh.triangle_parts, b.mesh.triangle_parts) << what;
    ASSERT_EQ(a.mesh.parts.size(), b.mesh.parts.size()) << what;
    for (size_t i = 0; i < a.mesh.parts.size(); ++i) EXPECT_EQ(a.mesh.parts[i].name, b.mesh.parts[i].name) << what;
    EXPECT_EQ(a.report.warnings, b.report.warnings) << what;
    EXPECT_EQ(a.report.file_vertices, b.report.file_vertices) << what;
    EXPECT_EQ(a.report.polygons, b.report.polygons) << what;
    EXPECT_EQ(a.report.polygons_triangulated, b.report.polygons_triangulated) << what;
    EXPECT_EQ(a.report.seam_vertices, b.report.seam_vertices) << what;
}

// The message of the error reading `text` in ranges of `range_bytes`, or "" when none.
std::string errorOf(const std::string& text, size_t range_bytes, int threads) {
    try {
        io::detail::readObj(text, "cut.obj", {threads, range_bytes});
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

// `text` as a file, read by readObjFile with `split` (its size as given, or
// the file's); the error's message for an error.
struct FileRead {
    std::optional<io::ReadResult> read;
    std::string error;
};
FileRead readAsFile(const std::string& text, const io::detail::TextSplit& split, std::optional<uint64_t> size = {}) {
    const std::filesystem::path path = test::makeTempDir() / "cut.obj";
    std::ofstream(path, std::ios::binary) << text;
    const int fd = ::open(path.c_str(), O_RDONLY);
    EXPECT_GE(fd, 0);
    FileRead out;
    try {
        out.read = io::detail::readObjFile(fd, size.value_or(text.size()), "cut.obj", split);
    } catch (const Error& e) {
        out.error = e.what();
    }
    ::close(fd);
    std::filesystem::remove_all(path.parent_path());
    return out;
}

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

// Indices of 1 to 10 digits, read eight bytes at once mid-line and digit by
// digit near the text's end (fewer than 8 bytes left), with each member's
// slash after them: the index the error names is the one written.
TEST(ObjReader, IndicesOfAnyLengthReadAsWritten) {
    std::string index = "1";
    for (int digits = 1; digits <= 10; ++digits, index += static_cast<char>('0' + digits % 10)) {
        if (std::stoll(index) > 2147483647) break;
        for (const std::string& corners : {"1 2 " + index + " 3", "1/1 2/1 " + index + "/1", "1//1 2//1 " + index + "//1 3//1"})
        for (const char* after : {"", "\n", "\n# a line after it, so that eight bytes are left past the face\n"}) {
            const std::string face = "f " + corners + after;
            const std::string text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n" + face;
            const std::string message = std::stoll(index) <= 3 ? "" : "face indexes vertex " + index + " but the file defines 3";
            if (message.empty()) {
                EXPECT_NO_THROW(readString(text, Format::Obj)) << face;
            } else {
                expectError([&] { readString(text, Format::Obj, "bad.obj"); }, Errc::InvalidInput, "line 6: " + message);
            }
        }
    }
    expectError([] { readString("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 2147483648 3\n", Format::Obj); }, Errc::InvalidInput,
                "face has '2147483648', not an index (or one past 2^31)");
}

// The read's last check (validateRead: every coordinate within the range
// solidkit computes exactly) runs on every thread and names the first vertex.
TEST(ObjReader, TheFirstVertexOutsideTheRangeIsNamedOnAnyThreadCount) {
    std::string text;
    for (int i = 0; i < 150000; ++i)
        text += i == 99999 ? "v 0 1e200 0\n" : i == 140000 ? "v 1e-90 0 0\n" : "v 0.5 0.25 " + std::to_string(i) + "\n";
    for (const int threads : {1, 2, 3})
        expectError([&] { io::readMeshFromMemory(text, Format::Obj, "far.obj", {}, threads); }, Errc::InvalidInput,
                    "far.obj: vertex 100000 has coordinate 1e+200, outside the range solidkit computes exactly");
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

// Short decimals are read by their digits and one division (obj_reader.cpp);
// every one must be the double std::from_chars gives, which rounds correctly.
TEST(ObjReader, ShortDecimalsAreTheCorrectlyRoundedDouble) {
    std::string text;
    std::vector<std::string> written = test::fastPathDecimals(30000, 5, 17, false);
    while (written.size() % 3 != 0) written.push_back("1");
    for (size_t i = 0; i < written.size(); i += 3) text += "v " + written[i] + " " + written[i + 1] + " " + written[i + 2] + "\n";
    const io::ReadResult r = readString(text, Format::Obj);
    ASSERT_EQ(r.mesh.positions.size(), written.size() / 3);
    for (size_t i = 0; i < r.mesh.positions.size(); ++i)
        for (int k = 0; k < 3; ++k) {
            const std::string& n = written[3 * i + static_cast<size_t>(k)];
            double expected = 0;
            ASSERT_EQ(std::from_chars(n.data(), n.data() + n.size(), expected).ec, std::errc()) << n;
            EXPECT_EQ(r.mesh.positions[i][k], expected) << n;
        }
}

// The reader parses ranges of lines at once (readers.h, TextSplit). Cut
// anywhere, down to a range per line, it must read what one range reads.
TEST(ObjReader, CutIntoRangesAnywhereItReadsTheSame) {
    const std::string text = everyStatement();
    const io::ReadResult whole = io::detail::readObj(text, "cut.obj", {1, text.size()});
    // What the text holds, counted from how it was written: 96 vertices; per
    // block a triangle, a quad, two attribute triangles, and a pentagon after the first.
    EXPECT_EQ(whole.mesh.positions.size() - whole.report.seam_vertices, 96u);
    EXPECT_EQ(whole.report.polygons, 12u * 4 + 11);
    EXPECT_EQ(whole.mesh.triangles.size(), 12u * 5 + 11 * 3);
    EXPECT_GT(whole.report.seam_vertices, 0u);
    ASSERT_FALSE(whole.mesh.parts.empty());
    for (const size_t range : {1, 2, 7, 40, 333, 4096})
        for (const int threads : {1, 2, 3})
            expectSameRead(io::detail::readObj(text, "cut.obj", {threads, range}), whole,
                           "ranges of " + std::to_string(range) + " bytes, " + std::to_string(threads) + " threads");
}

// A file is read a block at a time into each range's buffer (readObjFile):
// whatever the block, down to a byte (every line longer than it), and the
// ranges, it reads what the text in memory reads; a byte-order mark and a
// last line without its end included.
TEST(ObjReader, ReadFromAFileInBlocksOfAnySizeItReadsTheSame) {
    for (const std::string& text : {everyStatement(), "\xEF\xBB\xBF" + everyStatement() + "f 1 2 3"}) {
        const io::ReadResult whole = io::detail::readObj(text, "cut.obj", {1, text.size()});
        for (const size_t block : {1, 2, 5, 13, 64, 4096})
            for (const size_t range : {0, 7, 333})
                for (const int threads : {1, 2}) {
                    const FileRead r = readAsFile(text, {threads, range, block});
                    const std::string what = "blocks of " + std::to_string(block) + ", ranges of " + std::to_string(range) +
                                             ", " + std::to_string(threads) + " threads";
                    ASSERT_TRUE(r.read) << what << ": " << r.error;
                    expectSameRead(*r.read, whole, what);
                }
    }
}

// A file shorter than the size it was opened with (it shrank while it was
// read) is a read error, not a mesh of what was left; UTF-16 text is refused
// from the file's first bytes as from memory.
TEST(ObjReader, AFileThatShrankOrIsUtf16IsAnErrorFromBlocksToo) {
    const std::string text = everyStatement();
    for (const size_t block : {5, 4096}) {
        const FileRead r = readAsFile(text, {2, 64, block}, text.size() + 100);
        EXPECT_EQ(r.error, "cut.obj: read error (the file changed or shrank while it was read); check the file system")
            << "blocks of " << block;
    }
    const std::string utf16("\xFF\xFEv\0 \0" "1\0", 8);
    EXPECT_EQ(readAsFile(utf16, {}).error, errorOf(utf16, utf16.size(), 1));
    EXPECT_NE(errorOf(utf16, utf16.size(), 1), "");
}

// Cut anywhere, the error is the first one in the file, with its line.
TEST(ObjReader, CutIntoRangesTheFirstErrorInTheFileIsReported) {
    const std::string good = everyStatement();
    size_t lines = 0;
    for (const char c : good) lines += c == '\n';
    const std::string at = "line " + std::to_string(lines + 1) + ": ";
    struct Case {
        std::string tail, message;
    };
    const std::vector<Case> cases = {
        {"v 1 2 x\n", "cut.obj: " + at + "vertex has 'x', not a number; fix the line"},
        {"f -1 -2 -100000\n", "cut.obj: " + at + "face's relative vertex index -100000 reaches before the first vertex; "
                                                 "only 96 are defined above this line"},
        // The relative index on that line comes before its bad token.
        {"f -100000 x\n", "cut.obj: " + at + "face's relative vertex index -100000 reaches before the first vertex"},
        // A relative index in reach, then a bad token in the same corner: the corner is never kept.
        {"f 1 2 3/-1/x\n", "cut.obj: " + at + "face has 'x', not an index"},
        {"f 1 -5000 \nv 1 2 x\n", "cut.obj: " + at + "face's relative vertex index -5000"},  // a short face's too
        {"f 1 2 999\nv 1 2 x\n", "cut.obj: line " + std::to_string(lines + 2) + ": vertex has 'x'"},
        {"f 1 2 999\n", "cut.obj: " + at + "face indexes vertex 999 but the file defines 96"},
        {std::string("\x01\x02 3\n"), "cut.obj: line " + std::to_string(lines + 1) + " is not OBJ text ('?" "?')"},
    };
    for (const Case& c : cases) {
        const std::string text = good + c.tail;
        const std::string one = errorOf(text, text.size(), 1);
        EXPECT_EQ(one.substr(0, c.message.size()), c.message) << c.tail;
        // And with more text after it, some of it bad: whatever comes first, the cut changes nothing.
        const std::string longer = text + good + "v 1 2 y\n";
        for (const size_t range : {1, 5, 64, 1000})
            for (const int threads : {1, 2}) {
                EXPECT_EQ(errorOf(text, range, threads), one) << c.tail << " in ranges of " << range;
                EXPECT_EQ(errorOf(longer, range, threads), errorOf(longer, longer.size(), 1)) << c.tail << " in ranges of " << range;
            }
        // Read from a file a block at a time, the same.
        for (const size_t block : {3, 4096}) {
            EXPECT_EQ(readAsFile(text, {2, 64, block}).error, one) << c.tail << " in blocks of " << block;
            EXPECT_EQ(readAsFile(longer, {2, 64, block}).error, errorOf(longer, longer.size(), 1)) << c.tail << " in blocks of " << block;
        }
    }
}

}  // namespace
}  // namespace solidkit
