// Polygon-face writers (PolygonMesh): OBJ, OFF and PLY keep the faces as
// polygons, and solidkit's readers, which triangulate, see every face again.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "io_test_util.h"

namespace solidkit {
namespace {

namespace fs = std::filesystem;
using io::Format;
using test::expectError;

void addFace(PolygonMesh& m, std::initializer_list<uint32_t> corners) {
    const std::vector<uint32_t> face(corners);
    m.addFace(face);
}

// Unit cube, six outward quads, with coordinates that float32 would round (1e-70,
// inside the range solidkit reads back, needs all its digits too).
PolygonMesh cube() {
    PolygonMesh m;
    for (int i = 0; i < 8; ++i)
        m.positions.push_back({(i & 1) ? 1000000.1234567891 : 0.1, (i & 2) ? 1.0 : 0.0, (i & 4) ? 1.0 : -1e-70});
    addFace(m, {0, 2, 3, 1});
    addFace(m, {4, 5, 7, 6});
    addFace(m, {0, 1, 5, 4});
    addFace(m, {2, 6, 7, 3});
    addFace(m, {0, 4, 6, 2});
    addFace(m, {1, 3, 7, 5});
    return m;
}

// Regular pentagonal prism: two pentagons and five quads, on top of the cube's
// vertices so that faces index past vertex 0.
PolygonMesh cubeAndPrism() {
    PolygonMesh m = cube();
    const auto base = static_cast<uint32_t>(m.positions.size());
    for (int k = 0; k < 2; ++k)
        for (int j = 0; j < 5; ++j) {
            const double phi = 2 * std::numbers::pi * j / 5;
            m.positions.push_back({5 + std::cos(phi), std::sin(phi), 2.0 * k});
        }
    auto at = [base](int k, int j) { return base + static_cast<uint32_t>(5 * k + (j % 5)); };
    addFace(m, {at(0, 0), at(0, 4), at(0, 3), at(0, 2), at(0, 1)});  // bottom, facing -z
    addFace(m, {at(1, 0), at(1, 1), at(1, 2), at(1, 3), at(1, 4)});  // top
    for (int j = 0; j < 5; ++j) addFace(m, {at(0, j), at(0, j + 1), at(1, j + 1), at(1, j)});
    return m;
}

io::WriteOptions options(bool binary) {
    io::WriteOptions o;
    o.binary = binary;
    return o;
}

// Read back: positions exact, one polygon per face, and each convex face fanned
// from its first corner, so winding and corner order are checked too.
void expectSameFaces(const PolygonMesh& expected, const io::ReadResult& back, const std::string& what) {
    EXPECT_EQ(back.mesh.positions, expected.positions) << what;
    EXPECT_EQ(back.report.polygons, expected.faceCount()) << what;
    std::vector<Triangle> fans;
    for (size_t f = 0; f < expected.faceCount(); ++f) {
        const auto face = expected.face(f);
        for (size_t i = 1; i + 1 < face.size(); ++i) fans.push_back({face[0], face[i], face[i + 1]});
    }
    EXPECT_EQ(back.mesh.triangles.size(), expected.corners.size() - 2 * expected.faceCount()) << what;
    EXPECT_EQ(back.mesh.triangles, fans) << what;
    EXPECT_EQ(back.report.nonconvex_polygons, 0u) << what;
}

TEST(PolygonWriter, ObjOffPlyKeepEveryFace) {
    const PolygonMesh m = cubeAndPrism();
    ASSERT_EQ(m.faceCount(), 13u);
    for (Format f : {Format::Obj, Format::Off, Format::Ply})
        for (bool binary : {false, true}) {
            if (f != Format::Ply && binary) continue;
            const std::string what = std::string(io::formatName(f)) + (binary ? " binary" : " ascii");
            io::WriteReport report;
            const std::string bytes = io::encodePolygonMesh(m, f, options(binary), report);
            EXPECT_EQ(report.format, f) << what;
            EXPECT_EQ(report.encoding, binary ? "binary_little_endian" : "ascii") << what;
            EXPECT_TRUE(report.dropped.empty()) << what;
            const io::ReadResult back = io::readMeshFromMemory(bytes, f, what);
            expectSameFaces(m, back, what);
            EXPECT_EQ(back.report.polygons_triangulated, 13u) << what;
        }
}

TEST(PolygonWriter, TextLayouts) {
    PolygonMesh quad;
    quad.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    addFace(quad, {0, 1, 2, 3});
    io::WriteReport r;
    EXPECT_EQ(io::encodePolygonMesh(quad, Format::Obj, {}, r),
              "# solidkit\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n");
    EXPECT_EQ(io::encodePolygonMesh(quad, Format::Off, {}, r), "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n");
    const std::string ply = io::encodePolygonMesh(quad, Format::Ply, options(false), r);
    EXPECT_NE(ply.find("element face 1\nproperty list uchar uint vertex_indices\nend_header\n"), std::string::npos) << ply;
    EXPECT_EQ(ply.substr(ply.size() - 10), "4 0 1 2 3\n");
}

TEST(PolygonWriter, PlyCountIsUintBeyond255Corners) {
    // A hull's cap on a dense circle: one face of 300 corners.
    PolygonMesh disc;
    std::vector<uint32_t> face;
    for (uint32_t j = 0; j < 300; ++j) {
        const double phi = 2 * std::numbers::pi * j / 300;
        disc.positions.push_back({std::cos(phi), std::sin(phi), 0.5});
        face.push_back(j);
    }
    disc.addFace(face);
    for (bool binary : {false, true}) {
        io::WriteReport report;
        const std::string bytes = io::encodePolygonMesh(disc, Format::Ply, options(binary), report);
        EXPECT_NE(bytes.find("property list uint uint vertex_indices\n"), std::string::npos);
        expectSameFaces(disc, io::readMeshFromMemory(bytes, Format::Ply, "disc.ply"), binary ? "binary" : "ascii");
    }
    // 255 corners still fit a uchar.
    disc.corners.resize(255);
    disc.face_offsets = {0, 255};
    io::WriteReport report;
    EXPECT_NE(io::encodePolygonMesh(disc, Format::Ply, {}, report).find("property list uchar uint"), std::string::npos);
}

TEST(PolygonWriter, XyzWritesThePositions) {
    const PolygonMesh m = cube();
    io::WriteReport report;
    const std::string bytes = io::encodePolygonMesh(m, Format::Xyz, {}, report);
    EXPECT_EQ(report.dropped, std::vector<std::string>{"faces"});
    EXPECT_EQ(io::readMeshFromMemory(bytes, Format::Xyz, "c.xyz").mesh.positions, m.positions);
}

TEST(PolygonWriter, TriangleOnlyFormatsRefuse) {
    const PolygonMesh m = cube();
    for (Format f : {Format::Stl, Format::Gltf, Format::Glb})
        for (bool binary : {false, true}) {
            io::WriteReport report;
            expectError([&] { io::encodePolygonMesh(m, f, options(binary), report); }, Errc::Usage,
                        "holds triangles only; write OBJ, OFF or PLY for polygon faces");
        }
    const fs::path dir = test::makeTempDir();
    const std::string path = (dir / "hull.stl").string();
    expectError([&] { io::writePolygonMesh(m, path); }, Errc::Usage, path + ": STL holds triangles only");
    expectError([&] { io::writePolygonMesh(m, (dir / "hull.gltf").string()); }, Errc::Usage, "glTF holds triangles only");
    EXPECT_TRUE(fs::is_empty(dir));  // nothing written, not even a temporary
    fs::remove_all(dir);
}

// A polygon mesh without vertices is nothing to write, in every format, and no
// file is created; with vertices and no faces, OBJ, OFF, PLY and XYZ write the
// points and read them back.
TEST(PolygonWriter, NothingToWriteIsAGeometryErrorInEveryFormat) {
    const PolygonMesh empty;
    const fs::path dir = test::makeTempDir();
    for (Format f : {Format::Obj, Format::Off, Format::Ply, Format::Stl, Format::Gltf, Format::Glb, Format::Xyz}) {
        io::WriteReport report;
        expectError([&] { io::encodePolygonMesh(empty, f, {}, report); }, Errc::Geometry,
                    "nothing to write: the mesh has no vertices");
        const std::string path = (dir / ("hull." + std::string(io::formatName(f)))).string();
        expectError([&] { io::writePolygonMesh(empty, path); }, Errc::Geometry,
                    path + ": nothing to write: the mesh has no vertices");
    }
    EXPECT_TRUE(fs::is_empty(dir));
    PolygonMesh points;
    points.positions = {{0, 0, 0}, {1, 0.5, 0}};
    for (Format f : {Format::Obj, Format::Off, Format::Ply, Format::Xyz})
        for (bool binary : {false, true}) {
            io::WriteReport report;
            const std::string bytes = io::encodePolygonMesh(points, f, options(binary), report);
            const io::ReadResult back = io::readMeshFromMemory(bytes, f, "points");
            EXPECT_EQ(back.mesh.positions, points.positions) << io::formatName(f);
            EXPECT_TRUE(back.mesh.triangles.empty()) << io::formatName(f);
        }
    fs::remove_all(dir);
}

TEST(PolygonWriter, WritesFilesAtomicallyWithTheFormatFromTheName) {
    const PolygonMesh m = cubeAndPrism();
    const fs::path dir = test::makeTempDir();
    for (const char* name : {"hull.obj", "hull.off", "hull.ply", "HULL.PLY"}) {
        const std::string path = (dir / name).string();
        const io::WriteReport report = io::writePolygonMesh(m, path);
        EXPECT_EQ(report.encoding, report.format == Format::Ply ? "binary_little_endian" : "ascii") << name;
        expectSameFaces(m, io::readMesh(path), name);
    }
    io::WriteOptions as_off;
    as_off.format = Format::Off;
    const std::string noext = (dir / "hull").string();
    EXPECT_EQ(io::writePolygonMesh(m, noext, as_off).format, Format::Off);
    std::ifstream in(noext);
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_EQ(text.str().rfind("OFF\n18 13 0\n", 0), 0u);
    expectError([&] { io::writePolygonMesh(m, (dir / "hull.txt").string()); }, Errc::Usage,
                "cannot tell the output format from the name");
    expectError([&] { io::writePolygonMesh(m, "-"); }, Errc::Usage, "-: cannot tell the output format");
    expectError([&] { io::writePolygonMesh(m, (dir / "missing" / "hull.obj").string()); }, Errc::OutputFailed,
                "does not exist");
    fs::remove_all(dir);
}

TEST(PolygonWriter, OutputIsDeterministic) {
    const PolygonMesh m = cubeAndPrism();
    for (Format f : {Format::Obj, Format::Off, Format::Ply, Format::Xyz}) {
        io::WriteReport r1, r2;
        EXPECT_EQ(io::encodePolygonMesh(m, f, {}, r1), io::encodePolygonMesh(m, f, {}, r2)) << io::formatName(f);
    }
}

TEST(PolygonWriterDeathTest, FaceWithFewerThanThreeCornersIsAPrecondition) {
    PolygonMesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}};
    addFace(m, {0, 1});
    io::WriteReport report;
    // The assert is on in debug and sanitizer builds; with NDEBUG the call just runs.
    EXPECT_DEBUG_DEATH(io::encodePolygonMesh(m, Format::Obj, {}, report), "size\\(\\) >= 3");
}

}  // namespace
}  // namespace solidkit
