// Round trips through every pair of formats: write as A, read, write as B, read;
// triangles must come back with the same corner positions, in the same order.
#include <gtest/gtest.h>

#include "io_test_util.h"

namespace solidkit {
namespace {

using io::Format;

constexpr Format kAll[] = {Format::Obj, Format::Off, Format::Ply, Format::Stl, Format::Gltf, Format::Glb};

bool holdsDoubles(Format f, bool binary) {
    return f == Format::Obj || f == Format::Off || f == Format::Ply || (f == Format::Stl && !binary);
}

// Two parts, a quad's worth of triangles each; coordinates given by `coord`.
Mesh sample(double (*coord)(int)) {
    Mesh m;
    for (int i = 0; i < 8; ++i) m.positions.push_back({coord(i), coord(i + 8), coord(i + 16)});
    m.triangles = {{0, 1, 2}, {0, 2, 3}, {4, 5, 6}, {4, 6, 7}, {1, 5, 6}};
    m.parts = {{"left"}, {"right"}};
    m.triangle_parts = {0, 0, 1, 1, 1};
    return m;
}

double floatCoord(int i) { return 0.25 * i - 1.5 + (i % 3) * 1024.0; }
double doubleCoord(int i) { return 1000000.1234567891 * (i % 4) + 0.1 * i - 1e-7 * i * i; }

void expectSameTriangles(const Mesh& expected, const Mesh& actual, double tol, const std::string& what) {
    ASSERT_EQ(actual.triangles.size(), expected.triangles.size()) << what;
    for (size_t t = 0; t < expected.triangles.size(); ++t)
        for (int k = 0; k < 3; ++k) {
            const Vec3 a = expected.positions[expected.triangles[t][k]], b = actual.positions[actual.triangles[t][k]];
            if (tol == 0)
                ASSERT_EQ(a, b) << what << ", triangle " << t << " corner " << k;
            else
                ASSERT_LE(length(a - b), tol * std::max(1.0, length(a))) << what << ", triangle " << t;
        }
}

Mesh through(const Mesh& mesh, Format format, bool binary) {
    io::WriteOptions options;
    options.binary = binary;
    io::WriteReport report;
    const std::string bytes = io::encodeMesh(mesh, format, options, report);
    return io::readMeshFromMemory(bytes, format, "roundtrip").mesh;
}

TEST(RoundTrip, EveryPairOfFormatsKeepsTriangles) {
    const Mesh exact = sample(floatCoord);  // float32-representable: every format is exact
    const Mesh precise = sample(doubleCoord);
    for (Format a : kAll)
        for (Format b : kAll)
            for (bool binary : {true, false}) {
                const std::string what = std::string(io::formatName(a)) + " -> " + std::string(io::formatName(b)) +
                                         (binary ? " (binary)" : " (ascii)");
                expectSameTriangles(exact, through(through(exact, a, binary), b, binary), 0.0, what);
                const bool lossless = holdsDoubles(a, binary) && holdsDoubles(b, binary);
                expectSameTriangles(precise, through(through(precise, a, binary), b, binary), lossless ? 0.0 : 1e-7,
                                    what + " doubles");
            }
}

TEST(RoundTrip, PartsSurviveObjAsciiStlAndGltf) {
    const Mesh m = sample(floatCoord);
    for (Format f : {Format::Obj, Format::Gltf, Format::Glb}) {
        const Mesh back = through(m, f, true);
        ASSERT_EQ(back.parts.size(), 2u) << io::formatName(f);
        EXPECT_EQ(back.parts[1].name, "right") << io::formatName(f);
        EXPECT_EQ(back.triangle_parts, m.triangle_parts) << io::formatName(f);
    }
    const Mesh stl = through(m, Format::Stl, false);
    ASSERT_EQ(stl.parts.size(), 2u);
    EXPECT_EQ(stl.parts[0].name, "left");
}

TEST(RoundTrip, UvsAndNormalsSurviveObjPlyAndGltf) {
    Mesh m = sample(floatCoord);
    m.parts.clear();
    m.triangle_parts.clear();
    for (int i = 0; i < 8; ++i) {
        m.uvs.push_back({0.125 * i, 1.0 - 0.0625 * i});
        m.normals.push_back(normalized(Vec3{1.0, double(i), 2.0}));
    }
    for (Format f : {Format::Obj, Format::Ply, Format::Gltf, Format::Glb}) {
        const Mesh back = through(m, f, true);
        ASSERT_EQ(back.uvs.size(), back.positions.size()) << io::formatName(f);
        ASSERT_EQ(back.normals.size(), back.positions.size()) << io::formatName(f);
        for (size_t t = 0; t < m.triangles.size(); ++t)
            for (int k = 0; k < 3; ++k) {
                const uint32_t a = m.triangles[t][k], b = back.triangles[t][k];
                EXPECT_NEAR(back.uvs[b][0], m.uvs[a][0], 1e-7) << io::formatName(f);
                EXPECT_NEAR(back.uvs[b][1], m.uvs[a][1], 1e-7) << io::formatName(f);
                EXPECT_NEAR(length(back.normals[b] - m.normals[a]), 0.0, 1e-6) << io::formatName(f);
            }
    }
}

TEST(RoundTrip, PointCloudSurvivesFormatsThatHoldPoints) {
    Mesh cloud;
    for (int i = 0; i < 5; ++i) cloud.positions.push_back({0.5 * i, -1.0 * i, 3.0});
    for (Format f : {Format::Obj, Format::Off, Format::Ply, Format::Xyz}) {
        const Mesh back = through(cloud, f, true);
        EXPECT_EQ(back.positions, cloud.positions) << io::formatName(f);
        EXPECT_TRUE(back.triangles.empty());
    }
}

// Whatever solidkit writes, solidkit reads back (docs/convert.md, "What every
// writer refuses"). A mesh without vertices (a glTF of lines only, an empty scene) is
// nothing to write in any format; a mesh of points alone is written by every
// format that holds points and read back as the same points, and refused by STL.
// Both refusals come before any file exists. Today an empty mesh is written as a
// glTF with "scenes":[null] and an empty XYZ, which solidkit refuses to read, and
// a point cloud as an STL of no triangles, which reads back as nothing.
TEST(RoundTrip, EveryFormatReadsBackWhatItWritesOrRefuses) {
    const Mesh empty;
    Mesh points;
    points.positions = {{0.5, -1, 3}, {1, 2, 0.25}, {-4, 0, 8}};
    constexpr Format kEvery[] = {Format::Obj, Format::Off, Format::Ply, Format::Stl,
                                 Format::Gltf, Format::Glb, Format::Xyz};
    const std::filesystem::path dir = test::makeTempDir();
    for (Format f : kEvery)
        for (bool binary : {true, false}) {
            const std::string what = std::string(io::formatName(f)) + (binary ? " (binary)" : " (ascii)");
            io::WriteOptions options;
            options.binary = binary;
            io::WriteReport report;
            test::expectError([&] { io::encodeMesh(empty, f, options, report); }, Errc::Geometry,
                              "output: nothing to write: the mesh has no vertices; give an input that holds "
                              "triangles or points");
            const std::string path = (dir / ("out." + std::string(io::formatName(f)))).string();
            test::expectError([&] { io::writeMesh(empty, path, options); }, Errc::Geometry,
                              path + ": nothing to write: the mesh has no vertices");
            if (f == Format::Stl) {
                test::expectError([&] { io::writeMesh(points, path, options); }, Errc::Geometry,
                                  path + ": nothing to write: the mesh has no triangles and STL holds triangles only; "
                                         "write OBJ, OFF, PLY, glTF or XYZ for points");
                continue;
            }
            io::writeMesh(points, path, options);
            const io::ReadResult back = io::readMesh(path);
            EXPECT_EQ(back.mesh.positions, points.positions) << what;
            EXPECT_TRUE(back.mesh.triangles.empty()) << what;
            std::filesystem::remove(path);
        }
    EXPECT_TRUE(std::filesystem::is_empty(dir));  // no refused output left a file, not even a temporary
    std::filesystem::remove_all(dir);
}

TEST(RoundTrip, OutputIsDeterministic) {
    const Mesh m = sample(doubleCoord);
    for (Format f : kAll) {
        io::WriteReport r1, r2;
        EXPECT_EQ(io::encodeMesh(m, f, {}, r1), io::encodeMesh(m, f, {}, r2)) << io::formatName(f);
    }
}

TEST(RoundTrip, TextFormatsAreTheSameBytesOnAnyThreadCount) {
    // More vertices than one encoding block (16384), with UVs and normals:
    // the blocks encoded on 1, 2 and 3 threads are appended in one order, and
    // the file reads back exactly.
    Mesh m;
    const int n = 50000;
    for (int i = 0; i < n; ++i) {
        m.positions.push_back({doubleCoord(i), 0.001 * i, -1e-9 * i * i});
        m.uvs.push_back({1.0 / (i + 1), 0.5});
        m.normals.push_back(normalized(Vec3{1, 0.001 * i, 1}));
    }
    for (uint32_t i = 0; i + 2 < static_cast<uint32_t>(n); i += 3) m.triangles.push_back({i, i + 1, i + 2});
    for (Format f : {Format::Obj, Format::Off, Format::Xyz}) {
        std::string first;
        for (int threads : {1, 2, 3}) {
            io::WriteOptions options;
            options.threads = threads;
            io::WriteReport report;
            const std::string bytes = io::encodeMesh(m, f, options, report);
            if (threads == 1) {
                first = bytes;
                const Mesh back = io::readMeshFromMemory(bytes, f, "threads").mesh;
                ASSERT_EQ(back.positions.size(), m.positions.size()) << io::formatName(f);
                EXPECT_EQ(back.positions, m.positions) << io::formatName(f);
                if (f == Format::Obj) {
                    EXPECT_EQ(back.normals.size(), m.normals.size());
                }
            }
            EXPECT_EQ(bytes, first) << io::formatName(f) << " on " << threads << " threads";
        }
    }
}

TEST(RoundTrip, Float32FormatsWarnOnlyWhenTheyRound) {
    io::WriteReport exact_report, rounded_report;
    io::encodeMesh(sample(floatCoord), Format::Stl, {}, exact_report);
    io::encodeMesh(sample(doubleCoord), Format::Stl, {}, rounded_report);
    EXPECT_TRUE(exact_report.warnings.empty());
    ASSERT_EQ(rounded_report.warnings.size(), 1u);
    EXPECT_NE(rounded_report.warnings[0].find("float32"), std::string::npos);
}

}  // namespace
}  // namespace solidkit
