// The skin's skeleton through the glTF reader (SkinJoint, gltf_scene.cpp):
// on the corpus' CesiumMan and Fox, the joints' names, parents, rest
// transforms and inverse bind matrices equal what the file states (read by
// glb_facts.h from its JSON and BIN chunks, not by solidkit), and
// bind_from_positions takes each vertex as read (node transforms applied) to
// where the file's inverse bind matrix takes its raw POSITION; merged
// instances keep one joint per name; broken skins are refused. And the glTF
// writer's two part options: a distinct material per part (colour_parts),
// and parts hung on the skeleton's nodes (part_joints), placed where the
// joints' rest transforms put them when read back.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <set>

#include "glb_facts.h"
#include "gltf_doc.h"
#include "io/mesh_io.h"

namespace {

using namespace gltf_test;
using solidkit::AffineMap;
using solidkit::SkinJoint;

std::string corpus(const std::string& name) {
    return (std::filesystem::path(SOLIDKIT_SOURCE_DIR) / "tests" / "corpus" / name).string();
}

void expectSkeletonAsTheFileSays(const std::string& name) {
    const glb_facts::Glb glb = glb_facts::readGlb(corpus(name));
    const glb_facts::SkinFacts f = glb_facts::skinFacts(glb);
    const solidkit::io::ReadResult r = solidkit::io::readMesh(corpus(name));
    const solidkit::Mesh& m = r.mesh;
    ASSERT_EQ(m.joint_names, f.names) << name;
    ASSERT_EQ(m.skeleton.size(), f.names.size()) << name;
    EXPECT_FALSE(solidkit::findInvariantViolation(m).has_value());
    const nlohmann::json& nodes = glb.json["nodes"];
    for (size_t j = 0; j < f.names.size(); ++j) {
        const SkinJoint& s = m.skeleton[j];
        EXPECT_EQ(s.parent.has_value(), f.parent[j].has_value()) << f.names[j];
        if (s.parent && f.parent[j]) {
            EXPECT_EQ(*s.parent, *f.parent[j]) << f.names[j];
        }
        // The inverse bind matrix, column-major in the file, as an affine map.
        const std::array<double, 16>& ibm = f.inverse_bind[j];
        for (int r0 = 0; r0 < 3; ++r0) {
            for (int c = 0; c < 3; ++c) EXPECT_EQ(s.inverse_bind.linear[r0][c], ibm[static_cast<size_t>(c * 4 + r0)]);
        }
        EXPECT_EQ(s.inverse_bind.offset.x, ibm[12]);
        EXPECT_EQ(s.inverse_bind.offset.y, ibm[13]);
        EXPECT_EQ(s.inverse_bind.offset.z, ibm[14]);
        // The rest transform as the node has it.
        const nlohmann::json& node = nodes[static_cast<size_t>(f.joint_nodes[j])];
        EXPECT_FALSE(s.matrix.has_value());
        const auto t = node.value("translation", std::vector<double>{0, 0, 0});
        const auto q = node.value("rotation", std::vector<double>{0, 0, 0, 1});
        const auto sc = node.value("scale", std::vector<double>{1, 1, 1});
        EXPECT_EQ(s.translation, (solidkit::Vec3{t[0], t[1], t[2]})) << f.names[j];
        EXPECT_EQ(s.rotation, (solidkit::Quat{q[0], q[1], q[2], q[3]})) << f.names[j];
        EXPECT_EQ(s.scale, (solidkit::Vec3{sc[0], sc[1], sc[2]})) << f.names[j];
    }
    // Bind space from the positions as read equals the file's IBM on the raw POSITION.
    ASSERT_EQ(m.positions.size(), f.positions.size());
    double extent = 0;
    for (const auto& p : f.positions) extent = std::max({extent, std::fabs(p[0]), std::fabs(p[1]), std::fabs(p[2])});
    for (size_t v = 0; v < m.positions.size(); v += 7)
        for (size_t j = 0; j < f.names.size(); j += 3) {
            const auto want = glb_facts::apply(f.inverse_bind[j].data(), f.positions[v]);
            const solidkit::Vec3 got = m.skeleton[j].bind_from_positions.apply(m.positions[v]);
            EXPECT_NEAR(got.x, want[0], 1e-12 * extent * 10);
            EXPECT_NEAR(got.y, want[1], 1e-12 * extent * 10);
            EXPECT_NEAR(got.z, want[2], 1e-12 * extent * 10);
        }
}

TEST(Skeleton, CesiumManAsTheFileSays) {
    expectSkeletonAsTheFileSays("CesiumMan.glb");
    // Its root joint (node 2) hangs under node 21 under node 0, whose matrix
    // has the columns (1,0,0), (0,0,-1), (0,1,0): (1,2,3) goes to (1,3,-2).
    const solidkit::io::ReadResult r = solidkit::io::readMesh(corpus("CesiumMan.glb"));
    const SkinJoint& root = r.mesh.skeleton[0];
    EXPECT_FALSE(root.parent.has_value());
    EXPECT_EQ(root.parent_world.apply({1, 2, 3}), (solidkit::Vec3{1, 3, -2}));
}

TEST(Skeleton, FoxAsTheFileSays) {
    expectSkeletonAsTheFileSays("Fox.glb");
    const solidkit::io::ReadResult r = solidkit::io::readMesh(corpus("Fox.glb"));
    EXPECT_EQ(r.mesh.skeleton[0].parent_world, AffineMap{});  // "root" has no transform
}

// A skin of two joints over one triangle, with inverse bind matrices `ibm`
// (16 floats each; none when empty) and the skinned node's own transform.
Doc skinDoc(const std::vector<float>& ibm, nlohmann::json body_extra = nlohmann::json::object()) {
    Doc d;
    const int pos = d.positions(kTriangle);
    const int joints = d.accessor(d.view(std::vector<uint8_t>{0, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}), kUByte, 3, "VEC4");
    const int weights = d.floats({1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}, "VEC4", 4);
    d.mesh(json::array({json{{"attributes", {{"POSITION", pos}, {"JOINTS_0", joints}, {"WEIGHTS_0", weights}}}}}));
    json body = {{"mesh", 0}, {"skin", 0}};
    body.update(body_extra);
    const int b = d.node(body);
    const int tip = d.node({{"name", "tip"}, {"translation", {0, 2, 0}}});
    const int hip = d.node({{"name", "hip"}, {"children", {tip}}});
    json skin = {{"joints", {hip, tip}}};
    if (!ibm.empty()) skin["inverseBindMatrices"] = d.floats(ibm, "MAT4", 16);
    d.j["skins"] = json::array({skin});
    d.scene({b, hip});
    return d;
}

const std::vector<float> kTwoIbms = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1,
                                     1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -2, 0, 1};

TEST(Skeleton, WithoutInverseBindMatricesTheyAreIdentity) {
    const ReadResult r = read(skinDoc({}).gltf());
    ASSERT_EQ(r.mesh.skeleton.size(), 2u);
    EXPECT_EQ(r.mesh.skeleton[0].inverse_bind, AffineMap{});
    EXPECT_EQ(r.mesh.skeleton[1].inverse_bind, AffineMap{});
    EXPECT_EQ(r.mesh.skeleton[1].parent, 0u);
    EXPECT_EQ(r.mesh.skeleton[1].translation, (Vec3{0, 2, 0}));
}

TEST(Skeleton, TheSkinnedNodesTransformIsUndoneOnTheWayToBindSpace) {
    // The node moves the triangle by (5, 0, 0) as read; bind space is IBM * raw POSITION.
    const ReadResult r = read(skinDoc(kTwoIbms, {{"translation", {5, 0, 0}}}).gltf());
    EXPECT_EQ(r.mesh.positions[1], (Vec3{6, 0, 0}));
    EXPECT_EQ(r.mesh.skeleton[1].bind_from_positions.apply(r.mesh.positions[1]), (Vec3{1, -2, 0}));
    EXPECT_EQ(r.mesh.skeleton[0].bind_from_positions.apply(r.mesh.positions[2]), (Vec3{0, 1, 0}));
}

TEST(Skeleton, BrokenSkinsAreRefused) {
    // Too few matrices for the joints.
    std::vector<float> one(kTwoIbms.begin(), kTwoIbms.begin() + 16);
    EXPECT_TRUE(contains(invalidInput([&] { read(skinDoc(one).gltf()); }), "1 matrices for 2 joints"));
    // Not MAT4.
    Doc vec = skinDoc({});
    vec.j["skins"][0]["inverseBindMatrices"] = vec.floats(kTwoIbms, "VEC4", 4);
    EXPECT_TRUE(contains(invalidInput([&] { read(vec.gltf()); }), "needs MAT4"));
    // A projective last row.
    std::vector<float> projective = kTwoIbms;
    projective[3] = 0.5f;
    EXPECT_TRUE(contains(invalidInput([&] { read(skinDoc(projective).gltf()); }), "not affine"));
    // Not finite.
    std::vector<float> nan = kTwoIbms;
    nan[0] = std::nanf("");
    EXPECT_TRUE(contains(invalidInput([&] { read(skinDoc(nan).gltf()); }), "not finite"));
    // A joint listed twice.
    Doc twice = skinDoc({});
    twice.j["skins"][0]["joints"] = {2, 2};
    EXPECT_TRUE(contains(invalidInput([&] { read(twice.gltf()); }), "twice"));
    // Nodes in a cycle, outside the scene: the joint's ancestry has no root.
    Doc cycle = skinDoc({});
    cycle.j["nodes"][1]["children"] = {2};  // tip -> hip -> tip
    EXPECT_FALSE(invalidInput([&] { read(cycle.gltf()); }).empty());
    // Two nodes in a cycle outside the scene, which the scene's walk never
    // meets: the skin's ancestry check does.
    Doc apart = skinDoc({});
    const int x = apart.node(json::object());
    const int y = apart.node({{"children", {x}}});
    apart.j["nodes"][static_cast<size_t>(x)]["children"] = {y};
    EXPECT_TRUE(contains(invalidInput([&] { read(apart.gltf()); }), "is its own ancestor"));
    // A child with two parents.
    Doc two = skinDoc({});
    two.node({{"children", {1}}});  // tip is hip's child already
    EXPECT_TRUE(contains(invalidInput([&] { read(two.gltf()); }), "is a child of nodes"));
}

TEST(Skeleton, InstancesMergeOneJointPerName) {
    // The same skin on two nodes: the joints once, parents kept.
    Doc d = skinDoc(kTwoIbms);
    const int second = d.node({{"mesh", 0}, {"skin", 0}, {"translation", {0, 0, 1}}});
    d.j["scenes"][0]["nodes"].push_back(second);
    const ReadResult r = read(d.gltf());
    EXPECT_EQ(r.mesh.joint_names, (std::vector<std::string>{"hip", "tip"}));
    ASSERT_EQ(r.mesh.skeleton.size(), 2u);
    EXPECT_EQ(r.mesh.skeleton[1].parent, 0u);
    EXPECT_FALSE(solidkit::findInvariantViolation(r.mesh).has_value());
}

// A mesh of `parts` unit cubes (8 corners, 12 triangles each) side by side,
// part k at x = 2k.
solidkit::Mesh cubes(size_t parts) {
    solidkit::Mesh m;
    const std::vector<solidkit::Triangle> faces = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                                                   {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
    for (size_t k = 0; k < parts; ++k) {
        const auto base = static_cast<uint32_t>(m.positions.size());
        for (int i = 0; i < 8; ++i)
            m.positions.push_back({2.0 * double(k) + double(i & 1), double(i >> 1 & 1), double(i >> 2 & 1)});
        for (const auto& t : faces) {
            m.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
            m.triangle_parts.push_back(static_cast<uint32_t>(k));
        }
        m.parts.push_back(solidkit::Part{"hull_" + std::to_string(k)});
    }
    return m;
}

nlohmann::json glbJson(const std::string& bytes) {
    uint32_t length;
    std::memcpy(&length, bytes.data() + 12, 4);
    return nlohmann::json::parse(bytes.substr(20, length));
}

TEST(GltfPartWrite, EachPartHasItsOwnColourWhenAsked) {
    const solidkit::Mesh m = cubes(5);
    solidkit::io::WriteOptions options;
    solidkit::io::WriteReport report;
    // Off by default: no invented materials.
    EXPECT_FALSE(glbJson(solidkit::io::encodeMesh(m, Format::Glb, options, report)).contains("materials"));
    options.colour_parts = true;
    const nlohmann::json j = glbJson(solidkit::io::encodeMesh(m, Format::Glb, options, report));
    ASSERT_EQ(j["materials"].size(), 5u);
    std::set<int> used;
    std::set<std::vector<double>> colours;
    for (const nlohmann::json& node : j["nodes"]) {
        const nlohmann::json& primitive = j["meshes"][node["mesh"].get<size_t>()]["primitives"][0];
        ASSERT_TRUE(primitive.contains("material")) << node["name"];
        EXPECT_TRUE(used.insert(primitive["material"].get<int>()).second) << node["name"];
        const auto c = j["materials"][primitive["material"].get<size_t>()]["pbrMetallicRoughness"]["baseColorFactor"]
                           .get<std::vector<double>>();
        ASSERT_EQ(c.size(), 4u);
        for (double x : c) EXPECT_TRUE(x >= 0 && x <= 1) << x;
        // Distinct enough to see: each pair of colours at least 0.1 apart in some channel.
        for (const auto& other : colours) {
            double apart = 0;
            for (size_t i = 0; i < 3; ++i) apart = std::max(apart, std::fabs(other[i] - c[i]));
            EXPECT_GT(apart, 0.1) << node["name"];
        }
        colours.insert(c);
    }
    EXPECT_EQ(used.size(), 5u);
    // The hulls read back as five parts with their names.
    const ReadResult back = solidkit::io::readMeshFromMemory(solidkit::io::encodeMesh(m, Format::Glb, options, report),
                                                             Format::Glb, "parts.glb");
    ASSERT_EQ(back.mesh.parts.size(), 5u);
    EXPECT_EQ(back.mesh.parts[3].name, "hull_3");
}

TEST(GltfPartWrite, PartsOnJointsArePlacedByTheRestTransforms) {
    // Joint 0 "hip" at the root, rotated a quarter turn about z; joint 1 "tip"
    // under it, translated (0, 2, 0) in hip's frame. Part 0 on tip, part 1 on hip.
    solidkit::Mesh m = cubes(2);
    m.joint_names = {"hip", "tip"};
    m.skeleton.resize(2);
    const double h = std::sqrt(0.5);
    m.skeleton[0].rotation = {0, 0, h, h};
    m.skeleton[1].parent = 0;
    m.skeleton[1].translation = {0, 2, 0};
    solidkit::io::WriteOptions options;
    options.part_joints = {1, 0};
    options.colour_parts = true;
    solidkit::io::WriteReport report;
    const std::string bytes = solidkit::io::encodeMesh(m, Format::Glb, options, report);
    const nlohmann::json j = glbJson(bytes);
    ASSERT_EQ(j["nodes"].size(), 2u);
    EXPECT_EQ(j["nodes"][0]["name"], "hip");
    EXPECT_EQ(j["nodes"][1]["name"], "tip");
    EXPECT_EQ(j["nodes"][0]["children"], json({1}));
    EXPECT_EQ(j["scenes"][0]["nodes"], json({0}));
    EXPECT_FALSE(j.contains("skins"));
    // Read back: tip's cube (x 0..1) goes through (0,2,0) then the quarter turn:
    // (x, y, z) -> (-(y + 2), x, z). Hip's cube (x 2..3) through the turn alone.
    const ReadResult back = solidkit::io::readMeshFromMemory(bytes, Format::Glb, "joints.glb");
    ASSERT_EQ(back.mesh.parts.size(), 2u);
    EXPECT_EQ(back.mesh.parts[0].name, "hip");  // scene order: hip's node first
    solidkit::Aabb tip_box, hip_box;
    for (size_t t = 0; t < back.mesh.triangles.size(); ++t)
        for (uint32_t v : back.mesh.triangles[t]) (back.mesh.triangle_parts[t] == 0 ? hip_box : tip_box).grow(back.mesh.positions[v]);
    auto near = [](Vec3 a, Vec3 b) { return std::fabs(a.x - b.x) < 1e-6 && std::fabs(a.y - b.y) < 1e-6 && std::fabs(a.z - b.z) < 1e-6; };
    EXPECT_TRUE(near(tip_box.lo, {-3, 0, 0}) && near(tip_box.hi, {-2, 1, 1}));
    EXPECT_TRUE(near(hip_box.lo, {-1, 2, 0}) && near(hip_box.hi, {0, 3, 1}));
}

TEST(GltfPartWrite, ARootJointsParentTransformIsASkeletonRootNode) {
    solidkit::Mesh m = cubes(1);
    m.joint_names = {"root"};
    m.skeleton.resize(1);
    m.skeleton[0].parent_world.offset = {0, 0, 10};
    solidkit::io::WriteOptions options;
    options.part_joints = {0};
    solidkit::io::WriteReport report;
    const std::string bytes = solidkit::io::encodeMesh(m, Format::Glb, options, report);
    const nlohmann::json j = glbJson(bytes);
    ASSERT_EQ(j["nodes"].size(), 2u);
    EXPECT_EQ(j["nodes"][1]["name"], "skeleton_root");
    EXPECT_EQ(j["nodes"][1]["children"], json({0}));
    const ReadResult back = solidkit::io::readMeshFromMemory(bytes, Format::Glb, "root.glb");
    EXPECT_EQ(solidkit::bounds(back.mesh).lo.z, 10);
}

}  // namespace
