// glTF and GLB reading and writing (src/io/gltf_*.cpp), through the public API.
//
// Documents are built here (gltf_doc.h) as JSON with an embedded base64 buffer, so
// that each test shows the exact bytes a reader sees; expected positions are worked out by
// hand from the node transforms. The corpus test checks real files against
// corpus.json, whose facts come from trimesh.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "core/base/error.h"
#include "gltf_doc.h"
#include "io/mesh_io.h"
#include "io_test_util.h"

namespace {

using nlohmann::json;
using solidkit::Errc;
using solidkit::Error;
using solidkit::Mesh;
using solidkit::Triangle;
using solidkit::Vec3;
using solidkit::io::Format;
using solidkit::io::ReadResult;

using namespace gltf_test;

Vec3 faceNormal(const Mesh& m, size_t t) {
    const Triangle& tri = m.triangles[t];
    return solidkit::cross(m.positions[tri[1]] - m.positions[tri[0]], m.positions[tri[2]] - m.positions[tri[0]]);
}

void expectNear(Vec3 actual, Vec3 expected, double tol, const std::string& what) {
    EXPECT_NEAR(actual.x, expected.x, tol) << what;
    EXPECT_NEAR(actual.y, expected.y, tol) << what;
    EXPECT_NEAR(actual.z, expected.z, tol) << what;
}

std::string encode(const Mesh& mesh, Format format, solidkit::io::WriteReport* report_out = nullptr) {
    solidkit::io::WriteReport report;
    std::string bytes = solidkit::io::encodeMesh(mesh, format, {}, report);
    if (report_out) *report_out = report;
    return bytes;
}

// A fresh folder under the system temporary directory, removed on destruction.
struct TempDir {
    TempDir() {
        std::string tmpl = (std::filesystem::temp_directory_path() / "solidkit-gltf-XXXXXX").string();
        if (::mkdtemp(tmpl.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
        path = tmpl;
    }
    ~TempDir() {
        std::error_code ec;
        std::filesystem::remove_all(path, ec);
    }
    void write(const std::string& name, const std::vector<unsigned char>& bytes) const {
        std::ofstream out(path / name, std::ios::binary);
        out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
    }
    std::filesystem::path path;
};

}  // namespace

// The smallest useful file: a data: URI buffer and one translated node.
TEST(Gltf, EmbeddedTriangleWithTranslation) {
    const ReadResult r = read(triangleDoc({{"name", "tri"}, {"translation", {1, 2, 3}}}).gltf());
    EXPECT_EQ(r.mesh.positions, (std::vector<Vec3>{{1, 2, 3}, {2, 2, 3}, {1, 3, 3}}));
    EXPECT_EQ(r.mesh.triangles, (std::vector<Triangle>{{0, 1, 2}}));
    ASSERT_EQ(r.mesh.parts.size(), 1u);
    EXPECT_EQ(r.mesh.parts[0].name, "tri");
    EXPECT_EQ(r.mesh.triangle_parts, (std::vector<uint32_t>{0}));
    EXPECT_EQ(r.report.reader, "tinygltf");
    EXPECT_EQ(r.report.encoding, "gltf_embedded");
    EXPECT_EQ(r.report.format, Format::Gltf);
    EXPECT_EQ(r.report.file_vertices, 3u);
    EXPECT_EQ(r.report.polygons, 1u);
    EXPECT_TRUE(r.report.warnings.empty());
}

// Parent T*S, child R (90 degrees about z), grandchild T: world = parent * child *
// grandchild, and within a node translation * rotation * scale. Nodes are listed
// children first, so the walk must follow `children`, not array order.
TEST(Gltf, NodeHierarchyComposesTransforms) {
    Doc d;
    const int pos = d.positions({{0, 0, 0}, {1, 0, 0}, {0, 0, 1}});
    d.mesh(json::array({json{{"attributes", {{"POSITION", pos}}}}}));
    const int grandchild = d.node({{"mesh", 0}, {"name", "leaf"}, {"translation", {1, 0, 0}}});
    const double h = std::sqrt(0.5);
    const int child = d.node({{"rotation", {0, 0, h, h}}, {"children", {grandchild}}});
    const int parent = d.node({{"translation", {10, 0, 0}}, {"scale", {2, 3, 4}}, {"children", {child}}});
    d.scene({parent});
    const ReadResult r = read(d.gltf());
    // (x, y, z) + (1, 0, 0), then (x, y) -> (-y, x), then scaled by (2, 3, 4), then + (10, 0, 0).
    ASSERT_EQ(r.mesh.positions.size(), 3u);
    expectNear(r.mesh.positions[0], {10, 3, 0}, 1e-12, "vertex 0");
    expectNear(r.mesh.positions[1], {10, 6, 0}, 1e-12, "vertex 1");
    expectNear(r.mesh.positions[2], {10, 3, 4}, 1e-12, "vertex 2");
    ASSERT_EQ(r.mesh.parts.size(), 1u);
    EXPECT_EQ(r.mesh.parts[0].name, "leaf");
}

// Within one node the order is translation * rotation * scale: scale first.
TEST(Gltf, NodeTrsScalesThenRotatesThenTranslates) {
    Doc d;
    const int pos = d.positions({{1, 0, 0}, {0, 1, 0}, {0, 0, 1}});
    d.mesh(json::array({json{{"attributes", {{"POSITION", pos}}}}}));
    const double h = std::sqrt(0.5);
    d.scene({d.node({{"mesh", 0}, {"translation", {1, 1, 1}}, {"rotation", {0, 0, h, h}}, {"scale", {2, 3, 4}}})});
    const ReadResult r = read(d.gltf());
    ASSERT_EQ(r.mesh.positions.size(), 3u);
    // Scaled by (2, 3, 4), then (x, y) -> (-y, x), then + (1, 1, 1).
    expectNear(r.mesh.positions[0], {1, 3, 1}, 1e-12, "vertex 0");
    expectNear(r.mesh.positions[1], {-2, 1, 1}, 1e-12, "vertex 1");
    expectNear(r.mesh.positions[2], {1, 1, 5}, 1e-12, "vertex 2");
}

// glTF matrices are column-major: the first four numbers are the image of x.
TEST(Gltf, MatrixNodeIsColumnMajor) {
    const ReadResult r =
        read(triangleDoc({{"matrix", {0, 1, 0, 0, -1, 0, 0, 0, 0, 0, 1, 0, 10, 20, 30, 1}}}).gltf());
    EXPECT_EQ(r.mesh.positions, (std::vector<Vec3>{{10, 20, 30}, {10, 21, 30}, {9, 20, 30}}));

    const std::string message =
        invalidInput([] { read(triangleDoc({{"matrix", {1, 0, 0, 1, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}}}).gltf()); });
    EXPECT_TRUE(contains(message, "not affine")) << message;
}

// A mirroring transform turns counter-clockwise into clockwise; the reader flips
// the triangle back (glTF: "the winding order is reversed" for a negative
// determinant), and normals go through the inverse transpose.
TEST(Gltf, NegativeScaleFlipsWinding) {
    Doc d;
    const int pos = d.positions(kTriangle);
    const int nrm = d.floats({0, 0, 1, 1, 0, 0, 0, 0, 1}, "VEC3", 3);
    const int idx = d.indices(std::vector<uint16_t>{0, 1, 2}, kUShort);
    d.mesh(json::array({json{{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}}}, {"indices", idx}}}));
    d.scene({d.node({{"mesh", 0}, {"scale", {-1, 1, 1}}})});
    const ReadResult r = read(d.gltf());
    EXPECT_EQ(r.mesh.positions, (std::vector<Vec3>{{0, 0, 0}, {-1, 0, 0}, {0, 1, 0}}));
    EXPECT_EQ(r.mesh.triangles, (std::vector<Triangle>{{0, 2, 1}}));
    EXPECT_GT(faceNormal(r.mesh, 0).z, 0.0);
    ASSERT_EQ(r.mesh.normals.size(), 3u);
    EXPECT_EQ(r.mesh.normals[0], (Vec3{0, 0, 1}));
    EXPECT_EQ(r.mesh.normals[1], (Vec3{-1, 0, 0}));
}

TEST(Gltf, IndexComponentTypes) {
    const std::vector<Vec3> quad = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    const std::vector<Triangle> expected = {{0, 1, 2}, {0, 2, 3}};
    for (int type : {kUByte, kUShort, kUInt}) {
        Doc d;
        const int pos = d.positions(quad);
        int idx = -1;
        if (type == kUByte) idx = d.indices(std::vector<uint8_t>{0, 1, 2, 0, 2, 3}, type);
        if (type == kUShort) idx = d.indices(std::vector<uint16_t>{0, 1, 2, 0, 2, 3}, type);
        if (type == kUInt) idx = d.indices(std::vector<uint32_t>{0, 1, 2, 0, 2, 3}, type);
        d.mesh(json::array({json{{"attributes", {{"POSITION", pos}}}, {"indices", idx}}}));
        d.scene({d.node({{"mesh", 0}})});
        const ReadResult r = read(d.gltf());
        EXPECT_EQ(r.mesh.triangles, expected) << "component type " << type;
        EXPECT_EQ(r.mesh.positions, quad) << "component type " << type;
    }
}

TEST(Gltf, NonIndexedPrimitive) {
    Doc d;
    const int pos = d.positions({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}});
    d.mesh(json::array({json{{"attributes", {{"POSITION", pos}}}}}));
    d.scene({d.node({{"mesh", 0}})});
    const ReadResult r = read(d.gltf());
    EXPECT_EQ(r.mesh.triangles, (std::vector<Triangle>{{0, 1, 2}, {3, 4, 5}}));
    EXPECT_EQ(r.report.polygons, 2u);
}

// Strip triangle i is (v[i], v[i+1], v[i+2]) for even i and (v[i], v[i+2], v[i+1])
// for odd i, so a planar zig-zag faces one way throughout.
TEST(Gltf, TriangleStripAlternatesWinding) {
    Doc d;
    const int pos = d.positions({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 2, 0}});
    d.mesh(json::array({json{{"attributes", {{"POSITION", pos}}}, {"mode", 5}}}));
    d.scene({d.node({{"mesh", 0}})});
    const ReadResult r = read(d.gltf());
    EXPECT_EQ(r.mesh.triangles, (std::vector<Triangle>{{0, 1, 2}, {1, 3, 2}, {2, 3, 4}}));
    for (size_t t = 0; t < r.mesh.triangles.size(); ++t) EXPECT_GT(faceNormal(r.mesh, t).z, 0.0) << "triangle " << t;
    EXPECT_TRUE(r.report.warnings.empty());
}

// A repeated index (a strip restart) makes a triangle without area; it is dropped
// and counted.
TEST(Gltf, TriangleStripRestartIsDroppedWithWarning) {
    Doc d;
    const int pos = d.positions({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
    const int idx = d.indices(std::vector<uint16_t>{0, 1, 2, 2}, kUShort);
    d.mesh(json::array({json{{"attributes", {{"POSITION", pos}}}, {"indices", idx}, {"mode", 5}}}));
    d.scene({d.node({{"mesh", 0}})});
    const ReadResult r = read(d.gltf());
    EXPECT_EQ(r.mesh.triangles, (std::vector<Triangle>{{0, 1, 2}}));
    ASSERT_EQ(r.report.warnings.size(), 1u);
    EXPECT_TRUE(contains(r.report.warnings[0], "1 degenerate")) << r.report.warnings[0];
}

// Fan triangle i is (v[i+1], v[i+2], v[0]).
TEST(Gltf, TriangleFan) {
    Doc d;
    const int pos = d.positions({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}});
    d.mesh(json::array({json{{"attributes", {{"POSITION", pos}}}, {"mode", 6}}}));
    d.scene({d.node({{"mesh", 0}})});
    const ReadResult r = read(d.gltf());
    EXPECT_EQ(r.mesh.triangles, (std::vector<Triangle>{{1, 2, 0}, {2, 3, 0}}));
    for (size_t t = 0; t < r.mesh.triangles.size(); ++t) EXPECT_GT(faceNormal(r.mesh, t).z, 0.0) << "triangle " << t;
}

// KHR_mesh_quantization: normalised shorts map c to max(c / 32767, -1), padded to
// an 8-byte stride as vertex attributes must be; a byte normal maps c to c / 127.
TEST(Gltf, QuantizedPositionsAndNormals) {
    Doc d;
    d.j["extensionsUsed"] = {"KHR_mesh_quantization"};
    d.j["extensionsRequired"] = {"KHR_mesh_quantization"};
    const int pos = d.accessor(d.view(std::vector<int16_t>{0, 0, 0, 0, 32767, 0, 0, 0, 0, -32768, 16384, 0}, 8), kShort, 3,
                               "VEC3", true);
    const int nrm = d.accessor(d.view(std::vector<int8_t>{0, 0, 127, 0, 0, 0, 127, 0, 0, -127, 0, 0}, 4), kByte, 3,
                               "VEC3", true);
    d.mesh(json::array({json{{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}}}}}));
    d.scene({d.node({{"mesh", 0}, {"scale", {2, 2, 2}}})});
    const ReadResult r = read(d.gltf());
    ASSERT_EQ(r.mesh.positions.size(), 3u);
    EXPECT_EQ(r.mesh.positions[0], (Vec3{0, 0, 0}));
    EXPECT_EQ(r.mesh.positions[1], (Vec3{2, 0, 0}));
    EXPECT_EQ(r.mesh.positions[2], (Vec3{0, -2, 2 * (16384.0 / 32767.0)}));
    EXPECT_EQ(r.mesh.normals, (std::vector<Vec3>{{0, 0, 1}, {0, 0, 1}, {0, -1, 0}}));
}

// Sparse substitution over a bufferView, and over the zeros of an accessor that
// has no bufferView.
TEST(Gltf, SparseAccessors) {
    for (bool with_view : {true, false}) {
        Doc d;
        json a = {{"componentType", kFloat}, {"count", 3}, {"type", "VEC3"}};
        if (with_view) a["bufferView"] = d.view(std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0});
        const int sparse_indices = d.view(std::vector<uint16_t>{0, 2});
        const int sparse_values = d.view(std::vector<float>{7, 7, 7, 5, 6, 7});
        a["sparse"] = {{"count", 2},
                       {"indices", {{"bufferView", sparse_indices}, {"componentType", kUShort}}},
                       {"values", {{"bufferView", sparse_values}}}};
        const int pos = d.accessor(a);
        d.mesh(json::array({json{{"attributes", {{"POSITION", pos}}}}}));
        d.scene({d.node({{"mesh", 0}})});
        const ReadResult r = read(d.gltf());
        const Vec3 middle = with_view ? Vec3{1, 0, 0} : Vec3{0, 0, 0};
        EXPECT_EQ(r.mesh.positions, (std::vector<Vec3>{{7, 7, 7}, middle, {5, 6, 7}})) << "with bufferView " << with_view;
    }
}

// Interleaved position + normal: 24 bytes apart, the normal 12 bytes in.
TEST(Gltf, ByteStrideIsHonoured) {
    Doc d;
    const int v = d.view(std::vector<float>{0, 0, 0, 0, 0, 1, 1, 0, 0, 0, 1, 0, 0, 1, 0, 1, 0, 0}, 24);
    const int pos = d.accessor({{"bufferView", v}, {"componentType", kFloat}, {"count", 3}, {"type", "VEC3"}});
    const int nrm =
        d.accessor({{"bufferView", v}, {"byteOffset", 12}, {"componentType", kFloat}, {"count", 3}, {"type", "VEC3"}});
    d.mesh(json::array({json{{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}}}}}));
    d.scene({d.node({{"mesh", 0}})});
    const ReadResult r = read(d.gltf());
    EXPECT_EQ(r.mesh.positions, kTriangle);
    EXPECT_EQ(r.mesh.normals, (std::vector<Vec3>{{0, 0, 1}, {0, 1, 0}, {1, 0, 0}}));
}

// One mesh used by two nodes is two parts; parts are named by node, then mesh,
// then "node<N>".
TEST(Gltf, InstancesArePartsNamedByNodeThenMesh) {
    Doc d;
    const int pos = d.positions(kTriangle);
    d.mesh(json::array({json{{"attributes", {{"POSITION", pos}}}}}), "shape");
    d.mesh(json::array({json{{"attributes", {{"POSITION", pos}}}}}));
    const int a = d.node({{"mesh", 0}, {"name", "first"}});
    const int b = d.node({{"mesh", 0}, {"translation", {0, 0, 5}}});
    const int c = d.node({{"mesh", 1}});
    d.scene({a, b, c});
    const ReadResult r = read(d.gltf());
    ASSERT_EQ(r.mesh.parts.size(), 3u);
    EXPECT_EQ(r.mesh.parts[0].name, "first");
    EXPECT_EQ(r.mesh.parts[1].name, "shape");
    EXPECT_EQ(r.mesh.parts[2].name, "node2");
    EXPECT_EQ(r.mesh.triangles.size(), 3u);
    EXPECT_EQ(r.mesh.triangle_parts, (std::vector<uint32_t>{0, 1, 2}));
    EXPECT_EQ(r.mesh.positions[3], (Vec3{0, 0, 5}));
    EXPECT_EQ(r.report.file_vertices, 9u);
}

// `scene` picks the scene; without scenes every root node counts.
TEST(Gltf, DefaultSceneSelection) {
    Doc d = triangleDoc({{"name", "in_scene_0"}});
    d.scene({0});
    const int other = d.node({{"mesh", 0}, {"name", "in_scene_1"}, {"translation", {0, 0, 1}}});
    d.j["scenes"].push_back({{"nodes", {other}}});
    d.j["scene"] = 1;
    ReadResult r = read(d.gltf());
    ASSERT_EQ(r.mesh.parts.size(), 1u);
    EXPECT_EQ(r.mesh.parts[0].name, "in_scene_1");

    d.j.erase("scene");
    r = read(d.gltf());
    ASSERT_EQ(r.mesh.parts.size(), 1u);
    EXPECT_EQ(r.mesh.parts[0].name, "in_scene_0");

    d.j.erase("scenes");
    r = read(d.gltf());
    EXPECT_EQ(r.mesh.parts.size(), 2u);
}

// Lines are skipped and counted; points are vertices without triangles.
TEST(Gltf, LinesAreSkippedAndPointsAreVertices) {
    Doc d;
    const int pos = d.positions(kTriangle);
    const int extra = d.positions({{5, 5, 5}, {6, 6, 6}});
    d.mesh(json::array({json{{"attributes", {{"POSITION", pos}}}},
                        json{{"attributes", {{"POSITION", pos}}}, {"mode", 1}},
                        json{{"attributes", {{"POSITION", pos}}}, {"mode", 3}},
                        json{{"attributes", {{"POSITION", extra}}}, {"mode", 0}}}));
    d.scene({d.node({{"mesh", 0}})});
    const ReadResult r = read(d.gltf());
    EXPECT_EQ(r.mesh.triangles.size(), 1u);
    ASSERT_EQ(r.mesh.positions.size(), 5u);
    EXPECT_EQ(r.mesh.positions[4], (Vec3{6, 6, 6}));
    ASSERT_EQ(r.report.warnings.size(), 1u);
    EXPECT_TRUE(contains(r.report.warnings[0], "2 line primitive")) << r.report.warnings[0];
}

// JOINTS_0 as bytes and WEIGHTS_0 as normalised bytes, named by the skin's joint
// nodes; an index past the skin under a zero weight is harmless and becomes 0.
TEST(Gltf, SkinJointsWeightsAndNames) {
    Doc d;
    const int pos = d.positions(kTriangle);
    const int joints = d.accessor(d.view(std::vector<uint8_t>{0, 1, 0, 0, 1, 0, 0, 0, 1, 0, 9, 0}), kUByte, 3, "VEC4");
    const int weights =
        d.accessor(d.view(std::vector<uint8_t>{255, 0, 0, 0, 255, 0, 0, 0, 51, 204, 0, 0}), kUByte, 3, "VEC4", true);
    d.mesh(json::array({json{{"attributes", {{"POSITION", pos}, {"JOINTS_0", joints}, {"WEIGHTS_0", weights}}}}}));
    const int body = d.node({{"mesh", 0}, {"skin", 0}, {"name", "body"}});
    const int tip = d.node(json::object());
    const int hip = d.node({{"name", "hip"}, {"children", {tip}}});
    d.j["skins"] = json::array({json{{"joints", {hip, tip}}}});
    d.scene({body, hip});
    const ReadResult r = read(d.gltf());
    EXPECT_EQ(r.mesh.joint_names, (std::vector<std::string>{"hip", "node1"}));
    ASSERT_TRUE(r.mesh.hasSkin());
    EXPECT_EQ(r.mesh.joints[0], (std::array<uint16_t, 4>{0, 1, 0, 0}));
    EXPECT_EQ(r.mesh.joints[2], (std::array<uint16_t, 4>{1, 0, 0, 0}));
    EXPECT_EQ(r.mesh.weights[0], (std::array<double, 4>{1, 0, 0, 0}));
    EXPECT_DOUBLE_EQ(r.mesh.weights[2][0], 0.2);
    EXPECT_DOUBLE_EQ(r.mesh.weights[2][1], 0.8);
}

// Two skins sharing the joint "hip": one joint list, merged by name, and each
// instance's JOINTS_0 remapped onto it.
TEST(Gltf, SeveralSkinsMergeByJointName) {
    Doc d;
    const int pos = d.positions(kTriangle);
    const int joints = d.accessor(d.view(std::vector<uint8_t>{0, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}), kUByte, 3, "VEC4");
    const int weights = d.floats({1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}, "VEC4", 4);
    d.mesh(json::array({json{{"attributes", {{"POSITION", pos}, {"JOINTS_0", joints}, {"WEIGHTS_0", weights}}}}}));
    const int a = d.node({{"mesh", 0}, {"skin", 0}});
    const int b = d.node({{"mesh", 0}, {"skin", 1}});
    const int hip = d.node({{"name", "hip"}});
    const int knee = d.node({{"name", "knee"}});
    const int ankle = d.node({{"name", "ankle"}});
    d.j["skins"] = json::array({json{{"joints", {hip, knee}}}, json{{"joints", {ankle, hip}}}});
    d.scene({a, b, hip, knee, ankle});
    const ReadResult r = read(d.gltf());
    EXPECT_EQ(r.mesh.joint_names, (std::vector<std::string>{"hip", "knee", "ankle"}));
    ASSERT_EQ(r.mesh.joints.size(), 6u);
    EXPECT_EQ(r.mesh.joints[0][0], 0);  // hip
    EXPECT_EQ(r.mesh.joints[1][0], 1);  // knee
    EXPECT_EQ(r.mesh.joints[3][0], 2);  // skin 1's joint 0: ankle
    EXPECT_EQ(r.mesh.joints[4][0], 0);  // skin 1's joint 1: hip
}

TEST(Gltf, ExternalBufferIsReadFromBaseDir) {
    const Doc d = triangleDoc();
    const TempDir dir;
    dir.write("tri.bin", d.bin);
    const ReadResult r = read(d.gltfExternal("tri.bin"), dir.path);
    EXPECT_EQ(r.mesh.positions, kTriangle);
    EXPECT_EQ(r.report.encoding, "gltf_external");

    // Without a folder to resolve it against, an external buffer is an error.
    const std::string message = invalidInput([&] { read(d.gltfExternal("tri.bin")); });
    EXPECT_TRUE(contains(message, "tri.bin")) << message;
}

TEST(Gltf, MissingExternalBufferNamesTheFile) {
    const TempDir dir;
    const std::string message = invalidInput([&] { read(triangleDoc().gltfExternal("absent.bin"), dir.path); });
    EXPECT_TRUE(contains(message, "test.gltf")) << message;
    EXPECT_TRUE(contains(message, "absent.bin")) << message;
}

TEST(Gltf, OutOfRangeAccessorsAreRejected) {
    {  // 4 elements over a view of 3
        Doc d = triangleDoc();
        d.j["accessors"][0]["count"] = 4;
        const std::string message = invalidInput([&] { read(d.gltf()); });
        EXPECT_TRUE(contains(message, "accessor 0")) << message;
    }
    {  // a bufferView past the end of its buffer
        Doc d = triangleDoc();
        d.j["bufferViews"][0]["byteLength"] = 400;
        const std::string message = invalidInput([&] { read(d.gltf()); });
        EXPECT_TRUE(contains(message, "bufferView 0")) << message;
    }
    {  // an attribute naming an accessor that does not exist
        Doc d = triangleDoc();
        d.j["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 7;
        const std::string message = invalidInput([&] { read(d.gltf()); });
        EXPECT_TRUE(contains(message, "accessor 7")) << message;
    }
    {  // a sparse index past the accessor
        Doc d = triangleDoc();
        const int si = d.view(std::vector<uint8_t>{3, 0, 0, 0});
        const int sv = d.view(std::vector<float>{1, 1, 1});
        d.j["accessors"][0]["sparse"] = {{"count", 1},
                                         {"indices", {{"bufferView", si}, {"componentType", kUByte}}},
                                         {"values", {{"bufferView", sv}}}};
        const std::string message = invalidInput([&] { read(d.gltf()); });
        EXPECT_TRUE(contains(message, "accessor 0")) << message;
    }
}

TEST(Gltf, IndexPastVertexCountNamesTheAccessor) {
    Doc d = triangleDoc();
    d.bin[12 * 3 + 4] = 5;  // the third index (u16 at byte 36 + 4)
    const std::string message = invalidInput([&] { read(d.gltf()); });
    EXPECT_TRUE(contains(message, "accessor 1")) << message;
    EXPECT_TRUE(contains(message, "index 5")) << message;
}

TEST(Gltf, TruncatedGlbAndGarbageAreInvalidInput) {
    Mesh m;
    m.positions = kTriangle;
    m.triangles = {{0, 1, 2}};
    const std::string glb = encode(m, Format::Glb);
    for (size_t keep : {glb.size() - 8, glb.size() / 2, size_t{30}, size_t{10}}) {
        const std::string message = invalidInput(
            [&] { solidkit::io::readMeshFromMemory(glb.substr(0, keep), Format::Glb, "cut.glb"); });
        EXPECT_TRUE(contains(message, "cut.glb")) << message;
        EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
    const std::string garbage = "\x13\x37 this is not a mesh \xff\xfe";
    for (Format f : {Format::Glb, Format::Gltf}) {
        const std::string message =
            invalidInput([&] { solidkit::io::readMeshFromMemory(garbage, f, "junk"); });
        EXPECT_TRUE(contains(message, "junk")) << message;
        EXPECT_TRUE(contains(message, "tinygltf")) << message;
    }
    const std::string message = invalidInput([] { read("{\"asset\": {\"version\": \"2.0\"}, \"nodes\": ["); });
    EXPECT_TRUE(contains(message, "tinygltf")) << message;
}

TEST(Gltf, UnsupportedRequiredExtensionsAreNamed) {
    for (const char* ext : {"KHR_draco_mesh_compression", "EXT_meshopt_compression"}) {
        Doc d = triangleDoc();
        d.j["extensionsUsed"] = {ext};
        d.j["extensionsRequired"] = {ext};
        const std::string message = invalidInput([&] { read(d.gltf()); });
        EXPECT_TRUE(contains(message, ext)) << message;
    }
    // Draco used without being required, with no uncompressed fallback data.
    Doc d = triangleDoc();
    d.j["extensionsUsed"] = {"KHR_draco_mesh_compression"};
    d.j["accessors"][0].erase("bufferView");
    d.j["meshes"][0]["primitives"][0]["extensions"] = {
        {"KHR_draco_mesh_compression", {{"bufferView", 0}, {"attributes", {{"POSITION", 0}}}}}};
    const std::string message = invalidInput([&] { read(d.gltf()); });
    EXPECT_TRUE(contains(message, "KHR_draco_mesh_compression")) << message;
}

namespace {

// Two parts of two quads, with every attribute a glTF file keeps; all values are
// float32-exact, so a round trip must give them back unchanged.
Mesh attributedMesh() {
    Mesh m;
    for (int i = 0; i < 8; ++i) {
        m.positions.push_back({0.5 * (i % 2), 0.25 * (i / 2 % 2), -1.0 * (i / 4) + 1024});
        m.uvs.push_back({0.125 * i, 1 - 0.0625 * i});
        m.normals.push_back(i % 2 ? Vec3{0, 0, 1} : Vec3{0, -1, 0});
        m.joints.push_back({uint16_t(i % 2), uint16_t(1 - i % 2), 0, 0});
        m.weights.push_back({0.75, 0.25, 0, 0});
    }
    m.triangles = {{0, 1, 2}, {1, 3, 2}, {4, 5, 6}, {5, 7, 6}};
    m.parts = {{"left"}, {"right"}};
    m.triangle_parts = {0, 0, 1, 1};
    m.joint_names = {"root", "arm"};
    return m;
}

}  // namespace

TEST(Gltf, RoundTripKeepsPartsAttributesAndSkin) {
    const Mesh m = attributedMesh();
    for (Format f : {Format::Glb, Format::Gltf}) {
        solidkit::io::WriteReport w;
        const std::string bytes = encode(m, f, &w);
        EXPECT_EQ(w.encoding, f == Format::Glb ? "glb" : "gltf_embedded");
        EXPECT_TRUE(w.warnings.empty());
        EXPECT_TRUE(w.dropped.empty());
        const ReadResult r = solidkit::io::readMeshFromMemory(bytes, f, "round");
        const std::string what(solidkit::io::formatName(f));
        EXPECT_EQ(r.report.encoding, f == Format::Glb ? "glb" : "gltf_embedded") << what;
        EXPECT_EQ(r.mesh.positions, m.positions) << what;
        EXPECT_EQ(r.mesh.triangles, m.triangles) << what;
        EXPECT_EQ(r.mesh.uvs, m.uvs) << what;
        EXPECT_EQ(r.mesh.normals, m.normals) << what;
        EXPECT_EQ(r.mesh.joints, m.joints) << what;
        EXPECT_EQ(r.mesh.weights, m.weights) << what;
        EXPECT_EQ(r.mesh.joint_names, m.joint_names) << what;
        ASSERT_EQ(r.mesh.parts.size(), 2u) << what;
        EXPECT_EQ(r.mesh.parts[0].name, "left") << what;
        EXPECT_EQ(r.mesh.parts[1].name, "right") << what;
        EXPECT_EQ(r.mesh.triangle_parts, m.triangle_parts) << what;
    }
}

// Each part keeps only its own vertices, in mesh order; a vertex two parts share
// is written once per part.
TEST(Gltf, WriterReindexesPerPart) {
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 2, 2}};
    m.triangles = {{0, 1, 2}, {3, 2, 1}};
    m.parts = {{"a"}, {"b"}};
    m.triangle_parts = {1, 0};
    const ReadResult r = solidkit::io::readMeshFromMemory(encode(m, Format::Glb), Format::Glb, "x.glb");
    // Part "a" holds vertices 1, 2, 3; part "b" 0, 1, 2; vertex 4 (loose) is a point of the first node.
    EXPECT_EQ(r.mesh.positions,
              (std::vector<Vec3>{{1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 2, 2}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0}}));
    EXPECT_EQ(r.mesh.triangles, (std::vector<Triangle>{{2, 1, 0}, {4, 5, 6}}));
    ASSERT_EQ(r.mesh.parts.size(), 2u);
    EXPECT_EQ(r.mesh.parts[0].name, "a");
    EXPECT_EQ(r.mesh.triangle_parts, (std::vector<uint32_t>{0, 1}));
}

TEST(Gltf, PointCloudRoundTrips) {
    Mesh cloud;
    for (int i = 0; i < 5; ++i) cloud.positions.push_back({0.5 * i, -1.0 * i, 3.0});
    for (Format f : {Format::Glb, Format::Gltf}) {
        const ReadResult r = solidkit::io::readMeshFromMemory(encode(cloud, f), f, "cloud");
        EXPECT_EQ(r.mesh.positions, cloud.positions);
        EXPECT_TRUE(r.mesh.triangles.empty());
        EXPECT_TRUE(r.report.warnings.empty());
    }
}

// More than 65534 vertices in a part needs u32 indices.
TEST(Gltf, LargePartUsesWideIndices) {
    Mesh m;
    for (uint32_t i = 0; i < 70000; ++i) m.positions.push_back({double(i), double(i % 7), 0});
    for (uint32_t k = 0; k + 2 < 70000; k += 3) m.triangles.push_back({k, k + 1, k + 2});
    m.triangles.push_back({69999, 0, 1});
    const ReadResult r = solidkit::io::readMeshFromMemory(encode(m, Format::Glb), Format::Glb, "big.glb");
    EXPECT_EQ(r.mesh.positions, m.positions);
    EXPECT_EQ(r.mesh.triangles, m.triangles);
}

TEST(Gltf, Float32RoundingIsReported) {
    Mesh m;
    m.positions = {{0.1, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    m.triangles = {{0, 1, 2}};
    solidkit::io::WriteReport w;
    const std::string bytes = encode(m, Format::Glb, &w);
    EXPECT_EQ(w.warnings, (std::vector<std::string>{"glTF stores float32: coordinates are rounded"}));
    const ReadResult r = solidkit::io::readMeshFromMemory(bytes, Format::Glb, "x.glb");
    EXPECT_EQ(r.mesh.positions[0].x, double(0.1f));

    m.positions[0].x = 1e300;
    try {
        encode(m, Format::Glb);
        ADD_FAILURE() << "1e300 was written as float32";
    } catch (const Error& e) {
        EXPECT_EQ(e.code(), Errc::OutputFailed) << e.what();
    }
}

// What the glTF 2.0 schema asks of the written JSON.
TEST(Gltf, WrittenFileFollowsTheSchema) {
    const json doc = json::parse(encode(attributedMesh(), Format::Gltf));
    EXPECT_EQ(doc["asset"]["version"], "2.0");
    EXPECT_EQ(doc["asset"]["generator"], "solidkit");
    ASSERT_EQ(doc["buffers"].size(), 1u);
    EXPECT_TRUE(doc["buffers"][0]["uri"].get<std::string>().starts_with("data:application/octet-stream;base64,"));
    EXPECT_EQ(doc["buffers"][0]["byteLength"].get<size_t>() % 4, 0u);
    // Two parts, a skeleton root (glTF-Validator's SKIN_NO_COMMON_ROOT: joints must
    // share a root), and two joints under it.
    ASSERT_EQ(doc["nodes"].size(), 5u);
    EXPECT_EQ(doc["nodes"][0]["name"], "left");
    EXPECT_EQ(doc["nodes"][1]["name"], "right");
    EXPECT_EQ(doc["nodes"][2]["name"], "skeleton");
    EXPECT_EQ(doc["nodes"][2]["children"], json({3, 4}));
    EXPECT_EQ(doc["nodes"][3]["name"], "root");
    ASSERT_EQ(doc["skins"].size(), 1u);
    EXPECT_EQ(doc["skins"][0]["joints"], json({3, 4}));
    EXPECT_EQ(doc["skins"][0]["skeleton"], 2);
    for (const json& mesh : doc["meshes"]) {
        ASSERT_EQ(mesh["primitives"].size(), 1u);
        const json& p = mesh["primitives"][0];
        EXPECT_EQ(p["mode"], 4);
        const json& position = doc["accessors"][p["attributes"]["POSITION"].get<size_t>()];
        EXPECT_EQ(position["componentType"], kFloat);
        EXPECT_EQ(position["min"].size(), 3u);
        EXPECT_EQ(position["max"].size(), 3u);
        EXPECT_EQ(doc["accessors"][p["attributes"]["JOINTS_0"].get<size_t>()]["componentType"], kUShort);
        EXPECT_EQ(doc["bufferViews"][doc["accessors"][p["indices"].get<size_t>()]["bufferView"].get<size_t>()]["target"],
                  34963);
    }
    for (const json& view : doc["bufferViews"]) EXPECT_EQ(view.value("byteOffset", 0u) % 4, 0u);
    for (const json& a : doc["accessors"])
        if (a["type"] != "MAT4" && a["type"] != "SCALAR") {
            EXPECT_EQ(doc["bufferViews"][a["bufferView"].get<size_t>()]["target"], 34962);
        }
}

TEST(Gltf, OutputIsDeterministic) {
    const Mesh m = attributedMesh();
    for (Format f : {Format::Glb, Format::Gltf}) EXPECT_EQ(encode(m, f), encode(m, f));
}

// Real files against corpus.json (trimesh's facts): triangle counts, distinct
// positions and the volume of the closed ones, which only come out right with
// every node transform in place; skinned meshes keep their joints.
TEST(Gltf, CorpusMatchesReferenceFacts) {
    const std::filesystem::path corpus = solidkit::test::corpusDir();
    ASSERT_TRUE(std::filesystem::exists(corpus / "corpus.json")) << "no corpus at " << corpus;
    std::ifstream in(corpus / "corpus.json");
    const json facts = json::parse(in);
    const std::vector<std::pair<std::string, size_t>> files = {{"CesiumMan.glb", 19},   {"Fox.glb", 24},
                                                               {"CesiumMilkTruck.glb", 0}, {"TestScene.gltf", 0},
                                                               {"nested.glb", 0},      {"mengerSponge3.glb", 0}};
    for (const auto& [file, joints] : files) {
        const json* entry = nullptr;
        for (const json& m : facts["meshes"])
            if (m["file"] == file) entry = &m;
        ASSERT_NE(entry, nullptr) << file << " is not in corpus.json";
        const ReadResult r = solidkit::io::readMesh((corpus / file).string());
        const Mesh& mesh = r.mesh;
        EXPECT_EQ(mesh.triangles.size(), (*entry)["triangles"].get<size_t>()) << file;
        EXPECT_EQ(r.report.polygons, mesh.triangles.size()) << file;
        std::set<std::tuple<double, double, double>> distinct;
        for (const Vec3& p : mesh.positions) distinct.emplace(p.x, p.y, p.z);
        EXPECT_EQ(distinct.size(), (*entry)["positions_unique"].get<size_t>()) << file;
        EXPECT_EQ(mesh.joint_names.size(), joints) << file;
        if (joints > 0) {
            EXPECT_TRUE(mesh.hasSkin()) << file;
        }
        if (entry->contains("volume")) {
            double volume = 0;
            for (const Triangle& t : mesh.triangles)
                volume += solidkit::dot(mesh.positions[t[0]], solidkit::cross(mesh.positions[t[1]], mesh.positions[t[2]])) / 6;
            const double expected = (*entry)["volume"].get<double>();
            EXPECT_NEAR(volume, expected, 1e-9 * std::fabs(expected)) << file;
        }
    }
}
