// glTF files nobody here wrote (issue 12): glTF 1.0, wrong JSON types, required
// extensions, and headers that claim more than the file holds. Every document is
// built by hand (gltf_doc.h); the expected paths and numbers follow from it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "gltf_doc.h"
#include "io/gltf_json.h"
#include "io/mesh_io.h"

namespace {

using namespace gltf_test;
using solidkit::Mesh;
using solidkit::io::WriteReport;
using solidkit::io::detail::GltfLimits;

constexpr const char* kVersion1 = "glTF 1.0 is not supported; convert it to glTF 2.0";

// A GLB container around `json_text` (padded with spaces) and no BIN chunk.
std::string glb(std::string json_text, uint32_t version = 2) {
    while (json_text.size() % 4 != 0) json_text.push_back(' ');
    std::string out = "glTF";
    auto put = [&](uint32_t v) { out.append(reinterpret_cast<const char*>(&v), 4); };
    put(version);
    put(static_cast<uint32_t>(20 + json_text.size()));
    put(static_cast<uint32_t>(json_text.size()));
    put(0x4E4F534Au);  // "JSON"
    return out + json_text;
}

// The NORMAL values a .gltf written by solidkit holds (its one buffer is a data: URI).
std::vector<Vec3> writtenNormals(const std::string& gltf_text) {
    const json doc = json::parse(gltf_text);
    const std::string uri = doc["buffers"][0]["uri"];
    std::vector<unsigned char> bin;
    uint32_t acc = 0;
    int bits = 0;
    for (char ch : uri.substr(uri.find(',') + 1)) {
        const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
        const char* at = std::strchr(digits, ch);
        if (ch == '=' || at == nullptr) break;
        acc = acc << 6 | static_cast<uint32_t>(at - digits);
        if ((bits += 6) >= 8) bin.push_back(static_cast<unsigned char>(acc >> (bits -= 8)));
    }
    const json& a = doc["accessors"][doc["meshes"][0]["primitives"][0]["attributes"]["NORMAL"].get<size_t>()];
    const size_t offset = doc["bufferViews"][a["bufferView"].get<size_t>()].value("byteOffset", size_t{0});
    std::vector<Vec3> out;
    for (size_t i = 0; i < a["count"].get<size_t>(); ++i) {
        float v[3];
        std::memcpy(v, bin.data() + offset + 12 * i, 12);
        out.push_back({v[0], v[1], v[2]});
    }
    return out;
}

ReadResult readGlb(const std::string& bytes) { return solidkit::io::readMeshFromMemory(bytes, Format::Glb, "test.glb"); }

ReadResult readLimited(const std::string& text, size_t extra_numbers, size_t max_elements = size_t{1} << 31) {
    GltfLimits limits;
    limits.extra_numbers = extra_numbers;
    limits.max_elements = max_elements;
    return solidkit::io::detail::readGltfWithLimits(text, Format::Gltf, "test.gltf", {}, limits);
}

// glTF 1.0 in each of its spellings: today tinygltf reads every one as an empty
// 2.0 scene and the read "succeeds" with no triangles.
TEST(GltfUntrusted, Gltf10IsRefused) {
    // The shape of a collada2gltf export: dictionaries of objects, string ids.
    const json v1_body = {{"meshes", {{"box", {{"primitives", json::array()}}}}},
                          {"nodes", {{"root", {{"meshes", {"box"}}}}}},
                          {"scenes", {{"main", {{"nodes", {"root"}}}}}},
                          {"scene", "main"}};
    std::vector<std::pair<std::string, json>> docs;
    json d = v1_body;
    d["asset"] = {{"version", "1.0"}};
    docs.emplace_back("asset.version \"1.0\"", d);
    d["asset"] = {{"version", 1}};
    docs.emplace_back("asset.version 1 (a number)", d);
    d = v1_body;
    d["version"] = "1.0";
    docs.emplace_back("top-level version", d);
    d = v1_body;
    docs.emplace_back("no asset, dictionary meshes", d);
    d = v1_body;
    d.erase("scene");
    d["asset"] = {{"generator", "old"}};
    docs.emplace_back("asset without version, dictionary meshes", d);
    for (const auto& [what, doc] : docs) {
        const std::string message = invalidInput([&] { read(doc.dump()); });
        EXPECT_TRUE(contains(message, "test.gltf: ")) << what << ": " << message;
        EXPECT_TRUE(contains(message, kVersion1)) << what << ": " << message;
    }
    // Binary glTF 1.0 (KHR_binary_glTF) has version 1 in the GLB header.
    json bin = v1_body;
    bin["asset"] = {{"version", "1.0"}};
    const std::string message = invalidInput([&] { readGlb(glb(bin.dump(), 1)); });
    EXPECT_TRUE(contains(message, "GLB version 1")) << message;
    EXPECT_TRUE(contains(message, kVersion1)) << message;
    // glTF 2.0 proper still reads, and so does a 2.x minor version; a later major is refused.
    Doc two = triangleDoc();
    two.j["asset"]["version"] = "2.1";
    EXPECT_EQ(read(two.gltf()).mesh.triangles.size(), 1u);
    two.j["asset"]["version"] = "3.0";
    const std::string later = invalidInput([&] { read(two.gltf()); });
    EXPECT_EQ(later, "test.gltf: has asset.version \"3.0\", not 2.x; solidkit reads glTF 2.0");
}

// One wrong type at a time on the geometry path, each named by its JSON path.
// Today each gives an empty or wrong mesh with exit 0, or tinygltf's message
// without the path.
TEST(GltfUntrusted, WrongTypesOnTheGeometryPathNameTheJsonPath) {
    struct Case {
        std::function<void(json&)> spoil;
        std::string expected;
    };
    const std::vector<Case> cases = {
        {[](json& j) {
             const json first = j["meshes"][0]["primitives"][0];
             j["meshes"][0]["primitives"] = first;
         },
         "meshes[0].primitives: is an object, expected an array"},
        {[](json& j) {
             const json first = j["meshes"][0];
             j["meshes"] = first;
         },
         "meshes: is an object, expected an array"},
        {[](json& j) { j["scene"] = "0"; }, "scene: is a string, expected an integer"},
        {[](json& j) { j["scenes"][0]["nodes"] = 0; }, "scenes[0].nodes: is an integer, expected an array"},
        {[](json& j) { j["nodes"][0]["mesh"] = 0.0; }, "nodes[0].mesh: is a number with a fraction or exponent"},
        {[](json& j) { j["nodes"][0]["children"] = {"1"}; }, "nodes[0].children[0]: is a string, expected an integer"},
        {[](json& j) { j["nodes"][0]["translation"] = {1, "2", 3}; },
         "nodes[0].translation[1]: is a string, expected a number"},
        {[](json& j) { j["nodes"][0]["matrix"] = json::array({1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0}); },
         "nodes[0].matrix: has 15 numbers, expected 16"},
        {[](json& j) { j["nodes"][0]["name"] = 7; }, "nodes[0].name: is an integer, expected a string"},
        {[](json& j) { j["meshes"][0]["primitives"][0]["attributes"] = {0}; },
         "meshes[0].primitives[0].attributes: is an array, expected an object"},
        {[](json& j) { j["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = "0"; },
         "meshes[0].primitives[0].attributes.POSITION: is a string, expected an integer"},
        {[](json& j) { j["meshes"][0]["primitives"][0]["indices"] = 1.5; },
         "meshes[0].primitives[0].indices: is a number with a fraction or exponent (1.5), expected an integer"},
        {[](json& j) { j["meshes"][0]["primitives"][0]["mode"] = "TRIANGLES"; },
         "meshes[0].primitives[0].mode: is a string, expected an integer"},
        {[](json& j) { j["accessors"][0]["bufferView"] = -1; },
         "accessors[0].bufferView: is -1, expected an index (an integer of 0 or more)"},
        {[](json& j) { j["accessors"][1]["bufferView"] = 4294967297ull; },
         "accessors[1].bufferView: is 4294967297, beyond the range of a 32-bit integer"},
        {[](json& j) { j["accessors"][0]["count"] = "3"; }, "accessors[0].count: is a string, expected an integer"},
        {[](json& j) { j["accessors"][0]["normalized"] = 0; }, "accessors[0].normalized: is an integer, expected true or false"},
        {[](json& j) { j["accessors"][0]["sparse"] = json::array(); }, "accessors[0].sparse: is an array, expected an object"},
        {[](json& j) { j["bufferViews"][0]["byteOffset"] = -4; },
         "bufferViews[0].byteOffset: is -4, expected an integer of 0 or more"},
        {[](json& j) { j["bufferViews"][1] = 1; }, "bufferViews[1]: is an integer, expected an object"},
        {[](json& j) { j["buffers"][0]["byteLength"] = "42"; }, "buffers[0].byteLength: is a string, expected an integer"},
        {[](json& j) { j["skins"] = {{{"joints", {"hip"}}}}; }, "skins[0].joints[0]: is a string, expected an integer"},
        {[](json& j) { j["extensionsRequired"] = "KHR_mesh_quantization"; },
         "extensionsRequired: is a string, expected an array"},
    };
    for (const Case& c : cases) {
        json j = json::parse(triangleDoc().gltf());
        c.spoil(j);
        const std::string message = invalidInput([&] { read(j.dump()); });
        EXPECT_TRUE(contains(message, "test.gltf: " + c.expected)) << message;
        EXPECT_TRUE(contains(message, "; glTF 2.0 does not allow that here: export the file again")) << message;
        // The same document inside a GLB is checked the same way.
        const std::string in_glb = invalidInput([&] { readGlb(glb(j.dump())); });
        EXPECT_TRUE(contains(in_glb, "test.glb: " + c.expected)) << in_glb;
    }
}

// Materials and textures carry no geometry: their wrong types are warnings, and
// the triangle is read. Today tinygltf refuses some of these files outright
// (a material that is not an object) and passes others over in silence.
TEST(GltfUntrusted, WrongTypesInMaterialsAreWarnings) {
    const std::vector<std::pair<std::function<void(json&)>, std::string>> cases = {
        {[](json& j) { j["materials"] = {5}; }, "materials[0]: is an integer, expected an object"},
        {[](json& j) { j["materials"] = {{{"pbrMetallicRoughness", {"not an object"}}}}; },
         "materials[0].pbrMetallicRoughness: is an array, expected an object"},
        {[](json& j) { j["materials"] = {{{"normalTexture", {{"index", 0}, {"scale", "big"}}}}}; },
         "materials[0].normalTexture.scale: is a string, expected a number"},
        {[](json& j) { j["textures"] = {{"a", 1}}; }, "textures: is an object, expected an array"},
        {[](json& j) { j["meshes"][0]["primitives"][0]["material"] = "red"; },
         "meshes[0].primitives[0].material: is a string, expected an integer"},
    };
    for (const auto& [spoil, expected] : cases) {
        json j = json::parse(triangleDoc().gltf());
        spoil(j);
        for (bool binary : {false, true}) {
            const ReadResult r = binary ? readGlb(glb(j.dump())) : read(j.dump());
            EXPECT_EQ(r.mesh.triangles.size(), 1u) << expected;
            EXPECT_EQ(r.mesh.positions, kTriangle) << expected;
            ASSERT_EQ(r.report.warnings.size(), 1u) << expected;
            EXPECT_EQ(r.report.warnings[0], expected + "; materials and textures ignored");
        }
    }
}

// A Draco or meshopt file without fallback data makes tinygltf stop at "accessor[1]
// invalid bufferView", which reads like a corrupt file; solidkit names the
// extension first, and says how to decompress.
TEST(GltfUntrusted, RequiredCompressionIsNamedBeforeParseErrors) {
    for (const char* ext : {"KHR_draco_mesh_compression", "EXT_meshopt_compression"}) {
        Doc d = triangleDoc();
        d.j["extensionsUsed"] = {ext};
        d.j["extensionsRequired"] = {ext};
        d.j["accessors"][1].erase("bufferView");  // the indices live in the compressed stream
        const std::string message = invalidInput([&] { read(d.gltf()); });
        EXPECT_EQ(message, std::string("test.gltf: uses ") + ext +
                               ", which solidkit does not decode; decompress it first (e.g. `gltf-transform copy in.gltf "
                               "out.gltf`)");
        const std::string in_glb = invalidInput([&] { readGlb(glb(json::parse(d.gltf()).dump())); });
        EXPECT_TRUE(contains(in_glb, "`gltf-transform copy in.glb out.glb`")) << in_glb;
    }
    Doc d = triangleDoc();
    d.j["extensionsRequired"] = {"EXT_future_geometry"};
    const std::string message = invalidInput([&] { read(d.gltf()); });
    EXPECT_TRUE(contains(message, "requires the glTF extension EXT_future_geometry, which solidkit does not decode"))
        << message;
    // Extensions that change only looks stay accepted.
    d.j["extensionsRequired"] = {"KHR_materials_unlit", "KHR_texture_transform"};
    EXPECT_EQ(read(d.gltf()).mesh.triangles.size(), 1u);
}

// An accessor without a bufferView is zeros of any length it claims. 2^23 VEC3
// zeros are 25165824 numbers, past the budget of a file of a few hundred bytes
// (its 42 buffer bytes + 2^24); today they are allocated and read.
TEST(GltfUntrusted, ZeroFilledAccessorsAreBounded) {
    Doc d = triangleDoc();
    d.j["accessors"][0].erase("bufferView");
    d.j["accessors"][0]["count"] = size_t{1} << 23;
    d.j["meshes"][0]["primitives"][0].erase("indices");
    const std::string text = d.gltf();
    ASSERT_LT(text.size(), 1000u);
    const std::string message = invalidInput([&] { read(text); });
    EXPECT_TRUE(contains(message, "test.gltf: accessor 0 (POSITION of mesh 0 primitive 0): its 8388608 elements"))
        << message;
    EXPECT_TRUE(contains(message, "past 16777258 numbers (the 42 bytes of its buffers plus 16777216")) << message;
}

// Instancing multiplies a mesh without adding bytes: eight nodes (nested four
// deep) over one mesh of 2^16 zero-filled vertices are 8 * 3 * 2^16 = 1572864
// numbers, past a budget of 2^20 (the file has no buffers) at the sixth.
TEST(GltfUntrusted, InstancingIsBounded) {
    Doc d;
    d.j["accessors"].push_back({{"componentType", kFloat}, {"count", size_t{1} << 16}, {"type", "VEC3"}});
    d.mesh(json::array({json{{"attributes", {{"POSITION", 0}}}, {"mode", 0}}}));
    std::vector<int> roots;
    for (int i = 0; i < 2; ++i) {
        int child = -1;
        for (int depth = 0; depth < 4; ++depth) {
            json n = {{"mesh", 0}};
            if (child >= 0) n["children"] = {child};
            child = d.node(n);
        }
        roots.push_back(child);
    }
    d.scene(roots);
    const std::string message = invalidInput([&] { readLimited(d.j.dump(), size_t{1} << 20); });
    EXPECT_TRUE(contains(message, "past 1048576 numbers (the 0 bytes of its buffers plus 1048576")) << message;
    EXPECT_TRUE(contains(message, "instance the meshes less")) << message;
}

// triangleDoc's mesh instanced `count` times, each by a root node of its own.
std::string instances(int count) {
    Doc d = triangleDoc();
    std::vector<int> roots = {0};
    for (int i = 1; i < count; ++i) roots.push_back(d.node({{"mesh", 0}}));
    d.scene(roots);
    return d.gltf();
}

// The budget is the buffers' bytes plus the extra: with no extra, a file's own
// data still fits, and each instance beyond it is refused. The triangle's buffer
// is 36 bytes of positions and 6 of indices; one instance decodes 12 numbers.
TEST(GltfUntrusted, BudgetCountsTheFilesOwnBytes) {
    EXPECT_EQ(readLimited(instances(3), 0).mesh.triangles.size(), 3u);  // 36 numbers <= 42
    const std::string message = invalidInput([&] { readLimited(instances(4), 0); });
    EXPECT_TRUE(contains(message, "past 42 numbers (the 42 bytes of its buffers plus 0")) << message;
    EXPECT_EQ(readLimited(instances(4), 6).mesh.triangles.size(), 4u);  // 48 <= 48
}

// Vertices and triangles of the whole scene stay below the limit (2^31 by
// default: 32-bit indices); shown here with a limit of 7.
TEST(GltfUntrusted, VertexAndTriangleCountsAreLimited) {
    EXPECT_EQ(readLimited(instances(2), 1 << 20, 7).mesh.positions.size(), 6u);
    const std::string message = invalidInput([&] { readLimited(instances(3), 1 << 20, 7); });
    EXPECT_TRUE(contains(message, "mesh 0 primitive 0 takes the vertices of the scene to 6 + 3, past solidkit's limit "
                                  "of 6"))
        << message;
    EXPECT_EQ(GltfLimits{}.max_elements, size_t{1} << 31);
}

// glTF requires unit normals: non-unit ones are written normalised, and a
// zero-length one (an OBJ's `vn 0 0 0`) drops the normals, never reaches the file.
TEST(GltfUntrusted, WrittenNormalsAreUnitOrAbsent) {
    Mesh m;
    m.positions = kTriangle;
    m.triangles = {{0, 1, 2}};
    m.normals = {{0, 0, 2}, {0, 0, 1}, {0, 0.6, 0.8}};
    for (Format f : {Format::Glb, Format::Gltf}) {
        WriteReport w;
        const std::string bytes = solidkit::io::encodeMesh(m, f, {}, w);
        ASSERT_EQ(w.warnings.size(), 1u);
        EXPECT_EQ(w.warnings[0], "1 normal(s) were not of unit length and were normalised, as glTF requires");
        if (f == Format::Gltf) {
            const std::vector<Vec3> written = writtenNormals(bytes);
            ASSERT_EQ(written.size(), 3u);
            EXPECT_EQ(written[0], (Vec3{0, 0, 1}));
            EXPECT_EQ(written[1], (Vec3{0, 0, 1}));
            EXPECT_EQ(written[2], (Vec3{0, double(0.6f), double(0.8f)}));
        }
    }
    m.normals[1] = {0, 0, 0};
    for (Format f : {Format::Glb, Format::Gltf}) {
        WriteReport w;
        const std::string bytes = solidkit::io::encodeMesh(m, f, {}, w);
        EXPECT_EQ(w.dropped, (std::vector<std::string>{"normals"}));
        ASSERT_EQ(w.warnings.size(), 1u);
        EXPECT_TRUE(contains(w.warnings[0], "1 normal(s) are zero-length or not finite (the first at vertex 1)"))
            << w.warnings[0];
        EXPECT_EQ(bytes.find("NORMAL"), std::string::npos);
        const ReadResult r = solidkit::io::readMeshFromMemory(bytes, f, "n");
        EXPECT_TRUE(r.mesh.normals.empty());
        EXPECT_EQ(r.mesh.positions, kTriangle);
    }
}

// glTF requires skin weights that sum to one; CesiumMan's sample file has 210
// vertices whose weights do not, and today they are copied as they are.
TEST(GltfUntrusted, WrittenSkinWeightsSumToOne) {
    Mesh m;
    m.positions = kTriangle;
    m.triangles = {{0, 1, 2}};
    m.joints = {{0, 1, 0, 0}, {0, 1, 0, 0}, {0, 0, 0, 0}};
    m.weights = {{0.5, 0.25, 0, 0}, {0.75, 0.25, 0, 0}, {0, 0, 0, 0}};
    m.joint_names = {"a", "b"};
    WriteReport w;
    const std::string bytes = solidkit::io::encodeMesh(m, Format::Glb, {}, w);
    EXPECT_EQ(w.warnings, (std::vector<std::string>{"1 vertex skin weight set(s) did not sum to one and were normalised, "
                                                    "as glTF requires"}));
    const ReadResult r = solidkit::io::readMeshFromMemory(bytes, Format::Glb, "w.glb");
    ASSERT_EQ(r.mesh.weights.size(), 3u);
    EXPECT_NEAR(r.mesh.weights[0][0], 2.0 / 3, 1e-7);
    EXPECT_NEAR(r.mesh.weights[0][1], 1.0 / 3, 1e-7);
    EXPECT_EQ(r.mesh.weights[1], (std::array<double, 4>{0.75, 0.25, 0, 0}));
    EXPECT_EQ(r.mesh.weights[2], (std::array<double, 4>{0, 0, 0, 0}));  // no joint to give the weight to
}

}  // namespace
